/* The two structured-Newton paths of the travel simulation (--integrator
 * bdf-gmres: GMRES preconditioned by the structured O(N) solve of
 * src/travel/network_precond.c; bdf-structured: modified Newton with that solve as
 * the Newton matrix) against the original BDF method with the dense direct
 * Newton solver: all integrate the same equations at the same tolerance,
 * only the linear algebra of the Newton iteration differs, so their outputs
 * differ by the integration error alone. Also the energy balance. */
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

/* The start of the default travel (dwell, jerk-up, acceleration: the
 * strongest vibration) with N = 8 and N = 50, both methods at the default
 * rtol 1e-8, against a reference at rtol 1e-10 (the original method for
 * N = 8; for N = 50 the new one, the original taking minutes there: at 1e-10
 * either is ~100x closer to the exact solution than at 1e-8, whatever the
 * Newton solver). The linear algebra of the Newton iteration does not change
 * the equations, only the step sequence, so the new path must be as accurate
 * as the original: its error at most 1.5 times the original's (the two
 * errors are of the same size but not correlated; observed ratios 0.84-1.0).
 * The direct difference of the two is then bounded by the sum of their
 * errors (observed: the original's error is 4-6e-4 of the amplitude in a_cw,
 * the difference 1.5e-4). Energy: the bound 1e-6. */
static void compare(int masses, double t_end, lv_travel_integrator ref_method,
                    lv_travel_integrator method) {
  lv_installation in;
  lv_installation_default(&in);
  lv_travel_options o = lv_travel_options_default();
  o.masses = masses;
  o.t_end = t_end;
  o.rate = 2048.0;
  lv_travel_result ref, dn, gm;
  o.integrator = ref_method;
  o.rtol = 1e-10;
  run(&in, &o, &ref);
  o.rtol = LV_TRAVEL_DEFAULT_RTOL;
  o.integrator = LV_TRAVEL_INTEGRATOR_BDF;
  run(&in, &o, &dn);
  o.integrator = method;
  run(&in, &o, &gm);
  assert_int_equal(gm.integrator, method);
  assert_int_equal(gm.n, ref.n);
  assert_int_equal(dn.n, ref.n);
  const size_t n = ref.n;
  const double aa = max_abs(ref.a_car, n), aw = max_abs(ref.a_cw, n);
  const double ec_d = max_diff(dn.a_car, ref.a_car, n), ew_d = max_diff(dn.a_cw, ref.a_cw, n);
  const double ec_g = max_diff(gm.a_car, ref.a_car, n), ew_g = max_diff(gm.a_cw, ref.a_cw, n);
  const double dc = max_diff(gm.a_car, dn.a_car, n), dw = max_diff(gm.a_cw, dn.a_cw, n);
  print_message("%s, N = %d, %g s (amplitudes a_car %.3g, a_cw %.3g): error of dense a_car %.3g "
                "a_cw %.3g, of new a_car %.3g a_cw %.3g; new - dense a_car %.3g a_cw %.3g; "
                "energy residual %.3g (dense %.3g)\n",
                lv_travel_integrator_name(method), masses, t_end, aa, aw, ec_d, ew_d, ec_g, ew_g, dc, dw,
                gm.summary.energy_residual_rel, dn.summary.energy_residual_rel);
  assert_true(aa > 0.1); /* the run does include the start of motion */
  assert_true(ec_g <= 1.5 * ec_d);
  assert_true(ew_g <= 1.5 * ew_d);
  assert_true(dc <= ec_d + ec_g);
  assert_true(dw <= ew_d + ew_g);
  assert_true(gm.summary.energy_residual_rel < 1e-6);
  lv_travel_result_free(&ref);
  lv_travel_result_free(&dn);
  lv_travel_result_free(&gm);
}

static void test_gmres_matches_dense_n8(void **state) {
  (void)state;
  compare(8, 2.5, LV_TRAVEL_INTEGRATOR_BDF, LV_TRAVEL_INTEGRATOR_BDF_GMRES);
  compare(8, 2.5, LV_TRAVEL_INTEGRATOR_BDF, LV_TRAVEL_INTEGRATOR_BDF_STRUCT);
}

static void test_gmres_matches_dense_n50(void **state) {
  (void)state;
  compare(50, 2.5, LV_TRAVEL_INTEGRATOR_BDF_GMRES, LV_TRAVEL_INTEGRATOR_BDF_GMRES);
  compare(50, 2.5, LV_TRAVEL_INTEGRATOR_BDF_GMRES, LV_TRAVEL_INTEGRATOR_BDF_STRUCT);
}

/* The name round trip of the new methods. */
static void test_gmres_name(void **state) {
  (void)state;
  lv_travel_integrator m = LV_TRAVEL_INTEGRATOR_AUTO;
  assert_true(lv_travel_integrator_parse("bdf-gmres", &m));
  assert_int_equal(m, LV_TRAVEL_INTEGRATOR_BDF_GMRES);
  assert_string_equal(lv_travel_integrator_name(m), "bdf-gmres");
  assert_true(lv_travel_integrator_parse("bdf-structured", &m));
  assert_int_equal(m, LV_TRAVEL_INTEGRATOR_BDF_STRUCT);
  assert_string_equal(lv_travel_integrator_name(m), "bdf-structured");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_gmres_name),
      cmocka_unit_test(test_gmres_matches_dense_n8),
      cmocka_unit_test(test_gmres_matches_dense_n50),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
