/* Tests of the torque ripple (eq 5.10 generalised) and of the excitation
 * frequencies: at constant speed each term must show up at its frequency
 * with its amplitude and phase (direct DFT at the known frequency), and the
 * frequency formulas must reproduce the values worked out by hand in
 * docs/model-notes section 4 and the 2:1 erratum of section 3. */
#include <math.h>
#include <string.h>

#include "liftvib/drive.h"
#include "test_support.h"

static const double PI = 3.14159265358979323846;

static void lab_params(lv_drive_params *p) {
  memset(p, 0, sizeof *p);
  p->pole_pairs = 6;
  p->resistance = 0.33;
  p->inductance_d = 8.5e-3;
  p->inductance_q = 11.7e-3;
  p->flux_pm = sqrt(2.0) * 0.83;
  p->torque_constant = 10.44;
  p->inertia = 0.78;
  p->sheave_radius = 0.065;
  p->roping = 1;
  p->n_ripple = 4;
  p->ripple[0] = (lv_ripple_term){.order = 6, .reference = LV_RIPPLE_ELECTRICAL,
                                  .proportional_to_iq = true, .per_ampere = 0.1354, .phase = 0.4};
  p->ripple[1] = (lv_ripple_term){.order = 12, .reference = LV_RIPPLE_ELECTRICAL,
                                  .amplitude = 1.25};
  p->ripple[2] = (lv_ripple_term){.order = 1, .reference = LV_RIPPLE_MECHANICAL, .amplitude = 2.0,
                                  .phase = -1.0};
  p->ripple[3] = (lv_ripple_term){.order = 2, .reference = LV_RIPPLE_ELECTRICAL, .amplitude = 3.5};
}

/* Complex amplitude of x at frequency f from N samples spanning a whole
 * number of periods of every component: exact separation of harmonics. */
static void dft_at(const double *x, size_t n, double dt, double f, double *amp, double *phase) {
  double re = 0, im = 0;
  for (size_t i = 0; i < n; i++) {
    double w = 2 * PI * f * dt * (double)i;
    re += x[i] * cos(w);
    im += x[i] * sin(w);
  }
  /* x = A sin(wt + phi) = A (sin wt cos phi + cos wt sin phi) */
  double c = 2.0 * re / (double)n, s = 2.0 * im / (double)n;
  *amp = hypot(c, s);
  *phase = atan2(c, s);
}

static void test_ripple_spectrum(void **state) {
  (void)state;
  lv_drive_params p;
  lab_params(&p);
  const double v_car = 0.4, iq = 8.0;
  const double omega = v_car * lv_drive_shaft_per_car(&p);
  double fm, fs;
  lv_drive_excitation(&p, v_car, &fm, &fs);
  /* One whole shaft revolution holds an integer number of periods of every
   * term (orders are integers), so the DFT separates them exactly. */
  enum { N = 4096 };
  double x[N];
  double T = 1.0 / fm, dt = T / N;
  for (size_t i = 0; i < N; i++) {
    double t = dt * (double)i;
    x[i] = lv_drive_ripple(&p, omega * t, iq, t);
  }
  const double want_amp[4] = {0.1354 * iq, 1.25, 2.0, 3.5};
  const double want_phase[4] = {0.4, 0.0, -1.0, 0.0};
  for (size_t k = 0; k < 4; k++) {
    double f = lv_drive_ripple_frequency(&p, k, v_car), a, ph;
    dft_at(x, N, dt, f, &a, &ph);
    /* Exact up to rounding of N = 4096 terms: 1e-12. */
    assert_close(a, want_amp[k], 1e-12, 0);
    assert_true(fabs(ph - want_phase[k]) <= 1e-12);
  }
  /* Nothing at frequencies that no term has (3x and 5x electrical). */
  double a, ph;
  dft_at(x, N, dt, 3 * fs, &a, &ph);
  assert_true(a <= 1e-12);
  dft_at(x, N, dt, 5 * fs, &a, &ph);
  assert_true(a <= 1e-12);
}

static void test_excitation_frequencies(void **state) {
  (void)state;
  lv_drive_params p;
  lab_params(&p);
  double fm, fs;
  /* model-notes 4: 1:1 rig at 0.4 m/s: f_m = 0.98, f_s = 5.9, order 6 near
   * 35, 12 near 71, radial 2 near 12 Hz. By hand: 0.4 / (2 pi 0.065). */
  lv_drive_excitation(&p, 0.4, &fm, &fs);
  assert_close(fm, 0.4 / (2 * PI * 0.065), 1e-15, 0);
  assert_close(fm, 0.98, 5e-3, 0); /* the notes round to two digits */
  assert_close(fs, 6 * fm, 1e-15, 0);
  assert_close(lv_drive_ripple_frequency(&p, 0, 0.4), 36 * fm, 1e-15, 0);
  assert_close(lv_drive_ripple_frequency(&p, 1, 0.4), 72 * fm, 1e-15, 0);
  assert_close(lv_drive_ripple_frequency(&p, 2, 0.4), fm, 1e-15, 0);
  assert_close(lv_drive_ripple_frequency(&p, 3, 0.4), 12 * fm, 1e-15, 0);
  /* Down travel: frequencies are magnitudes. */
  assert_close(lv_drive_ripple_frequency(&p, 3, -0.4), 12 * fm, 1e-15, 0);
  assert_true(isnan(lv_drive_ripple_frequency(&p, 9, 0.4)));
  /* model-notes 3 (2:1 rig, p = 8, r = 0.08): 15 Hz electrical means a car
   * speed near 0.47 m/s because the rope runs at twice the car speed. */
  p.pole_pairs = 8;
  p.sheave_radius = 0.08;
  p.roping = 2;
  double v = 15.0 * 2 * PI * 0.08 / (8 * 2);
  lv_drive_excitation(&p, v, &fm, &fs);
  assert_close(fs, 15.0, 1e-14, 0);
  assert_close(v, 0.47, 3e-3, 0);
}

static void test_ripple_signal_and_angle(void **state) {
  (void)state;
  lv_drive_params p;
  lab_params(&p);
  const double t[] = {0.0, 1.0, 2.0}, tau[] = {0.0, 0.5, -0.5};
  lv_drive_table *tab;
  assert_int_equal(lv_drive_table_create(t, tau, 3, LV_DRIVE_INTERP_LINEAR, &tab, NULL), LV_OK);
  double base = lv_drive_ripple(&p, 0.7, 3.0, 0.5);
  p.ripple_signal = tab;
  assert_close(lv_drive_ripple(&p, 0.7, 3.0, 0.5), base + 0.25, 1e-14, 0);
  assert_close(lv_drive_ripple(&p, 0.7, 3.0, 1.5), base, 1e-14, 0);
  p.ripple_signal = NULL;
  lv_drive_table_free(tab);
  /* The ripple is a function of the angle: a full electrical period of
   * angle (2 pi / p) maps every electrical term onto itself, and the
   * i_q-proportional term flips sign with i_q (eq 5.10). */
  p.n_ripple = 2;
  double th = 0.37;
  assert_close(lv_drive_ripple(&p, th + 2 * PI / 6, 5.0, 0), lv_drive_ripple(&p, th, 5.0, 0), 1e-13,
               1.0);
  p.ripple[1].amplitude = 0.0;
  assert_close(lv_drive_ripple(&p, th, -5.0, 0), -lv_drive_ripple(&p, th, 5.0, 0), 1e-15, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ripple_spectrum),
      cmocka_unit_test(test_excitation_frequencies),
      cmocka_unit_test(test_ripple_signal_and_angle),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
