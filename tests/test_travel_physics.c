/* Physics checks of the travel simulation (issue 4, item 7): rest stays at
 * rest, no vibration at constant speed without ripple beyond the decaying
 * start transient, the energy balance, the mean machine torque (static
 * out-of-balance + friction + inertia), and the spectral lines of the ripple
 * at the frequencies computed from the actual speed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "liftvib/liftvib.h"
#include "test_support.h"

static void run(const lv_installation *inst, const lv_travel_options *o, lv_travel_result *r) {
  lv_error e = {0};
  lv_status st = lv_travel_simulate(inst, o, r, &e);
  if (st != LV_OK) fail_msg("simulate: %s", e.message);
}

static double max_abs_window(const lv_travel_result *r, const double *x, const double *sub,
                             double t0, double t1) {
  double m = 0.0;
  for (size_t k = 0; k < r->n; k++)
    if (r->t[k] >= t0 && r->t[k] <= t1) m = fmax(m, fabs(x[k] - (sub ? sub[k] : 0.0)));
  return m;
}

/* At rest in the exact static equilibrium with the drive in steady state
 * and no ripple, nothing may move. 1e-6 m/s^2 is the bound. The
 * level is rounding (~1e-12) with erk and bdf-structured; dense BDF at
 * N = 1 lets a rounding seed of the static state (1e-14 m/s^2) grow to
 * 6e-8 m/s^2 and 2e-9 m/s before its error control stops it (its orders
 * 3-5 are not stable for the lightly damped rope modes at 10 ms steps):
 * the integration error, inside the runner's velocity tolerance (rtol x
 * the static stretch x 2 pi 50 Hz, ~3e-9 m/s here). So the speed bound is
 * 1e-8 m/s. Also with many nodes, with the modal damping (the default,
 * docs/model-damping.md) and with point dampers only. */
static void test_rest(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  in.travel.to_car_rope = in.travel.from_car_rope;
  const int masses[] = {0, 1, 20, 1};
  for (size_t i = 0; i < 4; i++) {
    lv_travel_options o = lv_travel_options_default();
    o.ripple = false;
    o.masses = masses[i];
    o.modal_damping = i < 3;
    o.t_end = 2.0;
    lv_travel_result r;
    run(&in, &o, &r);
    double amax = fmax(max_abs_window(&r, r.a_car, NULL, 0, 1e9),
                       max_abs_window(&r, r.a_cw, NULL, 0, 1e9));
    amax = fmax(amax, max_abs_window(&r, r.a_sheave, NULL, 0, 1e9));
    double vmax = max_abs_window(&r, r.v_car, NULL, 0, 1e9);
    if (!(amax < 1e-6)) fail_msg("N = %d: acceleration %g m/s^2 at rest", masses[i], amax);
    if (!(vmax < 1e-8)) fail_msg("N = %d: speed %g m/s at rest", masses[i], vmax);
    /* the holding torque is the static out-of-balance (thesis eq 5.47 with our
     * sign: > 0 lifts the car), rope stretch included: compare with the rigid
     * formula to the strain order mg/EA ~ 1e-3 */
    const double lc = in.travel.from_car_rope, lw = in.rope.length - lc;
    const double rigid = (in.car.mass - in.counterweight.mass +
                          in.rope.linear_density * (lc - lw)) * in.gravity * in.sheave.radius;
    assert_close(r.torque[r.n - 1], rigid, 2e-3, 0.0);
    assert_close(r.torque[r.n - 1], r.summary.torque_static_start, 1e-9, 0.0);
    lv_travel_result_free(&r);
  }
}

/* Without ripple, the constant-speed stage is a steady transport: the start
 * transient (jerk-excited rope modes, speed-loop settling) decays through the
 * guide and sheave dampers. The last second of the stage must be much
 * calmer than its first second (factor 20) and below 1 mm/s^2. */
static void test_no_ripple_steady(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  lv_travel_options o = lv_travel_options_default();
  o.ripple = false;
  lv_travel_result r;
  run(&in, &o, &r);
  const lv_travel_summary *s = &r.summary;
  double early = max_abs_window(&r, r.a_car, r.a_ref, s->t_cruise0, s->t_cruise0 + 1.0);
  double late = max_abs_window(&r, r.a_car, r.a_ref, s->t_cruise1 - 1.0, s->t_cruise1);
  double late_cw = max_abs_window(&r, r.a_cw, NULL, s->t_cruise1 - 1.0, s->t_cruise1);
  print_message("no ripple: cruise a_car max first s %.3g, last s %.3g, a_cw last s %.3g\n",
                early, late, late_cw);
  assert_true(late < early / 20.0);
  assert_true(late < 1e-3);
  assert_true(late_cw < 1e-3);
  /* and the rim speed settles on the reference (speed PI with integral
   * action; the ramp of the rope out-of-balance torque, 2 mu g r v = 0.05 N m/s,
   * leaves a rim speed error of r * rate / k_i ~ 2e-5 m/s). The car itself moves
   * faster than the rim by the rate of change of the car-side stretch,
   * (m_car + mu l_c) g v / EA ~ 3e-4 m/s: allow 1e-3 there. */
  double rim[1];
  double verr = 0.0, vcar = 0.0;
  for (size_t k = 0; k < r.n; k++) {
    if (r.t[k] < s->t_cruise1 - 1.0 || r.t[k] > s->t_cruise1) continue;
    rim[0] = r.omega_m[k] * in.sheave.radius;
    verr = fmax(verr, fabs(rim[0] - r.v_ref[k]));
    vcar = fmax(vcar, fabs(r.v_car[k] - r.v_ref[k]));
  }
  print_message("cruise end: rim speed error %.3g m/s, car %.3g m/s\n", verr, vcar);
  assert_true(verr < 1e-4);
  assert_true(vcar < 1e-3);
  lv_travel_result_free(&r);
}

/* Motor work = change of kinetic + gravitational + strain energy +
 * dissipation (point dampers and the modal damping, on by default). The
 * model is autonomous and the identity exact, so the residual is integration
 * error only; the bound 1e-6 relative. */
static void test_energy_balance(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  const int masses[] = {1, 8};
  for (size_t i = 0; i < 2; i++) {
    lv_travel_options o = lv_travel_options_default();
    o.masses = masses[i];
    /* N = 8 (A-stable BDF2 by default) on the whole travel, at a tolerance
     * where order 2 still closes the balance well below the bound */
    if (masses[i] > 2) o.rtol = 1e-9;
    lv_travel_result r;
    run(&in, &o, &r);
    const lv_travel_summary *s = &r.summary;
    print_message("N = %d: work %.6g J, dE = %.6g + %.6g + %.6g, dissipated %.6g, rel res %.3g\n",
                  masses[i], s->work_motor, s->d_kinetic, s->d_gravity, s->d_strain,
                  s->dissipated, s->energy_residual_rel);
    assert_true(s->energy_residual_rel < 1e-6);
    /* the gravitational change is, to the strain order, the rigid one:
     * car up 4.5 m, counterweight down, rope moved from car side to cw side */
    const double d = in.travel.from_car_rope - in.travel.to_car_rope;
    const double lc0 = in.travel.from_car_rope, lw0 = in.rope.length - lc0;
    const double mu = in.rope.linear_density, g = in.gravity;
    const double rigid = g * (in.car.mass - in.counterweight.mass) * d -
                         0.5 * mu * g * ((lc0 - d) * (lc0 - d) + (lw0 + d) * (lw0 + d) -
                                         lc0 * lc0 - lw0 * lw0);
    assert_close(s->d_gravity, rigid, 2e-3, 0.0);
    lv_travel_result_free(&r);
  }
}

typedef struct {
  double tau, tau_static, friction, omega0, omega1, t0, t1;
} window_mean;

/* Mean torque over [t0, t1] and the terms of the rigid-body prediction. */
static window_mean torque_window(const lv_installation *in, const lv_travel_result *r, int masses,
                                 double t0, double t1) {
  window_mean w = {0};
  size_t n = 0, k0 = 0, k1 = 0;
  const double rad = in->sheave.radius;
  for (size_t k = 0; k < r->n; k++) {
    if (r->t[k] < t0 || r->t[k] > t1) continue;
    if (!n) k0 = k;
    k1 = k;
    w.tau += r->torque[k];
    /* dampers: sheave on the rim speed, guides on the car and cw speeds; the guide
     * friction law of docs/model-damping.md written out, F0 tanh(v / 0.01 m/s) */
    w.friction += rad * (in->damping.sheave * r->omega_m[k] * rad +
                         in->damping.car_guides * r->v_car[k] -
                         in->damping.counterweight_guides * r->v_cw[k] +
                         in->damping.car_guide_friction * tanh(r->v_car[k] / 0.01) -
                         in->damping.counterweight_guide_friction * tanh(r->v_cw[k] / 0.01));
    n++;
  }
  w.tau /= (double)n;
  w.friction /= (double)n;
  /* the static torque is a smooth function of position: Simpson on 9 points */
  double sum = 0.0;
  for (int j = 0; j <= 8; j++) {
    size_t k = k0 + (size_t)((double)(k1 - k0) * j / 8.0);
    double ts;
    lv_error e = {0};
    if (lv_travel_static(in, masses, r->car_rope[k], &ts, &e) != LV_OK)
      fail_msg("%s", e.message);
    sum += ts * ((j == 0 || j == 8) ? 1.0 : (j % 2 ? 4.0 : 2.0));
  }
  w.tau_static = sum / 24.0;
  w.omega0 = r->omega_m[k0];
  w.omega1 = r->omega_m[k1];
  w.t0 = r->t[k0];
  w.t1 = r->t[k1];
  return w;
}

/* Constant speed: mean torque = static out-of-balance + friction. Acceleration
 * stage: + inertia of all moving masses (car, cw, rope, sheave) times the
 * mean rim acceleration. The elastic parts average out over the windows;
 * the bound 0.5 %. Ripple on: it averages out too. */
static void mean_torque_of(const lv_installation *inst) {
  lv_installation in = *inst;
  lv_travel_options o = lv_travel_options_default();
  lv_travel_result r;
  run(&in, &o, &r);
  const lv_travel_summary *s = &r.summary;
  /* cruise, after 2 s of settling, to a whole number of shaft revolutions is
   * not needed: 8 s hold many ripple periods */
  window_mean c = torque_window(&in, &r, 1, s->t_cruise0 + 2.0, s->t_cruise1);
  double pred = c.tau_static + c.friction;
  print_message("cruise: torque %.6g, static %.6g + friction %.6g\n", c.tau, c.tau_static,
                c.friction);
  assert_close(c.tau, pred, 5e-3, 0.0);
  /* the friction term is no small part of it: check it is really there */
  assert_true(c.friction > 0.1 * c.tau_static);
  /* acceleration stage: from the start of motion to the start of cruise */
  window_mean a = torque_window(&in, &r, 1, r.profile.t_seg[0], r.profile.t_seg[3]);
  const double rad = in.sheave.radius;
  const double m_all = in.car.mass + in.counterweight.mass +
                       in.rope.linear_density * in.rope.length +
                       in.sheave.inertia / (rad * rad);
  const double acc = (a.omega1 - a.omega0) * rad / (a.t1 - a.t0);
  const double inertia = m_all * acc * rad;
  pred = a.tau_static + a.friction + inertia;
  print_message("acceleration: torque %.6g, static %.6g + friction %.6g + inertia %.6g\n", a.tau,
                a.tau_static, a.friction, inertia);
  assert_close(a.tau, pred, 5e-3, 0.0);
  /* deceleration stage likewise */
  window_mean d = torque_window(&in, &r, 1, r.profile.t_seg[4], r.profile.t_seg[7]);
  const double dec = (d.omega1 - d.omega0) * rad / (d.t1 - d.t0);
  pred = d.tau_static + d.friction + m_all * dec * rad;
  print_message("deceleration: torque %.6g, predicted %.6g\n", d.tau, pred);
  assert_close(d.tau, pred, 5e-3, 0.0);
  /* the balance closes with whatever dissipates */
  assert_true(s->energy_residual_rel < 1e-6);
  lv_travel_result_free(&r);
}

static void test_mean_torque(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  mean_torque_of(&in);
}

/* The same with guide friction (constant running resistance) beside the viscous guides: 40 N
 * on the car and 25 N on the counterweight of the lab rig (~1.6 N m at the sheave, about the
 * viscous guides' share at 0.5 m/s): the torque balance carries it and the energy balance
 * closes. */
static void test_mean_torque_friction(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  in.damping.car_guide_friction = 40.0;
  in.damping.counterweight_guide_friction = 25.0;
  mean_torque_of(&in);
  /* the friction is in the torque: the cruise torque rises by (40 + 25) N x r */
  lv_installation plain;
  lv_installation_default(&plain);
  lv_travel_options o = lv_travel_options_default();
  lv_travel_result a, b;
  run(&plain, &o, &a);
  run(&in, &o, &b);
  window_mean wa = torque_window(&plain, &a, 1, a.summary.t_cruise0 + 2.0, a.summary.t_cruise1);
  window_mean wb = torque_window(&in, &b, 1, b.summary.t_cruise0 + 2.0, b.summary.t_cruise1);
  assert_close(wb.tau - wa.tau, 65.0 * in.sheave.radius, 2e-2, 0.0);
  /* and in the dissipated energy: F0 times the distance each body runs (4.5 m) */
  const double d = fabs(in.travel.from_car_rope - in.travel.to_car_rope);
  assert_close(b.summary.dissipated - a.summary.dissipated, 65.0 * d, 2e-2, 0.0);
  lv_travel_result_free(&a);
  lv_travel_result_free(&b);
}

/* Amplitude of the Fourier component of x at f over the window (Hann). */
static double line_amplitude(const lv_travel_result *r, const double *x, double t0, double t1,
                             double f) {
  double re = 0, im = 0, wsum = 0;
  for (size_t k = 0; k < r->n; k++) {
    if (r->t[k] < t0 || r->t[k] > t1) continue;
    const double w = 0.5 - 0.5 * cos(2.0 * M_PI * (r->t[k] - t0) / (t1 - t0));
    re += w * x[k] * cos(2.0 * M_PI * f * r->t[k]);
    im += w * x[k] * sin(2.0 * M_PI * f * r->t[k]);
    wsum += w;
  }
  return 2.0 * hypot(re, im) / wsum;
}

/* The ripple terms of the default installation (1x mechanical, 1x, 2x, 6x,
 * 12x electrical, ...) excite the car at order * (p or 1) * f_m with f_m
 * from the ACTUAL mean shaft speed. At each such frequency the car
 * acceleration has a line: its amplitude exceeds 10 times the level at
 * frequencies between the lines (the no-ripple run's level there is the
 * background); and the line is at the computed frequency: the amplitude a
 * quarter of the Hann main-lobe away is lower. */
static void test_spectral_lines(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  lv_travel_options o = lv_travel_options_default();
  lv_travel_result r;
  run(&in, &o, &r);
  const lv_travel_summary *s = &r.summary;
  const double t0 = s->t_cruise0 + 2.0, t1 = s->t_cruise1;
  double om = 0;
  size_t n = 0;
  for (size_t k = 0; k < r.n; k++)
    if (r.t[k] >= t0 && r.t[k] <= t1) {
      om += r.omega_m[k];
      n++;
    }
  om /= (double)n;
  const double fm = om / (2.0 * M_PI);
  const double bin = 1.0 / (t1 - t0);
  for (size_t i = 0; i < in.n_ripple; i++) {
    const lv_ripple_term *rt = &in.ripple[i];
    const double f = rt->order * fm *
                     (rt->reference == LV_RIPPLE_ELECTRICAL ? in.motor.pole_pairs : 1.0);
    const double a = line_amplitude(&r, r.a_car, t0, t1, f);
    /* background: half-way to the neighbouring harmonic of f_m on both sides */
    const double b = 0.5 * (line_amplitude(&r, r.a_car, t0, t1, f + 0.5 * fm) +
                            line_amplitude(&r, r.a_car, t0, t1, f - 0.5 * fm));
    const double off = line_amplitude(&r, r.a_car, t0, t1, f + 1.0 * bin);
    print_message("ripple %zu at %.3f Hz: line %.3g m/s^2, background %.3g, 1 bin off %.3g\n", i,
                  f, a, b, off);
    assert_true(a > 10.0 * b);
    assert_true(a > off);
  }
  lv_travel_result_free(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rest),
      cmocka_unit_test(test_no_ripple_steady),
      cmocka_unit_test(test_energy_balance),
      cmocka_unit_test(test_mean_torque),
      cmocka_unit_test(test_mean_torque_friction),
      cmocka_unit_test(test_spectral_lines),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
