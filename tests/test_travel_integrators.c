/* The travel simulation's integrators against each other: the explicit
 * Runge-Kutta path (--integrator erk) reproduces the original CVODE BDF
 * method, closes the energy balance, keeps the lift at rest, and the
 * accelerations taken from the dense output's derivative agree with those
 * from a right-hand-side evaluation at the output state. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "liftvib/liftvib.h"
#include "test_support.h"

static void run(const lv_installation *in, const lv_travel_options *o, lv_travel_result *r) {
  lv_error e = {0};
  if (lv_travel_simulate(in, o, r, &e) != LV_OK) fail_msg("simulate: %s", e.message);
}

static double max_diff(const double *a, const double *b, size_t n) {
  double m = 0.0;
  for (size_t k = 0; k < n; k++) m = fmax(m, fabs(a[k] - b[k]));
  return m;
}

static double max_abs(const double *a, size_t n) {
  double m = 0.0;
  for (size_t k = 0; k < n; k++) m = fmax(m, fabs(a[k]));
  return m;
}

/* ERK at the default tolerance against the original BDF method at a tight
 * one (1e-10, its own error there is ~1e-7 of the signal), over the whole
 * default travel, N = 1, at common sample times. Bound 1e-4 of the signal
 * amplitude: the original method at its default rtol 1e-8 is itself 9e-5
 * away from its tight-tolerance result (measured), so 1e-4 says "as good
 * as the original method at its default"; the ERK observed: 2.7e-5 (a_car),
 * 2.3e-6 (a_cw). Also the velocities and the torque. */
static void test_erk_matches_bdf(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  lv_travel_options o = lv_travel_options_default();
  lv_travel_result ref, erk;
  o.integrator = LV_TRAVEL_INTEGRATOR_BDF;
  o.rtol = 1e-10;
  run(&in, &o, &ref);
  assert_int_equal(ref.integrator, LV_TRAVEL_INTEGRATOR_BDF);
  o.integrator = LV_TRAVEL_INTEGRATOR_ERK;
  o.rtol = LV_TRAVEL_DEFAULT_RTOL;
  run(&in, &o, &erk);
  assert_int_equal(erk.integrator, LV_TRAVEL_INTEGRATOR_ERK);
  assert_int_equal(erk.n, ref.n);
  const double da = max_diff(erk.a_car, ref.a_car, ref.n), aa = max_abs(ref.a_car, ref.n);
  const double dw = max_diff(erk.a_cw, ref.a_cw, ref.n), aw = max_abs(ref.a_cw, ref.n);
  const double dv = max_diff(erk.v_car, ref.v_car, ref.n), av = max_abs(ref.v_car, ref.n);
  const double dt = max_diff(erk.torque, ref.torque, ref.n), at = max_abs(ref.torque, ref.n);
  print_message("erk vs bdf: a_car %.3g of %.3g, a_cw %.3g of %.3g, v_car %.3g of %.3g, "
                "torque %.3g of %.3g\n", da, aa, dw, aw, dv, av, dt, at);
  assert_true(da < 1e-4 * aa);
  assert_true(dw < 1e-4 * aw);
  assert_true(dv < 1e-6 * av); /* velocities are integrated states: far tighter */
  assert_true(dt < 1e-4 * at);
  /* the summary describes the same travel */
  assert_close(erk.summary.a_car_rms, ref.summary.a_car_rms, 1e-3, 0.0);
  assert_close(erk.summary.work_motor, ref.summary.work_motor, 1e-7, 0.0);
  lv_travel_result_free(&ref);
  lv_travel_result_free(&erk);
}

/* With discrete controllers (8 kHz) the default method for N <= 2 is ERK
 * (src/travel/simulate.c, resolve_integrator): it must be at least as
 * accurate as BDF at the default tolerance, against BDF at rtol 1e-11, over
 * the first 3 s (rest, start, early cruise), and within the 1e-4 of the
 * amplitude of test_erk_matches_bdf. Observed: ERK 8e-7, BDF 4e-4 m/s^2 of
 * 1.07 (a_car). */
static void test_auto_discrete_control(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  in.control.sample_rate = 8000.0;
  lv_travel_options o = lv_travel_options_default();
  o.t_end = 3.0;
  lv_travel_result ref, bdf, aut;
  o.integrator = LV_TRAVEL_INTEGRATOR_BDF;
  o.rtol = 1e-11;
  run(&in, &o, &ref);
  o.rtol = LV_TRAVEL_DEFAULT_RTOL;
  run(&in, &o, &bdf);
  o.integrator = LV_TRAVEL_INTEGRATOR_AUTO;
  run(&in, &o, &aut);
  assert_int_equal(aut.integrator, LV_TRAVEL_INTEGRATOR_ERK);
  assert_int_equal(aut.n, ref.n);
  const double aa = max_abs(ref.a_car, ref.n), aw = max_abs(ref.a_cw, ref.n);
  const double ea = max_diff(aut.a_car, ref.a_car, ref.n), ew = max_diff(aut.a_cw, ref.a_cw, ref.n);
  const double ba = max_diff(bdf.a_car, ref.a_car, ref.n), bw = max_diff(bdf.a_cw, ref.a_cw, ref.n);
  print_message("discrete control: auto (erk) a_car %.3g, a_cw %.3g; bdf %.3g, %.3g (of %.3g, %.3g)\n",
                ea, ew, ba, bw, aa, aw);
  assert_true(ea < 1e-4 * aa && ew < 1e-4 * aw);
  assert_true(ea <= ba && ew <= bw);
  /* continuous control: BDF (its tolerance-convergence contract), on the
   * structured Newton matrix (test_travel_numerics, test_travel_gmres) */
  in.control.sample_rate = 0.0;
  o.t_end = 0.5;
  lv_travel_result cont;
  run(&in, &o, &cont);
  assert_int_equal(cont.integrator, LV_TRAVEL_INTEGRATOR_BDF_STRUCT);
  lv_travel_result_free(&cont);
  lv_travel_result_free(&ref);
  lv_travel_result_free(&bdf);
  lv_travel_result_free(&aut);
}

/* The energy bound (1e-6 relative) with the new method, N = 1 and 2
 * (the explicit path's range); observed ~2e-11. */
static void test_erk_energy_balance(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  for (int m = 1; m <= 2; m++) {
    lv_travel_options o = lv_travel_options_default();
    o.integrator = LV_TRAVEL_INTEGRATOR_ERK;
    o.masses = m;
    lv_travel_result r;
    run(&in, &o, &r);
    print_message("erk N = %d: relative energy residual %.3g, %ld steps\n", m,
                  r.summary.energy_residual_rel, r.summary.steps);
    assert_true(r.summary.energy_residual_rel < 1e-6);
    lv_travel_result_free(&r);
  }
}

/* Rest stays rest (the bound of test_travel_physics, 1e-6 m/s^2; observed
 * ~1e-14): the explicit step is capped inside its stability region, so the
 * undamped rope modes cannot grow from rounding. N = 0, 1, 2. */
static void test_erk_rest(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  in.travel.to_car_rope = in.travel.from_car_rope;
  for (int m = 0; m <= 2; m++) {
    lv_travel_options o = lv_travel_options_default();
    o.integrator = LV_TRAVEL_INTEGRATOR_ERK;
    o.ripple = false;
    o.masses = m;
    o.t_end = 2.0;
    lv_travel_result r;
    run(&in, &o, &r);
    const double a = fmax(max_abs(r.a_car, r.n), fmax(max_abs(r.a_cw, r.n), max_abs(r.a_sheave, r.n)));
    print_message("erk rest N = %d: max |a| %.3g m/s^2\n", m, a);
    assert_true(a < 1e-6);
    lv_travel_result_free(&r);
  }
}

/* Accelerations from the dense output's derivative against accelerations
 * from the right-hand side at the same output states, both methods, N = 1,
 * the first 4 s (start, acceleration, cruise). The two differ by the
 * interpolation error of the derivative, which the tolerance does not
 * control: bound 2e-5 of the signal amplitude, 5x below the 1e-4 agreement
 * between the methods (observed 1.5e-6 (a_car) and 4e-6 (a_cw) for BDF5's
 * Nordsieck derivative, 1e-7 and 5e-7 for ERK's cubic Hermite derivative). */
static void test_dense_accelerations(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  const lv_travel_integrator methods[] = {LV_TRAVEL_INTEGRATOR_BDF, LV_TRAVEL_INTEGRATOR_ERK};
  for (size_t i = 0; i < 2; i++) {
    lv_travel_options o = lv_travel_options_default();
    o.integrator = methods[i];
    o.t_end = 4.0;
    lv_travel_result d, f;
    o.accel_from_rhs = false;
    run(&in, &o, &d);
    o.accel_from_rhs = true;
    run(&in, &o, &f);
    assert_int_equal(d.n, f.n);
    /* the states are the same: only the acceleration columns may differ */
    assert_true(max_diff(d.v_car, f.v_car, d.n) == 0.0);
    const double da = max_diff(d.a_car, f.a_car, d.n), aa = max_abs(f.a_car, f.n);
    const double dw = max_diff(d.a_cw, f.a_cw, d.n), aw = max_abs(f.a_cw, f.n);
    print_message("%s: dense vs rhs accelerations: a_car %.3g of %.3g, a_cw %.3g of %.3g\n",
                  lv_travel_integrator_name(methods[i]), da, aa, dw, aw);
    assert_true(da < 2e-5 * aa);
    assert_true(dw < 2e-5 * aw);
    lv_travel_result_free(&d);
    lv_travel_result_free(&f);
  }
}

/* Output rate does not touch the ERK steps either: 2048 Hz samples equal
 * every 8th 16384 Hz sample (same steps, same cubic Hermite, to rounding). */
static void test_erk_rate_independent(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  lv_travel_options o = lv_travel_options_default();
  o.integrator = LV_TRAVEL_INTEGRATOR_ERK;
  o.t_end = 3.0;
  lv_travel_result a, b;
  run(&in, &o, &a);
  o.rate = 16384.0;
  run(&in, &o, &b);
  assert_int_equal(b.n, 8 * (a.n - 1) + 1);
  double m = 0.0;
  for (size_t k = 0; k < a.n; k++) m = fmax(m, fabs(a.a_car[k] - b.a_car[8 * k]));
  assert_true(m < 1e-12 * max_abs(a.a_car, a.n));
  assert_int_equal(a.summary.steps, b.summary.steps);
  lv_travel_result_free(&a);
  lv_travel_result_free(&b);
}

/* Bad choices are input errors. */
static void test_integrator_errors(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  lv_travel_options o = lv_travel_options_default();
  o.integrator = LV_TRAVEL_INTEGRATOR_ERK;
  o.masses = LV_TRAVEL_ERK_MAX_MASSES + 1;
  o.t_end = 0.1;
  lv_travel_result r;
  lv_error e = {0};
  assert_int_equal(lv_travel_simulate(&in, &o, &r, &e), LV_ERR_INPUT);
  lv_travel_result_free(&r);
  o.masses = 1;
  o.integrator = (lv_travel_integrator)42;
  assert_int_equal(lv_travel_simulate(&in, &o, &r, &e), LV_ERR_INPUT);
  lv_travel_result_free(&r);
  lv_travel_integrator m;
  assert_true(lv_travel_integrator_parse("erk", &m) && m == LV_TRAVEL_INTEGRATOR_ERK);
  assert_true(lv_travel_integrator_parse("bdf", &m) && m == LV_TRAVEL_INTEGRATOR_BDF);
  assert_false(lv_travel_integrator_parse("rk4", &m));
}

/* The one-step implicit method (ESDIRK with the structured Newton matrix)
 * on a 2:1 lift with N = 3 and discrete control at 8 kHz: it crosses each
 * controller sample without restarting (only the currents' slope jumps,
 * integrator.c), so it takes fewer than 2 steps per sample (observed 1.7;
 * a restarting BDF takes 10, the DIRK with a reset at each sample 2.3).
 * Against BDF at a tight tolerance its error is that of the restarting BDF
 * at the same rtol (observed 8.7e-6 / 6.1e-6 of the amplitudes in a_car /
 * a_cw, BDF 8.5e-6 / 7.2e-6): at most 1.5x, as test_travel_gmres asks of
 * the structured solvers; and its energy balance closes. */
static void test_dirk_matches_bdf(void **state) {
  (void)state;
  lv_installation in;
  lv_error e = {0};
  assert_int_equal(lv_installation_load(test_source_path("examples/lab-2to1.yaml"), &in, &e), LV_OK);
  in.control.sample_rate = 8000.0;
  lv_travel_options o = lv_travel_options_default();
  o.masses = 3;
  o.t_end = 2.5;
  o.integrator = LV_TRAVEL_INTEGRATOR_BDF;
  o.rtol = 1e-10;
  lv_travel_result ref, r, b;
  run(&in, &o, &ref);
  o.integrator = LV_TRAVEL_INTEGRATOR_BDF_STRUCT;
  o.rtol = LV_TRAVEL_DEFAULT_RTOL;
  run(&in, &o, &b);
  o.integrator = LV_TRAVEL_INTEGRATOR_AUTO; /* large model, discrete control: the DIRK */
  run(&in, &o, &r);
  assert_int_equal(r.integrator, LV_TRAVEL_INTEGRATOR_DIRK_STRUCT);
  assert_int_equal(r.n, ref.n);
  assert_int_equal(b.n, ref.n);
  const double ac = max_abs(ref.a_car, ref.n), aw = max_abs(ref.a_cw, ref.n);
  const double dc = max_diff(r.a_car, ref.a_car, r.n), dw = max_diff(r.a_cw, ref.a_cw, r.n);
  const double bc = max_diff(b.a_car, ref.a_car, r.n), bw = max_diff(b.a_cw, ref.a_cw, r.n);
  print_message("dirk: a_car %.3g, a_cw %.3g; bdf-structured %.3g, %.3g (of the amplitudes); "
                "%ld steps for %zu samples\n",
                dc / ac, dw / aw, bc / ac, bw / aw, r.summary.steps, r.restarts);
  assert_true(dc < 1.5 * bc);
  assert_true(dw < 1.5 * bw);
  assert_true(dc < 1e-4 * ac);
  assert_true(r.summary.energy_residual_rel < 1e-6);
  assert_true(r.restarts > 19000); /* one per sample: 8 kHz for 2.5 s */
  assert_true(r.summary.steps < 2 * (long)r.restarts);
  lv_travel_result_free(&ref);
  lv_travel_result_free(&r);
  lv_travel_result_free(&b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_erk_matches_bdf),
      cmocka_unit_test(test_auto_discrete_control),     cmocka_unit_test(test_erk_energy_balance),
      cmocka_unit_test(test_erk_rest),            cmocka_unit_test(test_dense_accelerations),
      cmocka_unit_test(test_erk_rate_independent), cmocka_unit_test(test_integrator_errors),
      cmocka_unit_test(test_dirk_matches_bdf),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
