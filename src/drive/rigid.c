/* The drive closed around a rigid shaft, J dw/dt = tau - tau_L - c w,
 * integrated with CVODE. Used by the drive tests and benchmark, and as the
 * worked example of how the travel simulation drives the drive layer:
 * continuous controllers are ODE states; discrete ones are sampled with the
 * integrator stopped exactly at each sample instant and restarted after
 * (the held voltages make the right-hand side jump there). */
#include <math.h>
#include <stdlib.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "liftvib/drive.h"

typedef struct {
  const lv_drive_params *par;
  const lv_drive_rigid_load *load;
  lv_drive_reference_fn ref;
  void *ref_ctx;
  lv_drive_state st; /* holds and discrete integrators live here between samples */
} rigid_ctx;

/* y = [theta, omega, drive ODE states] */
static void unpack(rigid_ctx *c, double t, const double *y, lv_drive_input *in) {
  lv_drive_state_from_array(c->par, y + 2, &c->st);
  *in = (lv_drive_input){0};
  in->t = t;
  in->theta_m = y[0];
  in->omega_m = y[1];
  in->omega_ref = c->ref(t, c->ref_ctx);
}

static int rhs(sunrealtype t, N_Vector yv, N_Vector ydotv, void *user) {
  rigid_ctx *c = user;
  const double *y = N_VGetArrayPointer(yv);
  double *yd = N_VGetArrayPointer(ydotv);
  lv_drive_input in;
  lv_drive_state st_saved = c->st, d;
  lv_drive_output o;
  unpack(c, t, y, &in);
  lv_drive_derivatives(c->par, &c->st, &in, &d, &o);
  c->st = st_saved; /* the RHS must not change the held state */
  yd[0] = y[1];
  yd[1] = (o.torque - c->load->load_torque - c->load->viscous * y[1]) / c->load->inertia;
  lv_drive_state_to_array(c->par, &d, yd + 2);
  return isfinite(yd[1]) ? 0 : 1;
}

static void record(rigid_ctx *c, double t, const double *y, lv_drive_rigid_sample *s) {
  lv_drive_input in;
  lv_drive_state d;
  unpack(c, t, y, &in);
  lv_drive_derivatives(c->par, &c->st, &in, &d, &s->out);
  s->t = t;
  s->theta_m = y[0];
  s->omega_m = y[1];
  s->omega_ref = in.omega_ref;
  s->state = c->st;
}

lv_status lv_drive_rigid_run(const lv_drive_params *par, const lv_drive_rigid_load *load,
                             lv_drive_reference_fn ref, void *ref_ctx, const lv_drive_state *st0,
                             double omega0, double dt_out, size_t n_out, double rtol, double atol,
                             lv_drive_rigid_sample *out, lv_error *err) {
  if (!par || !load || !ref || !out || n_out == 0 || !(dt_out > 0.0) || !(load->inertia > 0.0) ||
      !(rtol > 0.0) || !(atol > 0.0))
    return lv_error_set(err, LV_ERR_INPUT, "rigid run: bad arguments");
  rigid_ctx c = {.par = par, .load = load, .ref = ref, .ref_ctx = ref_ctx};
  if (st0) c.st = *st0;
  const size_t n = 2 + lv_drive_ode_size(par);
  const double ts = par->sample_period;

  SUNContext ctx = NULL;
  void *mem = NULL;
  N_Vector y = NULL;
  SUNMatrix A = NULL;
  SUNLinearSolver LS = NULL;
  lv_status status = LV_OK;
  if (SUNContext_Create(NULL, &ctx) != 0)
    return lv_error_set(err, LV_ERR_NOMEM, "rigid run: SUNDIALS context");
  y = N_VNew_Serial((sunindextype)n, ctx);
  mem = CVodeCreate(CV_BDF, ctx);
  if (!y || !mem) {
    status = lv_error_set(err, LV_ERR_NOMEM, "rigid run: CVODE allocation");
    goto done;
  }
  double *yp = N_VGetArrayPointer(y);
  yp[0] = 0.0;
  yp[1] = omega0;
  lv_drive_state_to_array(par, &c.st, yp + 2);
  A = SUNDenseMatrix((sunindextype)n, (sunindextype)n, ctx);
  LS = SUNLinSol_Dense(y, A, ctx);
  if (!A || !LS || CVodeInit(mem, rhs, 0.0, y) != CV_SUCCESS ||
      CVodeSStolerances(mem, rtol, atol) != CV_SUCCESS ||
      CVodeSetUserData(mem, &c) != CV_SUCCESS ||
      CVodeSetLinearSolver(mem, LS, A) != CV_SUCCESS ||
      CVodeSetMaxNumSteps(mem, 1000000) != CV_SUCCESS) {
    status = lv_error_set(err, LV_ERR_NUMERIC, "rigid run: CVODE set-up failed");
    goto done;
  }

  size_t k_out = 0, k_samp = 0;
  double t = 0.0;
  const double t_end = dt_out * (double)(n_out - 1);
  for (;;) {
    /* Sample instants come first so that outputs show the new holds. */
    if (ts > 0.0 && fabs(t - ts * (double)k_samp) <= 1e-9 * ts) {
      lv_drive_input in;
      unpack(&c, t, yp, &in);
      lv_drive_sample(par, &c.st, &in);
      lv_drive_state_to_array(par, &c.st, yp + 2);
      if (k_samp > 0 && CVodeReInit(mem, t, y) != CV_SUCCESS) {
        status = lv_error_set(err, LV_ERR_NUMERIC, "rigid run: CVODE restart failed at t = %g", t);
        goto done;
      }
      k_samp++;
    }
    if (fabs(t - dt_out * (double)k_out) <= 1e-9 * dt_out) {
      record(&c, t, yp, &out[k_out]);
      if (++k_out == n_out) break;
    }
    double t_next = dt_out * (double)k_out;
    if (ts > 0.0) t_next = fmin(t_next, ts * (double)k_samp);
    if (t_next > t_end) t_next = t_end;
    double tret = t;
    CVodeSetStopTime(mem, t_next);
    int flag = CVode(mem, t_next, y, &tret, CV_NORMAL);
    if (flag < 0) {
      status = lv_error_set(err, LV_ERR_NUMERIC, "rigid run: CVODE failed (flag %d) at t = %g",
                            flag, tret);
      goto done;
    }
    t = t_next; /* CV_TSTOP_RETURN lands on t_next exactly */
    lv_drive_state_from_array(par, yp + 2, &c.st);
  }
done:
  if (LS) SUNLinSolFree(LS);
  if (A) SUNMatDestroy(A);
  if (y) N_VDestroy(y);
  if (mem) CVodeFree(&mem);
  SUNContext_Free(&ctx);
  return status;
}
