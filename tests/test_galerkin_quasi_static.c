/* The DPM's quasi-static fast modes (docs/model-travel-dpm.md section 8,
 * src/galerkin/quasi_static.c): the rule that picks them, the reduced
 * system against the exact (fully dynamic) model, the error law of what it
 * neglects, and a mode driven at resonance, which the rule must keep and
 * whose forced reduction the comparison must catch. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "liftvib/liftvib.h"
#include "test_support.h"

static void run(const lv_installation *in, int n, double qs, double rtol, double t_end,
                lv_travel_result *r) {
  lv_travel_options o = lv_travel_options_for(LV_TRAVEL_MODEL_DPM);
  o.modes = n;
  o.quasi_static = qs;
  o.rtol = rtol;
  o.t_end = t_end;
  lv_error e = {0};
  if (lv_travel_simulate(in, &o, r, &e) != LV_OK) fail_msg("simulate: %s", e.message);
}

/* RMS over [t0, t1] of the car (body 0) or counterweight (1) acceleration
 * difference a - b; with b NULL the vibration of a (minus the reference). */
static double rms(const lv_travel_result *a, const lv_travel_result *b, int body, double t0,
                  double t1) {
  double s = 0.0;
  size_t c = 0;
  for (size_t k = 0; k < a->n; k++) {
    if (a->t[k] < t0 || a->t[k] > t1) continue;
    const double x = body ? a->a_cw[k] : a->a_car[k];
    const double y = b ? (body ? b->a_cw[k] : b->a_car[k]) : (body ? -a->a_ref[k] : a->a_ref[k]);
    s += (x - y) * (x - y);
    c++;
  }
  return sqrt(s / (double)c);
}

/* The lab rig with one electrical ripple line of the given order (1 N m). */
static void one_line(lv_installation *in, double order) {
  lv_installation_default(in);
  in->n_ripple = 1;
  in->ripple[0] = (lv_ripple_term){.order = order, .reference = LV_RIPPLE_ELECTRICAL,
                                   .amplitude = 1.0, .phase = 0.0, .proportional_to_iq = false};
}

static size_t fast_count(const lv_installation *in, int n, double qs) {
  lv_travel_result r;
  run(in, n, qs, LV_TRAVEL_DEFAULT_RTOL, 0.02, &r);
  const size_t k = r.summary.quasi_static_modes;
  lv_travel_result_free(&r);
  return k;
}

/* The rule: lab rig, highest ripple line 12 x 6 x 0.98 Hz = 70.5 Hz at the
 * rated 0.4 m/s, body modes 9-24 Hz, rope modes from 239 Hz: with the
 * default factor 3 the three rope modes of n = 5 are quasi-static, none of
 * n = 2; a line at 246.8 Hz (order 42, on the lowest rope mode) or a
 * discrete controller at 8 kHz keeps every mode dynamic; 0 is the exact
 * model; a negative factor is bad input. */
static void test_rule(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  assert_int_equal(fast_count(&in, 5, LV_TRAVEL_QUASI_STATIC_DEFAULT), 3);
  assert_int_equal(fast_count(&in, 2, LV_TRAVEL_QUASI_STATIC_DEFAULT), 0);
  assert_int_equal(fast_count(&in, 5, 0.0), 0);
  in.ripple[in.n_ripple++] = (lv_ripple_term){.order = 42, .reference = LV_RIPPLE_ELECTRICAL,
                                              .amplitude = 0.1};
  assert_int_equal(fast_count(&in, 5, LV_TRAVEL_QUASI_STATIC_DEFAULT), 0);
  lv_installation_default(&in);
  in.control.sample_rate = 8000.0;
  assert_int_equal(fast_count(&in, 5, LV_TRAVEL_QUASI_STATIC_DEFAULT), 0);
  lv_travel_options o = lv_travel_options_for(LV_TRAVEL_MODEL_DPM);
  o.quasi_static = -1.0;
  lv_travel_result r;
  lv_error e = {0};
  assert_int_equal(lv_travel_simulate(&in, &o, &r, &e), LV_ERR_INPUT);
  assert_string_equal(e.key, "quasi_static");
}

/* Against the exact model (lab n = 5, default ripple, first 3 s, all at
 * rtol 1e-12): the reduction neglects the rope modes' dynamic response, so
 * its error is below 1e-4 of the vibration RMS (observed 2.7e-5 car, 3.3e-6
 * counterweight; the DPM - LPM agreement being 4e-5 to 6e-5) and of the size
 * of the rope modes' whole share, exact n = 5 - exact n = 2 (2.6e-5, 2.4e-6).
 * Why rtol 1e-12 (here and below): at 1e-10 the exact n = 5 is itself 2.1e-5
 * of the car's vibration RMS from its 1e-12 run over these 3 s, as large as
 * what is measured (at 1e-10 the figures moved by 25 % with the coefficient
 * form of the Lagrangian, which changes the model by 3e-8 of that RMS).
 * With the table's held-rim side modes (docs/model-travel-dpm.md section 5)
 * that share is no longer the dynamic response alone: the side modes are not
 * stiffness-orthogonal to the body modes, so their static deflection follows
 * the body modes (the D a_S of the constraint), which n = 2 lacks and the
 * reduction keeps; the error is compared with the share only in size
 * (within a factor 2), and that it is the dynamic response is
 * test_error_law's r^2 growth. The energy identity holds as for the full
 * model (observed 3.5e-13). */
static void test_against_exact(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  lv_travel_result ex, e2, q;
  run(&in, 5, 0.0, 1e-12, 3.0, &ex);
  run(&in, 2, 0.0, 1e-12, 3.0, &e2);
  run(&in, 5, LV_TRAVEL_QUASI_STATIC_DEFAULT, 1e-12, 3.0, &q);
  assert_int_equal(q.summary.quasi_static_modes, 3);
  printf("quasi-static energy residual %.3g\n", q.summary.energy_residual_rel);
  assert_true(q.summary.energy_residual_rel < 1e-6);
  for (int body = 0; body < 2; body++) {
    const double vib = rms(&ex, NULL, body, 0.0, 3.0), err = rms(&q, &ex, body, 0.0, 3.0);
    const double share = rms(&e2, &ex, body, 0.0, 3.0);
    printf("%s: quasi-static - exact %.3e, exact n = 2 - n = 5 %.3e of the vibration RMS\n",
           body ? "counterweight" : "car", err / vib, share / vib);
    assert_true(err <= 2.0 * share && err >= 0.5 * share);
    assert_true(err < 1e-4 * vib);
  }
  lv_travel_result_free(&ex);
  lv_travel_result_free(&e2);
  lv_travel_result_free(&q);
}

/* The error law: a fast mode k forced through the sheave by a torque line
 * at omega_e has the dynamic response r^2 / (1 - r^2) (r = omega_e /
 * omega_k) in the body acceleration, beyond its static deflection, which
 * the reduction keeps. One line at 47 and at 94 Hz (orders 8, 16), factor 1
 * so that the rope modes are quasi-static in both, cruise window 2-3.5 s
 * (lowest rope mode 240-265 Hz there): the error must (a) be of the size of
 * the rope modes' share exact n = 5 - exact n = 2 (within a factor 2: with
 * the side-mode basis the share also holds their static deflection, see
 * test_against_exact; observed 1.06) and (b) grow from 47 to 94 Hz by the
 * predicted factor of a dynamic response, 4.0 (r -> 0) to 4.6 (r = 94 / 240;
 * observed 4.31);
 * bound [3.6, 5.4], which excludes an error of order r (2) or r^4 (16) and
 * an r-independent part beside it (a neglected static term would hold the
 * ratio near 1). */
static void test_error_law(void **state) {
  (void)state;
  double err[2];
  for (int c = 0; c < 2; c++) {
    lv_installation in;
    one_line(&in, c ? 16.0 : 8.0);
    lv_travel_result ex, e2, q;
    run(&in, 5, 0.0, 1e-12, 3.5, &ex);
    run(&in, 2, 0.0, 1e-12, 3.5, &e2);
    run(&in, 5, 1.0, 1e-12, 3.5, &q);
    assert_int_equal(q.summary.quasi_static_modes, 3);
    err[c] = rms(&q, &ex, 0, 2.0, 3.5);
    const double share = rms(&e2, &ex, 0, 2.0, 3.5);
    printf("line %s Hz: car error %.4e m/s^2, rope-mode share %.4e\n", c ? "94" : "47", err[c],
           share);
    assert_true(err[c] <= 2.0 * share && err[c] >= 0.5 * share);
    lv_travel_result_free(&ex);
    lv_travel_result_free(&e2);
    lv_travel_result_free(&q);
  }
  printf("error ratio 94 / 47 Hz: %.3f (predicted 4.0-4.6)\n", err[1] / err[0]);
  assert_true(err[1] / err[0] > 3.6 && err[1] / err[0] < 5.4);
}

/* A line at 246.8 Hz drives the lowest rope mode at resonance: the rule
 * keeps it dynamic (test_rule), and the reduction forced on it (factor 0.9:
 * threshold 222 Hz) misses most of the car's vibration (observed 0.6 of its
 * RMS; bound > 0.3), so a comparison with the exact model catches a wrong
 * choice; the rule's own run is the exact model (no mode quasi-static). */
static void test_resonance(void **state) {
  (void)state;
  lv_installation in;
  one_line(&in, 42.0);
  lv_travel_result ex, q, d;
  run(&in, 5, 0.0, 1e-12, 3.5, &ex);
  run(&in, 5, 0.9, 1e-12, 3.5, &q);
  run(&in, 5, LV_TRAVEL_QUASI_STATIC_DEFAULT, 1e-12, 3.5, &d);
  assert_int_equal(q.summary.quasi_static_modes, 3);
  assert_int_equal(d.summary.quasi_static_modes, 0);
  const double vib = rms(&ex, NULL, 0, 2.0, 3.5), err = rms(&q, &ex, 0, 2.0, 3.5);
  printf("resonant line: forced reduction misses %.3f of the car vibration RMS; rule %.2e\n",
         err / vib, rms(&d, &ex, 0, 2.0, 3.5) / vib);
  assert_true(err > 0.3 * vib);
  assert_true(rms(&d, &ex, 0, 2.0, 3.5) < 1e-9 * vib);
  lv_travel_result_free(&ex);
  lv_travel_result_free(&q);
  lv_travel_result_free(&d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rule),
      cmocka_unit_test(test_against_exact),
      cmocka_unit_test(test_error_law),
      cmocka_unit_test(test_resonance),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
