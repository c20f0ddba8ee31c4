/* Time integrators of the travel simulations behind one small interface
 * (driver.h), for any ODE given by its right-hand side (trv_ode): CVODE
 * BDF with the dense direct Newton solver (the original method), with GMRES
 * or modified Newton on a model's structured preconditioner (the LPM's,
 * precond.c), and ARKODE's explicit Runge-Kutta (ERKStep) for small
 * models. Choice and measurements: docs/model-travel.md, "Time
 * integration": restarts at controller samples, what each method keeps
 * across them). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <sundials/sundials_config.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "core/nvector_fast.h"
#include "driver.h"

/* Explicit method: the 6-stage 4(3) ERK of Kennedy and Carpenter's
 * ARK4(3)6L. Higher-order pairs (Verner 6(5), Fehlberg 7(8)) are unstable
 * near the imaginary axis, where the undamped rope modes sit, and take 2-7
 * times more steps (docs/model-travel.md has the measurements). */
#define ERK_TABLE ARKODE_ARK436L2SA_ERK_6_3_4
/* Degree of ARKODE's Hermite dense output: 3 uses only the step's end
 * values and slopes (degrees 4 and 5 cost 1 and 2 extra right-hand sides
 * per output sample). */
#define ERK_INTERP_DEGREE 3
/* One-step implicit method: an L-stable, stiffly accurate ESDIRK (the
 * implicit table of Kennedy and Carpenter's ARK4(3)6L, 5 implicit stages),
 * which damps the unresolved rope modes instead of ringing and, being
 * one-step, restarts at a controller sample without dropping to order 1. */
#define DIRK_TABLE ARKODE_ARK324L2SA_DIRK_4_2_3
/* Krylov dimension of GMRES: with the structured preconditioner a linear
 * solve takes a few iterations; more is a sign of a stale preconditioner,
 * which CVODE then refreshes. */
#define GMRES_MAXL 10

/* Stability limits of the explicit method: the largest y such that
 * |R(i y')| <= 1 for all 0 <= y' <= y (undamped oscillations), and the same
 * on the negative real axis (the current loop), from the Butcher table:
 * R(z) = 1 + z b.k, k_i = 1 + z sum_{j<i} a_ij k_j. */
void trv_erk_stability(double *imag_limit, double *real_limit) {
  ARKodeButcherTable B = ARKodeButcherTable_LoadERK(ERK_TABLE);
  *imag_limit = *real_limit = 0.0;
  if (!B) return;
  const int s = B->stages;
  for (int axis = 0; axis < 2; axis++) {
    double lim = 0.0;
    for (double x = 1e-3; x < 10.0; x += 1e-3) {
      const double complex z = axis == 0 ? CMPLX(0.0, x) : CMPLX(-x, 0.0);
      double complex k[16], r = 1.0;
      for (int i = 0; i < s && i < 16; i++) {
        k[i] = 1.0;
        for (int j = 0; j < i; j++) k[i] += z * B->A[i][j] * k[j];
        r += z * B->b[i] * k[i];
      }
      if (cabs(r) > 1.0 + 1e-12) break;
      lim = x;
    }
    if (axis == 0)
      *imag_limit = lim;
    else
      *real_limit = lim;
  }
  ARKodeButcherTable_Free(B);
}

const char *trv_integ_method(int kind) {
  switch (kind) {
  case LV_TRAVEL_INTEGRATOR_BDF: return "CVODE BDF, dense Newton";
  case LV_TRAVEL_INTEGRATOR_BDF_GMRES:
    return "CVODE BDF, GMRES Newton with the structured O(N) preconditioner";
  case LV_TRAVEL_INTEGRATOR_BDF_STRUCT:
    return "CVODE BDF, modified Newton with the structured O(N) Newton matrix";
  case LV_TRAVEL_INTEGRATOR_ERK: return "ARKODE ERK, ARK4(3)6L explicit table, Hermite dense output";
  case LV_TRAVEL_INTEGRATOR_DIRK_STRUCT:
    return "ARKODE ESDIRK, ARK4(3)6L implicit table, modified Newton with the structured O(N) "
           "Newton matrix";
  case LV_TRAVEL_INTEGRATOR_DIRK: return "ARKODE ESDIRK, ARK4(3)6L implicit table, dense Newton";
  default: return "unknown";
  }
}

const char *trv_integ_flag_name(const trv_integ *ig, int flag) {
  if (ig->kind == LV_TRAVEL_INTEGRATOR_ERK || ig->kind == LV_TRAVEL_INTEGRATOR_DIRK_STRUCT ||
      ig->kind == LV_TRAVEL_INTEGRATOR_DIRK)
    return "ARKODE error";
  return CVodeGetReturnFlagName(flag);
}

/* The Hermite data at the start of a step sequence: y and f(t, y) there. */
static int hermite_start(trv_integ *ig, double t) {
  const size_t ny = ig->ode.ny;
  memcpy(ig->hy1, N_VGetArrayPointer(ig->y), ny * sizeof *ig->hy1);
  ig->ht1 = t;
  N_Vector f = ig->ydout; /* scratch */
  if (ig->ode.rhs(t, ig->y, f, ig->ode.user) != 0) return -1;
  memcpy(ig->hf1, N_VGetArrayPointer(f), ny * sizeof *ig->hf1);
  return 0;
}

/* After a step to t: shift, then the new end value and slope (ARKODE's
 * Hermite derivative at the step end is f(t1, y1) exactly). */
static int hermite_push(trv_integ *ig, double t) {
  double *p = ig->hy0, *q = ig->hf0;
  ig->hy0 = ig->hy1;
  ig->hf0 = ig->hf1;
  ig->hy1 = p;
  ig->hf1 = q;
  ig->ht0 = ig->ht1;
  ig->ht1 = t;
  const size_t ny = ig->ode.ny;
  memcpy(ig->hy1, N_VGetArrayPointer(ig->y), ny * sizeof *ig->hy1);
  const int ok = ig->kind == LV_TRAVEL_INTEGRATOR_ERK
                     ? ERKStepGetDky(ig->mem, t, 1, ig->ydout) == ARK_SUCCESS
                     : ARKStepGetDky(ig->mem, t, 1, ig->ydout) == ARK_SUCCESS;
  if (!ok) return -1;
  memcpy(ig->hf1, N_VGetArrayPointer(ig->ydout), ny * sizeof *ig->hf1);
  return 0;
}

/* Cubic Hermite value and derivative at t in [t0, t1]. */
static void hermite_eval(const trv_integ *ig, double t, double *y, double *yd) {
  const size_t ny = ig->ode.ny;
  const double h = ig->ht1 - ig->ht0;
  if (!(h > 0.0)) {
    memcpy(y, ig->hy1, ny * sizeof *y);
    memcpy(yd, ig->hf1, ny * sizeof *yd);
    return;
  }
  const double s = (t - ig->ht0) / h, s2 = s * s, s3 = s2 * s;
  const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0, h10 = (s3 - 2.0 * s2 + s) * h;
  const double h01 = -2.0 * s3 + 3.0 * s2, h11 = (s3 - s2) * h;
  const double d00 = (6.0 * s2 - 6.0 * s) / h, d10 = 3.0 * s2 - 4.0 * s + 1.0;
  const double d01 = -d00, d11 = 3.0 * s2 - 2.0 * s;
  const double *y0 = ig->hy0, *f0 = ig->hf0, *y1 = ig->hy1, *f1 = ig->hf1;
  for (size_t i = 0; i < ny; i++) {
    y[i] = h00 * y0[i] + h10 * f0[i] + h01 * y1[i] + h11 * f1[i];
    yd[i] = d00 * y0[i] + d10 * f0[i] + d01 * y1[i] + d11 * f1[i];
  }
}

/* Modified Newton with the structured preconditioner as the Newton matrix
 * itself (LV_TRAVEL_INTEGRATOR_BDF_STRUCT): a linear solver whose set-up and
 * solve are the preconditioner's (CVODE hands it its own wrappers, which
 * pass y, f and gamma). It declares itself "iterative" because CVODE never
 * calls the set-up of a matrix-embedded solver; it ignores the Jacobian-
 * vector product and the tolerance: one structured solve is its answer, and
 * an inexact Newton matrix only slows the Newton convergence, which CVODE
 * monitors (and then refreshes the set-up or cuts the step). */
typedef struct {
  void *pdata;
  SUNPSetupFn pset;
  SUNPSolveFn psol;
} pn_content;
static SUNLinearSolver_Type pn_type(SUNLinearSolver S) {
  (void)S;
  return SUNLINEARSOLVER_ITERATIVE;
}
static int pn_setatimes(SUNLinearSolver S, void *adata, SUNATimesFn atimes) {
  (void)S;
  (void)adata;
  (void)atimes;
  return SUNLS_SUCCESS;
}
static int pn_setprec(SUNLinearSolver S, void *pdata, SUNPSetupFn pset, SUNPSolveFn psol) {
  pn_content *c = S->content;
  c->pdata = pdata;
  c->pset = pset;
  c->psol = psol;
  return SUNLS_SUCCESS;
}
static int pn_setup(SUNLinearSolver S, SUNMatrix A) {
  (void)A;
  pn_content *c = S->content;
  return c->pset ? c->pset(c->pdata) : SUNLS_SUCCESS;
}
static int pn_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, double tol) {
  (void)A;
  pn_content *c = S->content;
  return c->psol(c->pdata, b, x, tol, SUN_PREC_LEFT);
}
static int pn_free(SUNLinearSolver S) {
  if (!S) return 0;
  free(S->content);
  S->content = NULL;
  SUNLinSolFreeEmpty(S);
  return 0;
}
static SUNLinearSolver pn_create(SUNContext sctx) {
  SUNLinearSolver S = SUNLinSolNewEmpty(sctx);
  if (!S) return NULL;
  S->content = calloc(1, sizeof(pn_content));
  if (!S->content) {
    SUNLinSolFreeEmpty(S);
    return NULL;
  }
  S->ops->gettype = pn_type;
  S->ops->setpreconditioner = pn_setprec;
  S->ops->setatimes = pn_setatimes;
  S->ops->setup = pn_setup;
  S->ops->solve = pn_solve;
  S->ops->free = pn_free;
  return S;
}

static bool uses_prec(int kind) {
  return kind == LV_TRAVEL_INTEGRATOR_BDF_GMRES || kind == LV_TRAVEL_INTEGRATOR_BDF_STRUCT ||
         kind == LV_TRAVEL_INTEGRATOR_DIRK_STRUCT;
}
static bool is_dirk(int kind) {
  return kind == LV_TRAVEL_INTEGRATOR_DIRK_STRUCT || kind == LV_TRAVEL_INTEGRATOR_DIRK;
}
static bool is_cvode(int kind) {
  return kind == LV_TRAVEL_INTEGRATOR_BDF || (uses_prec(kind) && !is_dirk(kind));
}
/* The one-step methods keep their own Hermite data for the dense output. */
static bool is_onestep(int kind) { return kind == LV_TRAVEL_INTEGRATOR_ERK || is_dirk(kind); }

/* The integrator's own callbacks in front of the ODE's: the right-hand side
 * and the preconditioner get the ODE's user data; the set-up may keep the
 * structured Newton matrix across a restart (below). */
static int integ_rhs(double t, N_Vector y, N_Vector yd, void *user) {
  trv_integ *ig = user;
  return ig->ode.rhs(t, y, yd, ig->ode.user);
}
/* A restart at a controller sample changes the drive's held outputs, which
 * enter only the right-hand side of the currents; the mechanics and the
 * drive's Jacobian (shaft speed, currents) are continuous there. CVODE
 * after CVodeReInit (its step count is 0) asks for a fresh Newton-matrix
 * set-up (jok false); the first such request after a restart therefore
 * keeps the last set-up unless it is older than
 * SETUP_MAX_AGE steps (SUNDIALS' own Jacobian age limit, CVLS_MSBJ and
 * ARKLS_MSBJ, is 51 steps). A Newton convergence failure asks again with
 * jok false, and then the matrix is rebuilt. */
#define SETUP_MAX_AGE 51
static int integ_psetup(double t, N_Vector y, N_Vector fy, sunbooleantype jok,
                        sunbooleantype *jcur, double gamma, void *user) {
  trv_integ *ig = user;
  if (!jok && ig->setup_keep && ig->steps - ig->setup_step < SETUP_MAX_AGE) jok = SUNTRUE;
  ig->setup_keep = false;
  const int ret = ig->ode.prec_setup(t, y, fy, jok, jcur, gamma, ig->ode.user);
  if (ret == 0 && *jcur) {
    ig->setup_step = ig->steps;
    ig->n_setups++;
  }
  return ret;
}
static int integ_psolve(double t, N_Vector y, N_Vector fy, N_Vector r, N_Vector z, double gamma,
                        double delta, int lr, void *user) {
  trv_integ *ig = user;
  return ig->ode.prec_solve(t, y, fy, r, z, gamma, delta, lr, ig->ode.user);
}

/* Dense Newton: the ny x ny matrix (ARKODE's or CVODE's difference-quotient
 * Jacobian goes into it) and its LAPACK LU solver; NULL when out of memory. */
static SUNLinearSolver dense_newton(trv_integ *ig, sunindextype ny) {
  ig->A = SUNDenseMatrix(ny, ny, ig->sctx);
  return ig->A ? trv_lapack_dense(ig->A, ig->sctx) : NULL;
}

lv_status trv_integ_create(trv_integ *ig, int kind, int max_order, double h_max,
                           const trv_ode *ode, const double *y0, double t0, double rtol,
                           const double *atol, lv_error *err) {
  memset(ig, 0, sizeof *ig);
  ig->kind = kind;
  ig->ode = *ode;
  ig->max_order = max_order;
  const char *name = ode->name;
  const size_t nys = ode->ny;
  const sunindextype ny = (sunindextype)nys;
  if (uses_prec(kind) && !(ode->prec_create && ode->prec_setup && ode->prec_solve))
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "integrator",
                       "%s needs a structured preconditioner, which the %s model does not have; "
                       "use bdf or erk",
                       kind == LV_TRAVEL_INTEGRATOR_BDF_GMRES ? "bdf-gmres"
                       : is_dirk(kind)                        ? "dirk-structured"
                                                              : "bdf-structured",
                       name);
  if (SUNContext_Create(NULL, &ig->sctx) != 0)
    return lv_error_set(err, LV_ERR_NOMEM, "%s: SUNDIALS context", name);
  ig->y = N_VNew_Serial(ny, ig->sctx);
  if (!ig->y) return lv_error_set(err, LV_ERR_NOMEM, "%s: SUNDIALS vectors", name);
  /* fused vector operations (one pass for a linear combination instead of
   * a chain of pairwise sums); the integrators' vectors are clones of y, and
   * so are the dense output's (CVodeGetDky's linear combination of the
   * Nordsieck history: without them a chain of N_VScale and N_VLinearSum of
   * Debian's unoptimised serial vectors, 10 % of the lab DPM n = 5 run) */
  N_VEnableFusedOps_Serial(ig->y, SUNTRUE);
  lv_nvec_use_fast_kernels(ig->y);
  ig->yout = N_VClone(ig->y);
  ig->ydout = N_VClone(ig->y);
  ig->atol = N_VClone(ig->y);
  if (!ig->yout || !ig->ydout || !ig->atol)
    return lv_error_set(err, LV_ERR_NOMEM, "%s: SUNDIALS vectors", name);
  memcpy(N_VGetArrayPointer(ig->y), y0, nys * sizeof *y0);
  memcpy(N_VGetArrayPointer(ig->atol), atol, nys * sizeof *atol);
  int ok = 1;
  if (is_cvode(kind)) {
    ig->mem = CVodeCreate(CV_BDF, ig->sctx);
    if (!ig->mem) return lv_error_set(err, LV_ERR_NOMEM, "%s: CVODE allocation", name);
    if (uses_prec(kind)) {
      if (ode->prec_create(ode->user) != 0)
        return lv_error_set(err, LV_ERR_NOMEM, "%s: preconditioner", name);
      ig->prec_made = true;
    }
    if (kind == LV_TRAVEL_INTEGRATOR_BDF_GMRES) {
      ig->LS = SUNLinSol_SPGMR(ig->y, SUN_PREC_LEFT, GMRES_MAXL, ig->sctx);
    } else if (kind == LV_TRAVEL_INTEGRATOR_BDF_STRUCT) {
      ig->LS = pn_create(ig->sctx);
    } else {
      ig->LS = dense_newton(ig, ny);
    }
    ok = ig->LS && CVodeInit(ig->mem, integ_rhs, t0, ig->y) == CV_SUCCESS &&
         CVodeSVtolerances(ig->mem, rtol, ig->atol) == CV_SUCCESS &&
         CVodeSetUserData(ig->mem, ig) == CV_SUCCESS &&
         CVodeSetLinearSolver(ig->mem, ig->LS, ig->A) == CV_SUCCESS &&
         CVodeSetMaxNumSteps(ig->mem, 100000000L) == CV_SUCCESS &&
         CVodeSetMaxStep(ig->mem, LV_TRAVEL_MAX_STEP) == CV_SUCCESS &&
         CVodeSetMaxOrd(ig->mem, max_order) == CV_SUCCESS &&
         (!uses_prec(kind) ||
          CVodeSetPreconditioner(ig->mem, integ_psetup, integ_psolve) == CV_SUCCESS);
  } else if (is_dirk(kind)) {
    ig->mem = ARKStepCreate(NULL, integ_rhs, t0, ig->y, ig->sctx);
    if (!ig->mem) return lv_error_set(err, LV_ERR_NOMEM, "%s: ARKODE allocation", name);
    if (uses_prec(kind)) {
      if (ode->prec_create(ode->user) != 0)
        return lv_error_set(err, LV_ERR_NOMEM, "%s: preconditioner", name);
      ig->prec_made = true;
      ig->LS = pn_create(ig->sctx);
    } else {
      /* dense Newton with ARKODE's difference-quotient Jacobian, as CVODE's */
      ig->LS = dense_newton(ig, ny);
      /* stage predictor from the last step's interpolant instead of the trivial
       * one: 4.3 instead of 12 Newton iterations per step on the DPM (lab n = 5),
       * convergence failures 1 instead of ~9 k (docs/model-travel-dpm.md section 8) */
      ARKStepSetPredictorMethod(ig->mem, 1);
    }
    ok = ig->LS && ARKStepSVtolerances(ig->mem, rtol, ig->atol) == ARK_SUCCESS &&
         ARKStepSetUserData(ig->mem, ig) == ARK_SUCCESS &&
         ARKStepSetTableNum(ig->mem, DIRK_TABLE, ARKODE_ERK_NONE) == ARK_SUCCESS &&
         ARKStepSetLinearSolver(ig->mem, ig->LS, ig->A) == ARK_SUCCESS &&
         (!uses_prec(kind) ||
          ARKStepSetPreconditioner(ig->mem, integ_psetup, integ_psolve) == ARK_SUCCESS) &&
         ARKStepSetInterpolantType(ig->mem, ARK_INTERP_HERMITE) == ARK_SUCCESS &&
         ARKStepSetInterpolantDegree(ig->mem, ERK_INTERP_DEGREE) == ARK_SUCCESS &&
         ARKStepSetMaxNumSteps(ig->mem, 100000000L) == ARK_SUCCESS &&
         ARKStepSetMaxStep(ig->mem, LV_TRAVEL_MAX_STEP) == ARK_SUCCESS &&
         /* a stage's derivative from its Newton solution, f = (z - data) /
          * (h gamma), instead of one more right-hand side per stage (3 of
          * 9 per step; the energy balance then closes to 1e-8 instead of
          * 1e-11 on the high-rise lift, docs/model-travel.md section 9) */
         ARKStepSetDeduceImplicitRhs(ig->mem, SUNTRUE) == ARK_SUCCESS;
  } else {
    ig->mem = ERKStepCreate(ode->rhs, t0, ig->y, ig->sctx);
    if (!ig->mem) return lv_error_set(err, LV_ERR_NOMEM, "%s: ARKODE allocation", name);
    ok = ERKStepSVtolerances(ig->mem, rtol, ig->atol) == ARK_SUCCESS &&
         ERKStepSetUserData(ig->mem, ode->user) == ARK_SUCCESS &&
         ERKStepSetTableNum(ig->mem, ERK_TABLE) == ARK_SUCCESS &&
         ERKStepSetInterpolantType(ig->mem, ARK_INTERP_HERMITE) == ARK_SUCCESS &&
         ERKStepSetInterpolantDegree(ig->mem, ERK_INTERP_DEGREE) == ARK_SUCCESS &&
         ERKStepSetMaxNumSteps(ig->mem, 100000000L) == ARK_SUCCESS &&
         ERKStepSetMaxStep(ig->mem, fmin(h_max, LV_TRAVEL_MAX_STEP)) == ARK_SUCCESS;
  }
  if (!ok) return lv_error_set(err, LV_ERR_NUMERIC, "%s: integrator set-up failed", name);
  if (is_onestep(kind)) {
    ig->hmem = malloc(4 * nys * sizeof *ig->hmem);
    if (!ig->hmem) return lv_error_set(err, LV_ERR_NOMEM, "%s: out of memory", name);
    ig->hy0 = ig->hmem;
    ig->hf0 = ig->hy0 + nys;
    ig->hy1 = ig->hf0 + nys;
    ig->hf1 = ig->hy1 + nys;
    if (hermite_start(ig, t0) != 0)
      return lv_error_set(err, LV_ERR_NUMERIC, "%s: right-hand side failed at the start", name);
  }
  return LV_OK;
}

/* The first step after a CVODE restart: the step the error control
 * proposed last (not the last step taken, which the stop shortened),
 * divided evenly into the interval to the next stop so that no sliver step
 * remains. */
static double first_step(const trv_integ *ig, double t, double t_stop) {
  const double span = t_stop - t, h = ig->h_next;
  if (!(h > 0.0) || !(span > 0.0)) return 0.0;
  if (h >= span) return span;
  return span / ceil(span / h);
}

int trv_integ_step(trv_integ *ig, double t_stop, double *t, int *at_stop) {
  double tret = *t;
  int flag;
  *at_stop = 0;
  if (ig->h0_pending) {
    ig->h0_pending = false;
    const double h0 = first_step(ig, *t, t_stop);
    if (h0 > 0.0) CVodeSetInitStep(ig->mem, h0);
  }
  ig->steps++;
  if (is_cvode(ig->kind)) {
    CVodeSetStopTime(ig->mem, t_stop);
    flag = CVode(ig->mem, t_stop, ig->y, &tret, CV_ONE_STEP);
    if (flag < 0) return flag;
    if (flag == CV_TSTOP_RETURN) *at_stop = 1;
    CVodeGetLastStep(ig->mem, &ig->h_last);
    CVodeGetCurrentStep(ig->mem, &ig->h_next);
  } else if (is_dirk(ig->kind)) {
    ARKStepSetStopTime(ig->mem, t_stop);
    flag = ARKStepEvolve(ig->mem, t_stop, ig->y, &tret, ARK_ONE_STEP);
    if (flag < 0) return flag;
    if (flag == ARK_TSTOP_RETURN) *at_stop = 1;
    ARKStepGetLastStep(ig->mem, &ig->h_last);
    ARKStepGetCurrentStep(ig->mem, &ig->h_next);
    if (hermite_push(ig, *at_stop ? t_stop : tret) != 0) return -1;
  } else {
    ERKStepSetStopTime(ig->mem, t_stop);
    flag = ERKStepEvolve(ig->mem, t_stop, ig->y, &tret, ARK_ONE_STEP);
    if (flag < 0) return flag;
    if (flag == ARK_TSTOP_RETURN) *at_stop = 1;
    ERKStepGetLastStep(ig->mem, &ig->h_last);
    if (hermite_push(ig, *at_stop ? t_stop : tret) != 0) return -1;
  }
  *t = *at_stop ? t_stop : tret;
  return 0;
}

int trv_integ_dky(trv_integ *ig, double t, int k) {
  if (is_onestep(ig->kind)) {
    /* value and derivative together: k = 1 after k = 0 at the same t is free */
    if (k == 0 || t != ig->dky_t) {
      hermite_eval(ig, t, N_VGetArrayPointer(ig->yout), N_VGetArrayPointer(ig->ydout));
      ig->dky_t = t;
    }
    return 0;
  }
  N_Vector out = k ? ig->ydout : ig->yout;
  if (is_cvode(ig->kind)) return CVodeGetDky(ig->mem, t, k, out) == CV_SUCCESS ? 0 : -1;
  return ERKStepGetDky(ig->mem, t, k, out) == ARK_SUCCESS ? 0 : -1;
}

/* The slope of the Hermite data at t after the input jump: the ODE's jump
 * function updates the components the held outputs change; without it the
 * whole right-hand side. */
static int hermite_jump(trv_integ *ig, double t) {
  if (!ig->ode.jump) return hermite_start(ig, t);
  memcpy(ig->hy1, N_VGetArrayPointer(ig->y), ig->ode.ny * sizeof *ig->hy1);
  ig->ht1 = t;
  return ig->ode.jump(t, ig->hy1, ig->hf1, ig->ode.user);
}

int trv_integ_restart(trv_integ *ig, double t) {
  ig->n_restarts++;
  if (is_cvode(ig->kind)) {
    /* CVODE begins again at order 1; its first step from the error
     * control's last proposal (first_step), its Newton matrix kept */
    ig->setup_keep = true;
    ig->h0_pending = true;
    return CVodeReInit(ig->mem, t, ig->y) == CV_SUCCESS ? 0 : -1;
  }
  if (is_dirk(ig->kind)) {
    /* No reset: the state is continuous, only the right-hand side of the
     * currents jumps, and a one-step method whose step begins at the jump
     * sees nothing of the old one: ARKStep evaluates every stage afresh
     * (the first, explicit stage of the ESDIRK included: it does not reuse
     * the last step's derivative), its error controller and step size
     * carry on, and the Newton matrix stays. Only the dense output's slope
     * at t is the left one: hermite_jump. Measured against the reset
     * (ARKStepReset, which also re-evaluates f, clears the step history
     * and asks for a new Newton set-up): the same samples to 1e-8 of the
     * amplitude, each 3.5e-7 from a tight reference (docs/model-travel.md section 9).
     * That the first stage is evaluated afresh is ARKODE 6's behaviour (the
     * Debian version, 6.4.1); later versions may carry a stiffly accurate
     * method's last stage over, so there the reset stays, with the first
     * step from the error control and the Newton matrix kept. */
#if SUNDIALS_VERSION_MAJOR == 6
    return hermite_jump(ig, t);
#else
    if (ig->h_next > 0.0) ARKStepSetInitStep(ig->mem, ig->h_next);
    ig->setup_keep = true;
    if (ARKStepReset(ig->mem, t, ig->y) != ARK_SUCCESS) return -1;
    return hermite_jump(ig, t);
#endif
  }
  if (ig->h_last > 0.0) ERKStepSetInitStep(ig->mem, ig->h_last);
  /* the ERK's first stage is the stored derivative at the step start: a
   * re-initialisation evaluates it afresh */
  if (ERKStepReInit(ig->mem, ig->ode.rhs, t, ig->y) != ARK_SUCCESS) return -1;
  return hermite_jump(ig, t);
}

/* The counters of both packages restart at every re-initialisation: add
 * them up. */
void trv_integ_stats(trv_integ *ig, lv_travel_summary *s) {
  long v = 0;
  double hl = 0.0;
  if (is_cvode(ig->kind)) {
    CVodeGetNumSteps(ig->mem, &v);
    s->steps += v;
    CVodeGetNumRhsEvals(ig->mem, &v);
    s->rhs_evals += v;
    CVodeGetNumLinRhsEvals(ig->mem, &v);
    s->rhs_evals += v;
    CVodeGetNumJacEvals(ig->mem, &v);
    s->jac_evals += v; /* the dense Newton's; 0 for the structured kinds (below) */
    CVodeGetNumNonlinSolvIters(ig->mem, &v);
    s->newton_iters += v;
    CVodeGetNumNonlinSolvConvFails(ig->mem, &v);
    s->newton_fails += v;
    CVodeGetNumErrTestFails(ig->mem, &v);
    s->error_test_fails += v;
    CVodeGetLastStep(ig->mem, &hl);
  } else if (is_dirk(ig->kind)) {
    long now[7] = {0}, fe = 0, fi = 0;
    ARKStepGetNumSteps(ig->mem, &now[0]);
    ARKStepGetNumRhsEvals(ig->mem, &fe, &fi);
    now[1] = fe + fi;
    ARKStepGetNumLinRhsEvals(ig->mem, &now[2]);
    if (uses_prec(ig->kind)) ARKStepGetNumPrecEvals(ig->mem, &now[3]);
    else ARKStepGetNumJacEvals(ig->mem, &now[3]);
    ARKStepGetNumNonlinSolvIters(ig->mem, &now[4]);
    ARKStepGetNumNonlinSolvConvFails(ig->mem, &now[5]);
    ARKStepGetNumErrTestFails(ig->mem, &now[6]);
    long d[7];
    for (int k = 0; k < 7; k++) {
      d[k] = now[k] - ig->dirk_seen[k];
      ig->dirk_seen[k] = now[k];
    }
    s->steps += d[0];
    s->rhs_evals += d[1] + d[2];
    /* structured: set-up calls, most of them keeping the matrix (the rebuilds
     * below); dense: the difference-quotient Jacobians */
    if (!uses_prec(ig->kind)) s->jac_evals += d[3];
    s->newton_iters += d[4];
    s->newton_fails += d[5];
    s->error_test_fails += d[6];
    ARKStepGetLastStep(ig->mem, &hl);
  } else {
    ERKStepGetNumSteps(ig->mem, &v);
    s->steps += v;
    ERKStepGetNumRhsEvals(ig->mem, &v);
    s->rhs_evals += v;
    ERKStepGetNumErrTestFails(ig->mem, &v);
    s->error_test_fails += v;
    ERKStepGetLastStep(ig->mem, &hl);
  }
  s->last_step = hl;
  /* structured kinds: the Newton-matrix set-ups that rebuilt it */
  s->jac_evals += ig->n_setups - ig->setups_seen;
  ig->setups_seen = ig->n_setups;
}

void trv_integ_free(trv_integ *ig) {
  if (ig->mem) {
    if (is_cvode(ig->kind))
      CVodeFree(&ig->mem);
    else if (is_dirk(ig->kind))
      ARKStepFree(&ig->mem);
    else
      ERKStepFree(&ig->mem);
  }
  if (ig->LS) SUNLinSolFree(ig->LS);
  if (ig->A) SUNMatDestroy(ig->A);
  if (ig->prec_made && ig->ode.prec_free) ig->ode.prec_free(ig->ode.user);
  N_Vector *v[4] = {&ig->y, &ig->yout, &ig->ydout, &ig->atol};
  for (int k = 0; k < 4; k++)
    if (*v[k]) N_VDestroy(*v[k]);
  if (ig->sctx) SUNContext_Free(&ig->sctx);
  free(ig->hmem);
  memset(ig, 0, sizeof *ig);
}
