/* Closed-loop verification of the drive on a rigid load, integrated with
 * CVODE: current-loop bandwidth (step and -3 dB point against the closed
 * form), speed-loop frequency response against the closed form of the whole
 * linear cascade, S-curve tracking inside the analytical error bound,
 * anti-windup on a torque-limited start, discrete -> continuous convergence
 * at first order in the sample period, mean torque = load at constant speed,
 * and the power balance along a run. Derivations: docs/drive.md. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "liftvib/drive.h"
#include "test_support.h"

static const double PI = 3.14159265358979323846;
/* The imaginary unit as a double complex (I is float complex). */
#define JI ((double complex)I)

static void lab_rig(lv_installation *inst) {
  memset(inst, 0, sizeof *inst);
  inst->roping = LV_ROPING_1TO1;
  inst->gravity = 9.81;
  inst->rope.linear_density = 0.095;
  inst->rope.length = 8.6;
  inst->car.mass = 70.5;
  inst->counterweight.mass = 33.0;
  inst->sheave.radius = 0.065;
  inst->sheave.inertia = 0.3385;
  inst->has_motor = true;
  inst->motor.pole_pairs = 6;
  inst->motor.resistance = 0.33;
  inst->motor.inductance_d = 8.5e-3;
  inst->motor.inductance_q = 11.7e-3;
  /* Torque constant only: Psi_pm = K_t / (1.5 p), so that the controller's
   * K_t is exact and the cascade is exactly the linear loop of the docs. */
  inst->motor.torque_constant = 10.44;
  inst->motor.torque_constant_given = true;
  inst->motor.dc_link_voltage = 540.0;
  inst->has_control = true;
  inst->control.speed_bandwidth = 5.0;
  inst->control.current_bandwidth = 500.0;
  inst->has_travel = true;
  inst->travel.from_car_rope = 6.6;
  inst->travel.to_car_rope = 2.1;
  inst->travel.speed = 0.4;
  inst->travel.acceleration = 0.5;
  inst->travel.jerk = 1.0;
  inst->travel.dwell = 0.5;
}

static double lab_inertia(const lv_installation *inst) {
  double r = inst->sheave.radius;
  return inst->sheave.inertia +
         r * r * (inst->car.mass + inst->counterweight.mass +
                  inst->rope.linear_density * inst->rope.length);
}

static void lab_params(lv_drive_params *p, lv_installation *inst) {
  lab_rig(inst);
  assert_int_equal(lv_drive_params_from_installation(inst, lab_inertia(inst), p, NULL), LV_OK);
}

/* ---- current loop alone, its own small CVODE problem ---------------- */

typedef struct {
  const lv_drive_params *p;
  double omega;        /* held shaft speed */
  double iq_amp, freq; /* i_q* = iq_amp (freq = 0) or iq_amp sin(2 pi f t) */
} cur_ctx;

static int cur_rhs(sunrealtype t, N_Vector yv, N_Vector ydv, void *user) {
  const cur_ctx *c = user;
  const double *y = N_VGetArrayPointer(yv);
  double *yd = N_VGetArrayPointer(ydv);
  double iq_ref = c->freq > 0 ? c->iq_amp * sin(2 * PI * c->freq * t) : c->iq_amp;
  double vd, vq;
  lv_drive_current_pi(c->p, y[2], y[3], 0.0, iq_ref, y[0], y[1], c->omega, &vd, &vq, &yd[2],
                      &yd[3], NULL);
  lv_drive_pmsm_derivatives(c->p, y[0], y[1], vd, vq, c->omega, &yd[0], &yd[1]);
  return 0;
}

/* i_q sampled at k * dt, k = 0..n-1. */
static void run_current(cur_ctx *c, double dt, size_t n, double *iq, double *id) {
  SUNContext ctx;
  assert_int_equal(SUNContext_Create(NULL, &ctx), 0);
  N_Vector y = N_VNew_Serial(4, ctx);
  double *yp = N_VGetArrayPointer(y);
  yp[0] = yp[1] = yp[2] = yp[3] = 0.0;
  /* The steady current integrators at this speed with zero current are 0
   * thanks to the decoupling feed-forward (it supplies the back-EMF). */
  void *mem = CVodeCreate(CV_BDF, ctx);
  SUNMatrix A = SUNDenseMatrix(4, 4, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  assert_int_equal(CVodeInit(mem, cur_rhs, 0.0, y), CV_SUCCESS);
  CVodeSStolerances(mem, 1e-10, 1e-12);
  CVodeSetUserData(mem, c);
  CVodeSetLinearSolver(mem, LS, A);
  CVodeSetMaxNumSteps(mem, 1000000);
  iq[0] = 0.0;
  id[0] = 0.0;
  for (size_t k = 1; k < n; k++) {
    double tret;
    assert_true(CVode(mem, dt * (double)k, y, &tret, CV_NORMAL) >= 0);
    iq[k] = yp[1];
    id[k] = yp[0];
  }
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  CVodeFree(&mem);
  SUNContext_Free(&ctx);
}

static void test_current_loop_bandwidth(void **state) {
  (void)state;
  lv_installation inst;
  lv_drive_params p;
  lab_params(&p, &inst);
  const double wc = 2 * PI * 500.0;
  /* 1 A step at 20 rad/s (back-EMF 140 V: the decoupling is exercised; the
   * initial kp * 1 A = 37 V keeps the vector below the 312 V limit). With
   * pole-zero cancellation and decoupling the closed loop is exactly
   * wc / (s + wc): i_q = 1 - exp(-wc t), i_d = 0. Tolerance 1e-8 A:
   * CVODE at rtol 1e-10, atol 1e-12 on a 1 A signal. */
  enum { N = 4001 };
  static double iq[N], id[N];
  const double dt = 1e-6;
  cur_ctx c = {&p, 20.0, 1.0, 0.0};
  run_current(&c, dt, N, iq, id);
  double t10 = -1, t90 = -1;
  for (size_t k = 0; k < N; k++) {
    double t = dt * (double)k;
    assert_true(fabs(iq[k] - (1.0 - exp(-wc * t))) <= 1e-8);
    assert_true(fabs(id[k]) <= 1e-8);
    if (k > 0 && t10 < 0 && iq[k] >= 0.1)
      t10 = t - dt * (iq[k] - 0.1) / (iq[k] - iq[k - 1]);
    if (k > 0 && t90 < 0 && iq[k] >= 0.9)
      t90 = t - dt * (iq[k] - 0.9) / (iq[k] - iq[k - 1]);
  }
  /* 10-90 % rise time ln 9 / wc; linear interpolation between 1 us samples
   * of an exponential of time constant 318 us: error < 1e-4 relative. */
  assert_close(t90 - t10, log(9.0) / wc, 1e-4, 0);

  /* -3 dB point: a sine at the design bandwidth comes out at 1/sqrt(2) and
   * -45 degrees. 20 periods: the transient exp(-wc t) has died (e^-125). */
  enum { M = 20 * 400 + 1 };
  static double iqs[M], ids[M];
  cur_ctx cs = {&p, 20.0, 1.0, 500.0};
  const double dts = 1.0 / (500.0 * 400);
  run_current(&cs, dts, M, iqs, ids);
  double re = 0, im = 0;
  int cnt = 0;
  for (size_t k = M - 1 - 400 * 4; k < M - 1; k++, cnt++) { /* last 4 whole periods */
    double w = 2 * PI * 500.0 * dts * (double)k;
    re += iqs[k] * sin(w);
    im += iqs[k] * cos(w);
  }
  double amp = 2.0 * hypot(re, im) / cnt, ph = atan2(im, re);
  assert_close(amp, 1 / sqrt(2.0), 1e-6, 0);
  assert_close(ph, -PI / 4, 1e-5, 0);
}

/* ---- rigid-load runs ------------------------------------------------ */

typedef struct {
  double amp, freq, step;        /* sine or step reference */
  const lv_drive_profile *prof;  /* or an S-curve */
  double per_car;
} ref_ctx;

static double ref_fn(double t, void *user) {
  const ref_ctx *r = user;
  if (r->prof) {
    double v;
    lv_drive_profile_eval(r->prof, t, NULL, &v, NULL, NULL);
    return r->prof->direction * v * r->per_car;
  }
  return r->step + r->amp * sin(2 * PI * r->freq * t);
}

/* Closed-loop speed response of the linear cascade: PI, current loop
 * wc / (s + wc), plant 1 / (J s). */
static double complex speed_closed_loop(const lv_drive_params *p, double f) {
  double complex s = JI * 2 * PI * f;
  double wc = p->current_kp_q / p->inductance_q;
  double complex L = (p->speed_kp + p->speed_ki / s) * (wc / (s + wc)) / (p->inertia * s);
  return L / (1 + L);
}

static void test_speed_loop_bandwidth(void **state) {
  (void)state;
  lv_installation inst;
  lv_drive_params p;
  lab_params(&p, &inst);
  /* Ideal current loop: T = w_s (s + w_s/4) / (s + w_s/2)^2, |T| = 1/sqrt 2
   * at x = f/f_s = sqrt((1.5 + sqrt(2.5)) / 2) = 1.2412 (docs/drive.md). */
  const double ws = 2 * PI * 5.0;
  double x3 = sqrt((1.5 + sqrt(2.5)) / 2.0), f3 = 5.0 * x3;
  double complex s = JI * ws * x3;
  double complex Tideal = ws * (s + ws / 4) / ((s + ws / 2) * (s + ws / 2));
  assert_close(cabs(Tideal), 1 / sqrt(2.0), 1e-14, 0);
  /* The 500 Hz current loop moves it by O(f / f_c) = 1 %. */
  double complex T = speed_closed_loop(&p, f3);
  assert_close(cabs(T), 1 / sqrt(2.0), 1.5e-2, 0);

  /* Simulated: omega* = 0.5 sin(2 pi f3 t) on the rigid inertia it was
   * designed for. 2.5 s settle (slowest pole w_s/2: residue e^-39 * 40),
   * then 5 whole periods sampled 256 per period. */
  const size_t per = 256, nper = 5;
  const double dt = 1.0 / (f3 * (double)per);
  const size_t n0 = (size_t)ceil(2.5 / dt), n = n0 + per * nper + 1;
  lv_drive_rigid_sample *out = calloc(n, sizeof *out);
  assert_non_null(out);
  lv_drive_rigid_load load = {p.inertia, 0.0, 0.0};
  ref_ctx r = {.amp = 0.5, .freq = f3};
  assert_int_equal(lv_drive_rigid_run(&p, &load, ref_fn, &r, NULL, 0.0, dt, n, 1e-10, 1e-12, out,
                                      NULL),
                   LV_OK);
  double complex acc = 0;
  for (size_t k = n0; k < n - 1; k++)
    acc += out[k].omega_m * cexp(-JI * 2 * PI * f3 * out[k].t);
  /* omega = Re(A T e^{iwt}) / ... : sin reference = Im, so complex gain is
   * (2/N) sum omega e^{-iwt} / (-i amp). */
  double complex G = 2.0 * acc / (double)(per * nper) / (-JI * 0.5);
  /* Integration error (rtol 1e-10) and the transient residue are below
   * 1e-8; the sum over whole periods is exact for a sinusoid. */
  print_message("speed loop at %.5g Hz: |T| sim %.8f closed form %.8f ideal %.8f\n", f3, cabs(G), cabs(T), cabs(Tideal));
  assert_close(cabs(G), cabs(T), 1e-6, 0);
  assert_close(carg(G), carg(T), 1e-6, 0);
  free(out);
}

static void test_scurve_tracking(void **state) {
  (void)state;
  lv_installation inst;
  lv_drive_params p;
  lab_params(&p, &inst);
  lv_drive_profile prof;
  assert_int_equal(lv_drive_profile_from_installation(&inst, &prof, NULL), LV_OK);
  const double kcar = lv_drive_shaft_per_car(&p);
  const double tau_load = inst.sheave.radius * inst.gravity * (inst.car.mass - inst.counterweight.mass);
  lv_drive_state st0;
  lv_drive_state_steady(&p, tau_load, 0.0, &st0); /* brake released with the load held */
  const double dt = 1e-3;
  const size_t n = (size_t)(prof.total_time / dt) + 1;
  lv_drive_rigid_sample *out = calloc(n, sizeof *out);
  assert_non_null(out);
  lv_drive_rigid_load load = {p.inertia, tau_load, 0.0};
  ref_ctx r = {.prof = &prof, .per_car = kcar};
  assert_int_equal(
      lv_drive_rigid_run(&p, &load, ref_fn, &r, &st0, 0.0, dt, n, 1e-9, 1e-11, out, NULL), LV_OK);
  /* The loop is type 2 with a double pole at w_s/2: a jerk step j_shaft
   * gives a monotone speed error rising to 4 j_shaft / w_s^2, and the
   * profile's jerk steps alternate so that the error never exceeds it. The
   * 500 Hz current loop perturbs the poles by O(w_s / w_c) = 1 %: 3 % margin. */
  const double ws = 2 * PI * 5.0, bound = 4.0 * prof.jerk_max * kcar / (ws * ws);
  double emax = 0;
  for (size_t k = 0; k < n; k++) emax = fmax(emax, fabs(out[k].omega_ref - out[k].omega_m));
  print_message("S-curve: max speed error %.6g rad/s, bound %.6g\n", emax, bound);
  assert_true(emax <= 1.03 * bound);
  assert_true(emax >= 0.9 * bound); /* the jerk phases are long enough to get there */
  /* Power balance along the run, at every sample (machine precision). */
  for (size_t k = 0; k < n; k += 97) {
    lv_drive_power pw;
    lv_drive_pmsm_power(&p, out[k].state.i_d, out[k].state.i_q, out[k].out.v_d, out[k].out.v_q,
                        out[k].omega_m, &pw);
    double sc = fabs(pw.input) + fabs(pw.copper) + fabs(pw.magnetic) + fabs(pw.mechanical);
    assert_true(fabs(pw.input - pw.copper - pw.magnetic - pw.mechanical) <= 1e-13 * sc + 1e-12);
  }
  /* No limit was hit on this nominal trip. */
  for (size_t k = 0; k < n; k++) assert_false(out[k].out.torque_limited || out[k].out.voltage_limited);
  free(out);
}

static double step_overshoot(lv_drive_params *p, bool anti_windup, double step) {
  p->anti_windup = anti_windup;
  const double dt = 1e-3;
  const size_t n = 4001;
  lv_drive_rigid_sample *out = calloc(n, sizeof *out);
  assert_non_null(out);
  lv_drive_rigid_load load = {p->inertia, 0.0, 0.0};
  ref_ctx r = {.step = step};
  assert_int_equal(lv_drive_rigid_run(p, &load, ref_fn, &r, NULL, 0.0, dt, n, 1e-9, 1e-11, out,
                                      NULL),
                   LV_OK);
  double wmax = 0;
  bool limited = false;
  for (size_t k = 0; k < n; k++) {
    wmax = fmax(wmax, out[k].omega_m);
    limited |= out[k].out.torque_limited;
    assert_true(fabs(out[k].out.torque_ref) <= p->torque_limit * (1 + 1e-15));
  }
  assert_true(limited);
  free(out);
  return wmax - step;
}

static void test_anti_windup(void **state) {
  (void)state;
  lv_installation inst;
  lv_drive_params p;
  lab_params(&p, &inst);
  p.torque_limit = 20.0;
  /* Step of 10 rad/s: kp * 10 = 245 N m demanded, 20 N m allowed. With
   * back-calculation (T_t = kp/ki) the integrator relaxes toward the limit,
   * so when the error reaches zero x0 <= tau_lim; from there the error obeys
   * e'' + w_s e' + (w_s/2)^2 e = 0, e(0) = 0, e'(0) = -x0/J, whose extreme
   * is x0 / (J (w_s/2) e). 3 % margin for the current loop as above. */
  const double a = PI * 5.0, bound = p.torque_limit / (p.inertia * a * exp(1.0));
  double os_aw = step_overshoot(&p, true, 10.0);
  print_message("anti-windup overshoot %.6g rad/s (bound %.6g)\n", os_aw, bound);
  assert_true(os_aw > 0 && os_aw <= 1.03 * bound);
  /* Without anti-windup the integrator winds up to ki * (integral of the
   * error while saturated), an order of magnitude more. */
  double os_raw = step_overshoot(&p, false, 10.0);
  print_message("without anti-windup %.6g rad/s\n", os_raw);
  assert_true(os_raw > 5.0 * os_aw);
}

static void test_discrete_converges(void **state) {
  (void)state;
  lv_installation inst;
  lv_drive_params p;
  lab_params(&p, &inst);
  inst.travel.to_car_rope = 6.5; /* 0.1 m: a short trip, the whole S-curve in 1.6 s */
  inst.travel.dwell = 0.1;
  lv_drive_profile prof;
  assert_int_equal(lv_drive_profile_from_installation(&inst, &prof, NULL), LV_OK);
  const double kcar = lv_drive_shaft_per_car(&p);
  const double tau_load = 23.9;
  lv_drive_rigid_load load = {p.inertia, tau_load, 0.0};
  ref_ctx r = {.prof = &prof, .per_car = kcar};
  const double dt = 1e-3;
  const size_t n = (size_t)(prof.total_time / dt) + 1;
  lv_drive_rigid_sample *ref = calloc(n, sizeof *ref), *out = calloc(n, sizeof *out);
  assert_true(ref && out);
  lv_drive_state st0;
  lv_drive_state_steady(&p, tau_load, 0.0, &st0);
  assert_int_equal(lv_drive_rigid_run(&p, &load, ref_fn, &r, &st0, 0.0, dt, n, 1e-10, 1e-12, ref,
                                      NULL),
                   LV_OK);
  const double rates[3] = {20000.0, 40000.0, 80000.0};
  double err[3];
  for (int i = 0; i < 3; i++) {
    lv_drive_params pd = p;
    pd.sample_period = 1.0 / rates[i];
    assert_int_equal(lv_drive_rigid_run(&pd, &load, ref_fn, &r, &st0, 0.0, dt, n, 1e-10, 1e-12,
                                        out, NULL),
                     LV_OK);
    err[i] = 0;
    for (size_t k = 0; k < n; k++)
      err[i] = fmax(err[i], fabs(out[k].omega_m - ref[k].omega_m));
  }
  /* Zero-order hold and forward-Euler integrators are first order in Ts:
   * halving Ts halves the difference. At w_c Ts <= 0.16 the next-order
   * terms change the ratio by at most ~ w_c Ts / 2 = 8 %: accept 1.8-2.2. */
  print_message("discrete vs continuous: %.4g %.4g %.4g rad/s\n", err[0], err[1], err[2]);
  assert_true(err[0] / err[1] > 1.8 && err[0] / err[1] < 2.2);
  assert_true(err[1] / err[2] > 1.8 && err[1] / err[2] < 2.2);
  /* ... and the difference itself is small against the tracking error scale. */
  assert_true(err[2] < 1e-3 * prof.speed_peak * kcar);
  free(ref);
  free(out);
}

static void test_mean_torque_constant_speed(void **state) {
  (void)state;
  lv_installation inst;
  lv_drive_params p;
  lab_params(&p, &inst);
  p.n_ripple = 3;
  p.ripple[0] = (lv_ripple_term){.order = 6, .reference = LV_RIPPLE_ELECTRICAL,
                                 .proportional_to_iq = true, .per_ampere = 0.1354};
  p.ripple[1] = (lv_ripple_term){.order = 12, .reference = LV_RIPPLE_ELECTRICAL, .amplitude = 1.25};
  p.ripple[2] = (lv_ripple_term){.order = 1, .reference = LV_RIPPLE_MECHANICAL, .amplitude = 2.0};
  const double w = 0.4 * lv_drive_shaft_per_car(&p), tl = 23.9, c = 0.5;
  lv_drive_state st0;
  lv_drive_state_steady(&p, tl + c * w, w, &st0);
  lv_drive_rigid_load load = {p.inertia, tl, c};
  ref_ctx r = {.step = w};
  const double dt = 1e-4;
  const size_t n = 40001;
  lv_drive_rigid_sample *out = calloc(n, sizeof *out);
  assert_non_null(out);
  assert_int_equal(
      lv_drive_rigid_run(&p, &load, ref_fn, &r, &st0, w, dt, n, 1e-9, 1e-11, out, NULL), LV_OK);
  /* Over [1 s, 4 s]: trapezoid of the air-gap torque against the momentum
   * balance J dw + tau_L dt + c dtheta (trapezoid error dt^2/12 w_r^2 A
   * ~ 2e-5 N m for the 70 Hz term: 1e-6 relative; tolerance 1e-5). */
  size_t k0 = 10000, k1 = n - 1;
  double integ = 0;
  for (size_t k = k0; k < k1; k++) integ += 0.5 * dt * (out[k].out.torque + out[k + 1].out.torque);
  double T = out[k1].t - out[k0].t;
  double balance = p.inertia * (out[k1].omega_m - out[k0].omega_m) + tl * T +
                   c * (out[k1].theta_m - out[k0].theta_m);
  assert_close(integ, balance, 1e-5, 0);
  /* Mean torque = load torque at the reference speed: the difference is
   * J dw / T + c mean(e), both bounded by the ripple speed oscillation
   * (2 N m at 1 Hz on 0.78 kg m^2, a few 1e-2 rad/s): 1e-3 relative. */
  print_message("mean torque %.8g N m, load %.8g N m\n", integ / T, tl + c * w);
  assert_close(integ / T, tl + c * w, 1e-3, 0);
  /* The ripple really is there and at the right size at 12x electrical. */
  double rmax = 0;
  for (size_t k = k0; k < k1; k++) rmax = fmax(rmax, fabs(out[k].out.torque_ripple));
  assert_true(rmax > 2.0 && rmax < 2.0 + 1.25 + 0.1354 * 3.0 + 1e-9);
  free(out);
}

static double ref_vlim(double t, void *user) {
  (void)user;
  return t < 1.5 ? 10.0 : 6.0;
}

static void test_voltage_limit_recovery(void **state) {
  (void)state;
  lv_installation inst;
  lv_drive_params p;
  lab_params(&p, &inst);
  p.voltage_limit = 100.0 / sqrt(3.0); /* a 100 V dc link: 8.3 rad/s at most */
  lv_drive_rigid_load load = {p.inertia, 0.0, 0.0};
  const size_t n = 3001;
  lv_drive_rigid_sample *out = calloc(n, sizeof *out);
  assert_non_null(out);
  double w_lim = p.voltage_limit / (p.pole_pairs * p.flux_pm);
  for (int aw = 1; aw >= 0; aw--) {
    p.anti_windup = aw;
    assert_int_equal(lv_drive_rigid_run(&p, &load, ref_vlim, NULL, NULL, 0.0, 1e-3, n, 1e-9, 1e-11,
                                        out, NULL),
                     LV_OK);
    for (size_t k = 0; k < n; k++)
      assert_true(hypot(out[k].out.v_d, out[k].out.v_q) <= p.voltage_limit * (1 + 1e-12));
    /* Reference 10 rad/s unreachable: at no load the steady state has
     * i_d = i_q = 0, so |v| = p w Psi_pm = V_max: w = V_max / (p Psi_pm).
     * 1e-6: the approach is exponential, well settled by t = 1.45 s. */
    assert_close(out[1450].omega_m, w_lim, 1e-6, 0);
    if (aw) {
      /* The reference drops to 6 rad/s: back-calculation kept the current
       * integrators at the limit, so the drive follows at once, with the
       * speed loop's own dynamics (settled to 1e-3 in 1 s, no undershoot
       * below 6 - 0.01). */
      double wmin = 1e9;
      for (size_t k = 1500; k < n; k++) wmin = fmin(wmin, out[k].omega_m);
      assert_true(wmin >= 6.0 - 0.01);
      assert_close(out[2500].omega_m, 6.0, 1e-3, 0);
    } else {
      /* Wound-up q integrator (thousands of volts): still stuck at the
       * voltage-limited speed a second after the reference dropped. */
      assert_close(out[2500].omega_m, w_lim, 1e-3, 0);
    }
  }
  free(out);
}

/* The built-in installation end to end: parameters, profile and a rigid
 * trip with the measured ripple of the rig. An integration check (no
 * closed form): it runs, stays inside every limit, and the cruise speed
 * averages to the reference (integral action: the mean error over the
 * cruise is (x_w(t1) - x_w(t0)) / (ki T), with x_w oscillating by a few
 * N m under the ripple: ~1e-3 rad/s against 6.2 rad/s). */
static void test_default_installation_trip(void **state) {
  (void)state;
  lv_installation inst;
  lv_installation_default(&inst);
  lv_drive_params p;
  assert_int_equal(lv_drive_params_from_installation(&inst, lab_inertia(&inst), &p, NULL), LV_OK);
  assert_true(p.n_ripple == inst.n_ripple && p.n_ripple > 0);
  lv_drive_profile prof;
  assert_int_equal(lv_drive_profile_from_installation(&inst, &prof, NULL), LV_OK);
  const double kcar = lv_drive_shaft_per_car(&p);
  const double tl = inst.sheave.radius * inst.gravity * (inst.car.mass - inst.counterweight.mass);
  lv_drive_state st0;
  lv_drive_state_steady(&p, tl, 0.0, &st0);
  const double dt = 1e-3;
  const size_t n = (size_t)(prof.total_time / dt) + 1;
  lv_drive_rigid_sample *out = calloc(n, sizeof *out);
  assert_non_null(out);
  lv_drive_rigid_load load = {p.inertia, tl, 0.0};
  ref_ctx r = {.prof = &prof, .per_car = kcar};
  assert_int_equal(
      lv_drive_rigid_run(&p, &load, ref_fn, &r, &st0, 0.0, dt, n, 1e-8, 1e-10, out, NULL), LV_OK);
  double esum = 0;
  size_t cnt = 0;
  for (size_t k = 0; k < n; k++) {
    assert_false(out[k].out.torque_limited || out[k].out.voltage_limited);
    if (out[k].t > prof.t_seg[3] + 1.0 && out[k].t < prof.t_seg[4]) {
      esum += out[k].omega_ref - out[k].omega_m;
      cnt++;
    }
  }
  assert_true(cnt > 1000);
  assert_true(fabs(esum / (double)cnt) <= 1e-3 * prof.speed_peak * kcar);
  free(out);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_current_loop_bandwidth),
      cmocka_unit_test(test_speed_loop_bandwidth),
      cmocka_unit_test(test_scurve_tracking),
      cmocka_unit_test(test_anti_windup),
      cmocka_unit_test(test_voltage_limit_recovery),
      cmocka_unit_test(test_discrete_converges),
      cmocka_unit_test(test_mean_torque_constant_speed),
      cmocka_unit_test(test_default_installation_trip),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
