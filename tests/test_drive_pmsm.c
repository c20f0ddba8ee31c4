/* Tests of the PMSM dq model (eqs 5.6-5.8), its power balance, the
 * dq <-> abc transforms, the parameter set-up from an installation and the
 * gain design, and the controller building blocks (limits, anti-windup). */
#include <math.h>
#include <string.h>

#include "liftvib/drive.h"
#include "test_support.h"

static const double PI = 3.14159265358979323846;

/* The 1:1 laboratory rig of docs/model-notes section 2, written out here so
 * that the test does not depend on the model loader. */
static void lab_rig(lv_installation *inst) {
  memset(inst, 0, sizeof *inst);
  inst->roping = LV_ROPING_1TO1;
  inst->gravity = 9.81;
  inst->rope.linear_density = 0.095;
  inst->rope.axial_stiffness = 1e6;
  inst->rope.length = 8.6;
  inst->car.mass = 70.5;
  inst->counterweight.mass = 33.0;
  inst->sheave.radius = 0.065;
  inst->sheave.inertia = 0.3385;
  inst->has_motor = true;
  inst->motor.pole_pairs = 6;
  inst->motor.slots = 72;
  inst->motor.resistance = 0.33;
  inst->motor.inductance_d = 8.5e-3;
  inst->motor.inductance_q = 11.7e-3;
  inst->motor.torque_constant = 10.44;
  inst->motor.torque_constant_given = true;
  inst->motor.flux_linkage_rms = 0.83;
  inst->motor.flux_linkage_given = true;
  inst->motor.dc_link_voltage = 540.0;
  inst->has_control = true;
  inst->control.speed_bandwidth = 5.0;
  inst->control.current_bandwidth = 500.0;
  inst->n_ripple = 2;
  inst->ripple[0] = (lv_ripple_term){.order = 6, .reference = LV_RIPPLE_ELECTRICAL,
                                     .proportional_to_iq = true, .per_ampere = 0.1354};
  inst->ripple[1] = (lv_ripple_term){.order = 12, .reference = LV_RIPPLE_ELECTRICAL,
                                     .amplitude = 1.25};
  inst->has_travel = true;
  inst->travel.from_car_rope = 6.6;
  inst->travel.to_car_rope = 2.1;
  inst->travel.speed = 0.4;
  inst->travel.acceleration = 0.5;
  inst->travel.jerk = 1.0;
  inst->travel.dwell = 0.5;
}

static double lab_inertia(const lv_installation *inst) {
  double r = inst->sheave.radius;
  return inst->sheave.inertia +
         r * r * (inst->car.mass + inst->counterweight.mass +
                  inst->rope.linear_density * inst->rope.length);
}

static void test_params(void **state) {
  (void)state;
  lv_installation inst;
  lab_rig(&inst);
  lv_drive_params p;
  double J = lab_inertia(&inst);
  assert_int_equal(lv_drive_params_from_installation(&inst, J, &p, NULL), LV_OK);
  /* Flux peak = sqrt(2) * rms; table 5.1 is consistent with K_t = 1.5 p Psi. */
  assert_close(p.flux_pm, sqrt(2.0) * 0.83, 1e-15, 0);
  assert_close(p.torque_constant, 10.44, 0, 0);
  /* Gains: by hand from the formulas. */
  assert_close(p.current_kp_d, 8.5e-3 * 2 * PI * 500, 1e-15, 0);
  assert_close(p.current_kp_q, 11.7e-3 * 2 * PI * 500, 1e-15, 0);
  assert_close(p.current_ki_q, 0.33 * 2 * PI * 500, 1e-15, 0);
  assert_close(p.speed_kp, J * 2 * PI * 5, 1e-15, 0);
  assert_close(p.speed_ki, J * pow(2 * PI * 5, 2) / 4, 1e-15, 0);
  assert_close(p.voltage_limit, 540 / sqrt(3.0), 1e-15, 0);
  double need = 0.065 * 9.81 * (37.5 + 0.095 * 8.6) + J * 0.5 / 0.065;
  assert_close(p.torque_limit, 3.0 * need, 1e-14, 0);
  assert_close(lv_drive_shaft_per_car(&p), 1 / 0.065, 1e-15, 0);
  assert_int_equal(lv_drive_ode_size(&p), 5);

  /* Only the torque constant: Psi = K_t / (1.5 p). */
  inst.motor.flux_linkage_given = false;
  assert_int_equal(lv_drive_params_from_installation(&inst, J, &p, NULL), LV_OK);
  assert_close(p.flux_pm, 10.44 / 9.0, 1e-15, 0);
  /* Explicit gains override; no dc link means no voltage limit; 2:1. */
  inst.control.speed_gains_given = inst.control.current_gains_given = true;
  inst.control.speed_kp = 7;
  inst.control.speed_ki = 70;
  inst.control.current_kp = 3;
  inst.control.current_ki = 300;
  inst.motor.dc_link_voltage = 0;
  inst.roping = LV_ROPING_2TO1;
  inst.control.sample_rate = 20000;
  assert_int_equal(lv_drive_params_from_installation(&inst, J, &p, NULL), LV_OK);
  assert_true(p.speed_kp == 7 && p.speed_ki == 70 && p.current_kp_d == 3 && p.current_ki_q == 300);
  assert_true(isinf(p.voltage_limit));
  assert_close(lv_drive_shaft_per_car(&p), 2 / 0.065, 1e-15, 0);
  assert_close(p.sample_period, 5e-5, 1e-15, 0);
  assert_int_equal(lv_drive_ode_size(&p), 2);

  /* Errors. */
  lv_error err;
  lab_rig(&inst);
  inst.control.sample_rate = 2000; /* current loop 500 Hz: w Ts = 1.57 */
  assert_int_equal(lv_drive_params_from_installation(&inst, J, &p, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "control.sample_rate"));
  lab_rig(&inst);
  inst.has_motor = false;
  assert_int_equal(lv_drive_params_from_installation(&inst, J, &p, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "motor"));
  lab_rig(&inst);
  assert_int_equal(lv_drive_params_from_installation(&inst, 0.0, &p, &err), LV_ERR_INPUT);
  assert_int_equal(lv_drive_design_gains(&p, -1.0, 500.0, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "speed_bandwidth"));
  /* No control block: the documented default bandwidths. */
  inst.has_control = false;
  assert_int_equal(lv_drive_params_from_installation(&inst, J, &p, NULL), LV_OK);
  assert_close(p.current_kp_d, 8.5e-3 * 2 * PI * LV_DRIVE_DEFAULT_CURRENT_BANDWIDTH, 1e-15, 0);
  assert_close(p.speed_kp, J * 2 * PI * LV_DRIVE_DEFAULT_SPEED_BANDWIDTH, 1e-15, 0);
}

static void test_torque_and_power(void **state) {
  (void)state;
  lv_installation inst;
  lab_rig(&inst);
  lv_drive_params p;
  assert_int_equal(lv_drive_params_from_installation(&inst, 1.0, &p, NULL), LV_OK);
  /* Eq 5.8 in its flux form, with Psi_d, Psi_q from 5.4-5.5. */
  double id = -3.7, iq = 12.3;
  double psid = p.inductance_d * id + p.flux_pm, psiq = p.inductance_q * iq;
  assert_close(lv_drive_pmsm_torque(&p, id, iq), 1.5 * 6 * (psid * iq - psiq * id), 1e-14, 0);
  /* i_d = 0: eq 5.9. */
  assert_close(lv_drive_pmsm_torque(&p, 0, iq), 1.5 * 6 * p.flux_pm * iq, 1e-15, 0);
  /* The derivatives satisfy eqs 5.6-5.7 when substituted back. */
  double vd = 17.0, vq = -45.0, w = 6.2, did, diq;
  lv_drive_pmsm_derivatives(&p, id, iq, vd, vq, w, &did, &diq);
  assert_close(p.resistance * id + p.inductance_d * did - 6 * w * p.inductance_q * iq, vd, 1e-13, 0);
  assert_close(p.resistance * iq + p.inductance_q * diq + 6 * w * (p.inductance_d * id + p.flux_pm),
               vq, 1e-13, 0);
  /* Power balance: input = copper + dW/dt + tau w, to machine precision
   * (each term ~ 1e3 W, rounding ~ 1e-13 relative). */
  for (int k = 0; k < 20; k++) {
    double a = sin(1.3 * k), b = cos(0.7 * k);
    id = 10 * a;
    iq = 30 * b;
    vd = 100 * a * b;
    vq = 200 * (a - b);
    w = 20 * sin(k);
    lv_drive_power pw;
    lv_drive_pmsm_power(&p, id, iq, vd, vq, w, &pw);
    double scale = fabs(pw.copper) + fabs(pw.magnetic) + fabs(pw.mechanical) + fabs(pw.input);
    assert_true(fabs(pw.input - pw.copper - pw.magnetic - pw.mechanical) <= 1e-14 * scale);
  }
  /* Magnetic energy W = 0.75 (L_d i_d^2 + L_q i_q^2): dW/dt against a
   * central difference along the exact derivative direction. */
  lv_drive_pmsm_derivatives(&p, id, iq, vd, vq, w, &did, &diq);
  double h = 1e-6;
  double Wp = 0.75 * (p.inductance_d * pow(id + h * did, 2) + p.inductance_q * pow(iq + h * diq, 2));
  double Wm = 0.75 * (p.inductance_d * pow(id - h * did, 2) + p.inductance_q * pow(iq - h * diq, 2));
  lv_drive_power pw;
  lv_drive_pmsm_power(&p, id, iq, vd, vq, w, &pw);
  assert_close((Wp - Wm) / (2 * h), pw.magnetic, 1e-8, 0); /* quadratic: exact but rounding */
}

static void test_transforms(void **state) {
  (void)state;
  /* Amplitude invariance: a balanced set of peak I at angle phi has
   * d = I cos(phi - theta), q = I sin(phi - theta)... and the round trip. */
  double I = 7.0;
  for (int k = 0; k < 12; k++) {
    double th = 0.53 * k - 2.0, phi = 0.3 + 0.1 * k;
    double a = I * cos(phi), b = I * cos(phi - 2 * PI / 3), c = I * cos(phi + 2 * PI / 3);
    double d, q;
    lv_drive_abc_to_dq(th, a, b, c, &d, &q);
    assert_close(hypot(d, q), I, 1e-14, 0);
    assert_close(d, I * cos(phi - th), 1e-13, 1.0);
    assert_close(q, I * sin(phi - th), 1e-13, 1.0);
    double a2, b2, c2;
    lv_drive_dq_to_abc(th, d, q, &a2, &b2, &c2);
    assert_close(a2, a, 1e-13, 1.0);
    assert_close(b2, b, 1e-13, 1.0);
    assert_close(c2, c, 1e-13, 1.0);
    assert_true(fabs(a2 + b2 + c2) <= 1e-13);
  }
  /* Pure q current at theta = 0: phase a current is -i_q sin 0 = 0, b > 0. */
  double a, b, c;
  lv_drive_dq_to_abc(0.0, 0.0, 1.0, &a, &b, &c);
  assert_true(fabs(a) <= 1e-15);
  assert_close(b, sqrt(3.0) / 2, 1e-15, 0);
}

static void test_controller_blocks(void **state) {
  (void)state;
  lv_installation inst;
  lab_rig(&inst);
  lv_drive_params p;
  assert_int_equal(lv_drive_params_from_installation(&inst, lab_inertia(&inst), &p, NULL), LV_OK);
  double tau, dx;
  bool lim;
  /* Unsaturated: tau = kp e + x, dx = ki e. */
  lv_drive_speed_pi(&p, 3.0, 1.0, 0.9, 0.0, &tau, &dx, &lim);
  assert_close(tau, p.speed_kp * 0.1 + 3.0, 1e-15, 0);
  assert_close(dx, p.speed_ki * 0.1, 1e-15, 0);
  assert_false(lim);
  /* Feed-forward adds to the output, not to the integrator. */
  lv_drive_speed_pi(&p, 3.0, 1.0, 0.9, 5.0, &tau, &dx, &lim);
  assert_close(tau, p.speed_kp * 0.1 + 8.0, 1e-15, 0);
  assert_close(dx, p.speed_ki * 0.1, 1e-15, 0);
  /* Saturated: output on the limit; back-calculation drives the integrator
   * towards the value that leaves the output just on the limit. */
  lv_drive_speed_pi(&p, 0.0, 100.0, 0.0, 0.0, &tau, &dx, &lim);
  assert_true(lim);
  assert_close(tau, p.torque_limit, 1e-15, 0);
  double u = p.speed_kp * 100.0;
  assert_close(dx, p.speed_ki * 100 + p.speed_ki / p.speed_kp * (p.torque_limit - u), 1e-12, 0);
  p.anti_windup = false;
  lv_drive_speed_pi(&p, 0.0, 100.0, 0.0, 0.0, &tau, &dx, &lim);
  assert_close(dx, p.speed_ki * 100, 1e-15, 0);
  p.anti_windup = true;

  /* Current PI with decoupling at steady state: zero error, the integrator
   * at R i, gives exactly the steady voltages of eqs 5.6-5.7 (di/dt = 0). */
  double w = 6.0, iq = 5.0, vd, vq, dxd, dxq;
  lv_drive_current_pi(&p, 0.0, p.resistance * iq, 0.0, iq, 0.0, iq, w, &vd, &vq, &dxd, &dxq, &lim);
  double did, diq;
  lv_drive_pmsm_derivatives(&p, 0.0, iq, vd, vq, w, &did, &diq);
  assert_true(fabs(did) <= 1e-12);
  assert_true(fabs(diq) <= 1e-12);
  assert_true(dxd == 0.0 && dxq == 0.0 && !lim);
  /* Voltage limit: the vector is scaled to the limit with its angle kept. */
  lv_drive_current_pi(&p, 0.0, 0.0, 300.0, 400.0, 0.0, 0.0, 0.0, &vd, &vq, &dxd, &dxq, &lim);
  assert_true(lim);
  assert_close(hypot(vd, vq), p.voltage_limit, 1e-14, 0);
  assert_close(vq / vd, (p.current_kp_q * 400) / (p.current_kp_d * 300), 1e-14, 0);

  /* Steady state helper: all derivatives zero with the speed at its
   * reference and the machine torque equal to the load. */
  lv_drive_state st, d;
  lv_drive_state_steady(&p, 25.0, 6.0, &st);
  lv_drive_input in = {.t = 0, .theta_m = 0.3, .omega_m = 6.0, .omega_ref = 6.0};
  p.n_ripple = 0;
  lv_drive_output o;
  lv_drive_derivatives(&p, &st, &in, &d, &o);
  assert_close(o.torque, 25.0, 1e-14, 0);
  assert_true(fabs(d.i_d) <= 1e-12);
  assert_true(fabs(d.i_q) <= 1e-12);
  assert_true(fabs(d.x_speed) <= 1e-12);
  assert_true(fabs(d.x_d) <= 1e-12);
  assert_true(fabs(d.x_q) <= 1e-12);
  /* Pack / unpack round trip. */
  double y[LV_DRIVE_MAX_ODE];
  lv_drive_state st2 = {0};
  lv_drive_state_to_array(&p, &st, y);
  lv_drive_state_from_array(&p, y, &st2);
  assert_true(st2.i_q == st.i_q && st2.x_q == st.x_q && st2.x_speed == st.x_speed);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_params),
      cmocka_unit_test(test_torque_and_power),
      cmocka_unit_test(test_transforms),
      cmocka_unit_test(test_controller_blocks),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
