/* Physics of travels on the network model, reevings other than plain 1:1
 * (the 1:1 model has its own in test_travel_physics.c): rest, the energy
 * balance, the constant-speed torque from first principles, convergence in
 * the elements per span, and the mirror symmetry of 2:1. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_support.h"

#include "liftvib/liftvib.h"

static void load(const char *name, lv_installation *inst) {
  lv_error err = {0};
  if (lv_installation_load(test_source_path(name), inst, &err) != LV_OK)
    fail_msg("%s: %s", name, err.message);
}

static void run(const lv_installation *inst, lv_travel_options *o, lv_travel_result *r) {
  lv_error err = {0};
  memset(r, 0, sizeof *r);
  if (lv_travel_simulate(inst, o, r, &err) != LV_OK) fail_msg("simulate: %s", err.message);
}

static const char *const TWO_TO_ONE[] = {"examples/lab-2to1.yaml", "examples/mrl-2to1.yaml"};
/* the other reevings: a diverting pulley, compensation ropes */
static const char *const OTHERS[] = {"examples/mr-1to1-diverter.yaml",
                                     "examples/lab-1to1-as-built.yaml",
                                     "examples/highrise-1to1-comp.yaml"};

/* At rest (before the start, no ripple) nothing moves: the static
 * equilibrium with its free pulleys and the drive holding it are exact. */
static void test_rest(void **state) {
  (void)state;
  for (int f = 0; f < 5; f++) {
    lv_installation inst;
    load(f < 2 ? TWO_TO_ONE[f] : OTHERS[f - 2], &inst);
    for (int masses = 0; masses <= 4; masses += 4) {
      lv_travel_options o = lv_travel_options_default();
      o.masses = masses;
      o.ripple = false;
      o.t_end = 0.9 * inst.travel.dwell;
      lv_travel_result r;
      run(&inst, &o, &r);
      double amax = 0.0;
      for (size_t k = 0; k < r.n; k++)
        amax = fmax(amax, fmax(fabs(r.a_car[k]), fmax(fabs(r.a_cw[k]), fabs(r.a_sheave[k]))));
      assert_true(amax < 1e-6);
      lv_travel_result_free(&r);
    }
  }
}

/* The rigid out-of-balance of 2:1 from its geometry alone (heights below
 * the sheave contacts: anchors at -h, car pulley at -h - l1, counterweight
 * pulley at -h - l2, l1 + l2 = S): V(l1) of the bodies and the four spans'
 * rope (a uniform straight span's weight acts at its middle). The car rises
 * by rho / 2, so the holding torque is r dV/drho = -(r / 2) dV/dl1. */
static double potential_2to1(const lv_installation *in, double l1) {
  const double h = in->sheave.height_above_anchors, S = lv_installation_hoist_sum(in);
  const double l2 = S - l1, mu = in->rope.linear_density, g = in->gravity;
  const double zc = -h - l1, zw = -h - l2;
  const double rope = l1 * (-h + zc) / 2 + (l1 + h) * zc / 2 + (l2 + h) * zw / 2 + l2 * (zw - h) / 2;
  return mu * g * rope + in->car.mass * g * zc + in->counterweight.mass * g * zw;
}

static double static_torque_2to1(const lv_installation *in, double l1) {
  const double d = 1e-4;
  return -(in->sheave.radius / 2.0) * (potential_2to1(in, l1 + d) - potential_2to1(in, l1 - d)) /
         (2 * d);
}

static double torque_2to1(const lv_installation *in, double l1, double v_car) {
  const double r = in->sheave.radius, tq = static_torque_2to1(in, l1);
  /* viscous dampers at constant speed: their power over the shaft speed */
  const double v_rim = 2.0 * v_car, v_cw = -v_car;
  /* and the guide friction, F0 tanh(v / 0.01 m/s) (docs/model-damping.md) */
  const double p = in->damping.car_guides * v_car * v_car +
                   in->damping.counterweight_guides * v_cw * v_cw +
                   in->damping.sheave * v_rim * v_rim +
                   in->damping.car_guide_friction * tanh(v_car / 0.01) * v_car +
                   in->damping.counterweight_guide_friction * tanh(v_cw / 0.01) * v_cw;
  return tq + p * r / v_rim;
}

/* Energy balance over the whole travel, and the mean torque at constant
 * speed against first principles within 0.5 %. */
static void test_energy_and_torque(void **state) {
  (void)state;
  /* the two 2:1 examples, then the first again with guide friction (300 N on the car,
   * 200 N on the counterweight) beside its viscous guides */
  for (int f = 0; f < 3; f++) {
    lv_installation inst;
    load(TWO_TO_ONE[f % 2], &inst);
    if (f == 2) {
      inst.damping.car_guide_friction = 300.0;
      inst.damping.counterweight_guide_friction = 200.0;
    }
    lv_travel_options o = lv_travel_options_default();
    o.ripple = false;
    lv_travel_result r;
    run(&inst, &o, &r);
    assert_true(r.summary.energy_residual_rel < 1e-6);
    double sim = 0.0, ref = 0.0;
    size_t n = 0;
    const double t0 = r.summary.t_cruise0 + 0.5, t1 = r.summary.t_cruise1;
    for (size_t k = 0; k < r.n; k++) {
      if (r.t[k] < t0 || r.t[k] > t1) continue;
      sim += r.torque[k];
      ref += torque_2to1(&inst, r.car_rope[k], r.v_ref[k]);
      n++;
    }
    assert_true(n > 100);
    sim /= (double)n;
    ref /= (double)n;
    /* the static holding torque too (strain order apart) */
    assert_close(r.summary.torque_static_start,
                 static_torque_2to1(&inst, inst.travel.from_car_rope), 5e-3,
                 1e-3 * inst.car.mass * inst.gravity * inst.sheave.radius);
    if (fabs(sim - ref) > 5e-3 * fabs(ref))
      fail_msg("%s%s: mean torque %.6g N m, first principles %.6g", TWO_TO_ONE[f % 2],
               f == 2 ? " with friction" : "", sim, ref);
    lv_travel_result_free(&r);
  }
}

/* Energy balance over a whole travel of the other reevings (the diverting
 * pulley's rope and inertia, the compensation loop with its tension pulley
 * hanging in it). */
static void test_energy_others(void **state) {
  (void)state;
  for (int f = 0; f < 3; f++) {
    lv_installation inst;
    load(OTHERS[f], &inst);
    lv_travel_options o = lv_travel_options_default();
    lv_travel_result r;
    run(&inst, &o, &r);
    if (!(r.summary.energy_residual_rel < 1e-6))
      fail_msg("%s: energy residual %g", OTHERS[f], r.summary.energy_residual_rel);
    assert_true(r.summary.energy_scale > 0.0);
    lv_travel_result_free(&r);
  }
}

/* The car's vibration converges as the elements per span grow: the
 * differences of the cruise RMS between successive doublings shrink. */
static void test_converges_in_elements(void **state) {
  (void)state;
  lv_installation inst;
  load("examples/lab-2to1.yaml", &inst);
  const int ns[4] = {1, 3, 7, 15};
  double rms[4];
  for (int i = 0; i < 4; i++) {
    lv_travel_options o = lv_travel_options_default();
    o.masses = ns[i];
    o.t_end = 4.0;
    lv_travel_result r;
    run(&inst, &o, &r);
    rms[i] = r.summary.a_car_rms;
    lv_travel_result_free(&r);
  }
  const double d1 = fabs(rms[1] - rms[0]), d2 = fabs(rms[2] - rms[1]), d3 = fabs(rms[3] - rms[2]);
  assert_true(d2 < d1 && d3 < d2);
  assert_true(d3 < 0.05 * rms[3]);
}

/* 2:1 with equal car and counterweight (the lab rig, equal pulleys, a
 * symmetric layout): a travel mirrored across the middle (the car starts
 * where the counterweight did and goes down) gives the car the
 * counterweight's response and the machine the opposite torque. */
static void test_mirror_2to1(void **state) {
  (void)state;
  lv_installation a;
  load("examples/lab-2to1.yaml", &a);
  lv_installation b = a;
  const double S = lv_installation_hoist_sum(&a);
  b.travel.from_car_rope = S - a.travel.from_car_rope;
  b.travel.to_car_rope = S - a.travel.to_car_rope;
  lv_travel_options o = lv_travel_options_default();
  o.ripple = false;
  o.t_end = 4.0;
  o.integrator = LV_TRAVEL_INTEGRATOR_BDF;
  o.rtol = 1e-11;

  lv_travel_result ra, rb;
  run(&a, &o, &ra);
  run(&b, &o, &rb);
  assert_int_equal(ra.n, rb.n);
  double amax = 0.0, dc = 0.0, dw = 0.0, tmax = 0.0, dt = 0.0;
  for (size_t k = 0; k < ra.n; k++) {
    amax = fmax(amax, fabs(ra.a_car[k]));
    tmax = fmax(tmax, fabs(ra.torque[k]));
    dc = fmax(dc, fabs(rb.a_car[k] - ra.a_cw[k]));
    dw = fmax(dw, fabs(rb.a_cw[k] - ra.a_car[k]));
    dt = fmax(dt, fabs(rb.torque[k] + ra.torque[k]));
  }
  /* the integration error (different state variables see different error
   * control): observed 1.2e-6 of the amplitude at rtol 1e-10 and 6.6e-8 at
   * 1e-11, i.e. it falls with the tolerance; the equations are symmetric */
  assert_true(dc < 1e-6 * amax && dw < 1e-6 * amax);
  assert_true(dt < 1e-6 * tmax);
  lv_travel_result_free(&ra);
  lv_travel_result_free(&rb);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rest),
      cmocka_unit_test(test_energy_and_torque),
      cmocka_unit_test(test_energy_others),
      cmocka_unit_test(test_converges_in_elements),
      cmocka_unit_test(test_mirror_2to1),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
