/* The travel runner (runner.h): lv_travel_simulate for every model. It
 * checks the options, has the model built, designs the drive for it, starts
 * in the model's static equilibrium with the drive holding it, evaluates
 * the right-hand side (drive, torque ripple, the model's accelerations,
 * motor work and dissipation as two extra states so that the energy balance
 * can be checked sample by sample), records the outputs, and runs the loop
 * of driver.c with an integrator of integrator.c (choice and measurements:
 * docs/model-travel.md, "Time integration"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sys/mman.h>

#include "driver.h"
#include "runner.h"

/* Everything the right-hand side and the record need. State vector:
 * y = [q (nd), q_dot (nd), drive ODE states (ndrive), W, D_int]. */
typedef struct {
  const trv_model_ops *ops;
  void *model;
  trv_model_info info;
  lv_drive_params par;
  lv_drive_params par_core; /* par without the ripple, which trv_ripple adds */
  trv_ripple ripple;
  lv_drive_profile prof;
  lv_drive_state st; /* held outputs (discrete control) live here */
  size_t nd, ndrive, ny;
  trv_drive_link drive; /* par, prof, st, nd, the sheave and its radius for the loop */
  double *qdd;
  void *prec; /* the model's preconditioner (bdf-gmres, bdf-structured) */
} runner;

lv_travel_options lv_travel_options_for(lv_travel_model model) {
  lv_travel_options o = {0};
  o.model = model;
  o.masses = 1;
  o.modes = 2;
  o.table_tol = 1e-6;
  o.quasi_static = LV_TRAVEL_QUASI_STATIC_DEFAULT;
  o.rate = LV_TRAVEL_DEFAULT_RATE;
  o.rtol = LV_TRAVEL_DEFAULT_RTOL;
  o.ripple = true;
  o.t_end = 0.0;
  o.energy = true;
  o.max_order = 0;
  o.integrator = LV_TRAVEL_INTEGRATOR_AUTO;
  o.accel_from_rhs = false;
  o.modal_damping = true;
  return o;
}

lv_travel_options lv_travel_options_default(void) {
  return lv_travel_options_for(LV_TRAVEL_MODEL_LPM);
}

double trv_shaft_inertia_1to1(const lv_installation *inst) {
  const double rad = inst->sheave.radius;
  return inst->sheave.inertia + rad * rad * (inst->car.mass + inst->counterweight.mass +
                                             inst->rope.linear_density * inst->rope.length);
}

static int rhs(double t, N_Vector yv, N_Vector ydv, void *user) {
  runner *c = user;
  const double *y = N_VGetArrayPointer(yv);
  double *yd = N_VGetArrayPointer(ydv);
  const size_t nd = c->nd;
  lv_drive_input in;
  lv_drive_car_motion mo;
  lv_drive_state dst;
  lv_drive_output out;
  trv_drive_inputs(&c->drive, t, y, &in, &mo);
  lv_drive_derivatives(&c->par_core, &c->st, &in, &dst, &out);
  const double tau = out.torque + trv_ripple_eval(&c->ripple, in.theta_m, c->st.i_q, t);
  double power = 0.0;
  const int rc = c->ops->accel(c->model, y, y + nd, tau, c->qdd, &power);
  if (rc != 0) return rc;
  memcpy(yd, y + nd, nd * sizeof *yd);
  memcpy(yd + nd, c->qdd, nd * sizeof *yd);
  lv_drive_state_to_array(&c->par, &dst, yd + 2 * nd);
  yd[c->ny - 2] = tau * in.omega_m;
  yd[c->ny - 1] = power;
  return isfinite(c->qdd[c->info.sheave]) ? 0 : 1;
}

/* After a discrete controller sample: the held voltages enter only the
 * currents' derivatives (the air-gap torque is algebraic in the currents
 * and the angle, so the accelerations, W' and D_int' are continuous), so
 * f(t+, y) is f(t-, y) with the drive's part evaluated again: the drive
 * alone, not the mechanics (integrator.c's one-step restarts). */
static int rhs_jump(double t, const double *y, double *f, void *user) {
  runner *c = user;
  lv_drive_input in;
  lv_drive_car_motion mo;
  lv_drive_state dst;
  trv_drive_inputs(&c->drive, t, y, &in, &mo);
  lv_drive_derivatives(&c->par_core, &c->st, &in, &dst, NULL);
  lv_drive_state_to_array(&c->par, &dst, f + 2 * c->nd);
  return 0;
}

/* Column storage: the interface columns, then the extras, then the model's. */
enum { COL_T, COL_LC, COL_LW, COL_VREF, COL_VCAR, COL_ACAR, COL_ACW, COL_ASH, COL_TQ, COL_TQR,
       COL_ID, COL_IQ, COL_IA, COL_IB, COL_IC, COL_OM, COL_AREF, COL_VCW, COL_ERES, N_COLS };

static double **col_ptr(lv_travel_result *r, size_t k) {
  double **p[N_COLS] = {&r->t,      &r->car_rope, &r->counterweight_rope, &r->v_ref,
                        &r->v_car,  &r->a_car,    &r->a_cw,               &r->a_sheave,
                        &r->torque, &r->torque_ripple, &r->i_d,           &r->i_q,
                        &r->i_a,    &r->i_b,      &r->i_c,                &r->omega_m,
                        &r->a_ref,  &r->v_cw,     &r->energy_residual};
  return k < N_COLS ? p[k] : &r->extra[k - N_COLS];
}

/* One output sample from the state y at t. yd, when given, is the dense
 * output's time derivative: its velocity part is the accelerations (to the
 * integrator's accuracy), handed to the model, which then need not evaluate
 * them. The drive's outputs are algebraic in y: torque from the currents and
 * the angle, phase currents. */
static void record(void *user, double t, const double *y, const double *yd, lv_travel_result *r,
                   size_t k, trv_energy_track *et) {
  runner *c = user;
  const size_t nd = c->nd, sh = c->info.sheave;
  const double rad = c->info.radius;
  const double *q = y, *qd = y + nd, *yi = y + 2 * nd;
  lv_drive_car_motion mo;
  lv_drive_profile_car(&c->prof, t, &mo);
  const double theta_m = q[sh] / rad, i_d = yi[0], i_q = yi[1];
  const double ripple = trv_ripple_eval(&c->ripple, theta_m, i_q, t);
  const double torque = lv_drive_pmsm_torque(&c->par, i_d, i_q) + ripple;
  trv_sample s;
  c->ops->sample(c->model, q, qd, yd ? yd + nd : NULL, torque, &s);
  r->t[k] = t;
  r->car_rope[k] = s.car_rope;
  r->counterweight_rope[k] = s.counterweight_rope;
  r->v_ref[k] = mo.speed;
  r->a_ref[k] = mo.accel;
  r->v_car[k] = s.v_car;
  r->v_cw[k] = s.v_cw;
  r->a_car[k] = s.a_car;
  r->a_cw[k] = s.a_cw;
  r->a_sheave[k] = s.a_sheave;
  r->torque[k] = torque;
  r->torque_ripple[k] = ripple;
  r->i_d[k] = i_d;
  r->i_q[k] = i_q;
  trv_dq_to_abc(c->par.pole_pairs * theta_m, i_d, i_q, &r->i_a[k], &r->i_b[k], &r->i_c[k]);
  r->omega_m[k] = qd[sh] / rad;
  for (size_t j = 0; j < r->n_extra; j++) r->extra[j][k] = s.extra[j];
  trv_energy_record(r, k, s.kinetic, s.gravity, s.strain, y[c->ny - 2], y[c->ny - 1], et);
}

void lv_travel_result_free(lv_travel_result *res) {
  if (!res) return;
  free(res->t);
  for (size_t k = 0; k < N_COLS + LV_TRAVEL_MAX_EXTRA; k++) *col_ptr(res, k) = NULL;
  res->n = 0;
  res->n_extra = 0;
}

/* One block for all columns. A long 16384 Hz run holds tens of MB: in 4 kB
 * pages their first-touch faults cost as much as the whole integration
 * (measured 80 ms for 34 MB), so blocks of a huge page or more are 2 MB
 * aligned and offered to transparent huge pages. (From one huge page on:
 * the lab DPM travel's 5.9 MB took 1350 faults, ~30 us each on a
 * virtual machine, 0.04 s of a 0.1 s run; the alignment wastes < 2 MB of
 * address space.) */
#define HUGE_PAGE ((size_t)2 << 20)
static lv_status alloc_result(lv_travel_result *r, size_t n, bool energy,
                              const trv_model_info *info, lv_error *err) {
  const size_t ncols = N_COLS + info->n_extra;
  const size_t bytes = ncols * n * sizeof(double);
  double *block = NULL;
  if (bytes >= HUGE_PAGE) {
    void *p = NULL;
    if (posix_memalign(&p, HUGE_PAGE, bytes) == 0) block = p;
#ifdef MADV_HUGEPAGE
    if (block) (void)madvise(block, bytes, MADV_HUGEPAGE); /* advice only: may be refused */
#endif
  } else {
    block = malloc(bytes);
  }
  if (!block) return lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory for %zu samples", n);
  r->n_extra = info->n_extra;
  for (size_t k = 0; k < ncols; k++) *col_ptr(r, k) = block + k * n;
  for (size_t k = 0; k < info->n_extra; k++)
    snprintf(r->extra_name[k], sizeof r->extra_name[k], "%s", info->extra_name[k]);
  if (!energy) r->energy_residual = NULL;
  r->n = n;
  return LV_OK;
}

/* Absolute tolerances per state: rtol times a scale of each kind. */
static void set_atol(const runner *c, double rtol, const double *y0, double torque_scale,
                     double *atol) {
  const size_t nd = c->nd;
  double *xq = atol, *xv = atol + nd;
  if (c->ops->scales) {
    c->ops->scales(c->model, y0, xq, xv);
  } else {
    double x = 1e-6; /* m: the static stretch sets the displacement scale */
    for (size_t i = 0; i < nd; i++)
      if (i != c->info.sheave) x = fmax(x, fabs(y0[i]));
    const double v = x * 2.0 * M_PI * 50.0; /* m/s: that stretch vibrating at 50 Hz */
    for (size_t i = 0; i < nd; i++) {
      xq[i] = x;
      xv[i] = v;
    }
  }
  for (size_t i = 0; i < 2 * nd; i++) atol[i] *= rtol;
  const double kt = c->par.torque_constant > 0 ? c->par.torque_constant : 1.0;
  const double cur = fmax(torque_scale, 1.0) / kt;
  double *ad = atol + 2 * nd;
  ad[0] = ad[1] = rtol * cur; /* i_d, i_q */
  if (c->ndrive == 5) {
    ad[2] = rtol * fmax(torque_scale, 1.0);                  /* x_speed */
    ad[3] = ad[4] = rtol * fmax(c->par.resistance * cur, 1.0); /* x_d, x_q */
  }
  atol[c->ny - 2] = atol[c->ny - 1] = rtol * 1.0; /* J */
}

const char *lv_travel_integrator_name(lv_travel_integrator m) {
  switch (m) {
  case LV_TRAVEL_INTEGRATOR_AUTO: return "auto";
  case LV_TRAVEL_INTEGRATOR_BDF: return "bdf";
  case LV_TRAVEL_INTEGRATOR_ERK: return "erk";
  case LV_TRAVEL_INTEGRATOR_BDF_GMRES: return "bdf-gmres";
  case LV_TRAVEL_INTEGRATOR_BDF_STRUCT: return "bdf-structured";
  case LV_TRAVEL_INTEGRATOR_DIRK_STRUCT: return "dirk-structured";
  case LV_TRAVEL_INTEGRATOR_DIRK: return "dirk";
  }
  return "unknown";
}

bool lv_travel_integrator_parse(const char *name, lv_travel_integrator *m) {
  const lv_travel_integrator all[] = {LV_TRAVEL_INTEGRATOR_AUTO, LV_TRAVEL_INTEGRATOR_BDF,
                                      LV_TRAVEL_INTEGRATOR_ERK, LV_TRAVEL_INTEGRATOR_BDF_GMRES,
                                      LV_TRAVEL_INTEGRATOR_BDF_STRUCT,
                                      LV_TRAVEL_INTEGRATOR_DIRK_STRUCT, LV_TRAVEL_INTEGRATOR_DIRK};
  for (size_t k = 0; k < sizeof all / sizeof all[0]; k++)
    if (name && strcmp(name, lv_travel_integrator_name(all[k])) == 0) {
      *m = all[k];
      return true;
    }
  return false;
}

static bool needs_prec(lv_travel_integrator k) {
  return k == LV_TRAVEL_INTEGRATOR_BDF_GMRES || k == LV_TRAVEL_INTEGRATOR_BDF_STRUCT ||
         k == LV_TRAVEL_INTEGRATOR_DIRK_STRUCT;
}

/* AUTO with continuous controllers is BDF: the explicit method is
 * stability-capped, so its error does not fall with rtol (docs/model-travel.md,
 * "Time integration"), which the tolerance-convergence contract of the
 * default method requires. With a structured preconditioner modified Newton
 * on that O(N) matrix with the drive coupling, for every size: the LPM with
 * N = 50 takes the same steps as with dense Newton, 30x faster, twice as fast
 * as GMRES; at N = 1 it needs no difference Jacobian and no dense LU, 16-21 %
 * fewer instructions (1:1 and 2:1 lab rigs), at the same accuracy (its error
 * against a tight reference 0.14-1.5 times dense BDF's, docs/model-travel.md).
 * Without one (the DPM), the dense Newton solver. With discrete controllers and a
 * small model it is ERK: the integration restarts at every controller
 * sample, where a multistep BDF begins again at order 1 (5-7 steps per
 * sample) and the one-step ERK simply continues; its step is then set by
 * the sample period, below its stability cap. Measured (lab rig, 8 kHz
 * control, first 4 s, LPM N = 1): ERK 4x faster than BDF and 500x closer to
 * a BDF reference at rtol 1e-11 (a_car 8e-7 against 4e-4 m/s^2). With
 * discrete controllers and a large model it is the one-step ESDIRK on the
 * structured Newton matrix, which crosses a sample without restarting
 * (integrator.c): the high-rise lift, N = 4, 8 kHz, first 2 s: one step per
 * sample, 43 % fewer instructions than BDF, and 3.5e-7 of the amplitude
 * from a tight reference where BDF at the same rtol is 1.4e-4 away. */
static lv_travel_integrator resolve_integrator(const lv_installation *inst,
                                               const lv_travel_options *o,
                                               const trv_model_ops *ops,
                                               const trv_model_info *info) {
  if (o->integrator != LV_TRAVEL_INTEGRATOR_AUTO) return o->integrator;
  const bool discrete = inst->control.sample_rate > 0.0;
  if (!discrete) return ops->prec_setup ? LV_TRAVEL_INTEGRATOR_BDF_STRUCT : LV_TRAVEL_INTEGRATOR_BDF;
  if (info->large)
    return ops->prec_setup ? LV_TRAVEL_INTEGRATOR_DIRK_STRUCT : LV_TRAVEL_INTEGRATOR_BDF;
  return ops->max_frequency ? LV_TRAVEL_INTEGRATOR_ERK : LV_TRAVEL_INTEGRATOR_BDF;
}

/* The model's preconditioner behind the integrator's callbacks (user: the
 * runner), so that it can evaluate the whole right-hand side. */
static int prec_create(void *user) {
  runner *c = user;
  const trv_system sys = {rhs, c, c->nd, c->ndrive, c->ny};
  c->prec = c->ops->prec_create(c->model, &sys);
  return c->prec ? 0 : -1;
}
static void prec_free(void *user) {
  runner *c = user;
  c->ops->prec_free(c->prec);
  c->prec = NULL;
}
static int prec_setup(double t, N_Vector y, N_Vector fy, sunbooleantype jok, sunbooleantype *jcur,
                      double gamma, void *user) {
  runner *c = user;
  return c->ops->prec_setup(t, y, fy, jok, jcur, gamma, c->prec);
}
static int prec_solve(double t, N_Vector y, N_Vector fy, N_Vector r, N_Vector z, double gamma,
                      double delta, int lr, void *user) {
  runner *c = user;
  return c->ops->prec_solve(t, y, fy, r, z, gamma, delta, lr, c->prec);
}

static lv_status check_options(const lv_travel_options *o, const trv_model_ops *ops,
                               lv_error *err) {
  if (!ops)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "model", "unknown travel model %d",
                       (int)o->model);
  if (!(o->rate > 0.0) || !isfinite(o->rate) || o->rate > 1e7)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "rate", "%g Hz must be in (0, 1e7]", o->rate);
  if (!(o->rtol >= 1e-13 && o->rtol <= 1e-2))
    return lv_error_set(err, LV_ERR_INPUT, "travel: rtol %g must be in [1e-13, 1e-2]", o->rtol);
  if (o->max_order < 0 || o->max_order > 5)
    return lv_error_set(err, LV_ERR_INPUT, "travel: BDF order %d must be in 0..5", o->max_order);
  if ((int)o->integrator < 0 || (int)o->integrator > (int)LV_TRAVEL_INTEGRATOR_DIRK)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "integrator", "unknown integrator %d",
                       (int)o->integrator);
  if (o->integrator == LV_TRAVEL_INTEGRATOR_ERK && !ops->max_frequency)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "integrator",
                       "'erk' is not available for the %s model (it gives no highest "
                       "frequency for the step cap)", ops->name);
  if (needs_prec(o->integrator) && !ops->prec_setup)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "integrator",
                       "'%s' is not available for the %s model (auto, bdf or erk: the "
                       "structured kinds need a structured preconditioner, which it has not)",
                       lv_travel_integrator_name(o->integrator), ops->name);
  return LV_OK;
}

/* The drive for the model: gains designed for its shaft inertia, the
 * ripple evaluated apart (trv_ripple), the link to the sheave coordinate. */
static lv_status drive_setup(runner *c, const lv_installation *inst, bool ripple,
                             lv_error *err) {
  lv_status st;
  if ((st = lv_drive_params_from_installation(inst, c->info.shaft_inertia, &c->par, err)) !=
          LV_OK ||
      (st = lv_drive_profile_from_installation(inst, &c->prof, err)) != LV_OK)
    return st;
  if (!ripple) {
    c->par.n_ripple = 0;
    c->par.ripple_signal = NULL;
  }
  c->par_core = c->par;
  c->par_core.n_ripple = 0;
  c->par_core.ripple_signal = NULL;
  trv_ripple_init(&c->ripple, &c->par);
  c->nd = c->info.nd;
  c->drive = (trv_drive_link){&c->par,         &c->prof,       &c->st, c->nd, c->info.sheave,
                              lv_drive_shaft_per_car(&c->par), c->info.radius};
  c->ndrive = lv_drive_ode_size(&c->par);
  c->ny = 2 * c->nd + c->ndrive + 2;
  return LV_OK;
}

lv_status lv_travel_simulate(const lv_installation *inst, const lv_travel_options *opt,
                             lv_travel_result *res, lv_error *err) {
  const lv_travel_model m = opt ? opt->model : LV_TRAVEL_MODEL_LPM;
  return trv_runner_run(trv_model_ops_of(m), inst, opt, res, err);
}

lv_status trv_runner_run(const trv_model_ops *ops, const lv_installation *inst,
                         const lv_travel_options *opt_in, lv_travel_result *res, lv_error *err) {
  if (!res) return lv_error_set(err, LV_ERR_INPUT, "travel: no result");
  memset(res, 0, sizeof *res);
  if (!inst) return lv_error_set(err, LV_ERR_INPUT, "travel: no installation");
  const lv_travel_options opt = opt_in ? *opt_in : lv_travel_options_default();
  runner c;
  memset(&c, 0, sizeof c);
  c.ops = ops;
  lv_status st = check_options(&opt, c.ops, err);
  if (st != LV_OK) return st;
  if (!inst->has_travel)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "travel",
                       "the simulation needs a travel block");
  if ((st = c.ops->create(inst, &opt, &c.model, &c.info, &res->summary, err)) != LV_OK)
    return st;
  double *y0 = NULL;
  if (c.info.n_extra > LV_TRAVEL_MAX_EXTRA) {
    st = lv_error_set(err, LV_ERR_INPUT, "%s: %zu extra columns (at most %d)", c.ops->name,
                      c.info.n_extra, LV_TRAVEL_MAX_EXTRA);
    goto done;
  }
  if ((st = drive_setup(&c, inst, opt.ripple, err)) != LV_OK) goto done;
  res->profile = c.prof;
  res->model = opt.model;
  res->masses = opt.masses;
  res->modes = opt.modes;
  res->rate = opt.rate;
  const lv_travel_integrator method = resolve_integrator(inst, &opt, c.ops, &c.info);
  res->integrator = method;

  const double t_total = opt.t_end > 0.0 ? opt.t_end : c.prof.total_time;
  trv_grid grid;
  if ((st = trv_output_grid(c.ops->name, t_total, opt.rate, &grid, err)) != LV_OK) goto done;
  y0 = calloc(2 * c.ny, sizeof *y0);
  double *atol = y0 ? y0 + c.ny : NULL;
  c.qdd = malloc(c.nd * sizeof *c.qdd);
  if (!c.qdd || !y0) {
    st = lv_error_set(err, LV_ERR_NOMEM, "%s: out of memory", c.ops->name);
    goto done;
  }
  if ((st = alloc_result(res, grid.n, opt.energy, &c.info, err)) != LV_OK) goto done;
  /* exact static equilibrium, drive in steady state holding it */
  double tau0 = 0.0;
  if ((st = c.ops->equilibrium(c.model, y0, &tau0, err)) != LV_OK) goto done;
  res->summary.torque_static_start = tau0;
  lv_drive_state_steady(&c.par, tau0, 0.0, &c.st);
  lv_drive_state_to_array(&c.par, &c.st, y0 + 2 * c.nd);
  set_atol(&c, opt.rtol, y0, fmax(fabs(tau0), 1.0), atol);
  /* the explicit method's step cap: inside its stability region for the
   * model's fastest undamped mode and the current loop (driver.c) */
  double h_max = LV_TRAVEL_MAX_STEP;
  if (method == LV_TRAVEL_INTEGRATOR_ERK) {
    double w_max = 0.0;
    if ((st = c.ops->max_frequency(c.model, &w_max, err)) != LV_OK) goto done;
    h_max = trv_erk_step_cap(w_max, &c.par);
  }
  /* BDF orders 3-5 are not A-stable: on the lightly damped rope modes
   * (up to several kHz with many nodes) they are stability-limited to steps
   * that resolve the highest mode, so the cost grows with N. BDF2 is A-stable
   * and its step is accuracy-limited by the resolved dynamics only
   * (docs/model-travel.md, "Time integration", has the measurements). Few
   * coordinates keep the highest frequency moderate: there the accuracy of
   * the high order pays. */
  const int max_order = opt.max_order > 0 ? opt.max_order : (c.info.large ? 2 : 5);
  const bool prec = c.ops->prec_setup != NULL;
  const trv_run run = {
      .ode = {.name = c.ops->name, .ny = c.ny, .rhs = rhs, .user = &c,
              .prec_create = prec ? prec_create : NULL, .prec_free = prec ? prec_free : NULL,
              .prec_setup = prec ? prec_setup : NULL, .prec_solve = prec ? prec_solve : NULL,
              .jump = rhs_jump},
      .kind = (int)method, .max_order = max_order,
      .h_max = h_max, .rtol = opt.rtol, .y0 = y0, .atol = atol, .grid = grid,
      .drive = c.drive,
      .dense_derivative = !opt.accel_from_rhs, .record = record,
      .progress = opt.progress, .progress_ctx = opt.progress_ctx};
  st = trv_run_integrate(&run, res, err);
done:
  free(y0);
  free(c.qdd);
  c.ops->free(c.model);
  return st;
}
