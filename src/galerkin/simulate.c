/* Travel simulation of the DPM Galerkin model: drive + Galerkin mechanics,
 * run by the travel loop shared with the LPM (src/travel/driver.c: segment
 * and controller-sample stops, restarts, uniform output by dense output),
 * with BDF or ERK (docs/model-travel-dpm.md, section 9); motor work and
 * dissipated energy integrated as two extra states. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "galerkin_internal.h"
#include "travel/driver.h"

typedef struct {
  gk_mech mech;
  lv_drive_params par;
  lv_drive_profile prof;
  lv_drive_state st;
  size_t nd, ndrive, ny;
  double spc;
  trv_drive_link drive; /* par, prof, st, nd, spc and the radius for the driver */
  double qdd[LV_GALERKIN_MAX_MODES];
} sim_ctx;

lv_galerkin_options lv_galerkin_options_default(void) {
  lv_galerkin_options o;
  memset(&o, 0, sizeof o);
  o.modes = 2;
  o.rate = LV_TRAVEL_DEFAULT_RATE;
  o.rtol = LV_TRAVEL_DEFAULT_RTOL;
  o.ripple = true;
  o.energy = true;
  o.max_order = 0;
  o.modal_damping = true;
  o.table_tol = 1e-6;
  o.integrator = LV_TRAVEL_INTEGRATOR_AUTO;
  return o;
}

static void drive_eval(sim_ctx *c, double t, const double *y, lv_drive_state *dst,
                       lv_drive_output *out, lv_drive_car_motion *mo) {
  lv_drive_input in;
  trv_drive_inputs(&c->drive, t, y, &in, mo);
  lv_drive_derivatives(&c->par, &c->st, &in, dst, out);
}

static int rhs(double t, N_Vector yv, N_Vector ydv, void *user) {
  sim_ctx *c = user;
  const double *y = N_VGetArrayPointer(yv);
  double *yd = N_VGetArrayPointer(ydv);
  const size_t nd = c->nd;
  lv_drive_state dst;
  lv_drive_output out;
  lv_drive_car_motion mo;
  gk_energy en;
  drive_eval(c, t, y, &dst, &out, &mo);
  /* energies are cheap here (the assembly computes the pieces anyway) and
   * the dissipation power is needed for the balance */
  if (gk_mech_accel(&c->mech, y, y + nd, out.torque, c->qdd, &en) != 0) return -1;
  memcpy(yd, y + nd, nd * sizeof *yd);
  memcpy(yd + nd, c->qdd, nd * sizeof *yd);
  lv_drive_state_to_array(&c->par, &dst, yd + 2 * nd);
  yd[c->ny - 2] = out.torque * y[nd] / c->mech.radius;
  yd[c->ny - 1] = en.dissipation;
  return isfinite(c->qdd[0]) ? 0 : 1;
}

enum { COL_T, COL_LC, COL_LW, COL_VREF, COL_VCAR, COL_ACAR, COL_ACW, COL_ASH, COL_TQ, COL_TQR,
       COL_ID, COL_IQ, COL_IA, COL_IB, COL_IC, COL_OM, COL_AREF, COL_VCW, COL_ERES, N_COLS };

/* Same column block layout as src/travel/simulate.c (t owns the block), so
 * that lv_travel_result_free releases it. */
static lv_status alloc_result(lv_travel_result *r, size_t n, bool energy, lv_error *err) {
  double *block = malloc((size_t)N_COLS * n * sizeof *block);
  if (!block) return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory for %zu samples", n);
  double **p[N_COLS] = {&r->t,      &r->car_rope, &r->counterweight_rope, &r->v_ref,
                        &r->v_car,  &r->a_car,    &r->a_cw,               &r->a_sheave,
                        &r->torque, &r->torque_ripple, &r->i_d,           &r->i_q,
                        &r->i_a,    &r->i_b,      &r->i_c,                &r->omega_m,
                        &r->a_ref,  &r->v_cw,     &r->energy_residual};
  for (int k = 0; k < N_COLS; k++) *p[k] = block + (size_t)k * n;
  if (!energy) r->energy_residual = NULL;
  r->n = n;
  return LV_OK;
}

/* The accelerations come from the mechanics at y (record needs the
 * assembly's end-body quantities anyway), so the dense derivative yd is not
 * used. */
static void record(void *user, double t, const double *y, const double *yd, lv_travel_result *r,
                   size_t k, lv_travel_energy_track *et) {
  (void)yd;
  sim_ctx *c = user;
  const size_t nd = c->nd;
  const double rad = c->mech.radius;
  lv_drive_state dst;
  lv_drive_output out;
  lv_drive_car_motion mo;
  gk_energy en;
  drive_eval(c, t, y, &dst, &out, &mo);
  gk_mech_accel(&c->mech, y, y + nd, out.torque, c->qdd, &en);
  const double *q = y, *qd = y + nd;
  r->t[k] = t;
  r->car_rope[k] = c->mech.l0[0] - q[0];
  r->counterweight_rope[k] = c->mech.l0[1] + q[0];
  r->v_ref[k] = mo.speed;
  r->a_ref[k] = mo.accel;
  r->v_car[k] = en.v_car;
  r->v_cw[k] = en.v_cw;
  r->a_car[k] = en.a_car;
  r->a_cw[k] = en.a_cw;
  r->a_sheave[k] = c->qdd[0];
  r->torque[k] = out.torque;
  r->torque_ripple[k] = out.torque_ripple;
  r->i_d[k] = c->st.i_d;
  r->i_q[k] = c->st.i_q;
  lv_drive_dq_to_abc(c->par.pole_pairs * q[0] / rad, c->st.i_d, c->st.i_q, &r->i_a[k],
                     &r->i_b[k], &r->i_c[k]);
  r->omega_m[k] = qd[0] / rad;
  lv_travel_energy_record(r, k, en.kinetic, en.gravity, en.strain, y[c->ny - 2], y[c->ny - 1], et);
}

static void set_atol(const sim_ctx *c, double rtol, const double *y0, double torque_scale,
                     double *atol) {
  const size_t nd = c->nd;
  double x = 1e-6;
  for (size_t i = 1; i < nd; i++) x = fmax(x, fabs(y0[i]));
  const double v = x * 2.0 * M_PI * 50.0;
  const double kt = c->par.torque_constant > 0 ? c->par.torque_constant : 1.0;
  const double cur = fmax(torque_scale, 1.0) / kt;
  /* rho is a displacement of metres but its vibration is of the size of the
   * static stretch, hence the same scale; a_k likewise (modal amplitudes of
   * mass-normalised shapes, m sqrt(kg)) */
  for (size_t i = 0; i < nd; i++) {
    atol[i] = rtol * x;
    atol[nd + i] = rtol * v;
  }
  double *ad = atol + 2 * nd;
  ad[0] = ad[1] = rtol * cur;
  if (c->ndrive == 5) {
    ad[2] = rtol * fmax(torque_scale, 1.0);
    ad[3] = ad[4] = rtol * fmax(c->par.resistance * cur, 1.0);
  }
  atol[c->ny - 2] = atol[c->ny - 1] = rtol * 1.0;
}

/* The table range: the travel plus a margin for overshoot and vibration. */
static void table_range(const lv_installation *inst, double *lo, double *hi) {
  const double lt = inst->rope.length;
  const double d = inst->has_travel ? inst->travel.from_car_rope - inst->travel.to_car_rope : 0.0;
  const double margin = fmax(0.05 * fabs(d), 0.01 * lt);
  *lo = fmin(0.0, d) - margin;
  *hi = fmax(0.0, d) + margin;
  const double l0 = inst->has_travel ? inst->travel.from_car_rope : 0.5 * lt;
  /* keep both sides at least 0.5 % of the rope long */
  *hi = fmin(*hi, l0 - 0.005 * lt);
  *lo = fmax(*lo, l0 - 0.995 * lt);
}

/* AUTO: the LPM's rule for few unknowns (src/travel/simulate.c,
 * resolve_integrator): with a discrete controller the integration restarts
 * at every sample, where BDF begins again at order 1 and the one-step ERK
 * simply continues, its step then set by the sample period below the
 * stability cap; with continuous control BDF, whose error falls with rtol. */
static lv_travel_integrator resolve_integrator(const lv_installation *inst,
                                               const lv_galerkin_options *o) {
  if (o->integrator != LV_TRAVEL_INTEGRATOR_AUTO) return o->integrator;
  return inst->control.sample_rate > 0.0 ? LV_TRAVEL_INTEGRATOR_ERK : LV_TRAVEL_INTEGRATOR_BDF;
}

/* Fastest undamped mode for the ERK step cap: the highest tracked modal
 * frequency at the table's nodes (the travel plus its margin). The Ritz
 * basis {rigid body, elastic modes} is spanned by exact eigenvectors of the
 * 1:1 system at the current lengths, so at rest the linearised Galerkin
 * system has exactly these frequencies (Rayleigh-Ritz on an invariant
 * subspace); the moving rope shifts them by terms of order v / c_wave
 * (below 1 % here) and the drive acts on the low rigid-body mode, both
 * well inside the factor 2 margin of trv_erk_step_cap. Between nodes the
 * frequencies are smooth and monotone on the table's scale, so the node
 * maximum is the maximum to the table's tolerance. */
static double max_mode_omega(const lv_galerkin_table *tab) {
  const gk_layout *L = gk_table_layout(tab);
  const double *x;
  const size_t nodes = gk_table_nodes(tab, &x);
  double *val = malloc(2 * L->len * sizeof *val), w = 0.0;
  if (!val) return -1.0;
  for (size_t i = 0; i < nodes; i++) {
    if (gk_table_eval(tab, x[i], val, val + L->len) != 0) continue;
    for (size_t k = 0; k < L->m; k++) w = fmax(w, fabs(val[gk_w(L) + k]));
  }
  free(val);
  return w;
}

lv_status lv_galerkin_simulate(const lv_installation *inst, const lv_galerkin_options *opt_in,
                               lv_travel_result *res, lv_error *err) {
  if (!res) return lv_error_set(err, LV_ERR_INPUT, "galerkin: no result");
  memset(res, 0, sizeof *res);
  if (!inst) return lv_error_set(err, LV_ERR_INPUT, "galerkin: no installation");
  lv_galerkin_options opt = opt_in ? *opt_in : lv_galerkin_options_default();
  if (!(opt.rate > 0.0) || !isfinite(opt.rate) || opt.rate > 1e7)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "rate", "%g Hz must be in (0, 1e7]", opt.rate);
  if (!(opt.rtol >= 1e-13 && opt.rtol <= 1e-2))
    return lv_error_set(err, LV_ERR_INPUT, "galerkin: rtol %g must be in [1e-13, 1e-2]", opt.rtol);
  if (opt.max_order < 0 || opt.max_order > 5)
    return lv_error_set(err, LV_ERR_INPUT, "galerkin: BDF order %d must be in 0..5",
                        opt.max_order);
  if (opt.integrator != LV_TRAVEL_INTEGRATOR_AUTO && opt.integrator != LV_TRAVEL_INTEGRATOR_BDF &&
      opt.integrator != LV_TRAVEL_INTEGRATOR_ERK)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "integrator",
                       "'%s' is not available for the DPM model (auto, bdf or erk; the "
                       "structured kinds need the LPM's structured preconditioner)",
                       lv_travel_integrator_name(opt.integrator));
  if (!inst->has_travel)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "travel", "the simulation needs a travel block");
  const double lt = inst->rope.length, l0 = inst->travel.from_car_rope;
  if (!(l0 > 0.0 && l0 < lt) || !(inst->travel.to_car_rope > 0.0 && inst->travel.to_car_rope < lt))
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "travel",
                       "from_car_rope %g m and to_car_rope %g m must be in (0, %g) m", l0,
                       inst->travel.to_car_rope, lt);
  sim_ctx c;
  memset(&c, 0, sizeof c);
  double lo, hi;
  table_range(inst, &lo, &hi);
  lv_galerkin_table *tab = NULL;
  lv_status st = lv_galerkin_table_build(inst, opt.modes, l0, lo, hi, opt.table_tol, &tab, err);
  if (st != LV_OK) return st;
  if ((st = gk_mech_init(&c.mech, inst, tab, l0, opt.modal_damping, err)) != LV_OK) {
    lv_galerkin_table_free(tab);
    return st;
  }
  const double rad = inst->sheave.radius;
  const double j_total = inst->sheave.inertia +
                         rad * rad * (inst->car.mass + inst->counterweight.mass +
                                      inst->rope.linear_density * inst->rope.length);
  double *y0 = NULL;
  if ((st = lv_drive_params_from_installation(inst, j_total, &c.par, err)) != LV_OK ||
      (st = lv_drive_profile_from_installation(inst, &c.prof, err)) != LV_OK)
    goto done;
  if (!opt.ripple) {
    c.par.n_ripple = 0;
    c.par.ripple_signal = NULL;
  }
  c.spc = lv_drive_shaft_per_car(&c.par);
  c.nd = c.mech.nd;
  c.drive = (trv_drive_link){&c.par, &c.prof, &c.st, c.nd, c.spc, c.mech.radius};
  c.ndrive = lv_drive_ode_size(&c.par);
  c.ny = 2 * c.nd + c.ndrive + 2;
  res->profile = c.prof;
  res->masses = -opt.modes;
  res->rate = opt.rate;
  const lv_travel_integrator method = resolve_integrator(inst, &opt);
  res->integrator = method;
  const double t_total = opt.t_end > 0.0 ? opt.t_end : c.prof.total_time;
  trv_grid grid;
  if ((st = trv_output_grid("galerkin", t_total, opt.rate, &grid, err)) != LV_OK) goto done;
  if ((st = alloc_result(res, grid.n, opt.energy, err)) != LV_OK) goto done;
  y0 = calloc(2 * c.ny, sizeof *y0);
  if (!y0) {
    st = lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
    goto done;
  }
  double *atol = y0 + c.ny;
  double tau0 = 0.0;
  if (gk_mech_static(&c.mech, 0.0, y0, &tau0) != 0) {
    st = lv_error_set(err, LV_ERR_NUMERIC, "galerkin: no static equilibrium");
    goto done;
  }
  res->summary.torque_static_start = tau0;
  lv_drive_state_steady(&c.par, tau0, 0.0, &c.st);
  lv_drive_state_to_array(&c.par, &c.st, y0 + 2 * c.nd);
  set_atol(&c, opt.rtol, y0, fmax(fabs(tau0), 1.0), atol);
  double h_max = LV_TRAVEL_MAX_STEP;
  if (method == LV_TRAVEL_INTEGRATOR_ERK) {
    const double w_max = max_mode_omega(tab);
    if (w_max < 0.0) {
      st = lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
      goto done;
    }
    h_max = trv_erk_step_cap(w_max, &c.par);
  }
  /* BDF5 by default: the few modes keep the system small and its highest
   * frequency moderate, so the accuracy of the high order pays (measured in
   * docs/model-travel-dpm.md; --bdf-order 2 is the A-stable alternative).
   * No structured preconditioner: the kinds that need one were rejected. */
  const trv_run run = {.model = {.name = "galerkin", .ny = c.ny, .rhs = rhs, .user = &c},
                       .kind = (int)method,
                       .max_order = opt.max_order > 0 ? opt.max_order : 5,
                       .h_max = h_max,
                       .rtol = opt.rtol,
                       .y0 = y0,
                       .atol = atol,
                       .grid = grid,
                       .drive = c.drive,
                       .record = record};
  st = trv_run_integrate(&run, res, err);
done:
  free(y0);
  gk_mech_free(&c.mech);
  lv_galerkin_table_free(tab);
  return st;
}

lv_status lv_galerkin_static(const lv_installation *inst, int modes, double *torque,
                             double *amp, lv_error *err) {
  if (!inst->has_travel)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "travel", "needs a travel block");
  double lo, hi;
  table_range(inst, &lo, &hi);
  lv_galerkin_table *tab = NULL;
  lv_status st = lv_galerkin_table_build(inst, modes, inst->travel.from_car_rope, lo, hi, 1e-6,
                                         &tab, err);
  if (st != LV_OK) return st;
  gk_mech mc;
  st = gk_mech_init(&mc, inst, tab, inst->travel.from_car_rope, true, err);
  double q[LV_GALERKIN_MAX_MODES];
  if (st == LV_OK && gk_mech_static(&mc, 0.0, q, torque) != 0)
    st = lv_error_set(err, LV_ERR_NUMERIC, "galerkin: no static equilibrium");
  if (st == LV_OK && amp)
    for (int k = 1; k < modes; k++) amp[k - 1] = q[k];
  gk_mech_free(&mc);
  lv_galerkin_table_free(tab);
  return st;
}
