/* Numerical checks of the travel model: its stationary limit against the
 * modal solvers (linearised frequencies = consistent-mass FE with N + 1
 * elements per side when the static stretch vanishes; convergence to the
 * exact DPM as N grows), and convergence of the simulation in the time
 * tolerance, the output rate and N. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "liftvib/liftvib.h"
#include "test_support.h"

#define NMAX_DOF 256

static void fe_frequencies(const lv_installation *in, lv_modal_model model, int elements,
                           double car_rope, size_t count, double *f) {
  lv_position pos;
  lv_network net;
  lv_modal_options mo = lv_modal_options_default();
  lv_modes modes;
  lv_error e = {0};
  mo.model = model;
  mo.elements = elements;
  mo.count = count;
  mo.shapes = false;
  if (lv_position_from_car_rope(in, car_rope, &pos, &e) != LV_OK ||
      lv_network_build(in, &pos, &net, &e) != LV_OK || lv_modal_solve(&net, &mo, &modes, &e) != LV_OK)
    fail_msg("modal: %s", e.message);
  assert_true(modes.n_modes >= count);
  for (size_t i = 0; i < count; i++) f[i] = modes.frequency_hz[i];
  lv_modal_modes_free(&modes);
}

/* Without gravity the static state is unstretched and the linearisation of
 * the moving-rope Lagrangian is exactly the consistent-mass FE rod model
 * with N + 1 elements per side (same shape functions, same integrals): the
 * frequencies agree to the finite-difference error of the linearisation
 * (~1e-8 relative). With gravity they differ by terms of the strain order
 * (m g / EA ~ 5e-3: transport of the static stretch, and the rope's own
 * out-of-balance stiffness -2 mu g on rho): within 1e-2 relative. */
static void test_linear_vs_fe(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  const double positions[] = {6.6, 4.3, 2.1};
  const int masses[] = {0, 1, 4};
  for (int gi = 0; gi < 2; gi++) {
    in.gravity = gi ? 9.81 : 0.0;
    for (size_t p = 0; p < 3; p++)
      for (size_t m = 0; m < 3; m++) {
        const int nm = masses[m];
        const size_t nd = 2 * (size_t)(nm + 1) + 1;
        double f[NMAX_DOF], ref[NMAX_DOF];
        lv_error e = {0};
        if (lv_travel_linear_frequencies(&in, nm, positions[p], f, NULL, &e) != LV_OK)
          fail_msg("%s", e.message);
        fe_frequencies(&in, LV_MODAL_FE, nm + 1, positions[p], nd, ref);
        assert_true(fabs(f[0]) < 0.05); /* rigid-body mode: 0, or the slow rope unbalance */
        for (size_t i = 1; i < nd; i++) assert_close(f[i], ref[i], gi ? 1e-2 : 1e-7, 0.0);
      }
  }
}

/* As N grows the model converges to the exact distributed-parameter model:
 * consistent linear elements converge as O(h^2), so each doubling of the
 * elements cuts the error of the second and third frequency by about 4
 * (accept 3..5). Gravity off to compare the same physics as the DPM. */
static void test_linear_converges_to_dpm(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  in.gravity = 0.0;
  double dpm[4];
  fe_frequencies(&in, LV_MODAL_DPM, 0, 4.3, 4, dpm);
  double prev[4] = {0};
  const int elements[] = {4, 8, 16, 32};
  for (size_t k = 0; k < 4; k++) {
    double f[NMAX_DOF];
    lv_error e = {0};
    if (lv_travel_linear_frequencies(&in, elements[k] - 1, 4.3, f, NULL, &e) != LV_OK)
      fail_msg("%s", e.message);
    for (size_t i = 1; i < 4; i++) {
      const double err = fabs(f[i] - dpm[i]);
      if (k > 0) {
        const double ratio = prev[i] / err;
        print_message("mode %zu, %d elements: error %.3g Hz, ratio %.2f\n", i, elements[k], err,
                      ratio);
        assert_true(ratio > 3.0 && ratio < 5.0);
      }
      prev[i] = err;
    }
  }
}

static void run(const lv_installation *in, const lv_travel_options *o, lv_travel_result *r) {
  lv_error e = {0};
  if (lv_travel_simulate(in, o, r, &e) != LV_OK) fail_msg("simulate: %s", e.message);
}

/* max |a - b| over the samples of a (b sampled `stride` times faster) */
static double max_diff(const double *a, size_t n, const double *b, size_t stride) {
  double m = 0.0;
  for (size_t k = 0; k < n; k++) m = fmax(m, fabs(a[k] - b[k * stride]));
  return m;
}

static double max_abs(const double *a, size_t n) {
  double m = 0.0;
  for (size_t k = 0; k < n; k++) m = fmax(m, fabs(a[k]));
  return m;
}

/* Tolerance convergence of the default method (bdf-structured for every
 * lift under continuous control): the car acceleration at rtol 1e-6 and
 * 1e-8 against a 1e-10 reference; the error must fall with the tolerance
 * (by > 10 for a factor 100, BDF5 error ~ tol) and be small against the
 * signal. On the 1:1 lab rig and on the 2:1 one (24 states at N = 1).
 * Output rate: dense output does not touch the steps, so the samples at
 * 2048 Hz equal every 8th sample at 16384 Hz (to rounding). */
static void time_convergence(const lv_installation *in, const char *label) {
  lv_travel_options o = lv_travel_options_default();
  o.t_end = 4.0; /* start, acceleration, the first part of the cruise */
  lv_travel_result r6, r8, r10, rfast;
  o.rtol = 1e-6;
  run(in, &o, &r6);
  o.rtol = 1e-8;
  run(in, &o, &r8);
  assert_int_equal(r8.integrator, LV_TRAVEL_INTEGRATOR_BDF_STRUCT);
  o.rtol = 1e-10;
  run(in, &o, &r10);
  const double e6 = max_diff(r6.a_car, r6.n, r10.a_car, 1);
  const double e8 = max_diff(r8.a_car, r8.n, r10.a_car, 1);
  const double amp = max_abs(r10.a_car, r10.n);
  print_message("%s: a_car error: rtol 1e-6 %.3g, 1e-8 %.3g m/s^2 (signal %.3g)\n", label, e6, e8,
                amp);
  assert_true(e8 < e6 / 10.0);
  assert_true(e8 < 1e-4 * amp);
  o.rtol = 1e-8;
  o.rate = 16384.0;
  run(in, &o, &rfast);
  assert_int_equal(rfast.n, 8 * (r8.n - 1) + 1);
  const double er = max_diff(r8.a_car, r8.n, rfast.a_car, 8);
  const double et = max_diff(r8.torque, r8.n, rfast.torque, 8);
  print_message("%s: rate 2048 vs 16384: a_car %.3g m/s^2, torque %.3g N m\n", label, er, et);
  assert_true(er < 1e-12 * amp);
  assert_true(et < 1e-12 * max_abs(r8.torque, r8.n));
  lv_travel_result_free(&r6);
  lv_travel_result_free(&r8);
  lv_travel_result_free(&r10);
  lv_travel_result_free(&rfast);
}

static void test_time_convergence(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  time_convergence(&in, "1:1 lab");
  lv_error err = {0};
  if (lv_installation_load(test_source_path("examples/lab-2to1.yaml"), &in, &err) != LV_OK)
    fail_msg("lab-2to1.yaml: %s", err.message);
  time_convergence(&in, "2:1 lab");
}

static void test_masses_convergence(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  lv_travel_options o = lv_travel_options_default();
  o.t_end = 3.0;
  o.rtol = 1e-9;
  o.max_order = 2; /* the same integrator for every N */
  lv_travel_result ref, r;
  o.masses = 15;
  run(&in, &o, &ref);
  const double amp = max_abs(ref.a_car, ref.n);
  const int masses[] = {1, 3, 7};
  double prev = INFINITY;
  for (size_t i = 0; i < 3; i++) {
    o.masses = masses[i];
    run(&in, &o, &r);
    const double d = max_diff(r.a_car, r.n, ref.a_car, 1);
    print_message("N = %d: max |a_car - a_car(N=15)| = %.3g m/s^2 (signal %.3g)\n", masses[i], d,
                  amp);
    assert_true(d < prev);
    prev = d;
    lv_travel_result_free(&r);
  }
  assert_true(prev < 0.02 * amp);
  lv_travel_result_free(&ref);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_linear_vs_fe),
      cmocka_unit_test(test_linear_converges_to_dpm),
      cmocka_unit_test(test_time_convergence),
      cmocka_unit_test(test_masses_convergence),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
