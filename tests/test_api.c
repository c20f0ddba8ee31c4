/* The api module (include/liftvib/api.h): results, installations, the PSD pipeline's
 * invariants, the sampling-rate check and the commands' columns. That the JSON equals the
 * CLI's is checked by tests/python (the binding against the command line). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/liftvib.h"
#include "test_support.h"

static lv_api_result *table(size_t n, double fs, double (*f)(double)) {
  lv_api_result *r = lv_api_result_create(2, n);
  double *t = malloc(n * sizeof *t), *x = malloc(n * sizeof *x);
  for (size_t i = 0; i < n; i++) {
    t[i] = (double)i / fs;
    x[i] = f(t[i]);
  }
  assert_int_equal(lv_api_result_set(r, 0, "t", t, NULL), LV_OK);
  assert_int_equal(lv_api_result_set(r, 1, "x", x, NULL), LV_OK);
  free(t), free(x);
  return r;
}

static double noise(double t) { /* deterministic, broadband */
  double s = sin(12.9898 * t * 1000.0 + 78.233) * 43758.5453;
  return s - floor(s) - 0.5 + 0.3 * sin(2.0 * M_PI * 7.0 * t);
}

static double tone(double t) { return 2.0 + sin(2.0 * M_PI * 12.5 * t); }
static double constant(double t) { (void)t; return 3.0; }

static void test_result_set(void **state) {
  (void)state;
  lv_api_result *r = lv_api_result_create(2, 3);
  double v[3] = {1, 2, 3};
  lv_error e;
  assert_int_equal(lv_api_result_set(r, 1, "b", v, &e), LV_ERR_INPUT); /* in order */
  assert_int_equal(lv_api_result_set(r, 0, "a", v, &e), LV_OK);
  assert_int_equal(lv_api_result_set(r, 1, "a", v, &e), LV_ERR_INPUT); /* twice */
  assert_non_null(strstr(e.message, "twice"));
  assert_int_equal(lv_api_result_set(r, 1, "b", v, &e), LV_OK);
  assert_int_equal(lv_api_result_set(r, 2, "c", v, &e), LV_ERR_INPUT); /* no room */
  assert_int_equal(lv_api_result_columns(r), 2);
  assert_string_equal(lv_api_result_name(r, 1), "b");
  assert_null(lv_api_result_name(r, 2));
  assert_true(lv_api_result_column(r, 0)[2] == 3.0);
  assert_null(lv_api_result_json(r));
  lv_api_result_free(r);
}

/* Welch with one rectangular segment of the whole record is the periodogram: by Parseval its
 * integral over 0..fs/2 is the variance, to rounding. */
static void test_psd_parseval(void **state) {
  (void)state;
  const size_t n = 2048;
  const double fs = 200.0;
  lv_api_result *in = table(n, fs, noise), *out = NULL;
  lv_error e;
  assert_int_equal(lv_api_psd(in, "synthetic", "x", NULL, 0.0, "welch", 0, (long)n, 0.0, "rect",
                              0, 0.0, &out, &e),
                   LV_OK);
  const double *x = lv_api_result_column(in, 1), *f = lv_api_result_column(out, 0),
               *p = lv_api_result_column(out, 1);
  size_t nf = lv_api_result_rows(out);
  assert_int_equal(nf, n / 2 + 1);
  double mean = 0.0, var = 0.0, integral = 0.0;
  for (size_t i = 0; i < n; i++) mean += x[i] / (double)n;
  for (size_t i = 0; i < n; i++) var += (x[i] - mean) * (x[i] - mean) / (double)n;
  for (size_t k = 0; k < nf; k++) integral += p[k] * fs / (double)n;
  assert_true(test_close(integral, var, 1e-12, 0.0));
  assert_true(f[1] == fs / (double)n);
  assert_non_null(strstr(lv_api_result_json(out), "\"segment\": 2048"));
  lv_api_result_free(out);
  lv_api_result_free(in);
}

/* A tone on a bin of the grid: the Burg and Welch peaks are at its frequency; the band cut
 * at fmax keeps the bins up to it; dB is 10 log10. */
static void test_psd_tone(void **state) {
  (void)state;
  lv_api_result *in = table(4000, 400.0, tone), *out = NULL;
  for (int burg = 0; burg < 2; burg++) {
    assert_int_equal(lv_api_psd(in, NULL, "x", "t", 0.0, burg ? "burg" : NULL, 20, 800, -1.0,
                                NULL, 800, 50.0, &out, NULL),
                     LV_OK);
    const double *f = lv_api_result_column(out, 0), *p = lv_api_result_column(out, 1),
                 *db = lv_api_result_column(out, 2);
    size_t nf = lv_api_result_rows(out), kmax = 0;
    for (size_t k = 0; k < nf; k++) kmax = p[k] > p[kmax] ? k : kmax;
    assert_true(fabs(f[kmax] - 12.5) < 1e-9);
    assert_true(f[nf - 1] <= 50.0 && f[nf - 1] > 49.0);
    assert_true(test_close(db[kmax], 10.0 * log10(p[kmax]), 1e-13, 0.0));
    lv_api_result_free(out);
  }
  lv_api_result_free(in);
}

static void test_psd_errors(void **state) {
  (void)state;
  lv_api_result *in = table(100, 10.0, constant), *out = NULL;
  lv_error e;
  assert_int_equal(lv_api_psd(in, NULL, "x", NULL, 0, NULL, 0, 0, -1, NULL, 0, 0, &out, &e),
                   LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "constant"));
  assert_null(out);
  assert_int_equal(lv_api_psd(in, NULL, "x", NULL, 0, "maxent", 0, 0, -1, NULL, 0, 0, &out, &e),
                   LV_ERR_INPUT);
  assert_string_equal(e.key, "method");
  assert_int_equal(lv_api_psd(in, "rec.csv", "y", NULL, 0, NULL, 0, 0, -1, NULL, 0, 0, &out, &e),
                   LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "rec.csv: no column 'y'"));
  assert_int_equal(lv_api_spectrogram(in, "rec.csv", "x", NULL, 0, NULL, 32, 0.5, 8, 0, NULL, 0,
                                      &out, &e),
                   LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "rec.csv: column 'x' is constant"));
  lv_api_result_free(in);
}

static void test_sampling(void **state) {
  (void)state;
  double t[5] = {1.0, 1.5, 2.0, 2.5, 3.0}, fs, t0;
  lv_error e;
  assert_int_equal(lv_signal_sampling(t, 5, 0.0, "f.csv", "t", &fs, &t0, &e), LV_OK);
  assert_true(fs == 2.0 && t0 == 1.0);
  assert_int_equal(lv_signal_sampling(t, 5, 100.0, "f.csv", "t", &fs, &t0, &e), LV_OK);
  assert_true(fs == 100.0 && t0 == 0.0);
  t[2] = 2.1;
  assert_int_equal(lv_signal_sampling(t, 5, 0.0, "f.csv", "time", &fs, &t0, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "f.csv: time column 'time' is not uniformly sampled"));
  assert_non_null(strstr(e.message, "data row 3"));
  t[2] = 2.0;
  t[4] = 0.0;
  assert_int_equal(lv_signal_sampling(t, 5, 0.0, "f.csv", "t", &fs, &t0, &e), LV_ERR_INPUT);
  assert_int_equal(lv_signal_sampling(t, 1, 0.0, "f.csv", "t", &fs, &t0, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "at least 2"));
}

/* The spectrogram's long form: block after block, frequency fastest; times on the input's
 * clock (the table starts at t = 0 here: block centres inside the record). */
static void test_spectrogram_layout(void **state) {
  (void)state;
  lv_api_result *in = table(2000, 200.0, tone), *out = NULL;
  assert_int_equal(lv_api_spectrogram(in, NULL, "x", NULL, 0, "stft", 100, 0.5, 0, 0, "hann", 200,
                                      &out, NULL),
                   LV_OK);
  const double *t = lv_api_result_column(out, 0), *f = lv_api_result_column(out, 1);
  const char *js = lv_api_result_json(out);
  assert_non_null(strstr(js, "\"n_frequencies\": 101"));
  size_t nf = 101, nt = lv_api_result_rows(out) / nf;
  assert_int_equal(nt * nf, lv_api_result_rows(out));
  assert_true(nt > 30);
  /* fs from the time stamps: 1 / their mean step, 200 Hz to rounding */
  assert_true(t[0] == t[nf - 1] && t[nf] > t[0] && f[nf] == 0.0);
  assert_true(test_close(f[1], 1.0, 1e-14, 0.0) && test_close(t[nf] - t[0], 0.25, 1e-13, 0.0));
  assert_true(t[0] > 0.0 && t[(nt - 1) * nf] < 10.0);
  lv_api_result_free(out);
  lv_api_result_free(in);
}

static void test_installations_and_modes(void **state) {
  (void)state;
  lv_error e;
  lv_installation *d = lv_api_installation_default();
  char *yaml = lv_api_installation_yaml(d, &e);
  assert_non_null(strstr(yaml, "mass: 70.5"));
  lv_api_free(yaml);
  lv_installation *j = lv_api_installation_parse(
      "{\"roping\": \"1:1\", \"rope\": {\"linear_density\": 0.095, \"axial_stiffness\": 1e6, "
      "\"length\": 8.6}, \"car\": {\"mass\": 70.5}, \"counterweight\": {\"mass\": 33}, "
      "\"sheave\": {\"radius\": 0.065, \"inertia\": 0.3385}}",
      "<dict>", &e);
  assert_non_null(j);
  lv_api_result *a = NULL, *b = NULL;
  assert_int_equal(lv_api_modes(d, 6.6, NAN, NULL, -1, 4, 0.0, &a, &e), LV_OK);
  assert_int_equal(lv_api_modes(j, 6.6, NAN, "dpm", -1, 4, 0.0, &b, &e), LV_OK);
  assert_string_equal(lv_api_result_json(a), lv_api_result_json(b)); /* the same rig */
  assert_non_null(strstr(lv_api_result_json(a), "\"frequency_hz\": 9.2499"));
  assert_int_equal(lv_api_result_columns(a), 0);
  lv_api_result_free(a);
  lv_api_result_free(b);
  assert_int_equal(lv_api_modes(d, 6.6, 2.0, NULL, -1, 4, 0.0, &a, &e), LV_ERR_INPUT);
  assert_null(a);
  assert_int_equal(lv_api_modes(d, 6.6, NAN, "xfem", -1, 4, 0.0, &a, &e), LV_ERR_INPUT);
  assert_string_equal(e.key, "model");
  lv_installation *bad = lv_api_installation_parse("roping: \"1:1\"\nrope: {length: -1}\n",
                                                   "<dict>", &e);
  assert_null(bad);
  assert_string_equal(e.file, "<dict>");
  assert_true(e.line > 0);
  lv_api_installation_free(j);
  lv_api_installation_free(d);
}

/* Sweep columns: the two rope lengths add up to the hoist sum at every position; the rigid
 * mode is at 0 Hz; names as in the CSV. */
static void test_sweep_columns(void **state) {
  (void)state;
  lv_installation *d = lv_api_installation_default();
  lv_api_result *r = NULL;
  lv_error e;
  assert_int_equal(lv_api_sweep(d, NULL, NAN, NAN, 9, "dpm,lpm", -1, 4, &r, &e), LV_OK);
  assert_int_equal(lv_api_result_columns(r), 2 + 4 + 4);
  assert_string_equal(lv_api_result_name(r, 2), "dpm_f1");
  assert_string_equal(lv_api_result_name(r, 9), "lpm_f4");
  const double *c = lv_api_result_column(r, 0), *w = lv_api_result_column(r, 1),
               *f1 = lv_api_result_column(r, 2);
  double sum = lv_installation_hoist_sum(d);
  assert_true(test_close(c[0], 6.6, 1e-15, 0.0) && test_close(c[8], 2.1, 1e-14, 0.0)); /* the travel */
  for (size_t i = 0; i < 9; i++) {
    assert_true(test_close(c[i] + w[i], sum, 1e-14, 0.0));
    assert_true(fabs(f1[i]) < 1e-6);
  }
  lv_api_result_free(r);
  assert_int_equal(lv_api_sweep(d, "sideways", NAN, NAN, 9, NULL, -1, 4, &r, &e), LV_ERR_INPUT);
  assert_string_equal(e.key, "by");
  lv_api_installation_free(d);
}

/* A run cut short holds no whole travel: no ride values, the reason for the JSON. */
static void test_simulate_short(void **state) {
  (void)state;
  lv_installation *d = lv_api_installation_default();
  lv_api_result *r = NULL;
  lv_error e;
  assert_int_equal(lv_api_simulate_with(d, NULL, -1, -1, 500.0, 0, 0, NULL, 1, 1, 0.5, &r, &e),
                   LV_OK);
  assert_int_equal(lv_api_result_rows(r), 251); /* 0.5 s at 500 Hz, both ends */
  assert_string_equal(lv_api_result_name(r, 0), "t");
  assert_true(lv_api_result_column(r, 0)[250] == 0.5);
  assert_non_null(strstr(lv_api_result_json(r), "\"ride\": null"));
  assert_non_null(strstr(lv_api_result_json(r), "before the travel ends"));
  assert_int_equal(lv_api_result_warnings(r), 0);
  lv_api_result_free(r);
  assert_int_equal(lv_api_simulate_with(d, "lpm", -1, 3, 0, 0, 0, NULL, 1, 1, 0.5, &r, &e),
                   LV_ERR_INPUT);
  assert_string_equal(e.key, "modes");
  lv_api_installation_free(d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_result_set),         cmocka_unit_test(test_psd_parseval),
      cmocka_unit_test(test_psd_tone),           cmocka_unit_test(test_psd_errors),
      cmocka_unit_test(test_sampling),           cmocka_unit_test(test_spectrogram_layout),
      cmocka_unit_test(test_installations_and_modes), cmocka_unit_test(test_sweep_columns),
      cmocka_unit_test(test_simulate_short),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
