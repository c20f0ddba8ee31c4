/* lv_signal_time_check: every degenerate time column is refused with its cause, and the
 * columns the methods can use pass (a uniform one; a jittered one within the tolerance). */
#include <math.h>
#include <string.h>

#include "liftvib/signal.h"
#include "test_support.h"

static void expect(const double *t, size_t n, double tol, const char *cause) {
  lv_error e;
  assert_int_equal(lv_signal_time_check(t, n, 2, tol, "rec.csv", "time", &e), LV_ERR_INPUT);
  if (!strstr(e.message, cause) || strncmp(e.message, "rec.csv: time column 'time'", 27) != 0)
    fail_msg("message '%s' lacks 'rec.csv: time column 'time'' or '%s'", e.message, cause);
}

static void test_causes(void **state) {
  (void)state;
  const double equal[4] = {1, 1, 1, 1}, repeat[4] = {0, 0.1, 0.1, 0.2},
               reverse[4] = {0.3, 0.2, 0.1, 0}, back[4] = {0, 0.1, 0.2, 0.15},
               gap[5] = {0, 0.1, 0.2, 0.4, 0.5}, nan[3] = {0, NAN, 0.2};
  expect(equal, 0, 0.0, "0 data rows (no data)");
  expect(equal, 1, 0.0, "1 data rows (a single row)");
  expect(equal, 4, 0.0, "all 4 time stamps are equal (1 s)");
  expect(repeat, 4, 0.0, "does not increase at data row 3: time stamp 0.1 s repeated");
  expect(reverse, 4, 0.0, "it decreases from 0.3 to 0 s");
  expect(back, 4, 0.0, "does not increase at data row 4: time goes back (0.15 s after 0.2 s)");
  expect(nan, 3, 0.0, "data row 2 is nan");
  /* mean step 0.5 / 4 = 0.125 s: the first step (0.1 s) is already 20 % off */
  expect(gap, 5, 0.01, "not uniformly sampled: step 0.1 s at data row 2 (t = 0.1 s), mean step 0.125 s");
  lv_error e;
  /* min_n above 2: too few samples for the method */
  assert_int_equal(lv_signal_time_check(gap, 5, 8, 0.0, "r.csv", "t", &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "5 data rows (too few samples); a time series needs at least 8"));
}

static void test_accepted(void **state) {
  (void)state;
  double t[100];
  for (int i = 0; i < 100; i++) t[i] = 0.01 * i + (i % 2 ? 5e-5 : 0.0); /* 0.5 % jitter */
  lv_error e;
  assert_int_equal(lv_signal_time_check(t, 100, 2, 0.01, "r.csv", "t", &e), LV_OK);
  /* the same jitter fails a tolerance below it: the check is not vacuous */
  assert_int_equal(lv_signal_time_check(t, 100, 2, 0.001, "r.csv", "t", &e), LV_ERR_INPUT);
  /* increasing but uneven: fine when uniformity is not asked for (ride, import) */
  const double gap[5] = {0, 0.1, 0.2, 0.4, 0.5};
  assert_int_equal(lv_signal_time_check(gap, 5, 2, 0.0, "r.csv", "t", &e), LV_OK);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_causes), cmocka_unit_test(test_accepted)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
