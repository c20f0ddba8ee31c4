/* Travel simulation of a lift on any reeving: the drive
 * (include/liftvib/drive.h) coupled to a non-stationary rope model whose
 * span lengths, rope masses and stiffnesses follow the ACTUAL motion.
 *
 * Mechanics. The LPM/FE (model lpm) is the moving-rope model on the
 * installation's rope network (1:1, 2:1, diverting pulley, compensation
 * ropes; derivation: docs/model-travel-network.md, its 1:1 special case
 * docs/model-travel.md): the network's coordinates (car, counterweight,
 * pulley and sheave rims) and, on each span, the elongation field on N + 1
 * linear elements (N interior nodes). Lagrange's equations of the exact
 * kinetic energy of the moving rope (consistent mass integrals), gravity,
 * strain energy, motor torque, sheave and guide dampers, guide friction,
 * modal damping. The model is autonomous, so d(T + V)/dt = tau omega_m -
 * dissipation holds exactly; the simulation integrates motor work and
 * dissipation alongside and reports the residual. On 1:1 roping N = 1 has
 * the 5 degrees of freedom of the thesis's 5-DOF LPM.
 *
 * The simulation itself (drive, time integration, outputs, summary) is one
 * runner for every mechanical model: lv_travel_simulate runs the model the
 * options name, this LPM or the DPM of galerkin.h (1:1 only;
 * docs/model-travel.md, section 9).
 *
 * Signs: coordinates and accelerations up positive, torque and omega_m > 0
 * when they lift the car (docs/interfaces.md). */
#ifndef LIFTVIB_TRAVEL_H
#define LIFTVIB_TRAVEL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "liftvib/drive.h"
#include "liftvib/json.h"
#include "liftvib/model.h"
#include "liftvib/ride.h"
#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LV_TRAVEL_DEFAULT_RATE 2048.0 /* Hz, output sampling */
#define LV_TRAVEL_DEFAULT_RTOL 1e-8   /* CVODE relative tolerance */
#define LV_TRAVEL_MAX_STEP 0.01       /* s, so that no change of the input is stepped over */
#define LV_TRAVEL_MAX_MASSES 1000     /* upper limit of N (interior nodes per side) */
/* Modal damping table: bound of the relative force error of the interpolated
 * damping operator (docs/model-damping.md). */
#define LV_TRAVEL_MODAL_TOL 1e-4

/* The mechanical models of the travel (docs/model-travel.md, section 9:
 * one runner for all of them). */
typedef enum {
  LV_TRAVEL_MODEL_LPM = 0, /* moving-rope LPM/FE (this header's derivation); default */
  LV_TRAVEL_MODEL_DPM      /* distributed-parameter rope by Galerkin on the tracked
                              stationary modes (galerkin.h, docs/model-travel-dpm.md) */
} lv_travel_model;

/* Time integrators (docs/model-travel.md, "Time integration"). */
typedef enum {
  LV_TRAVEL_INTEGRATOR_AUTO = 0, /* chosen by model and controller (lv_travel_options) */
  LV_TRAVEL_INTEGRATOR_BDF,      /* CVODE BDF, dense direct Newton (the original method) */
  LV_TRAVEL_INTEGRATOR_ERK,      /* ARKODE explicit Runge-Kutta (ARK4(3)6L explicit table),
                                    step capped at its stability limit; N <= 2 only; the
                                    fast choice for the 5-DOF model */
  LV_TRAVEL_INTEGRATOR_BDF_GMRES, /* CVODE BDF, matrix-free GMRES Newton solver with the O(N)
                                     structured preconditioner */
  LV_TRAVEL_INTEGRATOR_BDF_STRUCT, /* CVODE BDF, modified Newton whose matrix is that structured
                                     O(N) approximation: the fast choice for many nodes */
  LV_TRAVEL_INTEGRATOR_DIRK_STRUCT, /* ARKODE DIRK (one-step, L-stable ESDIRK), modified Newton on
                                      the same structured matrix: restarts at discrete
                                      controller samples without losing its order */
  LV_TRAVEL_INTEGRATOR_DIRK /* the same ESDIRK with the dense direct Newton solver (any model;
                               measured on the DPM, docs/model-travel-dpm.md section 8) */
} lv_travel_integrator;
#define LV_TRAVEL_ERK_MAX_MASSES 2
#define LV_TRAVEL_QUASI_STATIC_DEFAULT 3.0

typedef struct {
  lv_travel_model model; /* default LPM */
  int masses;    /* LPM: N >= 0 interior rope nodes per side (N + 1 elements); default 1 */
  int modes;     /* DPM: elastic modes n in 1..LV_GALERKIN_MAX_MODES (the thesis's Galerkin
                    terms; the rigid-body coordinate is always in); default 2 */
  double table_tol; /* DPM: relative interpolation error bound of the modal table; 1e-6 */
  /* DPM: factor F of the quasi-static rule (docs/model-travel-dpm.md section 8): a tracked
   * mode whose lowest frequency over the travel exceeds F times the highest excitation
   * frequency (the ripple orders at the rated speed, the controller's sample rate, the
   * highest dynamic mode) follows its static condition instead of its own dynamics;
   * 0: every mode dynamic (the exact model). Default LV_TRAVEL_QUASI_STATIC_DEFAULT. */
  double quasi_static;
  double rate;   /* Hz, output sampling rate (dense output); default 2048 */
  double rtol;   /* relative tolerance; default LV_TRAVEL_DEFAULT_RTOL */
  bool ripple;   /* include the installation's torque ripple; default true */
  double t_end;  /* s; <= 0: the whole profile (dwell, travel, dwell) */
  bool energy;   /* keep the energy columns (always computed for the summary); default true */
  int max_order; /* highest BDF order 1..5; 0 = automatic: 5, but 2 (A-stable) for the LPM
                    with N > 2 */
  /* default AUTO: for the LPM with continuous controllers bdf-structured;
   * with a discrete controller (control.sample_rate > 0) erk for N <= 2,
   * dirk-structured for N > 2. The DPM has bdf, erk and dirk (erk with a
   * discrete controller, else bdf). */
  lv_travel_integrator integrator;
  /* outputs: accelerations from a right-hand-side evaluation at each output
   * state (the original way) instead of the dense output's time derivative;
   * default false */
  bool accel_from_rhs;
  /* the lowest damping.modal_modes elastic modes of the model's stationary
   * problem at the current lengths get the excess of damping.modal_ratio
   * over the point dampers' modal share, in both models (docs/model-damping.md);
   * false: point dampers only (the behaviour before). Default true. */
  bool modal_damping;
  /* Progress of the integration: called with the fraction (0..1] of the output samples
   * written, at most once per integrator step, from the thread running lv_travel_simulate;
   * the callee decides what to show and how often. NULL (default): none. */
  void (*progress)(void *ctx, double fraction);
  void *progress_ctx;
} lv_travel_options;

/* The defaults (the LPM with N = 1), and the same for another model. */
lv_travel_options lv_travel_options_default(void);
lv_travel_options lv_travel_options_for(lv_travel_model model);
/* Name of a model ("lpm", "dpm") and the inverse (false for an unknown name). */
const char *lv_travel_model_name(lv_travel_model m);
bool lv_travel_model_parse(const char *name, lv_travel_model *m);

typedef struct {
  /* travel */
  double travel_time;      /* s, start to stop of the reference motion */
  double t_start, t_stop;  /* s, start and stop of the reference motion */
  double t_cruise0, t_cruise1; /* s, constant-speed stage (empty when t1 <= t0) */
  double speed_peak;       /* m/s, reached reference speed */
  double max_speed_error;  /* m/s, max |v_car - v_ref| over the run */
  /* constant-speed stage, car and counterweight acceleration minus the
   * reference (transport) acceleration, which is zero there */
  double a_car_max, a_car_rms; /* m/s^2 */
  double a_cw_max, a_cw_rms;   /* m/s^2 */
  double torque_static_start;  /* N m, static torque holding the lift at the start */
  /* energy balance at the end: work = d_kinetic + d_gravity + d_strain + dissipated */
  double work_motor;       /* J, integral of torque * omega_m */
  double d_kinetic, d_gravity, d_strain; /* J */
  double dissipated;       /* J, guide, sheave and modal dampers */
  double energy_residual;  /* J, max over the samples of |work - dE - dissipated| */
  double energy_scale;     /* J, max |work| + max kinetic + final dissipated */
  double energy_residual_rel; /* energy_residual / energy_scale */
  /* solver */
  long steps, rhs_evals, jac_evals, newton_iters, newton_fails, error_test_fails;
  double last_step;        /* s */
  size_t n_states;
  /* modal damping table (0 nodes: none applied) */
  size_t modal_nodes;
  double modal_interp_error; /* relative, outside the near-crossing intervals */
  /* DPM: tracked modes treated quasi-statically (options.quasi_static) */
  size_t quasi_static_modes;
} lv_travel_summary;

/* Model-specific columns after the extras below, at most this many. */
#define LV_TRAVEL_MAX_EXTRA 16
#define LV_TRAVEL_EXTRA_NAME 32 /* bytes of a name, the terminating zero included */

/* Time series, struct of arrays, one entry per output sample. */
typedef struct {
  size_t n;        /* samples */
  double rate;     /* Hz */
  lv_travel_model model; /* the model that ran */
  int masses;      /* the options' N (the LPM's) */
  int modes;       /* the options' n (the DPM's) */
  /* interface columns (docs/interfaces.md "Simulation time series") */
  double *t, *car_rope, *counterweight_rope, *v_ref, *v_car, *a_car, *a_cw, *a_sheave;
  double *torque, *torque_ripple, *i_d, *i_q, *i_a, *i_b, *i_c, *omega_m;
  /* extra columns */
  double *a_ref;   /* reference car acceleration, m/s^2 */
  double *v_cw;    /* counterweight speed, m/s, up positive */
  double *energy_residual; /* J, work - dE - dissipated (NULL when !energy) */
  /* the model's own columns (e.g. pulley speeds), n_extra of them */
  size_t n_extra;
  double *extra[LV_TRAVEL_MAX_EXTRA];
  char extra_name[LV_TRAVEL_MAX_EXTRA][LV_TRAVEL_EXTRA_NAME];
  lv_drive_profile profile;
  lv_travel_summary summary;
  lv_travel_integrator integrator; /* the method actually used (never AUTO) */
  size_t restarts;                 /* integrator restarts (segments, controller samples) */
} lv_travel_result;

/* Output samples (duration x rate + 1) and bytes of the time series a run with these options
 * produces, known before it starts (0 when the installation has no valid travel); the
 * command line checks them against its memory budget (--duration 1e4 needs 3 GB). The
 * solver's own state is small beside them. */
double lv_travel_result_samples(const lv_installation *inst, const lv_travel_options *opt);
double lv_travel_result_bytes(const lv_installation *inst, const lv_travel_options *opt);

/* Name of an integrator ("auto", "bdf", "erk") and the inverse
 * (returns false for an unknown name). */
const char *lv_travel_integrator_name(lv_travel_integrator m);
bool lv_travel_integrator_parse(const char *name, lv_travel_integrator *m);

/* Runs the travel of the installation's travel block (1:1 roping; motor and
 * travel blocks required) with the model opt->model (NULL: the defaults).
 * Starts in exact static equilibrium at from_car_rope with the drive in
 * steady state. res is overwritten; free it with lv_travel_result_free even
 * on failure. */
lv_status lv_travel_simulate(const lv_installation *inst, const lv_travel_options *opt,
                             lv_travel_result *res, lv_error *err);
void lv_travel_result_free(lv_travel_result *res);

/* Column names and arrays in CSV order (interface columns first, then extras,
 * then the model's own); returns the count (<= LV_TRAVEL_MAX_COLUMNS). */
#define LV_TRAVEL_MAX_COLUMNS (19 + LV_TRAVEL_MAX_EXTRA)
size_t lv_travel_columns(const lv_travel_result *res, const char *names[],
                         const double *cols[]);
/* Writes the CSV atomically ("-" = stdout) with `digits` significant digits. */
lv_status lv_travel_write_csv(const lv_travel_result *res, const char *path, int digits,
                              lv_error *err);
/* Writes the summary as the members of an open JSON object. */
void lv_travel_summary_json(lv_json *j, const lv_travel_result *res);

/* ISO 18738-1 values of the simulated car acceleration (absolute, without
 * gravity: no offset removed); the run must hold the whole travel. */
lv_status lv_travel_ride(const lv_travel_result *r, lv_ride_result *ride, lv_error *err);
/* The object of `simulate --json`: the summary members, then "ride" (the ride
 * values, or null and "ride_error" with the reason when ride is NULL). */
void lv_travel_result_json(lv_json *j, const lv_travel_result *r,
                           const lv_ride_result *ride, const char *ride_error);
/* The same with, inside "ride", the check against `limits` ([LV_RIDE_LIMIT_COUNT], SI, 0 for
 * none: the installation's ride_limits and --limit) in the fields of ride --json: "limits"
 * [{key, value, limit, pass}] and "verdict" ("pass", "fail", null), and "jerk_over_profile"
 * (the maximum jerk over profile_jerk, null when either is missing). limits NULL: as
 * lv_travel_result_json. */
void lv_travel_result_json_checked(lv_json *j, const lv_travel_result *r,
                                   const lv_ride_result *ride, const char *ride_error,
                                   const double *limits, double profile_jerk);

/* Figures: PREFIX-speed.png (reference and actual speed, rope lengths),
 * PREFIX-accel.png (car and counterweight acceleration, raw and with the travel profile
 * removed), PREFIX-torque.png; the format by PREFIX's extension (lv_plot_prefix_path). The
 * _named form puts the installation's name in the titles. */
lv_status lv_travel_plot(const lv_travel_result *res, const char *prefix, lv_error *err);
lv_status lv_travel_plot_named(const lv_travel_result *res, const char *name, const char *prefix,
                               lv_error *err);
/* out[0..n-1]: the car's (counterweight = 0) or the counterweight's (1) acceleration minus the
 * reference profile's (car a_ref, counterweight -a_ref): the vibration. LV_ERR_INPUT without
 * those series. */
lv_status lv_travel_vibration(const lv_travel_result *res, int counterweight, double *out);

/* ---- the mechanical model alone (tests, analysis) ------------------- */

/* The LPM/FE travel model's mechanics (the installation's rope network with
 * N = masses interior nodes per span) at rest at car-side length car_rope:
 * the holding torque (N m, > 0 lifts the car). */
lv_status lv_travel_static(const lv_installation *inst, int masses, double car_rope,
                           double *torque, lv_error *err);

/* Small-vibration frequencies (Hz, ascending) of the same mechanics
 * linearised about that equilibrium with the torque held constant (no
 * controller): one per coordinate, *count of them (may be NULL): the
 * network's coordinates plus N per span, 2 (N + 1) + 1 for 1:1 roping, at
 * most LV_NETWORK_MAX_COORDS + LV_NETWORK_MAX_SPANS * N. A negative value
 * -f stands for an unstable (real-exponent) mode of rate 2 pi f, e.g. the
 * rigid-body mode under the rope's own out-of-balance. */
lv_status lv_travel_linear_frequencies(const lv_installation *inst, int masses, double car_rope,
                                       double *freq_hz, size_t *count, lv_error *err);

/* ---- damping shared by the travel models (docs/model-damping.md) ----- */

/* Extra modal damping (kg/s per unit modal mass) of one mass-normalised
 * elastic mode of circular frequency omega whose sheave rim, car and
 * counterweight velocities per unit modal velocity are delta, v_car, v_cw:
 * c = max(0, 2 zeta omega - c_kk^point), c_kk^point = c_c v_car^2 +
 * c_w v_cw^2 + c_sh delta^2 (zeta = damping.modal_ratio), so that the mode's
 * total ratio is zeta and no loss is counted twice. */
double lv_travel_modal_excess(const lv_installation *inst, double omega, double delta,
                              double v_car, double v_cw);
/* How many of `available` elastic modes carry the modal ratio:
 * min(available, damping.modal_modes), 0 in the installation meaning the
 * default LV_DAMPING_MODAL_MODES_DEFAULT. */
size_t lv_travel_modal_count(const lv_installation *inst, size_t available);

typedef struct {
  size_t nodes;             /* grid points over rho */
  size_t modes;             /* damped modes */
  double rho_min, rho_max;  /* m */
  double max_interp_error;  /* relative force error at the midpoints, outside near-crossings */
  size_t crossing_intervals; /* intervals not resolving a near-crossing of modes 1..modes+1 */
  double crossing_error;    /* largest midpoint error there */
  size_t iterations;        /* subspace iterations in total */
  double min_interval;      /* m, finest grid interval */
} lv_travel_modal_info;

/* Builds the modal damping table of the LPM with N = masses over the
 * installation's travel (as lv_travel_simulate does) and describes it. */
lv_status lv_travel_modal_damping_info(const lv_installation *inst, int masses,
                                       lv_travel_modal_info *info, lv_error *err);

/* Damped small vibrations of the mechanics about the static equilibrium at
 * car_rope (torque held, no controller), with the point dampers (viscous; the guide friction
 * is left out, docs/model-damping.md section 6) and, when modal_damping, the modal damping: the oscillatory eigenvalue pairs as
 * undamped-equivalent frequency |lambda| / 2 pi (Hz, ascending) and damping
 * ratio -Re(lambda) / |lambda|. *count (<= 2 N + 2) pairs are written.
 * Dense (a (4 N + 6)^2 eigenproblem): meant for tests and N up to ~100. */
lv_status lv_travel_linear_damping(const lv_installation *inst, int masses, double car_rope,
                                   bool modal_damping, double *freq_hz, double *zeta,
                                   size_t *count, lv_error *err);

#ifdef __cplusplus
}
#endif
#endif
