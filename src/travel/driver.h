/* The runner's time integration (internal to src/travel: a model sees
 * runner.h only): the integrators behind one interface (integrator.c) and
 * the loop that runs them over a travel (driver.c): stops at the velocity
 * profile's segment boundaries and at the discrete controller's sample
 * instants, restarts, uniform output sampling by dense output, solver
 * statistics. runner.c gives them its right-hand side and record callback
 * (docs/model-travel.md, section 9). */
#ifndef LIFTVIB_TRAVEL_DRIVER_H
#define LIFTVIB_TRAVEL_DRIVER_H

#include <stdbool.h>
#include <stddef.h>

#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include "liftvib/drive.h"
#include "liftvib/status.h"
#include "liftvib/travel.h"
#include "runner.h"

/* An ODE as the integrators see it. The preconditioner callbacks are
 * optional (NULL): without them the kinds bdf-gmres and bdf-structured are
 * rejected. */
typedef struct {
  const char *name; /* message prefix: the model's name */
  size_t ny;        /* states */
  trv_rhs_fn rhs;
  void *user;       /* of rhs and the preconditioner callbacks */
  int (*prec_create)(void *user); /* 0 or -1 (out of memory) */
  void (*prec_free)(void *user);
  CVLsPrecSetupFn prec_setup;
  CVLsPrecSolveFn prec_solve;
  /* Optional (NULL: the whole right-hand side is evaluated): after a
   * discrete controller sample at t, updates in f = f(t-, y) the components
   * that the new held outputs change, giving f(t+, y). 0 or a flag. */
  int (*jump)(double t, const double *y, double *f, void *user);
} trv_ode;

/* ---- integrators (integrator.c) -------------------------------------- */

/* The methods behind lv_travel_integrator (resolved, never AUTO). */
typedef struct {
  int kind;             /* LV_TRAVEL_INTEGRATOR_* */
  int max_order;        /* BDF only */
  trv_ode ode;
  bool prec_made;       /* ode.prec_create succeeded: free it */
  SUNContext sctx;
  void *mem;
  N_Vector y, yout, ydout, atol;
  SUNMatrix A;
  SUNLinearSolver LS;
  double h_last;        /* s, last step taken (the ERK's restarts begin with it) */
  double h_next;        /* s, the step the error control proposes next */
  bool h0_pending;      /* restarted: the next step sets the first step (first_step) */
  long steps;           /* internal steps taken, over all restarts */
  bool setup_keep;      /* restarted: the next Newton set-up may keep the last one */
  long setup_step;      /* steps at the last Newton-matrix set-up */
  long n_setups;        /* Newton-matrix set-ups that rebuilt it */
  long setups_seen;     /* n_setups already in the statistics */
  long n_restarts;
  /* explicit method: cubic Hermite dense output over the last step [t0, t1]
   * from the end values and slopes (ARKODE's own costs ~100 ns a call) */
  double ht0, ht1, *hy0, *hf0, *hy1, *hf1, *hmem;
  double dky_t; /* time of the last Hermite evaluation */
  /* DIRK: ARKStepReset keeps its counters, so the statistics add the
   * differences since the last call */
  long dirk_seen[7];
} trv_integ;

/* The dense direct linear solver of bdf on LAPACK's LU (lapack_dense.c)
 * for the square dense matrix A; NULL when out of memory or A is not one. */
SUNLinearSolver trv_lapack_dense(SUNMatrix A, SUNContext sctx);

/* Creates the integrator for the state y0 (ny values copied) at t0; h_max
 * caps the step (besides LV_TRAVEL_MAX_STEP; the explicit method's
 * stability limit). */
lv_status trv_integ_create(trv_integ *ig, int kind, int max_order, double h_max,
                           const trv_ode *ode, const double *y0, double t0, double rtol,
                           const double *atol, lv_error *err);
/* One internal step towards t_stop (never beyond). *t gets the time
 * reached, *at_stop whether it is t_stop; the state is in ig->y. Returns 0 or
 * the (negative) SUNDIALS flag. */
int trv_integ_step(trv_integ *ig, double t_stop, double *t, int *at_stop);
/* Dense output at t within the last step: the state into ig->yout (k = 0)
 * or its time derivative into ig->ydout (k = 1). Returns 0 or a flag. */
int trv_integ_dky(trv_integ *ig, double t, int k);
/* Restart at (t, ig->y) after an input discontinuity. */
int trv_integ_restart(trv_integ *ig, double t);
/* Adds the counters since the last call to the summary. */
void trv_integ_stats(trv_integ *ig, lv_travel_summary *s);
void trv_integ_free(trv_integ *ig);
const char *trv_integ_method(int kind);
/* Stability limits |h lambda| of the explicit method on the imaginary and
 * the negative real axis. */
void trv_erk_stability(double *imag_limit, double *real_limit);
const char *trv_integ_flag_name(const trv_integ *ig, int flag);

/* ---- the travel loop (driver.c) --------------------------------------- */

/* Step cap of the explicit method for a model whose fastest undamped mode
 * is at w_max (rad/s) and whose current loop is that of par (margins:
 * driver.c). */
double trv_erk_step_cap(double w_max, const lv_drive_params *par);

/* The uniform output grid of a run: n samples at rate Hz, the last at
 * t_end. */
typedef struct {
  double rate, t_end;
  size_t n;
} trv_grid;
/* The grid of a run of t_total s at rate Hz. */
lv_status trv_output_grid(const char *name, double t_total, double rate, trv_grid *g,
                          lv_error *err);

/* The drive link: what the loop needs of the drive, for the discrete
 * controller samples, and how the drive reads the state y = [q (nd),
 * q_dot (nd), drive ODE states, W, D_int]: shaft angle q[sheave] / radius. */
typedef struct {
  const lv_drive_params *par;
  const lv_drive_profile *prof; /* its segment boundaries are stops too */
  lv_drive_state *st;           /* the held outputs the right-hand side reads */
  size_t nd, sheave;            /* coordinates; index of the sheave rim displacement */
  double spc, radius;           /* shaft speed per car speed; sheave radius, m */
} trv_drive_link;

/* The drive's inputs at (t, y), the same for the right-hand sides and the
 * controller samples: y's drive states into d->st, the car's reference
 * motion into mo, the measured shaft angle and speed and the speed
 * reference into in. */
void trv_drive_inputs(const trv_drive_link *d, double t, const double *y, lv_drive_input *in,
                      lv_drive_car_motion *mo);

/* Output sample k of res at t from the state y; yd is the dense output's
 * time derivative or NULL (at t = 0, or without dense_derivative). The
 * energies go to et (trv_energy_record). */
typedef void (*trv_record_fn)(void *user, double t, const double *y, const double *yd,
                              lv_travel_result *res, size_t k, trv_energy_track *et);

typedef struct {
  trv_ode ode;
  int kind;                 /* resolved LV_TRAVEL_INTEGRATOR_* */
  int max_order;            /* BDF */
  double h_max;             /* s, step cap (ERK stability) */
  double rtol;
  double *y0;               /* ny: the state at rest (the t = 0 controller sample is
                               applied to its drive states) */
  const double *atol;       /* ny */
  trv_grid grid;
  trv_drive_link drive;
  bool dense_derivative;    /* hand record the dense output's time derivative */
  trv_record_fn record;     /* user: ode.user */
  void (*progress)(void *ctx, double fraction); /* lv_travel_options.progress, may be NULL */
  void *progress_ctx;
} trv_run;

/* Integrates from (0, y0) to the end of the grid, recording every sample
 * into res (columns allocated), adds the solver statistics, the restarts
 * and the state count to its summary and closes it (trv_summarise). */
lv_status trv_run_integrate(const trv_run *r, lv_travel_result *res, lv_error *err);

#endif
