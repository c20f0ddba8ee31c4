/* The travel runner: one simulation of a lift's travel for every mechanical
 * model (docs/model-travel.md, section 9). A model is a table of operations
 * over its own object (void *), the way SUNDIALS' N_Vector or GSL's
 * gsl_odeiv2_system separate the problem from the solver; the runner owns
 * everything else:
 *
 *   state      y = [q (nd), q_dot (nd), drive ODE states, W, D_int]
 *   rhs        drive inputs from q[sheave] -> air-gap torque incl. ripple
 *              -> the model's accelerations -> drive derivatives,
 *              dW = tau omega_m, dD_int = the model's dissipation power
 *   set-up     options, the drive (gains designed for the model's shaft
 *              inertia) and profile, the start in the model's static
 *              equilibrium with the drive holding it, tolerances, the
 *              integrator (AUTO resolved), the ERK step cap from the
 *              model's highest frequency
 *   run        stops, controller samples, restarts, uniform dense output
 *              (driver.c), statistics
 *   output     the result's columns (allocation, drive columns, energy
 *              residual, the model's extra columns), the summary
 *
 * How a new model plugs in:
 *  1. add its value to lv_travel_model (include/liftvib/travel.h);
 *  2. write a const trv_model_ops table (below) in the model's module,
 *     declare it here next to trv_network_ops and add it to the table of
 *     src/travel/models.c (the table's name is then the model's name for
 *     lv_travel_model_name, lv_travel_model_parse and --model);
 *  3. nothing in the runner changes: it reads what it needs from the
 *     trv_model_info that `create` fills and calls the operations.
 * trv_runner_run runs a table directly, registered or not (a toy model in
 * tests/test_travel_runner.c).
 * The model sees the installation and the options (its own fields such as
 * masses, modes, table_tol; options it does not use it ignores), never the
 * drive: it gets the torque and returns accelerations and power. */
#ifndef LIFTVIB_TRAVEL_RUNNER_H
#define LIFTVIB_TRAVEL_RUNNER_H

#include <stdbool.h>
#include <stddef.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_types.h>

#include "liftvib/drive.h"
#include "liftvib/model.h"
#include "liftvib/status.h"
#include "liftvib/travel.h"

/* The ODE right-hand side (CVRhsFn / ARKRhsFn signature). */
typedef int (*trv_rhs_fn)(double t, N_Vector y, N_Vector ydot, void *user);

/* What the runner needs to know of one model instance (filled by create). */
typedef struct {
  size_t nd;            /* coordinates q */
  size_t sheave;        /* index in q of the traction sheave's rim displacement (m, > 0 lifts
                           the car): the shaft angle is q[sheave] / radius, its speed
                           q_dot[sheave] / radius */
  double radius;        /* m, that sheave's radius */
  double shaft_inertia; /* kg m^2: the inextensible system referred to the motor shaft (the
                           speed loop's gain design, lv_drive_params_from_installation) */
  bool large;           /* many coordinates: AUTO is bdf-structured (with a preconditioner)
                           or bdf, never erk, and the BDF order defaults to 2 (A-stable)
                           instead of 5 */
  size_t n_extra;       /* extra output columns, <= LV_TRAVEL_MAX_EXTRA */
  const char *extra_name[LV_TRAVEL_MAX_EXTRA]; /* their CSV names (copied into the result) */
} trv_model_info;

/* The mechanical values of one output sample. */
typedef struct {
  double car_rope, counterweight_rope; /* m, rope lengths of the interface columns */
  double v_car, v_cw;                  /* m/s, up positive */
  double a_car, a_cw, a_sheave;        /* m/s^2, up positive; a_sheave: the sheave rim */
  double kinetic, gravity, strain;     /* J, for the energy balance */
  double extra[LV_TRAVEL_MAX_EXTRA];   /* info.n_extra values */
} trv_sample;

/* The whole ODE as a model's preconditioner sees it: the runner's
 * right-hand side (drive included) and the state layout. */
typedef struct {
  trv_rhs_fn rhs;
  void *user;                /* of rhs */
  size_t nd, ndrive, ny;     /* y = [q (nd), q_dot (nd), drive (ndrive), W, D_int] */
} trv_system;

/* The model's table of operations. All but scales, max_frequency and the
 * prec_* are required. */
typedef struct {
  const char *name; /* "lpm", "dpm": messages, lv_travel_model_name */
  /* Builds the model of inst with opt into *model and describes it in info.
   * May fill model-specific fields of the summary (modal_nodes, ...). On
   * failure *model is freed and NULL. */
  lv_status (*create)(const lv_installation *inst, const lv_travel_options *opt, void **model,
                      trv_model_info *info, lv_travel_summary *sum, lv_error *err);
  void (*free)(void *model);
  /* Static equilibrium at the start of the travel: q0 (nd) and the motor
   * torque holding it (N m). */
  lv_status (*equilibrium)(void *model, double *q0, double *torque, lv_error *err);
  /* Accelerations qdd (nd) at (q, qd) under the air-gap torque tau (N m),
   * and the dissipation power (W, >= 0) into *power. Returns 0, < 0 when
   * the state is outside the model (unrecoverable), > 0 recoverable. The
   * hot path: called at every right-hand side. */
  int (*accel)(void *model, const double *q, const double *qd, double tau, double *qdd,
               double *power);
  /* One output sample at (q, qd) under tau: the mechanical columns, the
   * kinetic, gravity and strain energies (one op: an assembly gives both)
   * and the extra columns. qdd is the dense output's accelerations or NULL
   * (then the model computes them, if it uses them). */
  void (*sample)(void *model, const double *q, const double *qd, const double *qdd, double tau,
                 trv_sample *s);
  /* Absolute-tolerance scales per coordinate from the equilibrium q0:
   * displacement xq[i] (m or the coordinate's unit) and velocity xv[i].
   * NULL: every coordinate gets the largest |q0[i]| other than the sheave's
   * (the static stretch, at least 1e-6), velocities that at 50 Hz. */
  void (*scales)(void *model, const double *q0, double *xq, double *xv);
  /* Highest undamped circular frequency (rad/s) over the travel, for the
   * explicit method's step cap (only asked for erk; may refuse it with an
   * input error, key "integrator"; NULL: erk is refused). */
  lv_status (*max_frequency)(void *model, double *w_max, lv_error *err);
  /* Optional (NULL: bdf-gmres and bdf-structured are refused): the
   * structured preconditioner / Newton matrix. create returns NULL when out
   * of memory; setup and solve have the CVLsPrecSetupFn / CVLsPrecSolveFn
   * arguments with the preconditioner last instead of user data. */
  void *(*prec_create)(void *model, const trv_system *sys);
  void (*prec_free)(void *prec);
  int (*prec_setup)(double t, N_Vector y, N_Vector fy, sunbooleantype jok, sunbooleantype *jcur,
                    double gamma, void *prec);
  int (*prec_solve)(double t, N_Vector y, N_Vector fy, N_Vector r, N_Vector z, double gamma,
                    double delta, int lr, void *prec);
} trv_model_ops;

/* Runs the travel with the model of ops (lv_travel_simulate is this with
 * trv_model_ops_of(opt->model); opt->model itself is not read here, only
 * copied into the result). */
lv_status trv_runner_run(const trv_model_ops *ops, const lv_installation *inst,
                         const lv_travel_options *opt, lv_travel_result *res, lv_error *err);

/* The models (src/travel/models.c maps lv_travel_model to them). */
extern const trv_model_ops trv_network_ops; /* src/travel/network_model.c */
extern const trv_model_ops gk_dpm_ops;      /* src/galerkin/dpm_model.c */
/* The table of model m, NULL for an unknown value. */
const trv_model_ops *trv_model_ops_of(lv_travel_model m);

/* ---- pieces of the runner a model may use too ------------------------ */

/* Solve of the small symmetric positive definite n x n system a x = b
 * (row-major, a overwritten by its LDL' factors, b by x); -1 when a is not
 * positive definite or n > 64. For the few-coordinate border systems of the
 * right-hand sides. */
int trv_chol_solve(double *a, size_t n, double *b);

/* The inextensible 1:1 system (sheave, car, counterweight, the whole rope)
 * referred to the shaft, kg m^2: shaft_inertia of the 1:1 models. */
double trv_shaft_inertia_1to1(const lv_installation *inst);

/* Torque ripple evaluator (ripple_fast.c): lv_drive_ripple with one sin/cos
 * pair per reference angle when all orders are integers. */
typedef struct {
  const lv_drive_params *par;
  bool fast;
  int kmax_m, kmax_e;
  double cph[LV_RIPPLE_MAX], sph[LV_RIPPLE_MAX];
} trv_ripple;
void trv_ripple_init(trv_ripple *rp, const lv_drive_params *par);
double trv_ripple_eval(const trv_ripple *rp, double theta_m, double i_q, double t);
/* lv_drive_dq_to_abc with one sin/cos pair */
void trv_dq_to_abc(double theta_s, double d, double q, double *a, double *b, double *c);

/* ---- energy accounting (accounting.c) --------------------------------- */

/* Energy balance along a run: work - dissipated - (E - E(0)) per sample. */
typedef struct {
  double e0; /* total mechanical energy of the first sample */
  double kin0, grav0, strain0;
  double res_max, work_max, kin_max;
} trv_energy_track;

/* Records sample k's energies (J) into r (energy_residual column, summary
 * energy fields) and the running maxima of et (zero-initialised before k = 0). */
void trv_energy_record(lv_travel_result *r, size_t k, double kinetic, double gravity,
                       double strain, double work, double dissipated, trv_energy_track *et);
/* Fills the travel, cruise-acceleration and energy fields of r->summary from
 * the samples, the profile and et (solver statistics are the caller's). */
void trv_summarise(lv_travel_result *r, const trv_energy_track *et);

#endif
