/* Free-decay identification on synthetic records with known frequency and damping: clean,
 * with noise, an offset and a second mode, at the thesis's 16384 Hz, and the error cases. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/identify.h"
#include "test_support.h"

static double gauss(unsigned long long *s) {
  /* Box-Muller on a 64-bit LCG: deterministic noise */
  double u[2];
  for (int k = 0; k < 2; k++) {
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    u[k] = ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
  }
  return sqrt(-2.0 * log(u[0])) * cos(2.0 * M_PI * u[1]);
}

/* zero until t_imp, then A e^{-zeta wn t} sin(wd t) (+ a second mode) + offset + noise */
static double *decay_signal(size_t n, double fs, double t_imp, double fn, double zeta,
                            double offset, double noise_std, double f2, double a2) {
  double *x = malloc(n * sizeof *x), wn = 2 * M_PI * fn, wd = wn * sqrt(1 - zeta * zeta);
  unsigned long long s = 42;
  for (size_t i = 0; i < n; i++) {
    double t = (double)i / fs - t_imp, v = 0.0;
    if (t >= 0) {
      v = exp(-zeta * wn * t) * sin(wd * t);
      if (a2 > 0) v += a2 * exp(-0.02 * 2 * M_PI * f2 * t) * sin(2 * M_PI * f2 * t);
    }
    x[i] = v + offset + noise_std * gauss(&s);
  }
  return x;
}

static void test_clean(void **state) {
  (void)state;
  size_t n = 4 * 2048;
  double *x = decay_signal(n, 2048.0, 0.5, 9.9, 0.036, 0.0, 0.0, 0, 0);
  lv_identify_decay_result r;
  lv_error e;
  assert_int_equal(lv_identify_decay(x, n, 2048.0, NULL, &r, &e), LV_OK);
  double fd = 9.9 * sqrt(1 - 0.036 * 0.036);
  /* The phase of the analytic signal of a clean damped sinusoid grows exactly as wd t; the
   * fit is limited by the envelope's edge effects: 1e-3 is 1/70 of the half-power bandwidth
   * 2 zeta f. The Burg peak of a decaying (non-stationary) window is biased by up to a few per
   * cent (Burg assumes stationarity); it only locates the mode: 5 %. */
  assert_close(r.frequency_hz, fd, 1e-3, 0);
  assert_close(r.burg_frequency_hz, fd, 0.05, 0);
  assert_close(r.natural_frequency_hz, 9.9, 1e-3, 0);
  assert_close(r.peak_frequency_hz, fd, 1e-3, 0);
  /* noise-free: the band-pass passes a damped exponential unchanged once its own (much faster)
   * transient has gone, so both estimates are exact up to the peak interpolation at 200
   * samples per period (1 %) */
  assert_close(r.zeta_logdec, 0.036, 0.01, 0);
  assert_close(r.zeta_envelope, 0.036, 0.01, 0);
  assert_true(r.zeta_logdec_std < 0.001);
  assert_true(r.n_peaks >= 10);
  assert_close(r.t_from, 0.5 + 0.25 / fd, 0.05, 0); /* first peak after the impact */
  free(x);
}

static void test_noisy(void **state) {
  (void)state;
  /* offset 0.3, white noise 1 % of the initial amplitude, second mode at 47 Hz of amplitude
   * 0.3: the band-pass removes the mode and most of the noise; with 3 s of decay the
   * estimates must stay within 5 % of the truth (the noise's share of the fitted log-amplitude
   * is about 1 % / 0.05 floor = 20 % at the last cycles, averaged over ~ 20 cycles) */
  size_t n = 4 * 1024;
  double *x = decay_signal(n, 1024.0, 0.3, 9.6, 0.041, 0.3, 0.01, 47.0, 0.3);
  lv_identify_decay_result r;
  lv_error e;
  assert_int_equal(lv_identify_decay(x, n, 1024.0, NULL, &r, &e), LV_OK);
  assert_close(r.natural_frequency_hz, 9.6, 0.005, 0);
  assert_close(r.zeta_logdec, 0.041, 0.05, 0);
  assert_close(r.zeta_envelope, 0.041, 0.05, 0);
  assert_true(r.spread < 0.1 * 0.041);
  free(x);
}

static void test_fast_sampling(void **state) {
  (void)state;
  /* 16384 Hz as the thesis's acquisition: the spectrum is taken after decimation */
  size_t n = 3 * 16384;
  double *x = decay_signal(n, 16384.0, 0.2, 5.7, 0.07, -0.05, 0.002, 0, 0);
  lv_identify_decay_opts o;
  lv_identify_decay_opts_default(&o);
  o.from = 0.2;
  o.to = 2.9;
  lv_identify_decay_result r;
  lv_error e;
  assert_int_equal(lv_identify_decay(x, n, 16384.0, &o, &r, &e), LV_OK);
  assert_true(r.decimation > 1);
  assert_close(r.natural_frequency_hz, 5.7, 0.005, 0);
  assert_close(r.damping_ratio, 0.07, 0.05, 0);
  free(x);
}

static void test_damper(void **state) {
  (void)state;
  /* eq 5.53 closed form; and the thesis: zeta 0.036 on the 33 kg rig gives about 148 kg/s,
   * which implies omega = 148 / (2 0.036 33) = 62.3 rad/s (9.9 Hz, the 33 kg frequencies of
   * Table 6.2 are 9.6..14 Hz) */
  assert_close(lv_identify_guide_damper(0.036, 10.0, 33.0), 2 * 0.036 * 2 * M_PI * 10 * 33, 1e-15,
               0);
  assert_close(lv_identify_guide_damper(0.036, 62.29 / (2 * M_PI), 33.0), 148.0, 1e-3, 0);
}

static void test_errors(void **state) {
  (void)state;
  lv_identify_decay_result r;
  lv_error e;
  size_t n = 2048;
  double *x = decay_signal(n, 1024.0, 0.1, 10.0, 0.03, 0, 0, 0, 0);
  lv_identify_decay_opts o;
  lv_identify_decay_opts_default(&o);
  o.from = 0.5;
  o.to = 0.7; /* two periods */
  assert_int_equal(lv_identify_decay(x, n, 1024.0, &o, &r, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "too short"));
  o.from = 5.0;
  o.to = NAN;
  assert_int_equal(lv_identify_decay(x, n, 1024.0, &o, &r, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "outside"));
  assert_int_equal(lv_identify_decay(x, 10, 1024.0, NULL, &r, &e), LV_ERR_INPUT);
  x[100] = NAN;
  assert_int_equal(lv_identify_decay(x, n, 1024.0, NULL, &r, &e), LV_ERR_INPUT);
  free(x);
  /* an undamped tone has no decay: no cycle falls below the floor, but the fits report ~0;
   * pure noise has no dominant mode: few cycles above the floor or a spectral edge maximum */
  double *w = decay_signal(n, 1024.0, 10.0, 10.0, 0.03, 0.0, 1.0, 0, 0);
  lv_status st = lv_identify_decay(w, n, 1024.0, NULL, &r, &e);
  assert_int_not_equal(st, LV_OK);
  free(w);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_clean),  cmocka_unit_test(test_noisy),
      cmocka_unit_test(test_fast_sampling), cmocka_unit_test(test_damper),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
