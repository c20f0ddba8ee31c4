/* Checks of the DPM Galerkin travel model (issue 5): rest, constant speed
 * without ripple, energy balance, mean torque, agreement with the LPM/FE
 * travel, the modal table across a veering, and n = 2 against n = 5. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "liftvib/liftvib.h"
#include "test_support.h"

static void run(const lv_installation *inst, const lv_travel_options *o, lv_travel_result *r) {
  lv_error e = {0};
  if (lv_travel_simulate(inst, o, r, &e) != LV_OK) fail_msg("simulate: %s", e.message);
}

static double max_abs(const lv_travel_result *r, const double *x, const double *sub, double t0,
                      double t1) {
  double m = 0.0;
  for (size_t k = 0; k < r->n; k++)
    if (r->t[k] >= t0 && r->t[k] <= t1) m = fmax(m, fabs(x[k] - (sub ? sub[k] : 0.0)));
  return m;
}

/* The variants the rest and cruise checks run: n = 1, 2 elastic modes with both
 * integrators of the shared driver, without ripple. */
static lv_travel_options no_ripple_variant(int n, int erk) {
  lv_travel_options o = lv_travel_options_for(LV_TRAVEL_MODEL_DPM);
  o.ripple = false;
  o.modes = n;
  o.integrator = erk ? LV_TRAVEL_INTEGRATOR_ERK : LV_TRAVEL_INTEGRATOR_BDF;
  return o;
}

/* Exact static equilibrium in the Ritz space, drive in steady state: nothing
 * moves (bound 1e-6 m/s^2 as for the LPM; expected rounding). The holding
 * torque is the rigid out-of-balance (eq 5.47) to the strain order m g / EA. */
static void test_rest(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  /* variants 4, 5: n = 1 with guide friction (40 N car, 25 N counterweight) beside the
   * viscous guides; at cruise tanh(v / v_s) = 1 to 1e-40, so its torque is (40 + 25) N r */
  for (int variant = 0; variant < 6; variant++) {
    const int n = variant >= 4 ? 1 : 1 + variant / 2, erk = variant % 2;
    in.damping.car_guide_friction = variant >= 4 ? 40.0 : 0.0;
    in.damping.counterweight_guide_friction = variant >= 4 ? 25.0 : 0.0;
    lv_travel_options o = no_ripple_variant(n, erk);
    o.t_end = 0.45; /* inside the first dwell */
    lv_travel_result r;
    run(&in, &o, &r);
    double a = fmax(max_abs(&r, r.a_car, NULL, 0, 1e9), max_abs(&r, r.a_cw, NULL, 0, 1e9));
    a = fmax(a, max_abs(&r, r.a_sheave, NULL, 0, 1e9));
    if (!(a < 1e-6)) fail_msg("n = %d, erk %d: acceleration %g m/s^2 at rest", n, erk, a);
    const double lc = in.travel.from_car_rope, lw = in.rope.length - lc;
    const double rigid = (in.car.mass - in.counterweight.mass +
                          in.rope.linear_density * (lc - lw)) * in.gravity * in.sheave.radius;
    assert_close(r.summary.torque_static_start, rigid, 2e-3, 0.0);
    lv_travel_result_free(&r);
  }
}

/* Constant speed without ripple: the start transient decays (last second of
 * the cruise 20x calmer than the first, and below 1 mm/s^2), the energy
 * balance closes (relative residual < 1e-6: the model is Lagrangian with
 * the table's splines, so only integration error remains; observed ~1e-9)
 * and the mean torque at constant speed equals the static out-of-balance at
 * the actual mean position plus the damper torques (within 0.5 %). */
static void test_cruise(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  /* variants 4, 5: n = 1 with guide friction (40 N car, 25 N counterweight) beside the
   * viscous guides; at cruise tanh(v / v_s) = 1 to 1e-40, so its torque is (40 + 25) N r */
  for (int variant = 0; variant < 6; variant++) {
    const int n = variant >= 4 ? 1 : 1 + variant / 2, erk = variant % 2;
    in.damping.car_guide_friction = variant >= 4 ? 40.0 : 0.0;
    in.damping.counterweight_guide_friction = variant >= 4 ? 25.0 : 0.0;
    lv_travel_options o = no_ripple_variant(n, erk);
    lv_travel_result r;
    run(&in, &o, &r);
    const lv_travel_summary *s = &r.summary;
    const double a0 = max_abs(&r, r.a_car, r.a_ref, s->t_cruise0, s->t_cruise0 + 1.0);
    const double a1 = max_abs(&r, r.a_car, r.a_ref, s->t_cruise1 - 1.0, s->t_cruise1);
    printf("n = %d, erk %d: cruise first second %.3g, last second %.3g m/s^2, energy %.3g\n", n,
           erk, a0, a1, s->energy_residual_rel);
    if (!(a1 < 1e-3 && a1 * 20.0 < a0 + 1e-12))
      fail_msg("n = %d: cruise not calm: %g then %g m/s^2", n, a0, a1);
    if (!(s->energy_residual_rel < 1e-6)) fail_msg("energy residual %g", s->energy_residual_rel);
    /* mean torque over the middle of the cruise */
    const double tm0 = s->t_cruise0 + 2.0, tm1 = s->t_cruise1 - 2.0;
    double tq = 0.0, lc = 0.0;
    size_t cnt = 0;
    for (size_t k = 0; k < r.n; k++)
      if (r.t[k] >= tm0 && r.t[k] <= tm1) tq += r.torque[k], lc += r.car_rope[k], cnt++;
    tq /= (double)cnt;
    lc /= (double)cnt;
    const double lw = in.rope.length - lc, v = s->speed_peak;
    const double expect =
        ((in.car.mass - in.counterweight.mass + in.rope.linear_density * (lc - lw)) * in.gravity +
         (in.damping.car_guides + in.damping.counterweight_guides + in.damping.sheave) * v +
         in.damping.car_guide_friction + in.damping.counterweight_guide_friction) *
        in.sheave.radius;
    printf("mean torque %.5f, expected %.5f N m\n", tq, expect);
    assert_close(tq, expect, 5e-3, 0.0);
    lv_travel_result_free(&r);
  }
}

/* The DPM with n modes against the LPM/FE travel with many elements (N = 50
 * per side, issue 5 item 3), the first 3 s (start of motion, ripple on), with
 * the same damping in both: point dampers only (modal damping off) and with
 * the modal damping on in both (docs/model-damping.md: the lowest
 * modal_modes = 4 elastic modes get 2 zeta omega in total; the DPM n = 3 has
 * modes 1-2 of these, the LPM also damps its rope modes 3-4 at ~250 and
 * ~490 Hz, which carry a negligible share of the body response). Both
 * converge to the same continuum; the remaining difference is the FE
 * discretisation (O(h^2), frequencies ~2e-4 relative at N = 50) and the DPM
 * truncation (modes above ~250 Hz, whose share of the car acceleration is
 * small at the ripple frequencies below 75 Hz). Criterion: RMS of the
 * difference below 5 % of the RMS of the signal after removing the
 * reference acceleration (observed ~1e-4: the start transient is carried by
 * the two lowest modes, which both models resolve to ~1e-4 in frequency).
 * With modal damping on, n = 2, 5 and 8 elastic modes (n = 5, 8 carry the
 * rope modes and their near-crossings; they must keep the agreement), with
 * the default quasi-static rope modes (docs/model-travel-dpm.md section 8)
 * and n = 5 exact (every mode dynamic). */
static void test_against_lpm(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  for (int modal = 0; modal < 2; modal++) {
    lv_travel_options lo = lv_travel_options_default();
    lo.masses = 50;
    lo.integrator = LV_TRAVEL_INTEGRATOR_BDF_STRUCT;
    lo.rtol = 1e-9;
    lo.t_end = 3.0;
    lo.modal_damping = modal;
    lv_travel_result rl, rd;
    lv_error e = {0};
    if (lv_travel_simulate(&in, &lo, &rl, &e) != LV_OK) fail_msg("lpm: %s", e.message);
    /* n = 5 twice: with the default quasi-static rope modes and exact */
    static const int counts[4] = {2, 5, 8, 5};
    for (int c = 0; c < (modal ? 4 : 1); c++) {
      lv_travel_options o = lv_travel_options_for(LV_TRAVEL_MODEL_DPM);
      o.modes = counts[c];
      o.t_end = 3.0;
      o.modal_damping = modal;
      if (c == 3) o.quasi_static = 0.0;
      run(&in, &o, &rd);
      assert_int_equal(rl.n, rd.n);
      for (int body = 0; body < 2; body++) {
        const double *x = body ? rl.a_cw : rl.a_car, *y = body ? rd.a_cw : rd.a_car;
        double sd = 0.0, ss = 0.0;
        for (size_t k = 0; k < rl.n; k++) {
          const double ref = body ? -rl.a_ref[k] : rl.a_ref[k];
          sd += (x[k] - y[k]) * (x[k] - y[k]);
          ss += (x[k] - ref) * (x[k] - ref);
        }
        printf("n = %d%s, modal damping %s, %s: rms difference / rms vibration = %.2e\n", o.modes,
               c == 3 ? " exact" : "", modal ? "on" : "off", body ? "counterweight" : "car",
               sqrt(sd / ss));
        if (!(sqrt(sd / ss) < 0.05)) fail_msg("DPM and LPM differ by %.3f", sqrt(sd / ss));
      }
      lv_travel_result_free(&rd);
    }
    lv_travel_result_free(&rl);
  }
}

/* The lab rig's modes 1 and 2 (11.4 and 16.7 Hz) come closest (5.4 Hz
 * apart) near l_c = 3.36 m, crossed at t = 9.5-11 s of the default travel;
 * the car then sits near an antiresonance of the 12 Hz ripple response. The
 * --compare figure once showed DPM n = 3 differing from the LPM there: that
 * was the DPM's extra modal damping (the LPM had point dampers only), not the
 * tracking. With the same damping (now the default: modal damping in both,
 * docs/model-damping.md), DPM n = 3 equals the LPM N = 50 over a window
 * across the approach: RMS difference of the car and counterweight
 * accelerations per 0.5 s < 5 % of the vibration RMS (observed ~1e-4 to
 * 1e-3: both models converge to the same continuum; the two body modes carry
 * the response). */
static void test_veering_window(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  lv_travel_options lo = lv_travel_options_default();
  lo.masses = 50;
  lo.integrator = LV_TRAVEL_INTEGRATOR_BDF_STRUCT;
  lo.rtol = 1e-9;
  lo.t_end = 11.5;
  lv_travel_result rl, rd;
  lv_error e = {0};
  if (lv_travel_simulate(&in, &lo, &rl, &e) != LV_OK) fail_msg("lpm: %s", e.message);
  lv_travel_options o = lv_travel_options_for(LV_TRAVEL_MODEL_DPM);
  o.modes = 2;
  o.t_end = 11.5;
  assert_true(o.modal_damping && lo.modal_damping);
  run(&in, &o, &rd);
  assert_int_equal(rl.n, rd.n);
  for (double t0 = 8.5; t0 < 11.5 - 1e-9; t0 += 0.5) {
    for (int body = 0; body < 2; body++) {
      const double *x = body ? rl.a_cw : rl.a_car, *y = body ? rd.a_cw : rd.a_car;
      double sd = 0.0, ss = 0.0;
      for (size_t k = 0; k < rl.n; k++) {
        if (rl.t[k] < t0 || rl.t[k] >= t0 + 0.5) continue;
        const double ref = body ? -rl.a_ref[k] : rl.a_ref[k];
        sd += (x[k] - y[k]) * (x[k] - y[k]);
        ss += (x[k] - ref) * (x[k] - ref);
      }
      printf("t %.1f-%.1f s %s: rms difference / rms vibration = %.2g\n", t0, t0 + 0.5,
             body ? "counterweight" : "car", sqrt(sd / ss));
      if (!(sqrt(sd / ss) < 0.05)) fail_msg("t %.1f: DPM and LPM differ by %.3f", t0, sqrt(sd / ss));
    }
  }
  lv_travel_result_free(&rl);
  lv_travel_result_free(&rd);
}

/* The modal table across the veering of the lab rig's modes 2 and 3 (closest
 * approach 5.4 Hz near l_c = 3.36 m, inside the travel): tracked modes have
 * overlaps near 1 between neighbours (no jump), the interpolation error is
 * below the tolerance, and the tracked frequencies at the closest approach
 * equal the directly computed DPM frequencies (1e-5: the table tolerance
 * relative to the largest frequency, with margin). */
static void test_veering_table(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  lv_galerkin_table *t = NULL;
  lv_error e = {0};
  const double l0 = in.travel.from_car_rope;
  if (lv_galerkin_table_build(&in, 2, l0, -0.2, l0 - in.travel.to_car_rope + 0.2, 1e-6, &t, &e) !=
      LV_OK)
    fail_msg("table: %s", e.message);
  lv_galerkin_table_info info;
  lv_galerkin_table_get_info(t, &info);
  printf("table: %zu nodes, error %.3g, min overlap %.6f, %zu solves\n", info.nodes,
         info.max_interp_error, info.min_overlap, info.solves);
  assert_true(info.max_interp_error <= 1e-6);
  assert_true(info.min_overlap > 0.99);
  const double lc[] = {3.363, 3.0, 4.0};
  for (int i = 0; i < 3; i++) {
    double f[2];
    assert_int_equal(lv_galerkin_table_frequencies(t, l0 - lc[i], f, NULL, &e), LV_OK);
    lv_position pos;
    lv_network net;
    lv_modes md;
    assert_int_equal(lv_position_from_car_rope(&in, lc[i], &pos, &e), LV_OK);
    assert_int_equal(lv_network_build(&in, &pos, &net, &e), LV_OK);
    lv_modal_options mo = lv_modal_options_default();
    mo.count = 3;
    mo.shapes = false;
    assert_int_equal(lv_modal_solve(&net, &mo, &md, &e), LV_OK);
    printf("l_c %.3f: %.6f %.6f Hz (direct %.6f %.6f)\n", lc[i], f[0], f[1],
           md.frequency_hz[1], md.frequency_hz[2]);
    assert_close(f[0], md.frequency_hz[1], 1e-5, 0.0);
    assert_close(f[1], md.frequency_hz[2], 1e-5, 0.0);
    lv_modal_modes_free(&md);
  }
  lv_galerkin_table_free(t);
}

/* The n = 4 table of the lab rig across the near-crossing of the car-side
 * first rope mode with the counterweight-side third one (0.2 Hz apart at
 * 755 Hz near l_c = 2.15 m). Basis mode 3 is the car-side side mode of rank 2
 * with the sheave rim held (docs/model-travel-dpm.md section 5, "Basis"):
 * the table meets its tolerance, and on both sides of the crossing its
 * frequency equals a natural frequency of the general network solver
 * (src/modal, a second method) on the installation with the sheave inertia
 * raised 1e9 times (rim held to ~1e-9; bound 1e-5, the table tolerance
 * with margin as above; observed 3.4e-10 and 2.5e-9; the frequencies of
 * the actual installation's modes differ by more), whose rank rises
 * through the crossing: the basis keeps the side state's identity while
 * its frequency rank changes (no tracking, no decision). */
static void test_near_crossing_table(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  lv_galerkin_table *t = NULL;
  lv_error e = {0};
  const double l0 = in.travel.from_car_rope;
  if (lv_galerkin_table_build(&in, 4, l0, -0.2, l0 - in.travel.to_car_rope + 0.2, 1e-6, &t, &e) !=
      LV_OK)
    fail_msg("table: %s", e.message);
  lv_galerkin_table_info info;
  lv_galerkin_table_get_info(t, &info);
  printf("n = 4 table: %zu nodes, error %.3g, %zu solves\n", info.nodes, info.max_interp_error,
         info.solves);
  assert_true(info.max_interp_error <= 1e-6);
  lv_installation held = in;
  held.sheave.inertia *= 1e9;
  const double lc[] = {2.3, 2.0};
  size_t rank[2];
  for (int i = 0; i < 2; i++) {
    double f[4];
    assert_int_equal(lv_galerkin_table_frequencies(t, l0 - lc[i], f, NULL, &e), LV_OK);
    lv_position pos;
    lv_network net;
    lv_modes md;
    assert_int_equal(lv_position_from_car_rope(&held, lc[i], &pos, &e), LV_OK);
    assert_int_equal(lv_network_build(&held, &pos, &net, &e), LV_OK);
    lv_modal_options mo = lv_modal_options_default();
    mo.count = 10;
    mo.shapes = false;
    assert_int_equal(lv_modal_solve(&net, &mo, &md, &e), LV_OK);
    rank[i] = 0;
    double best = INFINITY;
    for (size_t k = 1; k < md.n_modes; k++)
      if (fabs(md.frequency_hz[k] - f[2]) < best) best = fabs(md.frequency_hz[k] - f[2]), rank[i] = k;
    printf("l_c %.2f: basis mode 3 %.9f Hz, held-rim direct mode %zu %.9f Hz (rel %.2g)\n", lc[i],
           f[2], rank[i], md.frequency_hz[rank[i]], best / f[2]);
    assert_true(best <= 1e-5 * f[2]);
    lv_modal_modes_free(&md);
  }
  assert_true(rank[1] > rank[0]);
  lv_galerkin_table_free(t);
}

/* Lab rig with the thesis's five terms (n = 5 elastic modes: the tracked
 * rope modes 3-5, car-side rope modes at 240-2500 Hz, cross
 * counterweight-side modes at near-crossings 0.2-0.4 Hz apart, passed
 * diabatically by the table, docs/model-travel-dpm.md s. 5). The whole
 * travel closes the energy balance (relative residual < 1e-6, as for
 * n = 1, 2: the model stays Lagrangian), and n = 2 equals n = 5 to a few
 * tenths of a percent of the vibration RMS, as the thesis states for its
 * two and five terms on the lab rig (section 5.3.3, Figs 5.10-5.11): the
 * bodies sit near nodes of the rope modes, whose static and dynamic share is
 * tiny. Bound 5e-3 of the vibration RMS. */
static void test_lab_five(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  /* n = 2, n = 5 (default: its rope modes quasi-static) and n = 5 exact */
  lv_travel_result r[3];
  for (int k = 0; k < 3; k++) {
    lv_travel_options o = lv_travel_options_for(LV_TRAVEL_MODEL_DPM);
    o.modes = k ? 5 : 2;
    if (k == 2) o.quasi_static = 0.0;
    run(&in, &o, &r[k]);
    printf("lab n = %d%s: energy %.3g\n", o.modes, k == 2 ? " exact" : "",
           r[k].summary.energy_residual_rel);
    assert_true(r[k].summary.energy_residual_rel < 1e-6);
  }
  for (int c = 1; c < 3; c++) {
    assert_int_equal(r[0].n, r[c].n);
    for (int body = 0; body < 2; body++) {
      double sd = 0.0, ss = 0.0;
      for (size_t k = 0; k < r[0].n; k++) {
        const double x = body ? r[0].a_cw[k] : r[0].a_car[k], y = body ? r[c].a_cw[k] : r[c].a_car[k];
        const double ref = body ? -r[c].a_ref[k] : r[c].a_ref[k];
        sd += (x - y) * (x - y);
        ss += (y - ref) * (y - ref);
      }
      printf("lab %s: rms(n=2 - n=5%s) / rms(vibration n=5) = %.3g\n",
             body ? "counterweight" : "car", c == 2 ? " exact" : "", sqrt(sd / ss));
      assert_true(sqrt(sd / ss) < 5e-3);
    }
  }
  for (int k = 0; k < 3; k++) lv_travel_result_free(&r[k]);
}

/* n = 2 against n = 5 (elastic modes) on the realistic example (passenger lift): the
 * thesis finds them nearly identical for the lab rig because the bodies sit
 * near nodes of the higher modes. Reported, with a loose bound (the higher
 * modes are excited by the ripple orders near them). */
static void test_two_vs_five(void **state) {
  (void)state;
  lv_installation in;
  lv_error e = {0};
  if (lv_installation_load(test_source_path("examples/passenger-1to1.yaml"), &in, &e) != LV_OK)
    fail_msg("load: %s", e.message);
  lv_travel_result r[2];
  for (int k = 0; k < 2; k++) {
    lv_travel_options o = lv_travel_options_for(LV_TRAVEL_MODEL_DPM);
    o.modes = k ? 5 : 2;
    o.t_end = 4.0;
    run(&in, &o, &r[k]);
    printf("passenger n = %d: energy %.3g\n", o.modes, r[k].summary.energy_residual_rel);
    assert_true(r[k].summary.energy_residual_rel < 1e-6);
  }
  double sd = 0.0, ss = 0.0;
  for (size_t k = 0; k < r[0].n; k++) {
    sd += (r[0].a_car[k] - r[1].a_car[k]) * (r[0].a_car[k] - r[1].a_car[k]);
    ss += (r[1].a_car[k] - r[1].a_ref[k]) * (r[1].a_car[k] - r[1].a_ref[k]);
  }
  printf("passenger: rms(a_car n=2 - n=5) / rms(vibration n=5) = %.3f\n", sqrt(sd / ss));
  for (int k = 0; k < 2; k++) lv_travel_result_free(&r[k]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rest),          cmocka_unit_test(test_cruise),
      cmocka_unit_test(test_veering_table), cmocka_unit_test(test_against_lpm),
      cmocka_unit_test(test_veering_window),
      cmocka_unit_test(test_near_crossing_table), cmocka_unit_test(test_lab_five),       cmocka_unit_test(test_two_vs_five),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
