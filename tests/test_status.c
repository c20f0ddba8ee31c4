/* Error reports: message layout and exit codes. */
#include <stdio.h>
#include <string.h>

#include "liftvib/liftvib.h"
#include "test_support.h"

static void test_error_at_layout(void **state) {
  (void)state;
  lv_error e;
  lv_status st = lv_error_at(&e, LV_ERR_INPUT, "lab.yaml", 12, "car.mass", "must be > 0 kg (got %g)",
                             -3.0);
  assert_int_equal(st, LV_ERR_INPUT);
  assert_string_equal(e.message, "lab.yaml:12: car.mass: must be > 0 kg (got -3)");
  assert_int_equal(e.line, 12);
  assert_string_equal(e.key, "car.mass");
  lv_error_at(&e, LV_ERR_INPUT, NULL, 0, "x", "bad");
  assert_string_equal(e.message, "x: bad");
}

static void test_exit_codes(void **state) {
  (void)state;
  assert_int_equal(lv_status_exit_code(LV_OK), 0);
  assert_int_equal(lv_status_exit_code(LV_ERR_INPUT), 2);
  assert_int_equal(lv_status_exit_code(LV_ERR_NUMERIC), 1);
  assert_true(strlen(lv_status_str(LV_ERR_NUMERIC)) > 0);
}

static void test_outfile_atomic(void **state) {
  (void)state;
  const char *path = test_scratch_path("atomic.txt");
  remove(path);
  lv_outfile out;
  lv_error e;
  assert_int_equal(lv_outfile_open(&out, path, &e), LV_OK);
  fprintf(out.fp, "hello\n");
  FILE *probe = fopen(path, "r");
  assert_null(probe); /* nothing at the final name before commit */
  assert_int_equal(lv_outfile_commit(&out, &e), LV_OK);
  probe = fopen(path, "r");
  assert_non_null(probe);
  fclose(probe);
  /* abort leaves the previous file untouched and no temporary behind */
  assert_int_equal(lv_outfile_open(&out, path, &e), LV_OK);
  fprintf(out.fp, "half");
  char tmp[4096];
  snprintf(tmp, sizeof tmp, "%s", out.tmp_path);
  lv_outfile_abort(&out);
  assert_null(fopen(tmp, "r"));
  char line[64] = {0};
  probe = fopen(path, "r");
  assert_non_null(fgets(line, sizeof line, probe));
  fclose(probe);
  assert_string_equal(line, "hello\n");
  assert_int_not_equal(lv_outfile_open(&out, "/dev/null/x.csv", &e), LV_OK);
}

/* Binary input quoted in a message is escaped, valid UTF-8 kept (issue 18). */
static void test_message_sanitized(void **state) {
  (void)state;
  lv_error err;
  lv_error_set(&err, LV_ERR_INPUT, "field '%s'", "a\x01\xff\x1b[31m\xc3\xa9z");
  assert_string_equal(err.message, "field 'a\\x01\\xFF\\x1B[31m\xc3\xa9z'");
  lv_error_at(&err, LV_ERR_INPUT, "f\x7f.csv", 2, "k", "x");
  assert_string_equal(err.message, "f\\x7F.csv:2: k: x");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_error_at_layout),
      cmocka_unit_test(test_exit_codes),
      cmocka_unit_test(test_outfile_atomic),
      cmocka_unit_test(test_message_sanitized),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
