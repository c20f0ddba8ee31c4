/* Real-recording handling of the ride evaluation: resampling of irregular time stamps, gaps,
 * repeated and decreasing stamps, clipping, and the errors for signals that cannot be evaluated
 * (each must say what is needed). References: exact linear interpolation of a straight line,
 * and the message texts. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/ride.h"
#include "test_support.h"

#define PI 3.14159265358979323846

static int has_warning(const lv_ride_warnings *w, const char *text) {
  for (int i = 0; i < w->n; i++)
    if (strstr(w->msg[i], text)) return 1;
  return 0;
}

/* A short travel: 1 s rest, 2 s at +0.5, 2 s constant, 2 s at -0.5 (smoothed by raised cosine
 * edges of 0.5 s), 1 s rest, on top of gravity. */
static double travel(double t) {
  double a = 0.0;
  if (t > 1.0 && t < 3.0) a = 0.5 * fmin(1.0, fmin(t - 1.0, 3.0 - t) / 0.5);
  if (t > 5.0 && t < 7.0) a = -0.5 * fmin(1.0, fmin(t - 5.0, 7.0 - t) / 0.5);
  return 9.81 + a;
}

static void test_resample(void **state) {
  (void)state;
  size_t n = 1000;
  double *t = malloc(n * sizeof *t), *x = malloc(n * sizeof *x), *y;
  size_t ny;
  double fs, t0;
  lv_ride_warnings w = {0};
  /* uniform with print jitter below 1 %: copied, fs from the mean step */
  for (size_t i = 0; i < n; i++) {
    t[i] = 5.0 + (double)i / 100.0 + ((i % 2) ? 5e-5 : 0.0);
    x[i] = 2.0 * t[i];
  }
  assert_int_equal(lv_ride_resample(t, x, n, 0, &y, &ny, &fs, &t0, &w, NULL), LV_OK);
  assert_int_equal((int)ny, (int)n);
  assert_close(fs, 100.0, 1e-3, 0.0);
  assert_close(t0, 5.0, 1e-15, 0.0);
  assert_int_equal(w.n, 0);
  free(y);
  /* phone-like jitter (steps 8-12 ms) and one 0.2 s gap: resampled at the median step with
   * linear interpolation, which is exact for a straight line */
  double tt = 0.0;
  for (size_t i = 0; i < n; i++) {
    t[i] = tt;
    x[i] = 3.0 * tt + 1.0;
    tt += (i == 500) ? 0.2 : 0.008 + 0.004 * (double)((i * 7) % 5) / 4.0;
  }
  assert_int_equal(lv_ride_resample(t, x, n, 0, &y, &ny, &fs, &t0, &w, NULL), LV_OK);
  assert_true(has_warning(&w, "irregular time stamps"));
  assert_true(has_warning(&w, "1 gaps longer than 5 sampling steps (longest 0.2 s"));
  for (size_t i = 0; i < ny; i++) assert_close(y[i], 3.0 * ((double)i / fs) + 1.0, 1e-12, 1.0);
  assert_true((double)(ny - 1) / fs <= t[n - 1] + 1e-12);
  free(y);
  /* repeated stamps are dropped */
  memset(&w, 0, sizeof w);
  for (size_t i = 0; i < n; i++) t[i] = (double)(i - (i == 10)) / 100.0;
  assert_int_equal(lv_ride_resample(t, x, n, 0, &y, &ny, &fs, &t0, &w, NULL), LV_OK);
  assert_true(has_warning(&w, "1 repeated time stamps"));
  free(y);
  /* decreasing stamps and non-finite values are errors naming the sample */
  lv_error err;
  t[10] = t[8];
  assert_int_equal(lv_ride_resample(t, x, n, 0, &y, &ny, &fs, &t0, &w, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "decrease at sample 11"));
  t[10] = 0.1;
  x[3] = NAN;
  assert_int_equal(lv_ride_resample(t, x, n, 0, &y, &ny, &fs, &t0, &w, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "sample 4"));
  free(t);
  free(x);
}

/* Issue 18: 40-byte files whose median step is tiny against their span asked for 1e8..1e21
 * samples (3.9 GB, 800 GB, a size_t overflow and a heap overflow). Refused before allocating. */
static void test_resample_bounds(void **state) {
  (void)state;
  const double spans[3][4] = {{0, 1e-6, 2e-6, 100}, {0, 1e-9, 2e-9, 100}, {0, 1e-15, 2e-15, 1e6}};
  double x[4] = {0, 0, 0, 0};
  double *y = NULL, fs, t0;
  size_t ny;
  lv_ride_warnings w;
  lv_error err;
  for (int i = 0; i < 3; i++) {
    memset(&w, 0, sizeof w);
    assert_int_equal(lv_ride_resample(spans[i], x, 4, 0, &y, &ny, &fs, &t0, &w, &err),
                     LV_ERR_INPUT);
    assert_null(y);
    assert_non_null(strstr(err.message, "interpolated across gaps"));
  }
  /* within the ratio but beyond an explicit budget: the estimate is in the message */
  enum { N = 1000 };
  double *t = malloc(N * sizeof *t), *v = calloc(N, sizeof *v);
  for (size_t i = 0; i < N; i++) t[i] = (double)i * 0.01 + (i % 2 ? 0.001 : 0.0);
  memset(&w, 0, sizeof w);
  assert_int_equal(lv_ride_resample(t, v, N, 1024, &y, &ny, &fs, &t0, &w, &err), LV_ERR_INPUT);
  assert_string_equal(err.message, "resampling to 909 samples needs about 7.1 KiB, more than the "
                                   "memory budget of 1 KiB (raise it with --max-memory)");
  assert_int_equal(lv_ride_resample(t, v, N, 0, &y, &ny, &fs, &t0, &w, &err), LV_OK);
  free(y);
  free(t);
  free(v);
}

static void test_errors(void **state) {
  (void)state;
  double fs = 200.0;
  size_t n = (size_t)(8.0 * fs);
  double *a = malloc(n * sizeof *a);
  for (size_t i = 0; i < n; i++) a[i] = travel((double)i / fs);
  lv_ride_options o;
  lv_ride_options_default(&o);
  lv_ride_result r;
  lv_error err;
  /* the travel itself evaluates (5e-3: the low-pass overshoots a little at the ramp kinks) */
  assert_int_equal(lv_ride_evaluate(a, n, fs, &o, &r, &err), LV_OK);
  assert_close(r.acceleration_max, 0.5, 5e-3, 0.0);
  assert_close(r.speed_max, 0.75, 5e-3, 0.0); /* 0.5 m/s^2 over 1.5 s net */
  lv_ride_result_free(&r);
  /* too low a rate */
  assert_int_equal(lv_ride_evaluate(a, n, 30.0, &o, &r, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "too low: ride quality needs at least 40 Hz"));
  /* too short */
  assert_int_equal(lv_ride_evaluate(a, 300, fs, &o, &r, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "too short"));
  assert_non_null(strstr(err.message, "at least 2 s"));
  /* starting at constant speed: only part of a travel */
  assert_int_equal(lv_ride_evaluate(a + (size_t)(3.5 * fs), n - (size_t)(3.5 * fs), fs, &o, &r, &err),
                   LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "only part of a travel"));
  /* starting in the middle of the acceleration */
  assert_int_equal(lv_ride_evaluate(a + (size_t)(2.0 * fs), n - (size_t)(2.0 * fs), fs, &o, &r, &err),
                   LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "starts during the travel"));
  /* no travel: gravity and noise only */
  double *q = malloc(n * sizeof *q);
  for (size_t i = 0; i < n; i++) q[i] = 9.81 + 0.01 * sin(2 * PI * 3.0 * (double)i / fs);
  assert_int_equal(lv_ride_evaluate(q, n, fs, &o, &r, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "no travel found"));
  /* horizontal without the vertical signal */
  o.axis = LV_RIDE_AXIS_Y;
  assert_int_equal(lv_ride_evaluate(q, n, fs, &o, &r, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "vertical acceleration"));
  o.axis = LV_RIDE_AXIS_Z;
  /* non-finite sample */
  a[17] = INFINITY;
  assert_int_equal(lv_ride_evaluate(a, n, fs, &o, &r, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "sample 18"));
  a[17] = 9.81;
  /* clipping: a sensor limited at 10.2 m/s^2 with a 6 Hz vibration riding on the
   * acceleration: repeated runs at the limit are reported, the evaluation still runs */
  for (size_t i = 0; i < n; i++) {
    double t = (double)i / fs;
    a[i] = fmin(travel(t) + 0.1 * sin(2 * PI * 6.0 * t), 10.2);
  }
  assert_int_equal(lv_ride_evaluate(a, n, fs, &o, &r, &err), LV_OK);
  assert_true(has_warning(&r.warnings, "clipping"));
  lv_ride_result_free(&r);
  /* a low rate is accepted with a warning about the band */
  size_t n2 = (size_t)(8.0 * 50.0);
  for (size_t i = 0; i < n2; i++) a[i] = travel((double)i / 50.0);
  assert_int_equal(lv_ride_evaluate(a, n2, 50.0, &o, &r, &err), LV_OK);
  assert_true(has_warning(&r.warnings, "covers only 0.4-25 Hz"));
  lv_ride_result_free(&r);
  free(a);
  free(q);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_resample),
      cmocka_unit_test(test_errors),
      cmocka_unit_test(test_resample_bounds),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
