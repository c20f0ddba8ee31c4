/* Travel simulation driver of the DPM Galerkin model: drive + Galerkin
 * mechanics integrated with CVODE (BDF, dense Newton), outputs sampled by
 * CVODE's dense output on a uniform grid, motor work and dissipated energy
 * integrated as two extra states (the same scheme as src/travel/simulate.c,
 * docs/model-travel.md section 9). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "core/nvector_fast.h"
#include "galerkin_internal.h"

typedef struct {
  gk_mech mech;
  lv_drive_params par;
  lv_drive_profile prof;
  lv_drive_state st;
  size_t nd, ndrive, ny;
  double spc;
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
  return o;
}

static void drive_eval(sim_ctx *c, double t, const double *y, lv_drive_state *dst,
                       lv_drive_output *out, lv_drive_car_motion *mo) {
  const double *q = y, *qd = y + c->nd;
  lv_drive_state_from_array(&c->par, y + 2 * c->nd, &c->st);
  lv_drive_profile_car(&c->prof, t, mo);
  lv_drive_input in = {0};
  in.t = t;
  in.theta_m = q[0] / c->mech.radius;
  in.omega_m = qd[0] / c->mech.radius;
  in.omega_ref = mo->speed * c->spc;
  lv_drive_derivatives(&c->par, &c->st, &in, dst, out);
}

static int rhs(sunrealtype t, N_Vector yv, N_Vector ydv, void *user) {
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

static void record(sim_ctx *c, double t, const double *y, lv_travel_result *r, size_t k,
                   lv_travel_energy_track *et) {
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

static void add_stats(void *mem, lv_travel_summary *s) {
  long v;
  CVodeGetNumSteps(mem, &v);
  s->steps += v;
  CVodeGetNumRhsEvals(mem, &v);
  s->rhs_evals += v;
  CVodeGetNumLinRhsEvals(mem, &v);
  s->rhs_evals += v;
  CVodeGetNumJacEvals(mem, &v);
  s->jac_evals += v;
  CVodeGetNumNonlinSolvIters(mem, &v);
  s->newton_iters += v;
  CVodeGetNumNonlinSolvConvFails(mem, &v);
  s->newton_fails += v;
  CVodeGetNumErrTestFails(mem, &v);
  s->error_test_fails += v;
  sunrealtype hl;
  CVodeGetLastStep(mem, &hl);
  s->last_step = hl;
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
  SUNContext sctx = NULL;
  void *mem = NULL;
  N_Vector y = NULL, yout = NULL, av = NULL;
  SUNMatrix A = NULL;
  SUNLinearSolver LS = NULL;
  if ((st = lv_drive_params_from_installation(inst, j_total, &c.par, err)) != LV_OK ||
      (st = lv_drive_profile_from_installation(inst, &c.prof, err)) != LV_OK)
    goto done;
  if (!opt.ripple) {
    c.par.n_ripple = 0;
    c.par.ripple_signal = NULL;
  }
  c.spc = lv_drive_shaft_per_car(&c.par);
  c.nd = c.mech.nd;
  c.ndrive = lv_drive_ode_size(&c.par);
  c.ny = 2 * c.nd + c.ndrive + 2;
  res->profile = c.prof;
  res->masses = -opt.modes;
  res->rate = opt.rate;
  const double t_total = opt.t_end > 0.0 ? opt.t_end : c.prof.total_time;
  const size_t n_out = (size_t)floor(t_total * opt.rate + 1e-9) + 1;
  if (n_out < 2 || n_out > (size_t)1 << 31) {
    st = lv_error_set(err, LV_ERR_INPUT, "galerkin: %g s at %g Hz gives %zu samples", t_total,
                      opt.rate, n_out);
    goto done;
  }
  const double t_end = (double)(n_out - 1) / opt.rate;
  if ((st = alloc_result(res, n_out, opt.energy, err)) != LV_OK) goto done;
  if (SUNContext_Create(NULL, &sctx) != 0) {
    st = lv_error_set(err, LV_ERR_NOMEM, "galerkin: SUNDIALS context");
    goto done;
  }
  y = N_VNew_Serial((sunindextype)c.ny, sctx);
  lv_nvec_use_fast_kernels(y); /* CVODE's vectors are clones of y */
  yout = N_VNew_Serial((sunindextype)c.ny, sctx);
  av = N_VNew_Serial((sunindextype)c.ny, sctx);
  mem = CVodeCreate(CV_BDF, sctx);
  if (!y || !yout || !av || !mem) {
    st = lv_error_set(err, LV_ERR_NOMEM, "galerkin: CVODE allocation");
    goto done;
  }
  double *y0 = N_VGetArrayPointer(y);
  memset(y0, 0, c.ny * sizeof *y0);
  double tau0 = 0.0;
  if (gk_mech_static(&c.mech, 0.0, y0, &tau0) != 0) {
    st = lv_error_set(err, LV_ERR_NUMERIC, "galerkin: no static equilibrium");
    goto done;
  }
  res->summary.torque_static_start = tau0;
  lv_drive_state_steady(&c.par, tau0, 0.0, &c.st);
  lv_drive_state_to_array(&c.par, &c.st, y0 + 2 * c.nd);
  set_atol(&c, opt.rtol, y0, fmax(fabs(tau0), 1.0), N_VGetArrayPointer(av));
  A = SUNDenseMatrix((sunindextype)c.ny, (sunindextype)c.ny, sctx);
  LS = SUNLinSol_Dense(y, A, sctx);
  if (!A || !LS || CVodeInit(mem, rhs, 0.0, y) != CV_SUCCESS ||
      CVodeSVtolerances(mem, opt.rtol, av) != CV_SUCCESS ||
      CVodeSetUserData(mem, &c) != CV_SUCCESS ||
      CVodeSetLinearSolver(mem, LS, A) != CV_SUCCESS ||
      CVodeSetMaxNumSteps(mem, 100000000L) != CV_SUCCESS) {
    st = lv_error_set(err, LV_ERR_NUMERIC, "galerkin: CVODE set-up failed");
    goto done;
  }
  const double ts = c.par.sample_period;
  size_t k_out = 0, k_samp = 0, k_seg = 0;
  lv_travel_energy_track et;
  memset(&et, 0, sizeof et);
  double t = 0.0;
  if (ts > 0.0) {
    lv_drive_input in = {0};
    lv_drive_sample(&c.par, &c.st, &in);
    lv_drive_state_to_array(&c.par, &c.st, y0 + 2 * c.nd);
    k_samp = 1;
  }
  CVodeSetMaxStep(mem, LV_TRAVEL_MAX_STEP);
  /* BDF5 by default: the few modes keep the system small and its highest
   * frequency moderate, so the accuracy of the high order pays (measured in
   * docs/model-travel-dpm.md; --bdf-order 2 is the A-stable alternative) */
  CVodeSetMaxOrd(mem, opt.max_order > 0 ? opt.max_order : 5);
  record(&c, 0.0, y0, res, k_out++, &et);
  for (;;) {
    while (k_seg < 8 && c.prof.t_seg[k_seg] <= t * (1.0 + 1e-14) + 1e-12) k_seg++;
    double t_stop = t_end;
    bool is_sample = false;
    if (k_seg < 8 && c.prof.t_seg[k_seg] < t_stop) t_stop = c.prof.t_seg[k_seg];
    if (ts > 0.0 && ts * (double)k_samp <= t_stop) {
      t_stop = ts * (double)k_samp;
      is_sample = true;
    }
    CVodeSetStopTime(mem, t_stop);
    int flag = CV_SUCCESS;
    while (flag != CV_TSTOP_RETURN) {
      double tret = t;
      flag = CVode(mem, t_stop, y, &tret, CV_ONE_STEP);
      if (flag < 0) {
        st = lv_error_set(err, LV_ERR_NUMERIC,
                          "galerkin: CVODE failed (flag %d: %s) at t = %.9g s", flag,
                          CVodeGetReturnFlagName(flag), tret);
        goto done;
      }
      if (flag == CV_TSTOP_RETURN) tret = t_stop;
      t = tret;
      while (k_out < n_out) {
        const double tk = (k_out + 1 == n_out) ? t_end : (double)k_out / opt.rate;
        if (tk > t) break;
        double *yo;
        if (flag == CV_TSTOP_RETURN && tk == t) {
          yo = N_VGetArrayPointer(y);
        } else {
          if (CVodeGetDky(mem, tk, 0, yout) != CV_SUCCESS) {
            st = lv_error_set(err, LV_ERR_NUMERIC, "galerkin: dense output failed at t = %g", tk);
            goto done;
          }
          yo = N_VGetArrayPointer(yout);
        }
        record(&c, tk, yo, res, k_out++, &et);
      }
    }
    if (k_out >= n_out || t >= t_end) break;
    double *yp = N_VGetArrayPointer(y);
    if (is_sample) {
      lv_drive_state dst;
      lv_drive_output out;
      lv_drive_car_motion mo;
      drive_eval(&c, t, yp, &dst, &out, &mo);
      lv_drive_input in = {0};
      in.t = t;
      in.theta_m = yp[0] / rad;
      in.omega_m = yp[c.nd] / rad;
      in.omega_ref = mo.speed * c.spc;
      lv_drive_sample(&c.par, &c.st, &in);
      lv_drive_state_to_array(&c.par, &c.st, yp + 2 * c.nd);
      k_samp++;
    }
    add_stats(mem, &res->summary);
    if (CVodeReInit(mem, t, y) != CV_SUCCESS) {
      st = lv_error_set(err, LV_ERR_NUMERIC, "galerkin: CVODE restart failed at t = %g", t);
      goto done;
    }
  }
  if (k_out < n_out) {
    st = lv_error_set(err, LV_ERR_NUMERIC, "galerkin: %zu of %zu samples written", k_out, n_out);
    goto done;
  }
  lv_travel_summarise(res, &et);
  add_stats(mem, &res->summary);
  res->summary.n_states = c.ny;
done:
  if (LS) SUNLinSolFree(LS);
  if (A) SUNMatDestroy(A);
  if (y) N_VDestroy(y);
  if (yout) N_VDestroy(yout);
  if (av) N_VDestroy(av);
  if (mem) CVodeFree(&mem);
  if (sctx) SUNContext_Free(&sctx);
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
