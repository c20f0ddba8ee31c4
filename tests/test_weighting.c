/* ISO 2631-1 frequency weightings Wk and Wd (include/liftvib/weighting.h).
 * Independent references: (1) the published one-third-octave table (ISO 2631-1:1997 Table 3,
 * values as recalled, see docs/ride-quality.md), (2) the analog transfer function written out
 * again here from the ISO 8041 definition with complex arithmetic (not the library's code), and
 * (3) the steady-state amplitude of a filtered sinusoid. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/weighting.h"
#include "test_support.h"

#define PI 3.14159265358979323846

/* One-third-octave nominal frequencies (Hz) and the weighting factors x 1000 of ISO 2631-1
 * Table 3 (the table is computed at the nominal frequencies). */
static const double NOMINAL[] = {0.1,  0.125, 0.16, 0.2,  0.25, 0.315, 0.4, 0.5, 0.63, 0.8,
                                 1,    1.25,  1.6,  2,    2.5,  3.15,  4,   5,   6.3,  8,
                                 10,   12.5,  16,   20,   25,   31.5,  40,  50,  63,   80,
                                 100,  125,   160,  200,  250,  315,   400};
static const double TABLE_WK[] = {31.2, 48.6, 79.0, 121,  182,  263,  352,  418,  459, 477,
                                  482,  484,  494,  531,  631,  804,  967,  1039, 1054, 1036,
                                  988,  902,  768,  636,  513,  405,  314,  246,  186,  132,
                                  88.7, 54.0, 28.5, 15.2, 7.90, 3.98, 1.95};
static const double TABLE_WD[] = {62.4, 97.3, 158,  243,  365,  530,  713,  853,  944,  992,
                                  1011, 1008, 968,  890,  776,  642,  512,  409,  323,  253,
                                  202,  161,  125,  100,  80.0, 63.2, 49.4, 38.8, 29.5, 21.1,
                                  14.1, 8.63, 4.55, 2.43, 1.26, 0.64, 0.31};
#define NBANDS (sizeof NOMINAL / sizeof NOMINAL[0])

/* One unit of the last printed digit of a table value (3 significant digits, 4 above 1000,
 * 2 below 1). */
static double last_digit(double v) {
  if (v >= 1000.0) return 1.0;
  if (v < 1.0) return 0.01;
  return pow(10.0, floor(log10(v)) - 2.0);
}

/* ISO 8041 written out independently: p = j 2 pi f. */
static double complex reference(lv_weighting_type type, double f) {
  double complex p = CMPLX(0.0, 2.0 * PI * f);
  double w1 = 2 * PI * 0.4, w2 = 2 * PI * 100.0;
  double complex hh = 1.0 / (1.0 + sqrt(2.0) * w1 / p + (w1 / p) * (w1 / p));
  double complex hl = 1.0 / (1.0 + sqrt(2.0) * p / w2 + (p / w2) * (p / w2));
  double f34 = type == LV_WEIGHTING_WK ? 12.5 : 2.0, w3 = 2 * PI * f34, w4 = w3;
  double complex ht = (1.0 + p / w3) / (1.0 + p / (0.63 * w4) + (p / w4) * (p / w4));
  double complex hs = 1.0;
  if (type == LV_WEIGHTING_WK) {
    double w5 = 2 * PI * 2.37, w6 = 2 * PI * 3.35;
    hs = (1.0 + p / (0.91 * w5) + (p / w5) * (p / w5)) /
         (1.0 + p / (0.91 * w6) + (p / w6) * (p / w6)) * (w5 / w6) * (w5 / w6);
  }
  return hh * hl * ht * hs;
}

/* The analog definition reproduces the published table. Tolerance: one unit of the printed
 * last digit (half a unit is the rounding; the other half covers the values recalled from the
 * standard that are printed rounded the other way, e.g. Wk 1.25 Hz = 484.55 printed 484). */
static void test_analog_matches_table(void **state) {
  (void)state;
  for (int t = 0; t < 2; t++) {
    lv_weighting_params p;
    assert_int_equal(lv_weighting_params_get((lv_weighting_type)t, &p, NULL), LV_OK);
    const double *tab = t == 0 ? TABLE_WK : TABLE_WD;
    for (size_t i = 0; i < NBANDS; i++) {
      double h = 1000.0 * lv_weighting_analog_mag(&p, NOMINAL[i]);
      if (fabs(h - tab[i]) > last_digit(tab[i]))
        fail_msg("%s at %g Hz: %.4f, table %g", lv_weighting_name((lv_weighting_type)t),
                 NOMINAL[i], h, tab[i]);
      /* library analog function against the independent complex formula: rounding only */
      double re, im;
      lv_weighting_analog(&p, NOMINAL[i], &re, &im);
      double complex r = reference((lv_weighting_type)t, NOMINAL[i]);
      assert_close(re, creal(r), 1e-12, 1e-12 * cabs(r));
      assert_close(im, cimag(r), 1e-12, 1e-12 * cabs(r));
    }
  }
  /* the landmarks of model-notes.md section 5 */
  lv_weighting_params k;
  lv_weighting_params_get(LV_WEIGHTING_WK, &k, NULL);
  assert_close(lv_weighting_analog_mag(&k, 1.0), 0.48, 0.01, 0.0);
  assert_close(lv_weighting_analog_mag(&k, 50.0), 0.25, 0.02, 0.0);
  assert_true(lv_weighting_analog_mag(&k, 6.0) > 1.05);
}

/* The digital magnitude is within 1 % of the analog one for 0.1 Hz <= f <= 0.3 fs (the
 * documented LV_WEIGHTING_ACCURATE_FRACTION), from the lowest accepted rate to 20 kHz, on a
 * dense log grid; and within 1 % + one printed digit of the table at every band up to 0.3 fs. */
static void test_digital_accuracy(void **state) {
  (void)state;
  const double rates[] = {20, 25, 32, 50, 64, 100, 128, 200, 256, 400, 500, 512,
                          1000, 1024, 2000, 2048, 4096, 5000, 8192, 10000, 16384, 20000};
  for (int t = 0; t < 2; t++) {
    const double *tab = t == 0 ? TABLE_WK : TABLE_WD;
    for (size_t r = 0; r < sizeof rates / sizeof rates[0]; r++) {
      double fs = rates[r], fmax = LV_WEIGHTING_ACCURATE_FRACTION * fs;
      lv_signal_sos sos;
      assert_int_equal(lv_weighting_design((lv_weighting_type)t, fs, &sos, NULL), LV_OK);
      assert_int_equal((int)sos.nsections, t == 0 ? 4 : 3);
      for (int i = 0; i <= 1000; i++) {
        double f = 0.1 * pow(fmax / 0.1, i / 1000.0), re, im;
        lv_signal_sos_freqz(&sos, f, fs, &re, &im);
        double e = hypot(re, im) / cabs(reference((lv_weighting_type)t, f)) - 1.0;
        if (fabs(e) > 0.01)
          fail_msg("%s fs %g Hz: digital/analog - 1 = %+.4f at %g Hz (%.3f fs)",
                   lv_weighting_name((lv_weighting_type)t), fs, e, f, f / fs);
      }
      for (size_t i = 0; i < NBANDS && NOMINAL[i] <= fmax; i++) {
        double re, im;
        lv_signal_sos_freqz(&sos, NOMINAL[i], fs, &re, &im);
        double h = 1000.0 * hypot(re, im);
        if (fabs(h - tab[i]) > 0.01 * tab[i] + last_digit(tab[i]))
          fail_msg("%s fs %g Hz at %g Hz: %.4f, table %g", lv_weighting_name((lv_weighting_type)t),
                   fs, NOMINAL[i], h, tab[i]);
      }
      /* stable: every pole pair inside the unit circle (a2 = |pole|^2 < 1) */
      for (size_t s = 0; s < sos.nsections; s++) assert_true(fabs(sos.coef[6 * s + 5]) < 1.0);
      lv_signal_sos_free(&sos);
    }
  }
}

/* A sinusoid filtered in the time domain settles to amplitude |H(f)|: the sections are applied
 * as designed. Settling: the slowest pole (0.4 Hz high-pass, time constant ~0.56 s) has decayed
 * to < 1e-7 after 10 s; the amplitude is read from the last 2 s by least squares on sin/cos,
 * exact for a pure tone up to rounding. */
static void test_time_domain_gain(void **state) {
  (void)state;
  double fs = 1000.0, freqs[] = {1.0, 6.3, 20.0};
  size_t n = 12000;
  double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
  assert_non_null(x);
  assert_non_null(y);
  for (int t = 0; t < 2; t++)
    for (int k = 0; k < 3; k++) {
      double f = freqs[k];
      for (size_t i = 0; i < n; i++) x[i] = sin(2 * PI * f * (double)i / fs);
      assert_int_equal(lv_weighting_apply((lv_weighting_type)t, fs, x, n, y, NULL), LV_OK);
      double ss = 0, sc = 0, cc = 0, ys = 0, yc = 0;
      for (size_t i = n - 2000; i < n; i++) {
        double s = sin(2 * PI * f * (double)i / fs), c = cos(2 * PI * f * (double)i / fs);
        ss += s * s; sc += s * c; cc += c * c; ys += y[i] * s; yc += y[i] * c;
      }
      double det = ss * cc - sc * sc, a = (ys * cc - yc * sc) / det, b = (ss * yc - sc * ys) / det;
      lv_signal_sos sos;
      lv_weighting_design((lv_weighting_type)t, fs, &sos, NULL);
      double re, im;
      lv_signal_sos_freqz(&sos, f, fs, &re, &im);
      assert_close(hypot(a, b), hypot(re, im), 1e-6, 0.0);
      lv_signal_sos_free(&sos);
    }
  free(x);
  free(y);
}

static void test_bad_input(void **state) {
  (void)state;
  lv_signal_sos sos;
  lv_error err;
  assert_int_equal(lv_weighting_design(LV_WEIGHTING_WK, 10.0, &sos, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "at least 20 Hz"));
  assert_int_equal(lv_weighting_design(LV_WEIGHTING_WK, NAN, &sos, &err), LV_ERR_INPUT);
  assert_int_equal(lv_weighting_design((lv_weighting_type)7, 100.0, &sos, &err), LV_ERR_INPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_analog_matches_table),
      cmocka_unit_test(test_digital_accuracy),
      cmocka_unit_test(test_time_domain_gain),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
