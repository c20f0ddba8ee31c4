/* Drive parameters from an installation: machine constants, controller
 * gains designed from bandwidths (or taken as given), inverter and torque
 * limits, and the ripple terms. The formulas are derived in docs/drive.md. */
#include <math.h>
#include <string.h>

#include "drive_internal.h"
#include "liftvib/drive.h"

lv_status lv_drive_design_gains(lv_drive_params *par, double speed_bandwidth,
                                double current_bandwidth, lv_error *err) {
  if (!isfinite(speed_bandwidth) || speed_bandwidth <= 0.0)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "control.speed_bandwidth",
                       "%g Hz must be > 0", speed_bandwidth);
  if (!isfinite(current_bandwidth) || current_bandwidth <= 0.0)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "control.current_bandwidth",
                       "%g Hz must be > 0", current_bandwidth);
  if (!(par->inertia > 0.0) || !isfinite(par->inertia))
    return lv_error_set(err, LV_ERR_INPUT, "drive: inertia %g kg m^2 must be > 0", par->inertia);
  /* Current loop: PI zero on the electrical pole R/L, so that the open loop
   * is w_c / s and the closed loop the first-order w_c / (s + w_c). */
  double wc = 2.0 * DRIVE_PI * current_bandwidth;
  par->current_kp_d = par->inductance_d * wc;
  par->current_ki_d = par->resistance * wc;
  par->current_kp_q = par->inductance_q * wc;
  par->current_ki_q = par->resistance * wc;
  /* Speed loop on J dw/dt = tau: characteristic s^2 + w_s s + w_s^2/4, a
   * double real pole at w_s/2; open-loop crossover 1.029 w_s. */
  double ws = 2.0 * DRIVE_PI * speed_bandwidth;
  par->speed_kp = par->inertia * ws;
  par->speed_ki = par->speed_kp * ws / 4.0;
  return LV_OK;
}

double lv_drive_shaft_per_car(const lv_drive_params *par) {
  return par->roping / par->sheave_radius;
}

lv_status lv_drive_params_from_installation(const lv_installation *inst, double inertia,
                                            lv_drive_params *par, lv_error *err) {
  if (!inst || !par) return lv_error_set(err, LV_ERR_INPUT, "drive: no installation");
  if (!inst->has_motor)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "motor",
                       "the travel simulation needs a motor block");
  if (!isfinite(inertia) || inertia <= 0.0)
    return lv_error_set(err, LV_ERR_INPUT, "drive: inertia %g kg m^2 must be > 0", inertia);
  memset(par, 0, sizeof *par);
  const int p = inst->motor.pole_pairs;
  par->pole_pairs = p;
  par->resistance = inst->motor.resistance;
  par->inductance_d = inst->motor.inductance_d;
  par->inductance_q = inst->motor.inductance_q;
  if (p <= 0 || !(par->resistance >= 0.0) || !(par->inductance_d > 0.0) ||
      !(par->inductance_q > 0.0))
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "motor",
                       "pole_pairs, inductances must be > 0 and resistance >= 0");
  /* Magnet flux: the given rms value as a peak (amplitude-invariant dq);
   * with only the torque constant, eq 5.9 inverted. The controller keeps
   * the torque constant as given: if both are given and disagree (the loader
   * warns), the speed loop's integral absorbs the difference. */
  if (inst->motor.flux_linkage_given && inst->motor.flux_linkage_rms > 0.0)
    par->flux_pm = sqrt(2.0) * inst->motor.flux_linkage_rms;
  else
    par->flux_pm = inst->motor.torque_constant / (1.5 * p);
  par->torque_constant =
      inst->motor.torque_constant > 0.0 ? inst->motor.torque_constant : 1.5 * p * par->flux_pm;
  if (!(par->flux_pm > 0.0) || !isfinite(par->flux_pm))
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "motor.torque_constant",
                       "a torque constant or flux linkage > 0 is needed");

  par->inertia = inertia;
  par->sheave_radius = inst->sheave.radius;
  par->roping = inst->roping == LV_ROPING_2TO1 ? 2 : 1;
  if (!(par->sheave_radius > 0.0))
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "sheave.radius", "must be > 0");

  double fs = LV_DRIVE_DEFAULT_SPEED_BANDWIDTH, fc = LV_DRIVE_DEFAULT_CURRENT_BANDWIDTH;
  if (inst->has_control) {
    if (inst->control.speed_bandwidth > 0.0) fs = inst->control.speed_bandwidth;
    if (inst->control.current_bandwidth > 0.0) fc = inst->control.current_bandwidth;
  }
  lv_status st = lv_drive_design_gains(par, fs, fc, err);
  if (st != LV_OK) return st;
  if (inst->has_control && inst->control.speed_gains_given) {
    par->speed_kp = inst->control.speed_kp;
    par->speed_ki = inst->control.speed_ki;
  }
  if (inst->has_control && inst->control.current_gains_given) {
    par->current_kp_d = par->current_kp_q = inst->control.current_kp;
    par->current_ki_d = par->current_ki_q = inst->control.current_ki;
  }
  if (!(par->speed_kp > 0.0) || !(par->speed_ki >= 0.0))
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "control.speed_kp",
                       "speed gains need kp > 0 and ki >= 0");
  if (!(par->current_kp_d > 0.0) || !(par->current_ki_d >= 0.0))
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "control.current_kp",
                       "current gains need kp > 0 and ki >= 0");
  par->decoupling = true;
  par->anti_windup = true;

  par->sample_period =
      inst->has_control && inst->control.sample_rate > 0.0 ? 1.0 / inst->control.sample_rate : 0.0;
  if (par->sample_period > 0.0) {
    /* A forward-Euler PI closing a first-order loop of crossover kp/L has its
     * pole near z = 1 - (kp/L) Ts: keep it well inside the unit circle. */
    double wd = par->current_kp_d / par->inductance_d, wq = par->current_kp_q / par->inductance_q;
    double w = fmax(wd, wq);
    if (w * par->sample_period >= 1.0)
      return lv_error_at(err, LV_ERR_INPUT, "", 0, "control.sample_rate",
                         "%g Hz is too slow for a current loop crossing over at %g Hz "
                         "(need sample_rate > %g Hz)",
                         1.0 / par->sample_period, w / (2.0 * DRIVE_PI), w);
  }

  par->voltage_limit =
      inst->motor.dc_link_voltage > 0.0 ? inst->motor.dc_link_voltage / sqrt(3.0) : HUGE_VAL;

  /* Torque limit: a margin over the worst steady torque, the whole
   * unbalance (masses and all the rope on one side) plus accelerating J at
   * the travel's acceleration (1 m/s^2 when no travel is given). */
  double g = inst->gravity > 0.0 ? inst->gravity : 9.81;
  double unbalance = fabs(inst->car.mass - inst->counterweight.mass) +
                     inst->rope.linear_density * inst->rope.length;
  double acc = inst->has_travel && inst->travel.acceleration > 0.0 ? inst->travel.acceleration : 1.0;
  double need = par->sheave_radius * g * unbalance / par->roping +
                inertia * acc * par->roping / par->sheave_radius;
  par->torque_limit = LV_DRIVE_TORQUE_LIMIT_FACTOR * need;

  par->n_ripple = inst->n_ripple <= LV_RIPPLE_MAX ? inst->n_ripple : LV_RIPPLE_MAX;
  for (size_t k = 0; k < par->n_ripple; k++) par->ripple[k] = inst->ripple[k];
  par->ripple_signal = NULL;
  return LV_OK;
}
