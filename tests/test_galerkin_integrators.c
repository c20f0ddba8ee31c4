/* The integrators of the DPM Galerkin travel model (the loop shared with the
 * LPM, src/travel/driver.c): with discrete controllers the default (AUTO) is
 * ERK, which must be at least as accurate as BDF at the default tolerance,
 * measured against BDF at a tight tolerance; the structured kinds are
 * rejected for the DPM. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "liftvib/liftvib.h"
#include "test_support.h"

static void run(const lv_installation *inst, const lv_travel_options *o, lv_travel_result *r) {
  lv_error e = {0};
  if (lv_travel_simulate(inst, o, r, &e) != LV_OK) fail_msg("simulate: %s", e.message);
}

static double max_abs(const double *x, size_t n) {
  double m = 0.0;
  for (size_t k = 0; k < n; k++) m = fmax(m, fabs(x[k]));
  return m;
}

static double max_diff(const double *x, const double *y, size_t n) {
  double m = 0.0;
  for (size_t k = 0; k < n; k++) m = fmax(m, fabs(x[k] - y[k]));
  return m;
}

/* n = 2 with the installation's discrete controller over the first t_end s
 * (rest, start of motion): the reference is BDF at rtol 1e-11; AUTO must
 * pick ERK, and its maximum error in a_car and a_cw must not exceed that of
 * BDF at the default rtol 1e-8 (the same criterion as the LPM's
 * test_auto_discrete_control) and stay below 1e-4 of the amplitude (the
 * LPM's ERK-vs-BDF bound). */
static void check_discrete(const char *label, const lv_installation *in, double t_end) {
  lv_travel_options o = lv_travel_options_for(LV_TRAVEL_MODEL_DPM);
  o.modes = 1;
  o.t_end = t_end;
  lv_travel_result ref, bdf, aut;
  o.integrator = LV_TRAVEL_INTEGRATOR_BDF;
  o.rtol = 1e-11;
  run(in, &o, &ref);
  o.rtol = LV_TRAVEL_DEFAULT_RTOL;
  run(in, &o, &bdf);
  o.integrator = LV_TRAVEL_INTEGRATOR_AUTO;
  run(in, &o, &aut);
  assert_int_equal(aut.integrator, LV_TRAVEL_INTEGRATOR_ERK);
  assert_int_equal(bdf.integrator, LV_TRAVEL_INTEGRATOR_BDF);
  assert_int_equal(aut.n, ref.n);
  assert_int_equal(bdf.n, ref.n);
  const size_t n = ref.n;
  const double aa = max_abs(ref.a_car, n), aw = max_abs(ref.a_cw, n);
  const double ea = max_diff(aut.a_car, ref.a_car, n), ew = max_diff(aut.a_cw, ref.a_cw, n);
  const double ba = max_diff(bdf.a_car, ref.a_car, n), bw = max_diff(bdf.a_cw, ref.a_cw, n);
  print_message("%s: auto (erk) a_car %.3g, a_cw %.3g; bdf %.3g, %.3g (of %.3g, %.3g); steps "
                "erk %ld, bdf %ld\n",
                label, ea, ew, ba, bw, aa, aw, aut.summary.steps, bdf.summary.steps);
  assert_true(ea < 1e-4 * aa && ew < 1e-4 * aw);
  assert_true(ea <= ba && ew <= bw);
  /* the energy balance closes as with BDF (bound of test_cruise) */
  assert_true(aut.summary.energy_residual_rel < 1e-6);
  lv_travel_result_free(&ref);
  lv_travel_result_free(&bdf);
  lv_travel_result_free(&aut);
}

static void test_auto_discrete_lab(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  in.control.sample_rate = 8000.0;
  check_discrete("lab, 8 kHz control", &in, 3.0);
  /* continuous control keeps BDF (its tolerance-convergence contract) */
  in.control.sample_rate = 0.0;
  lv_travel_options o = lv_travel_options_for(LV_TRAVEL_MODEL_DPM);
  o.t_end = 0.2;
  lv_travel_result r;
  run(&in, &o, &r);
  assert_int_equal(r.integrator, LV_TRAVEL_INTEGRATOR_BDF);
  lv_travel_result_free(&r);
}

/* The passenger example (8 kHz control), the first 2 s: the dwell and the
 * start of motion. */
static void test_auto_discrete_passenger(void **state) {
  (void)state;
  lv_installation in;
  lv_error e = {0};
  if (lv_installation_load(test_source_path("examples/passenger-1to1.yaml"), &in, &e) != LV_OK)
    fail_msg("load: %s", e.message);
  assert_true(in.control.sample_rate > 0.0);
  check_discrete("passenger", &in, 2.0);
}

/* bdf-gmres and bdf-structured need the LPM's structured preconditioner:
 * an input error naming the option. */
static void test_structured_rejected(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  const lv_travel_integrator bad[] = {LV_TRAVEL_INTEGRATOR_BDF_GMRES,
                                      LV_TRAVEL_INTEGRATOR_BDF_STRUCT, (lv_travel_integrator)42};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    lv_travel_options o = lv_travel_options_for(LV_TRAVEL_MODEL_DPM);
    o.integrator = bad[k];
    o.t_end = 0.1;
    lv_travel_result r;
    lv_error e = {0};
    assert_int_equal(lv_travel_simulate(&in, &o, &r, &e), LV_ERR_INPUT);
    assert_string_equal(e.key, "integrator");
    lv_travel_result_free(&r);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_auto_discrete_lab),
      cmocka_unit_test(test_auto_discrete_passenger),
      cmocka_unit_test(test_structured_rejected),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
