/* Drive layer of the travel simulation: the reference velocity profile, the
 * PMSM in the dq frame (thesis eqs 5.1-5.9), the cascaded speed/current PI
 * control with an averaged inverter, and the torque ripple (eq 5.10).
 *
 * Everything is built for an ODE right-hand side: plain structs, no
 * allocation, pure functions. The caller (the travel simulation) owns the
 * mechanical state (shaft angle theta_m, shaft speed omega_m) and passes it
 * in; the drive returns the air-gap torque and the derivatives of its own
 * states. Equations, conventions and gain formulas: docs/drive.md.
 *
 * Signs: omega_m > 0 when the car goes up; the torque is > 0 when it lifts
 * the car; car speed, acceleration and jerk are up positive. */
#ifndef LIFTVIB_DRIVE_H
#define LIFTVIB_DRIVE_H

#include <stdbool.h>
#include <stddef.h>

#include "liftvib/model.h"
#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------ */
/* Interpolated tables (reference speed from a CSV, measured ripple)    */
/* ------------------------------------------------------------------ */

typedef enum {
  LV_DRIVE_INTERP_LINEAR,  /* piecewise linear; integral = trapezoid rule, exact */
  LV_DRIVE_INTERP_MONOTONE /* Steffen's monotone cubic (GSL); exact cubic integral */
} lv_drive_interp;

typedef struct lv_drive_table lv_drive_table; /* opaque, immutable once created */

/* Copies the samples y(t). t strictly increasing, all finite; n >= 2
 * (linear) or n >= 3 (monotone). Outside [t[0], t[n-1]] the end values are
 * held: y constant, derivatives 0, the integral grows linearly. */
lv_status lv_drive_table_create(const double *t, const double *y, size_t n, lv_drive_interp method,
                                lv_drive_table **out, lv_error *err);
void lv_drive_table_free(lv_drive_table *tab);

double lv_drive_table_eval(const lv_drive_table *tab, double t);
double lv_drive_table_deriv(const lv_drive_table *tab, double t);  /* dy/dt */
double lv_drive_table_deriv2(const lv_drive_table *tab, double t); /* d2y/dt2 (0 for linear) */
/* Signed integral of the interpolant from t[0] to t (held end values outside). */
double lv_drive_table_integral(const lv_drive_table *tab, double t);
double lv_drive_table_t_first(const lv_drive_table *tab);
double lv_drive_table_t_last(const lv_drive_table *tab);

/* ------------------------------------------------------------------ */
/* Reference motion of the car                                          */
/* ------------------------------------------------------------------ */

/* Signed reference motion of the car at one instant. */
typedef struct {
  double car_rope; /* m, rope length car side (decreases when the car goes up) */
  double speed;    /* m/s, up positive */
  double accel;    /* m/s^2, up positive */
  double jerk;     /* m/s^3, up positive */
} lv_drive_car_motion;

/* Jerk-limited 7-segment S-curve: jerk +j, 0, -j, 0 (cruise), -j, 0, +j.
 * Segment k runs from t_seg[k] to t_seg[k+1] with constant jerk j_seg[k];
 * s_seg/v_seg/a_seg hold the distance, speed and acceleration magnitudes at
 * each boundary. Named boundaries:
 *   t_seg[0] start of motion (= dwell)      t_seg[4] start of deceleration
 *   t_seg[1] end of jerk-in, constant accel t_seg[5] constant deceleration
 *   t_seg[2] end of constant acceleration   t_seg[6] end of constant deceleration
 *   t_seg[3] end of acceleration = start of constant speed
 *   t_seg[7] stop; total_time = t_seg[7] + dwell.
 * Segments may have zero length (short trips). */
typedef struct {
  double distance;      /* m, >= 0 */
  double direction;     /* +1 car up, -1 car down, 0 no travel */
  double from_car_rope; /* m */
  double speed_max;     /* m/s, requested rated speed */
  double accel_max;     /* m/s^2, requested */
  double jerk_max;      /* m/s^3, requested */
  double speed_peak;    /* m/s, reached (< speed_max on short trips) */
  double accel_peak;    /* m/s^2, reached (< accel_max on very short trips) */
  double dwell;         /* s */
  double t_seg[8];
  double j_seg[7];
  double s_seg[8], v_seg[8], a_seg[8];
  double total_time; /* s */
} lv_drive_profile;

/* Builds the profile for a travel of `distance` (>= 0) at rated speed v,
 * acceleration a, jerk j (all > 0), with `dwell` (>= 0) at rest before and
 * after. Peak speed and acceleration are reduced exactly on short trips. */
lv_status lv_drive_profile_init(lv_drive_profile *prof, double distance, double v, double a,
                                double j, double dwell, lv_error *err);

/* From the travel block: distance |to - from|, up when to_car_rope < from_car_rope. */
lv_status lv_drive_profile_from_installation(const lv_installation *inst, lv_drive_profile *prof,
                                             lv_error *err);

/* Magnitudes along the path at time t (t measured from the start of the
 * first dwell): distance travelled s, speed, acceleration, jerk. */
void lv_drive_profile_eval(const lv_drive_profile *prof, double t, double *s, double *v, double *a,
                           double *jerk);

/* Signed car motion at time t (car_rope = from - direction * s, etc.). */
void lv_drive_profile_car(const lv_drive_profile *prof, double t, lv_drive_car_motion *m);

/* Car motion from a table of car speed v(t) (up positive), starting at
 * from_car_rope at t = t[0]: position is the exact integral of the interpolant,
 * acceleration its derivative. */
void lv_drive_table_car(const lv_drive_table *speed, double from_car_rope, double t,
                        lv_drive_car_motion *m);

/* ------------------------------------------------------------------ */
/* Parameters                                                           */
/* ------------------------------------------------------------------ */

typedef struct {
  /* machine (thesis table 5.1 symbols) */
  int pole_pairs;         /* p */
  double resistance;      /* R_s, ohm */
  double inductance_d;    /* L_d, H */
  double inductance_q;    /* L_q, H */
  double flux_pm;         /* Psi_pm, Wb PEAK (= sqrt(2) * rms) */
  double torque_constant; /* K_t, N m/A, used by the controller for i_q* = tau* / K_t */

  /* mechanics seen by the controller and the frequency formulas */
  double inertia;      /* J, kg m^2, total inertia referred to the shaft (gain design) */
  double sheave_radius;/* m */
  int roping;          /* 1 or 2: rope speed = roping * car speed */

  /* speed PI: tau* = kp e + x_w, e = omega* - omega */
  double speed_kp; /* N m s/rad */
  double speed_ki; /* N m/rad */
  /* current PIs: v* = kp e + x + decoupling */
  double current_kp_d, current_ki_d; /* V/A, V/(A s) */
  double current_kp_q, current_ki_q;
  bool decoupling; /* feed-forward of the cross-coupling and back-EMF terms */

  /* limits; INFINITY = none */
  double torque_limit;  /* N m, |tau*| <= torque_limit (current limit torque_limit / K_t) */
  double voltage_limit; /* V, |(v_d, v_q)| <= V_dc / sqrt(3) */
  /* back-calculation anti-windup: dx/dt += (u_sat - u_unsat) / T_t, T_t = kp / ki */
  bool anti_windup;

  double sample_period; /* s; 0 = continuous-time controllers */

  /* torque ripple */
  size_t n_ripple;
  lv_ripple_term ripple[LV_RIPPLE_MAX];
  const lv_drive_table *ripple_signal; /* measured ripple tau(t), N m, added; NULL = none, not owned */
} lv_drive_params;

/* Design bandwidths used when the installation has no control block. */
#define LV_DRIVE_DEFAULT_SPEED_BANDWIDTH 5.0     /* Hz */
#define LV_DRIVE_DEFAULT_CURRENT_BANDWIDTH 500.0 /* Hz */
/* Default torque limit = this factor times the torque needed (docs/drive.md). */
#define LV_DRIVE_TORQUE_LIMIT_FACTOR 3.0

/* Builds the parameters from the installation (motor block required) and
 * the total inertia J seen by the shaft (kg m^2, computed by the caller from
 * the rope network). Gains: explicit gains of the control block, else the
 * bandwidth design of lv_drive_design_gains. Limits: voltage V_dc / sqrt(3)
 * when dc_link_voltage > 0; torque LV_DRIVE_TORQUE_LIMIT_FACTOR times the
 * worst static + acceleration torque. Anti-windup and decoupling on. */
lv_status lv_drive_params_from_installation(const lv_installation *inst, double inertia,
                                            lv_drive_params *par, lv_error *err);

/* Gains from bandwidths (Hz) with the machine and J already in par:
 * current: kp = L 2 pi f_c, ki = R 2 pi f_c (each axis with its L);
 * speed:   kp = J 2 pi f_s, ki = kp 2 pi f_s / 4 (double closed-loop pole). */
lv_status lv_drive_design_gains(lv_drive_params *par, double speed_bandwidth,
                                double current_bandwidth, lv_error *err);

/* Shaft speed per car speed: roping / r (rad/s per m/s). */
double lv_drive_shaft_per_car(const lv_drive_params *par);

/* ------------------------------------------------------------------ */
/* State, inputs, outputs                                               */
/* ------------------------------------------------------------------ */

typedef struct {
  double i_d, i_q;    /* A, machine currents (always ODE states) */
  double x_speed;     /* N m, speed PI integrator */
  double x_d, x_q;    /* V, current PI integrators */
  /* discrete controller only: outputs held between samples (zero-order hold) */
  double v_d_hold, v_q_hold; /* V */
  double torque_ref_hold;    /* N m */
} lv_drive_state;

/* ODE layout: continuous control: y = [i_d, i_q, x_speed, x_d, x_q] (5);
 * discrete control: y = [i_d, i_q] (2), integrators change at samples only. */
#define LV_DRIVE_MAX_ODE 5
size_t lv_drive_ode_size(const lv_drive_params *par);
void lv_drive_state_to_array(const lv_drive_params *par, const lv_drive_state *st, double *y);
/* Overwrites the ODE fields of st from y; the held fields are left as they are. */
void lv_drive_state_from_array(const lv_drive_params *par, const double *y, lv_drive_state *st);

typedef struct {
  double t;         /* s, only for the measured ripple signal */
  double theta_m;   /* rad, shaft angle (integral of omega_m), car-up positive */
  double omega_m;   /* rad/s */
  double omega_ref; /* rad/s, reference shaft speed */
  double torque_ff; /* N m, optional feed-forward added to tau* before the limit
                       (e.g. J * d omega_ref/dt + static unbalance); 0 = plain PI */
} lv_drive_input;

typedef struct {
  double torque;        /* N m, air-gap torque including ripple */
  double torque_avg;    /* N m, eq 5.8 */
  double torque_ripple; /* N m */
  double torque_ref;    /* N m, tau* after the limit */
  double i_d_ref, i_q_ref; /* A */
  double v_d, v_q;      /* V, applied (after the voltage limit) */
  bool torque_limited, voltage_limited;
} lv_drive_output;

/* Zero state (currents, integrators, holds). */
void lv_drive_state_init(lv_drive_state *st);

/* The whole drive at one instant: controller (continuous, or the held
 * outputs when discrete), machine and ripple. Fills dst with the time
 * derivatives of the ODE fields (held fields 0) and out (may be NULL). */
void lv_drive_derivatives(const lv_drive_params *par, const lv_drive_state *st,
                          const lv_drive_input *in, lv_drive_state *dst, lv_drive_output *out);

/* Discrete controller: call at each sample instant t_k = k * sample_period
 * with the states sampled there. Computes tau*, v_d, v_q from the samples,
 * stores them in the hold fields and advances the integrators by one period
 * (forward Euler with back-calculation). */
void lv_drive_sample(const lv_drive_params *par, lv_drive_state *st, const lv_drive_input *in);

/* Puts the drive in equilibrium with a steady load torque at speed
 * omega_m: i_d = 0, i_q = tau / (1.5 p Psi_pm), integrators pre-loaded (for
 * torque_ff = 0; with a feed-forward subtract it from x_speed), holds set.
 * Lets a travel start without the sag a zero integrator would cause. */
void lv_drive_state_steady(const lv_drive_params *par, double load_torque, double omega_m,
                           lv_drive_state *st);

/* ------------------------------------------------------------------ */
/* Building blocks (also used by the tests)                             */
/* ------------------------------------------------------------------ */

/* Speed PI: tau* = sat(kp e + x_speed + torque_ff) and the integrator
 * derivative (continuous form, back-calculation on the whole output). */
void lv_drive_speed_pi(const lv_drive_params *par, double x_speed, double omega_ref,
                       double omega_m, double torque_ff, double *torque_ref, double *dx_speed,
                       bool *limited);

/* Current PIs with decoupling and the voltage limit. */
void lv_drive_current_pi(const lv_drive_params *par, double x_d, double x_q, double i_d_ref,
                         double i_q_ref, double i_d, double i_q, double omega_m, double *v_d,
                         double *v_q, double *dx_d, double *dx_q, bool *limited);

/* PMSM eqs 5.6-5.7: di_d/dt, di_q/dt. */
void lv_drive_pmsm_derivatives(const lv_drive_params *par, double i_d, double i_q, double v_d,
                               double v_q, double omega_m, double *did, double *diq);

/* Eq 5.8: 1.5 p (Psi_pm i_q + (L_d - L_q) i_d i_q). */
double lv_drive_pmsm_torque(const lv_drive_params *par, double i_d, double i_q);

/* Power balance (amplitude-invariant dq): P_in = 1.5 (v_d i_d + v_q i_q)
 * = P_cu + dW/dt + tau omega_m, with P_cu = 1.5 R (i_d^2 + i_q^2) and
 * W = 0.75 (L_d i_d^2 + L_q i_q^2). */
typedef struct {
  double input;      /* W */
  double copper;     /* W */
  double magnetic;   /* W, dW/dt */
  double mechanical; /* W, tau_avg * omega_m */
} lv_drive_power;
void lv_drive_pmsm_power(const lv_drive_params *par, double i_d, double i_q, double v_d, double v_q,
                         double omega_m, lv_drive_power *pw);

/* Amplitude-invariant inverse Park + Clarke at electrical angle theta_s:
 * i_a = i_d cos(theta_s) - i_q sin(theta_s), b and c at -/+ 2 pi / 3. */
void lv_drive_dq_to_abc(double theta_s, double d, double q, double *a, double *b, double *c);
/* The inverse: (2/3) sum_k x_k [cos, -sin](theta_s - 2 pi k / 3). */
void lv_drive_abc_to_dq(double theta_s, double a, double b, double c, double *d, double *q);

/* ------------------------------------------------------------------ */
/* Torque ripple and excitation frequencies                             */
/* ------------------------------------------------------------------ */

/* tau_r = sum A_k sin(order_k theta_ref + phase_k) (+ measured signal at t),
 * theta_ref = p theta_m (electrical) or theta_m (mechanical),
 * A_k = amplitude or per_ampere * i_q. */
double lv_drive_ripple(const lv_drive_params *par, double theta_m, double i_q, double t);

/* Shaft rotation frequency f_m = roping |v_car| / (2 pi r) and electrical
 * f_s = p f_m, Hz. */
void lv_drive_excitation(const lv_drive_params *par, double v_car, double *f_m, double *f_s);
/* Frequency (Hz) of ripple term k at car speed v_car. */
double lv_drive_ripple_frequency(const lv_drive_params *par, size_t k, double v_car);

/* ------------------------------------------------------------------ */
/* Rigid-load closed loop (tests, benchmarks, sanity runs)              */
/* ------------------------------------------------------------------ */

/* Shaft with inertia J and load: J d omega/dt = tau - load_torque - viscous * omega. */
typedef struct {
  double inertia;     /* kg m^2 */
  double load_torque; /* N m, > 0 resists lifting */
  double viscous;     /* N m s/rad */
} lv_drive_rigid_load;

/* Reference shaft speed omega*(t), rad/s. */
typedef double (*lv_drive_reference_fn)(double t, void *ctx);

typedef struct {
  double t, theta_m, omega_m, omega_ref;
  lv_drive_state state;
  lv_drive_output out;
} lv_drive_rigid_sample;

/* Integrates drive + rigid load with CVODE (BDF, dense Newton) from t = 0
 * with initial drive state *st0 (NULL = zero), theta = 0, omega = omega0, writing
 * n_out samples at t = k * dt_out. Discrete controllers are sampled at
 * k * sample_period with the integrator stopped and restarted there. */
lv_status lv_drive_rigid_run(const lv_drive_params *par, const lv_drive_rigid_load *load,
                             lv_drive_reference_fn ref, void *ref_ctx, const lv_drive_state *st0,
                             double omega0, double dt_out, size_t n_out, double rtol, double atol,
                             lv_drive_rigid_sample *out, lv_error *err);

#ifdef __cplusplus
}
#endif
#endif
