/* Running resistance (lv_identify_running_resistance): exact recovery from synthetic run means,
 * the input errors, and the Coulomb guide friction and viscous losses recovered from simulated
 * travels of the lab rig at two speeds with known friction (the travel models' law,
 * docs/model-damping.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "liftvib/liftvib.h"
#include "test_support.h"

static void test_synthetic(void **state) {
  (void)state;
  /* dtau = 2.5 sgn(w) + 0.0125 w at three runs, one down; r 0.065 m, 1:1 and 2:1 */
  const double w[3] = {3.0, 6.0, -4.0};
  double d[3];
  for (int i = 0; i < 3; i++) d[i] = 2.5 * (w[i] > 0 ? 1 : -1) + 0.0125 * w[i];
  lv_identify_resistance_result r;
  lv_error e = {0};
  assert_int_equal(lv_identify_running_resistance(w, d, 3, 0.065, 1, 100, 50, &r, &e), LV_OK);
  assert_close(r.coulomb_torque, 2.5, 1e-12, 0);
  assert_close(r.coulomb_force, 2.5 / 0.065, 1e-12, 0);
  assert_close(r.viscous_rim, 0.0125 / (0.065 * 0.065), 1e-12, 0);
  assert_close(r.sheave_damper, r.viscous_rim - 150.0, 1e-12, 0);
  assert_true(r.rms_residual < 1e-12);
  assert_int_equal(lv_identify_running_resistance(w, d, 3, 0.065, 2, 100, 50, &r, &e), LV_OK);
  assert_close(r.coulomb_force, 2.0 * 2.5 / 0.065, 1e-12, 0);
  assert_close(r.sheave_damper, r.viscous_rim - 150.0 / 4.0, 1e-12, 0);
  /* errors: one run; the same speed up and down (the terms are proportional); zero speed */
  assert_int_equal(lv_identify_running_resistance(w, d, 1, 0.065, 1, 0, 0, &r, &e), LV_ERR_INPUT);
  const double same[2] = {5.0, -5.0}, dd[2] = {1.0, -1.0}, zero[2] = {0.0, 5.0};
  assert_int_equal(lv_identify_running_resistance(same, dd, 2, 0.065, 1, 0, 0, &r, &e), LV_ERR_INPUT);
  assert_int_equal(lv_identify_running_resistance(zero, dd, 2, 0.065, 1, 0, 0, &r, &e), LV_ERR_INPUT);
  assert_int_equal(lv_identify_running_resistance(w, d, 3, 0.065, 3, 0, 0, &r, &e), LV_ERR_INPUT);
}

/* Mean shaft speed and mean torque minus the static out-of-balance over the constant-speed
 * stage (after 2 s of settling) of a simulated travel. The static torque (lv_travel_static) is
 * smooth in the position: Simpson on 9 points of the window. */
static void run_mean(const lv_installation *in, double *omega, double *dtau) {
  lv_travel_options o = lv_travel_options_default();
  o.ripple = false;
  lv_travel_result r;
  lv_error e = {0};
  if (lv_travel_simulate(in, &o, &r, &e) != LV_OK) fail_msg("simulate: %s", e.message);
  const double t0 = r.summary.t_cruise0 + 2.0, t1 = r.summary.t_cruise1;
  double tau = 0.0, w = 0.0;
  size_t n = 0, k0 = 0, k1 = 0;
  for (size_t k = 0; k < r.n; k++) {
    if (r.t[k] < t0 || r.t[k] > t1) continue;
    if (!n) k0 = k;
    k1 = k;
    tau += r.torque[k];
    w += r.omega_m[k];
    n++;
  }
  assert_true(n > 100);
  double sum = 0.0;
  for (int j = 0; j <= 8; j++) {
    size_t k = k0 + (size_t)((double)(k1 - k0) * j / 8.0);
    double ts;
    if (lv_travel_static(in, 1, r.car_rope[k], &ts, &e) != LV_OK) fail_msg("%s", e.message);
    sum += ts * ((j == 0 || j == 8) ? 1.0 : (j % 2 ? 4.0 : 2.0));
  }
  *omega = w / (double)n;
  *dtau = tau / (double)n - sum / 24.0;
  lv_travel_result_free(&r);
}

/* The lab rig with 40 N guide friction on the car and 25 N on the counterweight, travels at
 * 0.3 and 0.6 m/s: the fit gives 65 N of Coulomb friction and the viscous guides plus the
 * sheave damper, each within 2 % (the elastic parts average out over the windows). */
static void test_simulated_travels(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  in.damping.car_guide_friction = 40.0;
  in.damping.counterweight_guide_friction = 25.0;
  const double speeds[2] = {0.3, 0.6};
  double w[2], d[2];
  for (int i = 0; i < 2; i++) {
    in.travel.speed = speeds[i];
    run_mean(&in, &w[i], &d[i]);
  }
  lv_identify_resistance_result r;
  lv_error e = {0};
  assert_int_equal(lv_identify_running_resistance(w, d, 2, in.sheave.radius, 1, in.damping.car_guides,
                                                  in.damping.counterweight_guides, &r, &e),
                   LV_OK);
  const double c_all = in.damping.car_guides + in.damping.counterweight_guides + in.damping.sheave;
  print_message("Coulomb %.4g N (65), viscous %.4g kg/s (%.4g), sheave %.4g (%.4g)\n",
                r.coulomb_force, r.viscous_rim, c_all, r.sheave_damper, in.damping.sheave);
  assert_close(r.coulomb_force, 65.0, 2e-2, 0.0);
  assert_close(r.viscous_rim, c_all, 2e-2, 0.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_synthetic),
      cmocka_unit_test(test_simulated_travels),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
