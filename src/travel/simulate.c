/* Travel simulation of the LPM/FE model: drive + non-stationary rope
 * mechanics, run by the travel loop shared with the DPM (driver.c), which
 * samples the outputs on a uniform grid by the integrator's dense output.
 * Motor work and dissipated energy are integrated as two extra states so
 * that the energy balance can be checked sample by sample. The integrators
 * are in integrator.c (choice and measurements: docs/model-travel.md, "Time
 * integration"). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <sys/mman.h>

#include "liftvib/travel.h"
#include "travel_internal.h"

typedef trv_sim sim_ctx;

lv_travel_options lv_travel_options_default(void) {
  lv_travel_options o = {0};
  o.masses = 1;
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

/* Drive inputs and outputs at (t, y); fills c->st's ODE fields. */
static void drive_eval(sim_ctx *c, double t, const double *y, lv_drive_state *dst,
                       lv_drive_output *out, lv_drive_car_motion *mo) {
  lv_drive_input in;
  trv_drive_inputs(&c->drive, t, y, &in, mo);
  lv_drive_derivatives(&c->par_core, &c->st, &in, dst, out);
  out->torque_ripple = trv_ripple_eval(&c->ripple, in.theta_m, c->st.i_q, t);
  out->torque += out->torque_ripple;
}

/* Point dampers at qd, and the modal damping's power of the trv_mech_accel
 * call just made at the same state. */
static double dissipation_power(const trv_mech *m, const double *qd) {
  const size_t n = m->n;
  const double vc = qd[0] - qd[n], vw = -qd[0] - qd[2 * n];
  return m->c_sheave * qd[0] * qd[0] + m->side[0].damper * vc * vc +
         m->side[1].damper * vw * vw + m->modal_power;
}

int trv_sim_rhs(double t, N_Vector yv, N_Vector ydv, void *user) {
  sim_ctx *c = user;
  const double *y = N_VGetArrayPointer(yv);
  double *yd = N_VGetArrayPointer(ydv);
  const size_t nd = c->nd;
  lv_drive_state dst;
  lv_drive_output out;
  lv_drive_car_motion mo;
  drive_eval(c, t, y, &dst, &out, &mo);
  if (trv_mech_accel(&c->mech, y, y + nd, out.torque, c->qdd, NULL) != 0) return -1;
  memcpy(yd, y + nd, nd * sizeof *yd);
  memcpy(yd + nd, c->qdd, nd * sizeof *yd);
  lv_drive_state_to_array(&c->par, &dst, yd + 2 * nd);
  const double omega = y[nd] / c->mech.radius;
  yd[c->ny - 2] = out.torque * omega;
  yd[c->ny - 1] = dissipation_power(&c->mech, y + nd);
  return isfinite(c->qdd[0]) ? 0 : 1;
}

/* Column storage: the interface columns, then the extras. */
enum { COL_T, COL_LC, COL_LW, COL_VREF, COL_VCAR, COL_ACAR, COL_ACW, COL_ASH, COL_TQ, COL_TQR,
       COL_ID, COL_IQ, COL_IA, COL_IB, COL_IC, COL_OM, COL_AREF, COL_VCW, COL_ERES, N_COLS };

static double **col_ptr(lv_travel_result *r, int k) {
  double **p[N_COLS] = {&r->t,      &r->car_rope, &r->counterweight_rope, &r->v_ref,
                        &r->v_car,  &r->a_car,    &r->a_cw,               &r->a_sheave,
                        &r->torque, &r->torque_ripple, &r->i_d,           &r->i_q,
                        &r->i_a,    &r->i_b,      &r->i_c,                &r->omega_m,
                        &r->a_ref,  &r->v_cw,     &r->energy_residual};
  return p[k];
}

/* One output sample from the state y at t. yd, when given, is the dense
 * output's time derivative: its velocity part is the accelerations (to the
 * integrator's accuracy), so no right-hand side is evaluated; otherwise the
 * accelerations come from the mechanics at y (with the torque at y). The
 * other outputs are algebraic in y: torque from the currents and the angle,
 * phase currents, energies. */
static void record(void *user, double t, const double *y, const double *yd, lv_travel_result *r,
                   size_t k, lv_travel_energy_track *et) {
  sim_ctx *c = user;
  const size_t nd = c->nd, n = c->mech.n;
  const double rad = c->mech.radius;
  const double *q = y, *qd = y + nd, *yi = y + 2 * nd;
  lv_drive_car_motion mo;
  trv_energy en;
  lv_drive_profile_car(&c->prof, t, &mo);
  const double theta_m = q[0] / rad, i_d = yi[0], i_q = yi[1];
  const double ripple = trv_ripple_eval(&c->ripple, theta_m, i_q, t);
  const double torque = lv_drive_pmsm_torque(&c->par, i_d, i_q) + ripple;
  const double *a;
  if (yd) {
    a = yd + nd;
  } else {
    trv_mech_accel(&c->mech, q, qd, torque, c->qdd, NULL);
    a = c->qdd;
  }
  trv_mech_energy(&c->mech, q, qd, &en);
  r->t[k] = t;
  r->car_rope[k] = c->mech.side[0].l0 - q[0];
  r->counterweight_rope[k] = c->mech.side[1].l0 + q[0];
  r->v_ref[k] = mo.speed;
  r->a_ref[k] = mo.accel;
  r->v_car[k] = qd[0] - qd[n];
  r->v_cw[k] = -qd[0] - qd[2 * n];
  r->a_car[k] = a[0] - a[n];
  r->a_cw[k] = -a[0] - a[2 * n];
  r->a_sheave[k] = a[0];
  r->torque[k] = torque;
  r->torque_ripple[k] = ripple;
  r->i_d[k] = i_d;
  r->i_q[k] = i_q;
  trv_dq_to_abc(c->par.pole_pairs * theta_m, i_d, i_q, &r->i_a[k], &r->i_b[k], &r->i_c[k]);
  r->omega_m[k] = qd[0] / rad;
  lv_travel_energy_record(r, k, en.kinetic, en.gravity, en.strain, y[c->ny - 2], y[c->ny - 1], et);
}

void lv_travel_result_free(lv_travel_result *res) {
  if (!res) return;
  free(res->t);
  for (int k = 0; k < N_COLS; k++) *col_ptr(res, k) = NULL;
  res->n = 0;
}

/* One block for all columns. A long 16384 Hz run holds tens of MB: in 4 kB
 * pages their first-touch faults cost as much as the whole integration
 * (measured 80 ms for 34 MB), so large blocks are 2 MB aligned and offered
 * to transparent huge pages. */
#define HUGE_PAGE ((size_t)2 << 20)
static lv_status alloc_result(lv_travel_result *r, size_t n, bool energy, lv_error *err) {
  const size_t bytes = (size_t)N_COLS * n * sizeof(double);
  double *block = NULL;
  if (bytes >= 4 * HUGE_PAGE) {
    void *p = NULL;
    if (posix_memalign(&p, HUGE_PAGE, bytes) == 0) block = p;
#ifdef MADV_HUGEPAGE
    if (block) (void)madvise(block, bytes, MADV_HUGEPAGE); /* advice only: may be refused */
#endif
  } else {
    block = malloc(bytes);
  }
  if (!block) return lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory for %zu samples", n);
  for (int k = 0; k < N_COLS; k++) *col_ptr(r, k) = block + (size_t)k * n;
  if (!energy) r->energy_residual = NULL;
  r->n = n;
  return LV_OK;
}

/* Absolute tolerances per state: rtol times a scale of each kind. */
static void set_atol(const sim_ctx *c, double rtol, const double *y0, double torque_scale,
                     double *atol) {
  const size_t nd = c->nd;
  double x = 1e-6; /* m: the static stretch sets the displacement scale */
  for (size_t i = 1; i < nd; i++) x = fmax(x, fabs(y0[i]));
  const double v = x * 2.0 * M_PI * 50.0; /* m/s: that stretch vibrating at 50 Hz */
  const double kt = c->par.torque_constant > 0 ? c->par.torque_constant : 1.0;
  const double cur = fmax(torque_scale, 1.0) / kt;
  for (size_t i = 0; i < nd; i++) {
    atol[i] = rtol * x;
    atol[nd + i] = rtol * v;
  }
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
  }
  return "unknown";
}

bool lv_travel_integrator_parse(const char *name, lv_travel_integrator *m) {
  const lv_travel_integrator all[] = {LV_TRAVEL_INTEGRATOR_AUTO, LV_TRAVEL_INTEGRATOR_BDF,
                                      LV_TRAVEL_INTEGRATOR_ERK, LV_TRAVEL_INTEGRATOR_BDF_GMRES,
                                      LV_TRAVEL_INTEGRATOR_BDF_STRUCT};
  for (size_t k = 0; k < sizeof all / sizeof all[0]; k++)
    if (name && strcmp(name, lv_travel_integrator_name(all[k])) == 0) {
      *m = all[k];
      return true;
    }
  return false;
}

/* AUTO with continuous controllers is BDF: the explicit method is
 * stability-capped, so its error does not fall with rtol (docs/model-travel.md,
 * "Time integration"), which the tolerance-convergence contract of the
 * default method requires. For N <= 2 the original dense Newton solver (a
 * 13-15 state dense LU is cheap), beyond modified Newton on the structured
 * O(N) matrix with the drive coupling (same steps as dense Newton, 30x faster
 * at N = 50; twice as fast as GMRES on it). With discrete controllers and
 * N <= 2 it is ERK: the integration restarts at every controller sample,
 * where a multistep BDF begins again at order 1 (5-7 steps per sample) and
 * the one-step ERK simply continues; its step is then set by the sample
 * period, below its stability cap. Measured (lab rig, 8 kHz control, first
 * 4 s): ERK 4x faster than BDF and 500x closer to a BDF reference at
 * rtol 1e-11 (a_car 8e-7 against 4e-4 m/s^2). */
static lv_travel_integrator resolve_integrator(const lv_installation *inst,
                                               const lv_travel_options *o) {
  if (o->integrator != LV_TRAVEL_INTEGRATOR_AUTO) return o->integrator;
  if (o->masses > LV_TRAVEL_ERK_MAX_MASSES) return LV_TRAVEL_INTEGRATOR_BDF_STRUCT;
  return inst->control.sample_rate > 0.0 ? LV_TRAVEL_INTEGRATOR_ERK : LV_TRAVEL_INTEGRATOR_BDF;
}

/* Step cap of the explicit method (driver.c, trv_erk_step_cap): the
 * fastest rope mode is the highest linearised frequency at both ends of the
 * travel. */
static lv_status erk_step_limit(const lv_installation *inst, int masses,
                                const lv_drive_params *par, double *h_max, lv_error *err) {
  double f[2 * (LV_TRAVEL_ERK_MAX_MASSES + 1) + 1], w_max = 0.0;
  if (masses > LV_TRAVEL_ERK_MAX_MASSES)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "integrator",
                       "the explicit method is for N <= %d rope nodes (%d given): the rope modes "
                       "of finer models make it stability-limited; use bdf",
                       LV_TRAVEL_ERK_MAX_MASSES, masses);
  const double pos[2] = {inst->travel.from_car_rope, inst->travel.to_car_rope};
  for (int k = 0; k < 2; k++) {
    lv_status st = lv_travel_linear_frequencies(inst, masses, pos[k], f, err);
    if (st != LV_OK) return st;
    w_max = fmax(w_max, 2.0 * M_PI * f[2 * (masses + 1)]);
  }
  *h_max = trv_erk_step_cap(w_max, par);
  return LV_OK;
}

/* The structured preconditioner of bdf-gmres and bdf-structured (precond.c). */
static int prec_create(void *user) {
  sim_ctx *c = user;
  c->prec = trv_prec_create(c);
  return c->prec ? 0 : -1;
}
static void prec_free(void *user) {
  sim_ctx *c = user;
  trv_prec_free(c->prec);
  c->prec = NULL;
}

lv_status lv_travel_simulate(const lv_installation *inst, const lv_travel_options *opt_in,
                             lv_travel_result *res, lv_error *err) {
  if (!res) return lv_error_set(err, LV_ERR_INPUT, "travel: no result");
  memset(res, 0, sizeof *res);
  if (!inst) return lv_error_set(err, LV_ERR_INPUT, "travel: no installation");
  lv_travel_options opt = opt_in ? *opt_in : lv_travel_options_default();
  if (!(opt.rate > 0.0) || !isfinite(opt.rate) || opt.rate > 1e7)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "rate", "%g Hz must be in (0, 1e7]", opt.rate);
  if (!(opt.rtol >= 1e-13 && opt.rtol <= 1e-2))
    return lv_error_set(err, LV_ERR_INPUT, "travel: rtol %g must be in [1e-13, 1e-2]", opt.rtol);
  if (opt.max_order < 0 || opt.max_order > 5)
    return lv_error_set(err, LV_ERR_INPUT, "travel: BDF order %d must be in 0..5", opt.max_order);
  if ((int)opt.integrator < 0 || (int)opt.integrator > (int)LV_TRAVEL_INTEGRATOR_BDF_STRUCT)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "integrator", "unknown integrator %d",
                       (int)opt.integrator);
  if (!inst->has_travel)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "travel",
                       "the simulation needs a travel block");
  sim_ctx c;
  memset(&c, 0, sizeof c);
  lv_status st = trv_mech_init(&c.mech, inst, opt.masses, inst->travel.from_car_rope, err);
  if (st != LV_OK) return st;
  if (!(inst->travel.to_car_rope > 0.0) || !(inst->travel.to_car_rope < inst->rope.length)) {
    trv_mech_free(&c.mech);
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "travel.to_car_rope",
                       "%g m must be in the open interval (0, %g) m", inst->travel.to_car_rope,
                       inst->rope.length);
  }
  if (opt.modal_damping) {
    double r0, r1;
    trv_modal_travel_range(inst, &r0, &r1);
    if ((st = trv_mech_modal_init(&c.mech, inst, r0, r1, err)) != LV_OK) {
      trv_mech_free(&c.mech);
      return st;
    }
    lv_travel_modal_info mi;
    trv_modal_get_info(c.mech.modal, &mi);
    res->summary.modal_nodes = mi.nodes;
    res->summary.modal_interp_error = mi.max_interp_error;
  }
  const double rad = inst->sheave.radius;
  const double j_total = inst->sheave.inertia +
                         rad * rad * (inst->car.mass + inst->counterweight.mass +
                                      inst->rope.linear_density * inst->rope.length);
  if ((st = lv_drive_params_from_installation(inst, j_total, &c.par, err)) != LV_OK ||
      (st = lv_drive_profile_from_installation(inst, &c.prof, err)) != LV_OK) {
    trv_mech_free(&c.mech);
    return st;
  }
  if (!opt.ripple) {
    c.par.n_ripple = 0;
    c.par.ripple_signal = NULL;
  }
  c.par_core = c.par;
  c.par_core.n_ripple = 0;
  c.par_core.ripple_signal = NULL;
  trv_ripple_init(&c.ripple, &c.par);
  c.spc = lv_drive_shaft_per_car(&c.par);
  c.nd = c.mech.ndof;
  c.drive = (trv_drive_link){&c.par, &c.prof, &c.st, c.nd, c.spc, c.mech.radius};
  c.ndrive = lv_drive_ode_size(&c.par);
  c.ny = 2 * c.nd + c.ndrive + 2;
  res->profile = c.prof;
  res->masses = opt.masses;
  res->rate = opt.rate;
  const lv_travel_integrator method = resolve_integrator(inst, &opt);
  res->integrator = method;

  const double t_total = opt.t_end > 0.0 ? opt.t_end : c.prof.total_time;
  trv_grid grid;
  if ((st = trv_output_grid("travel", t_total, opt.rate, &grid, err)) != LV_OK) {
    trv_mech_free(&c.mech);
    return st;
  }

  double *y0 = calloc(2 * c.ny, sizeof *y0), *atol = y0 ? y0 + c.ny : NULL;
  c.qdd = malloc(c.nd * sizeof *c.qdd);
  if (!c.qdd || !y0) {
    st = lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory");
    goto done;
  }
  if ((st = alloc_result(res, grid.n, opt.energy, err)) != LV_OK) goto done;
  /* exact static equilibrium, drive in steady state holding it */
  double tau0 = 0.0;
  trv_mech_static(&c.mech, 0.0, y0, &tau0);
  res->summary.torque_static_start = tau0;
  lv_drive_state_steady(&c.par, tau0, 0.0, &c.st);
  lv_drive_state_to_array(&c.par, &c.st, y0 + 2 * c.nd);
  set_atol(&c, opt.rtol, y0, fmax(fabs(tau0), 1.0), atol);
  double h_max = LV_TRAVEL_MAX_STEP;
  if (method == LV_TRAVEL_INTEGRATOR_ERK &&
      (st = erk_step_limit(inst, opt.masses, &c.par, &h_max, err)) != LV_OK)
    goto done;
  /* BDF orders 3-5 are not A-stable: on the lightly damped rope modes
   * (up to several kHz with many nodes) they are stability-limited to steps
   * that resolve the highest mode, so the cost grows with N. BDF2 is A-stable
   * and its step is accuracy-limited by the resolved dynamics only
   * (docs/model-travel.md, "Time integration", has the measurements). */
  const int max_order = opt.max_order > 0 ? opt.max_order : (opt.masses <= 2 ? 5 : 2);
  const trv_run run = {
      .model = {.name = "travel", .ny = c.ny, .rhs = trv_sim_rhs, .user = &c,
                .prec_create = prec_create, .prec_free = prec_free,
                .prec_setup = trv_prec_setup, .prec_solve = trv_prec_solve},
      .kind = (int)method, .max_order = max_order,
      .h_max = h_max, .rtol = opt.rtol, .y0 = y0, .atol = atol, .grid = grid,
      .drive = c.drive,
      .dense_derivative = !opt.accel_from_rhs, .record = record};
  st = trv_run_integrate(&run, res, err);
done:
  free(y0);
  free(c.qdd);
  trv_mech_free(&c.mech);
  return st;
}
