/* Torque from phase currents with known truth: currents built from known i_d, i_q with a
 * known ripple at a known angle (lv_drive_dq_to_abc), analysed with the encoder angle, with
 * the integrated speed (offset calibrated from i_d = 0) and with the angle estimated from the
 * currents; the ripple harmonics recovered; constant-speed detection; friction eq 6.2. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/drive.h"
#include "liftvib/identify.h"
#include "test_support.h"

#define KT 10.44
#define P 6

typedef struct {
  double order;
  int electrical;
  double amp; /* N m */
  double phase;
} ripple;

/* the rig's measured ripple (model-notes section 2) */
static const ripple RIP[] = {{1, 0, 2.0, 0.3}, {1, 1, 0.3, 1.0}, {2, 1, 3.5, -0.4},
                             {6, 1, 0.3, 2.0}, {12, 1, 0.5, 0.7}};
#define NRIP (sizeof RIP / sizeof RIP[0])

static double gauss(unsigned long long *s) {
  double u[2];
  for (int k = 0; k < 2; k++) {
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    u[k] = ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
  }
  return sqrt(-2.0 * log(u[0])) * cos(2.0 * M_PI * u[1]);
}

typedef struct {
  size_t n;
  double fs, *t, *theta, *omega, *ia, *ib, *ic, *iq_true;
} run;

/* constant speed w (rad/s) from theta0; i_q = tau0 / Kt + ripple / Kt; i_d = 0 */
static run make_run(double fs, double dur, double w, double theta0, double tau0, double noise) {
  run r;
  r.n = (size_t)(fs * dur);
  r.fs = fs;
  r.t = malloc(r.n * sizeof(double));
  r.theta = malloc(r.n * sizeof(double));
  r.omega = malloc(r.n * sizeof(double));
  r.ia = malloc(r.n * sizeof(double));
  r.ib = malloc(r.n * sizeof(double));
  r.ic = malloc(r.n * sizeof(double));
  r.iq_true = malloc(r.n * sizeof(double));
  unsigned long long s = 3;
  for (size_t i = 0; i < r.n; i++) {
    double t = (double)i / fs, th = theta0 + w * t, tau = tau0;
    for (size_t k = 0; k < NRIP; k++)
      tau += RIP[k].amp * sin(RIP[k].order * (RIP[k].electrical ? P * th : th) + RIP[k].phase);
    r.t[i] = t;
    r.theta[i] = th;
    r.omega[i] = w;
    r.iq_true[i] = tau / KT;
    lv_drive_dq_to_abc(P * th, 0.0, tau / KT, &r.ia[i], &r.ib[i], &r.ic[i]);
    r.ia[i] += noise * gauss(&s);
    r.ib[i] += noise * gauss(&s);
    r.ic[i] += noise * gauss(&s);
  }
  return r;
}

static void free_run(run *r) {
  free(r->t);
  free(r->theta);
  free(r->omega);
  free(r->ia);
  free(r->ib);
  free(r->ic);
  free(r->iq_true);
}

static void test_transforms(void **state) {
  (void)state;
  for (double th = -7; th < 7; th += 0.37) {
    double a, b, c, d, q, al, be;
    lv_drive_dq_to_abc(th, 1.3, -2.1, &a, &b, &c);
    lv_identify_park(&a, &b, &c, &th, 1, &d, &q);
    assert_close(d, 1.3, 1e-13, 1e-13);
    assert_close(q, -2.1, 1e-13, 1e-13);
    /* amplitude-invariant Clarke: |alpha + j beta| = |i_d + j i_q| */
    lv_identify_clarke(a, b, c, &al, &be);
    assert_close(hypot(al, be), hypot(1.3, 2.1), 1e-13, 0);
  }
}

static void check_harmonics(const double *torque, size_t n, double fs, double w, double tol) {
  lv_identify_harmonic *h;
  size_t nh;
  double fm = w / (2 * M_PI), fe = P * fm;
  lv_error e;
  assert_int_equal(lv_identify_harmonics(torque, n, fs, NULL, fe, fm, &h, &nh, NULL, NULL, NULL,
                                         &e), LV_OK);
  for (size_t k = 0; k < NRIP; k++) {
    double f = RIP[k].order * (RIP[k].electrical ? fe : fm);
    size_t best = nh;
    for (size_t j = 0; j < nh; j++)
      if (fabs(h[j].frequency_hz - f) < 0.05) best = j;
    if (best == nh) fail_msg("harmonic at %g Hz not found (%zu found)", f, nh);
    assert_close(h[best].amplitude, RIP[k].amp, tol, 0);
    assert_close(h[best].frequency_hz, f, 1e-3, 0);
    if (RIP[k].electrical)
      assert_close(h[best].order_electrical, RIP[k].order, 1e-3, 0);
    else
      assert_close(h[best].order_mechanical, RIP[k].order, 1e-3, 0);
  }
  /* nothing else stands out in a noise-free record (noise: a few spurious small peaks may) */
  if (tol < 0.02) assert_int_equal(nh, NRIP);
  free(h);
}

static void test_round_trip(void **state) {
  (void)state;
  /* 0.4 m/s on r = 0.065 m: 6.15 rad/s, f_m 0.98 Hz, f_s 5.88 Hz; 11.3 s so that no tone falls
   * on a bin: the interpolation is exercised. Tones are >= 11 bins apart; the Hann leakage
   * there is below 2e-4 of the neighbour (3.5 N m), i.e. < 0.3 % of the weakest (0.3 N m):
   * 1 % tolerance. */
  double w = 0.4 / 0.065, fs = 2048;
  run r = make_run(fs, 11.3, w, 0.3, -150.0, 0.0);
  size_t n = r.n;
  double *th = malloc(n * sizeof *th), *id = malloc(n * sizeof *id), *iq = malloc(n * sizeof *iq);
  double *tq = malloc(n * sizeof *tq);

  /* (a) encoder angle, aligned: i_q exact */
  for (size_t i = 0; i < n; i++) th[i] = P * r.theta[i];
  lv_identify_park(r.ia, r.ib, r.ic, th, n, id, iq);
  for (size_t i = 0; i < n; i++) {
    assert_close(iq[i], r.iq_true[i], 1e-12, 1e-12);
    assert_true(fabs(id[i]) < 1e-12);
  }
  /* (b) speed only: angle from 0, offset calibrated on i_d = 0 with the torque sign negative
   * (the test's load): exact again (constant speed: the trapezoid rule is exact) */
  lv_identify_integrate_speed(r.omega, n, fs, th);
  for (size_t i = 0; i < n; i++) th[i] *= P;
  lv_identify_park(r.ia, r.ib, r.ic, th, n, id, iq);
  double phi = lv_identify_angle_offset(id, iq, n, -1);
  assert_close(cos(phi), cos(P * 0.3), 1e-9, 1e-9);
  assert_close(sin(phi), sin(P * 0.3), 1e-9, 1e-9);
  for (size_t i = 0; i < n; i++) th[i] += phi;
  lv_identify_park(r.ia, r.ib, r.ic, th, n, id, iq);
  for (size_t i = 0; i < n; i++) assert_close(iq[i], r.iq_true[i], 1e-9, 1e-9);
  /* (c) no encoder: current vector angle; with i_d = 0 it is theta_s - pi/2 for i_q < 0 */
  assert_int_equal(lv_identify_current_angle(r.ia, r.ib, r.ic, n, th, NULL), LV_OK);
  for (size_t i = 0; i < n; i++) th[i] += M_PI / 2;
  lv_identify_park(r.ia, r.ib, r.ic, th, n, id, iq);
  for (size_t i = 0; i < n; i++) assert_close(iq[i], r.iq_true[i], 1e-10, 1e-10);
  /* the unwrapped angle advances by p w per second */
  assert_close((th[n - 1] - th[0]) / ((double)(n - 1) / fs), P * w, 1e-9, 0);

  for (size_t i = 0; i < n; i++) tq[i] = KT * iq[i];
  check_harmonics(tq, n, fs, w, 0.01);
  free(th);
  free(id);
  free(iq);
  free(tq);
  free_run(&r);
}

static void test_noisy_currents(void **state) {
  (void)state;
  /* 0.2 A rms noise per phase at 16384 Hz (a current transducer's noise; i_q ~ 14 A): the
   * noise floor of the 20 s amplitude spectrum is ~ 2 Kt 0.2 / sqrt(n) ~ 2e-3 N m, so every
   * harmonic (>= 0.3 N m) is found within 3 % */
  double w = 0.4 / 0.065, fs = 16384;
  run r = make_run(fs, 20.7, w, 0.0, 150.0, 0.2);
  size_t n = r.n;
  double *th = malloc(n * sizeof *th), *id = malloc(n * sizeof *id), *iq = malloc(n * sizeof *iq);
  assert_int_equal(lv_identify_current_angle(r.ia, r.ib, r.ic, n, th, NULL), LV_OK);
  for (size_t i = 0; i < n; i++) th[i] -= M_PI / 2;
  lv_identify_park(r.ia, r.ib, r.ic, th, n, id, iq);
  for (size_t i = 0; i < n; i++) iq[i] *= KT;
  check_harmonics(iq, n, fs, w, 0.03);
  free(th);
  free(id);
  free(iq);
  free_run(&r);
}

static void test_constant_speed_and_friction(void **state) {
  (void)state;
  /* trapezoid: rest 1 s, ramp 1.2 s to 6 rad/s, constant until 9 s, ramp down, rest */
  double fs = 1000;
  size_t n = 12000, i0, i1;
  double *w = malloc(n * sizeof *w), *tau = malloc(n * sizeof *tau);
  for (size_t i = 0; i < n; i++) {
    double t = (double)i / fs;
    w[i] = t < 1 ? 0 : t < 2.2 ? 5 * (t - 1) : t < 9 ? 6 : t < 10.2 ? 6 - 5 * (t - 9) : 0;
  }
  lv_error e;
  assert_int_equal(lv_identify_constant_speed(w, n, fs, 0.03, &i0, &i1, &e), LV_OK);
  /* the 2 Hz low-pass rounds the corners over ~ 0.1 s; 3 % of 6 rad/s is 0.036 s of ramp */
  assert_true(fabs((double)i0 / fs - 2.2) < 0.15);
  assert_true(fabs((double)i1 / fs - 9.0) < 0.15);
  /* eq 6.2: tau / r = (c_sh + c_w + c_c) omega r with c_sh 3 kg/s, guides 148 kg/s each */
  double r = 0.065;
  for (size_t i = 0; i < n; i++) tau[i] = (3.0 + 148.0 + 148.0) * r * r * w[i];
  lv_identify_friction_result fr;
  assert_int_equal(lv_identify_friction(tau + i0, w + i0, i1 - i0, r, 1, 148, 148, 0.0, &fr, &e),
                   LV_OK);
  assert_close(fr.sheave_damper, 3.0, 1e-10, 0);
  /* 2:1: the guides move at half the rope speed, their share is divided by 4 */
  for (size_t i = 0; i < n; i++) tau[i] = (3.0 + 296.0 / 4) * r * r * w[i] + 20.0;
  assert_int_equal(lv_identify_friction(tau + i0, w + i0, i1 - i0, r, 2, 148, 148, 20.0, &fr, &e),
                   LV_OK);
  assert_close(fr.sheave_damper, 3.0, 1e-10, 0);
  /* errors: no motion; too short */
  memset(w, 0, n * sizeof *w);
  assert_int_equal(lv_identify_constant_speed(w, n, fs, 0.03, &i0, &i1, &e), LV_ERR_INPUT);
  assert_int_equal(lv_identify_constant_speed(w, 100, fs, 0.03, &i0, &i1, &e), LV_ERR_INPUT);
  assert_int_equal(lv_identify_friction(tau, w, n, r, 1, 148, 148, 0, &fr, &e), LV_ERR_INPUT);
  free(w);
  free(tau);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_transforms),
      cmocka_unit_test(test_round_trip),
      cmocka_unit_test(test_noisy_currents),
      cmocka_unit_test(test_constant_speed_and_friction),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
