/* Field-oriented cascade control (thesis section 5.1) with an averaged
 * inverter: outer speed PI -> tau*, i_q* = tau* / K_t, i_d* = 0; inner d/q
 * current PIs with decoupling feed-forward -> v_d*, v_q*, limited to the
 * linear range of space-vector modulation |v| <= V_dc / sqrt(3). Every
 * saturation has back-calculation anti-windup with tracking time
 * T_t = kp / ki: while saturated, the integrator relaxes to the value that
 * puts the PI output on the limit, so that it leaves the limit as soon as
 * the error changes sign.
 *
 * Continuous-time: the integrators are ODE states (lv_drive_derivatives).
 * Discrete: lv_drive_sample computes the outputs at each sample instant and
 * holds them (zero-order hold); the integrators advance by forward Euler. */
#include <math.h>

#include "liftvib/drive.h"

void lv_drive_state_init(lv_drive_state *st) {
  *st = (lv_drive_state){0};
}

size_t lv_drive_ode_size(const lv_drive_params *par) {
  return par->sample_period > 0.0 ? 2 : 5;
}

void lv_drive_state_to_array(const lv_drive_params *par, const lv_drive_state *st, double *y) {
  y[0] = st->i_d;
  y[1] = st->i_q;
  if (par->sample_period > 0.0) return;
  y[2] = st->x_speed;
  y[3] = st->x_d;
  y[4] = st->x_q;
}

void lv_drive_state_from_array(const lv_drive_params *par, const double *y, lv_drive_state *st) {
  st->i_d = y[0];
  st->i_q = y[1];
  if (par->sample_period > 0.0) return;
  st->x_speed = y[2];
  st->x_d = y[3];
  st->x_q = y[4];
}

/* Back-calculation term (u_sat - u) / T_t with T_t = kp / ki. */
static double windup_correction(const lv_drive_params *par, double kp, double ki, double u_sat,
                                double u) {
  if (!par->anti_windup || !(kp > 0.0)) return 0.0;
  return ki / kp * (u_sat - u);
}

void lv_drive_speed_pi(const lv_drive_params *par, double x_speed, double omega_ref,
                       double omega_m, double torque_ff, double *torque_ref, double *dx_speed,
                       bool *limited) {
  double e = omega_ref - omega_m;
  double u = par->speed_kp * e + x_speed + torque_ff;
  double lim = par->torque_limit;
  double us = u > lim ? lim : (u < -lim ? -lim : u);
  *torque_ref = us;
  *dx_speed = par->speed_ki * e + windup_correction(par, par->speed_kp, par->speed_ki, us, u);
  if (limited) *limited = us != u;
}

void lv_drive_current_pi(const lv_drive_params *par, double x_d, double x_q, double i_d_ref,
                         double i_q_ref, double i_d, double i_q, double omega_m, double *v_d,
                         double *v_q, double *dx_d, double *dx_q, bool *limited) {
  double ed = i_d_ref - i_d, eq = i_q_ref - i_q;
  double ud = par->current_kp_d * ed + x_d;
  double uq = par->current_kp_q * eq + x_q;
  if (par->decoupling) {
    /* Cancels the speed-dependent terms of eqs 5.6-5.7 so that each axis
     * sees the plain R-L plant 1 / (L s + R). */
    double we = par->pole_pairs * omega_m;
    ud += -we * par->inductance_q * i_q;
    uq += we * (par->inductance_d * i_d + par->flux_pm);
  }
  /* Vector limit: scale the voltage vector, keeping its angle. */
  double mag = hypot(ud, uq), scale = 1.0;
  if (mag > par->voltage_limit) scale = par->voltage_limit / mag;
  double uds = ud * scale, uqs = uq * scale;
  *v_d = uds;
  *v_q = uqs;
  *dx_d = par->current_ki_d * ed +
          windup_correction(par, par->current_kp_d, par->current_ki_d, uds, ud);
  *dx_q = par->current_ki_q * eq +
          windup_correction(par, par->current_kp_q, par->current_ki_q, uqs, uq);
  if (limited) *limited = scale < 1.0;
}

/* Controller outputs and integrator derivatives from one set of samples. */
static void controller(const lv_drive_params *par, const lv_drive_state *st,
                       const lv_drive_input *in, lv_drive_state *dst, lv_drive_output *out) {
  double tau_ref, dxs, vd, vq, dxd, dxq;
  bool tl, vl;
  lv_drive_speed_pi(par, st->x_speed, in->omega_ref, in->omega_m, in->torque_ff, &tau_ref, &dxs,
                    &tl);
  double iq_ref = tau_ref / par->torque_constant, id_ref = 0.0; /* no field weakening */
  lv_drive_current_pi(par, st->x_d, st->x_q, id_ref, iq_ref, st->i_d, st->i_q, in->omega_m, &vd,
                      &vq, &dxd, &dxq, &vl);
  dst->x_speed = dxs;
  dst->x_d = dxd;
  dst->x_q = dxq;
  out->torque_ref = tau_ref;
  out->i_d_ref = id_ref;
  out->i_q_ref = iq_ref;
  out->v_d = vd;
  out->v_q = vq;
  out->torque_limited = tl;
  out->voltage_limited = vl;
}

void lv_drive_derivatives(const lv_drive_params *par, const lv_drive_state *st,
                          const lv_drive_input *in, lv_drive_state *dst, lv_drive_output *out) {
  lv_drive_output o;
  lv_drive_state d = {0};
  if (par->sample_period > 0.0) {
    /* Zero-order hold: the outputs computed at the last sample instant. */
    o.torque_ref = st->torque_ref_hold;
    o.i_d_ref = 0.0;
    o.i_q_ref = st->torque_ref_hold / par->torque_constant;
    o.v_d = st->v_d_hold;
    o.v_q = st->v_q_hold;
    o.torque_limited = fabs(st->torque_ref_hold) >= par->torque_limit;
    o.voltage_limited = hypot(st->v_d_hold, st->v_q_hold) >= par->voltage_limit * (1.0 - 1e-12);
  } else {
    controller(par, st, in, &d, &o);
  }
  lv_drive_pmsm_derivatives(par, st->i_d, st->i_q, o.v_d, o.v_q, in->omega_m, &d.i_d, &d.i_q);
  o.torque_avg = lv_drive_pmsm_torque(par, st->i_d, st->i_q);
  o.torque_ripple = lv_drive_ripple(par, in->theta_m, st->i_q, in->t);
  o.torque = o.torque_avg + o.torque_ripple;
  if (dst) *dst = d;
  if (out) *out = o;
}

void lv_drive_sample(const lv_drive_params *par, lv_drive_state *st, const lv_drive_input *in) {
  lv_drive_state d = {0};
  lv_drive_output o;
  controller(par, st, in, &d, &o);
  st->torque_ref_hold = o.torque_ref;
  st->v_d_hold = o.v_d;
  st->v_q_hold = o.v_q;
  double ts = par->sample_period;
  st->x_speed += ts * d.x_speed;
  st->x_d += ts * d.x_d;
  st->x_q += ts * d.x_q;
}

void lv_drive_state_steady(const lv_drive_params *par, double load_torque, double omega_m,
                           lv_drive_state *st) {
  lv_drive_state_init(st);
  /* i_d = 0, so the machine torque is 1.5 p Psi_pm i_q (eq 5.9); the
   * controller commands it through K_t, which may differ. */
  double iq = load_torque / (1.5 * par->pole_pairs * par->flux_pm);
  double we = par->pole_pairs * omega_m;
  st->i_q = iq;
  st->x_speed = par->torque_constant * iq;
  /* Steady eqs 5.6-5.7 give the voltages; the integrators supply the part
   * the decoupling feed-forward does not. */
  double vd = -we * par->inductance_q * iq;
  double vq = par->resistance * iq + we * par->flux_pm;
  st->x_d = par->decoupling ? 0.0 : vd;
  st->x_q = par->decoupling ? par->resistance * iq : vq;
  st->torque_ref_hold = st->x_speed;
  st->v_d_hold = vd;
  st->v_q_hold = vq;
}
