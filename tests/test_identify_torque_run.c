/* lv_identify_torque_run, the pipeline of `liftvib torque`, on currents built from known i_d,
 * i_q and angle (lv_drive_dq_to_abc) over a travel with acceleration, constant speed and
 * deceleration: each angle source recovers i_q and the torque, the encoder offset is
 * calibrated to the true one, the torque sign follows the unbalance, the constant-speed stage
 * lies inside the true one, and the ripple harmonic there has its true amplitude. */
#include <math.h>
#include <stdlib.h>

#include "liftvib/drive.h"
#include "liftvib/identify.h"
#include "test_support.h"

#define KT 10.44
#define P 6
#define FS 2048.0
#define W 6.0        /* rad/s at constant speed */
#define TAU0 (-150.0) /* N m: counterweight heavier (the sign is negative) */
#define RIP 3.5       /* N m at order 2 electrical */
#define OFF 0.7       /* true electrical angle at theta_m = 0, rad */

typedef struct {
  size_t n;
  double *theta, *omega, *ia, *ib, *ic, *iq;
} travel;

/* 1 s ramp up, 8 s at W, 1 s ramp down: speed piecewise linear, so its trapezoid integral is
 * exact; i_q = (TAU0 + ripple) / KT, i_d = 0. */
static travel make(void) {
  travel r;
  r.n = (size_t)(10.0 * FS);
  double **a[6] = {&r.theta, &r.omega, &r.ia, &r.ib, &r.ic, &r.iq};
  for (int k = 0; k < 6; k++) *a[k] = malloc(r.n * sizeof(double));
  double th = 0.0;
  for (size_t i = 0; i < r.n; i++) {
    double t = (double)i / FS;
    double w = t < 1.0 ? W * t : t < 9.0 ? W : W * (10.0 - t);
    if (i > 0) th += 0.5 * (w + r.omega[i - 1]) / FS;
    r.omega[i] = w;
    r.theta[i] = th;
    double tau = TAU0 + RIP * sin(2.0 * P * th + 0.4);
    r.iq[i] = tau / KT;
    lv_drive_dq_to_abc(P * th + OFF, 0.0, r.iq[i], &r.ia[i], &r.ib[i], &r.ic[i]);
  }
  return r;
}

static void check(const travel *tr, const lv_identify_torque_result *r, double tol) {
  assert_int_equal(r->torque_sign, -1);
  /* the stage lies within the true constant speed [1, 9] s and covers most of it */
  assert_true(r->t[r->i0] >= 1.0 && r->t[r->i1 - 1] <= 9.0 + 1.0 / FS);
  assert_true(r->t[r->i1 - 1] - r->t[r->i0] > 6.0);
  assert_close(r->shaft_speed, W, 1e-6, 0);
  assert_close(r->mean_torque, TAU0, 1e-3, 0);
  for (size_t i = 0; i < tr->n; i++) {
    assert_close(r->i_q[i], tr->iq[i], tol, tol);
    assert_close(r->torque[i], KT * tr->iq[i], tol, tol * KT);
  }
  /* the ripple: order 2 electrical, 3.5 N m (the stage's length is not a whole number of
   * periods, so the interpolation and scalloping correction are exercised: 1 %) */
  int found = 0;
  for (size_t k = 0; k < r->n_harmonics; k++)
    if (fabs(r->harmonics[k].order_electrical - 2.0) < 0.02) {
      found = 1;
      assert_close(r->harmonics[k].amplitude, RIP, 0.01, 0);
      assert_close(r->harmonics[k].frequency_hz, 2.0 * P * W / (2.0 * M_PI), 1e-3, 0);
    }
  assert_true(found);
}

static void test_sources(void **state) {
  (void)state;
  travel tr = make();
  lv_identify_torque_opts o;
  lv_identify_torque_opts_default(&o);
  o.pole_pairs = P;
  o.torque_constant = KT;
  o.static_unbalance = -30.0;
  lv_identify_torque_result r;
  lv_error err;
  /* integrated speed, offset calibrated on mean i_d = 0: the true offset */
  o.source = LV_IDENTIFY_ANGLE_SPEED;
  o.aux = tr.omega;
  o.keep_spectrum = 1;
  assert_int_equal(lv_identify_torque_run(tr.ia, tr.ib, tr.ic, tr.n, FS, &o, &r, &err), LV_OK);
  assert_close(cos(r.angle_offset), cos(OFF), 1e-9, 1e-9);
  assert_close(sin(r.angle_offset), sin(OFF), 1e-9, 1e-9);
  assert_non_null(r.spectrum_f);
  check(&tr, &r, 1e-9);
  lv_identify_torque_result_free(&r);
  /* encoder angle with the offset given */
  o.source = LV_IDENTIFY_ANGLE_ENCODER;
  o.aux = tr.theta;
  o.auto_offset = 0;
  o.angle_offset = OFF;
  o.keep_spectrum = 0;
  assert_int_equal(lv_identify_torque_run(tr.ia, tr.ib, tr.ic, tr.n, FS, &o, &r, &err), LV_OK);
  assert_true(r.angle_offset == OFF);
  assert_null(r.spectrum_f);
  check(&tr, &r, 1e-9);
  lv_identify_torque_result_free(&r);
  /* the current vector's phase (i_d = 0): no encoder at all */
  o.source = LV_IDENTIFY_ANGLE_CURRENTS;
  o.aux = NULL;
  assert_int_equal(lv_identify_torque_run(tr.ia, tr.ib, tr.ic, tr.n, FS, &o, &r, &err), LV_OK);
  check(&tr, &r, 1e-9);
  lv_identify_torque_result_free(&r);
  /* an explicit stage, and one too short */
  o.from = 2.0;
  o.to = 8.0;
  assert_int_equal(lv_identify_torque_run(tr.ia, tr.ib, tr.ic, tr.n, FS, &o, &r, &err), LV_OK);
  assert_true(fabs((r.t[r.i0]) - (2.0)) <= 1.0 / FS);
  assert_true(fabs((r.t[r.i1 - 1]) - (8.0)) <= 1.0 / FS);
  lv_identify_torque_result_free(&r);
  o.to = 2.001;
  assert_int_equal(lv_identify_torque_run(tr.ia, tr.ib, tr.ic, tr.n, FS, &o, &r, &err), LV_ERR_INPUT);
  /* the sign: given explicitly it wins over the unbalance; wrong, i_q comes out negated */
  o.from = o.to = NAN;
  o.torque_sign = 1;
  assert_int_equal(lv_identify_torque_run(tr.ia, tr.ib, tr.ic, tr.n, FS, &o, &r, &err), LV_OK);
  assert_int_equal(r.torque_sign, 1);
  assert_close(r.i_q[tr.n / 2], -tr.iq[tr.n / 2], 1e-9, 1e-9);
  lv_identify_torque_result_free(&r);
  double **a[6] = {&tr.theta, &tr.omega, &tr.ia, &tr.ib, &tr.ic, &tr.iq};
  for (int k = 0; k < 6; k++) free(*a[k]);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_sources)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
