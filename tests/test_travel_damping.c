/* Modal damping of the LPM/FE travel model (issue 5, item 1;
 * docs/model-damping.md): the damped elastic modes get the total ratio
 * damping.modal_ratio, the others keep the point dampers' share, the table
 * meets its interpolation bound, and the energy balance closes with the modal
 * damping's dissipation. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "liftvib/liftvib.h"
#include "test_support.h"

#define MAXM 256

typedef struct {
  double f[MAXM], z[MAXM];
  size_t n;
} damped;

static damped linear(const lv_installation *in, int masses, bool modal) {
  damped d;
  lv_error e = {0};
  if (lv_travel_linear_damping(in, masses, in->travel.from_car_rope, modal, d.f, d.z, &d.n, &e) !=
      LV_OK)
    fail_msg("linear damping: %s", e.message);
  return d;
}

/* Eigenvalues of the damped linearisation at rest (lab rig and passenger
 * example, N = 1 and 20): with modal damping the lowest modal_modes elastic
 * modes have exactly zeta = modal_ratio, up to (i) the coupling of the modes
 * by the point dampers' off-diagonal terms, which changes Re(lambda) only at
 * third order and |lambda| at second, O(zeta^2) ~ 1e-3 relative, and (ii) the
 * linearisation being about the stretched static state with gravity while the
 * modes are those of the undeformed rope (as the DPM's), a strain-order
 * difference m g / EA ~ 1e-3. Bound: 1 % of zeta. Without modal damping the
 * ratio is the point dampers' share alone, smaller. The modes above
 * modal_modes keep the point-damper ratio: the modal damping of the lower
 * modes does not reach them (mass orthogonality; same second-order bound). */
static void test_linear_ratio(void **state) {
  (void)state;
  const char *files[] = {NULL, "examples/passenger-1to1.yaml"};
  const int masses[] = {1, 20};
  for (size_t fi = 0; fi < 2; fi++) {
    lv_installation in;
    lv_error e = {0};
    if (!files[fi]) lv_installation_default(&in);
    else if (lv_installation_load(test_source_path(files[fi]), &in, &e) != LV_OK)
      fail_msg("%s", e.message);
    const double zeta = in.damping.modal_ratio;
    const size_t nm = (size_t)in.damping.modal_modes;
    for (size_t mi = 0; mi < 2; mi++) {
      damped on = linear(&in, masses[mi], true), off = linear(&in, masses[mi], false);
      assert_int_equal(on.n, off.n);
      assert_true(on.n >= nm + (masses[mi] > 1 ? 1 : 0));
      for (size_t k = 0; k < on.n && k < nm + 3; k++) {
        print_message("%s N = %d mode %zu: %.3f Hz, zeta %.6f (point dampers only %.6f)\n",
                      files[fi] ? "passenger" : "lab", masses[mi], k + 1, on.f[k], on.z[k],
                      off.z[k]);
        if (k < nm) {
          assert_close(on.z[k], zeta, 1e-2, 0.0);
          assert_true(off.z[k] < on.z[k]);
        } else {
          assert_close(on.z[k], off.z[k], 1e-2, 1e-6);
        }
      }
    }
  }
}

/* damping.modal_modes = 2: modes 3 and 4 of the 5-DOF model keep the point
 * dampers' ratio, modes 1 and 2 get zeta (bounds as above). */
static void test_modal_modes_key(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  in.damping.modal_modes = 2;
  damped on = linear(&in, 1, true), off = linear(&in, 1, false);
  assert_int_equal(on.n, 4);
  for (size_t k = 0; k < 4; k++) {
    print_message("modal_modes 2, mode %zu: zeta %.6f (point only %.6f)\n", k + 1, on.z[k],
                  off.z[k]);
    if (k < 2) assert_close(on.z[k], in.damping.modal_ratio, 1e-2, 0.0);
    else assert_close(on.z[k], off.z[k], 1e-2, 1e-6);
  }
  /* modal_ratio 0: nothing added (no table at all) */
  in.damping.modal_ratio = 0.0;
  in.damping.modal_modes = 0;
  damped z0 = linear(&in, 1, true), z1 = linear(&in, 1, false);
  for (size_t k = 0; k < 4; k++) assert_close(z0.z[k], z1.z[k], 1e-9, 1e-12);
}

/* The table over the travel meets its bound LV_TRAVEL_MODAL_TOL everywhere
 * outside unresolved near-crossings, and there are none on the lab rig and
 * the passenger example (the bisection resolves the avoided crossings). */
static void test_table(void **state) {
  (void)state;
  const char *files[] = {NULL, "examples/passenger-1to1.yaml"};
  for (size_t fi = 0; fi < 2; fi++) {
    lv_installation in;
    lv_error e = {0};
    if (!files[fi]) lv_installation_default(&in);
    else if (lv_installation_load(test_source_path(files[fi]), &in, &e) != LV_OK)
      fail_msg("%s", e.message);
    const int masses[] = {1, 50};
    for (size_t mi = 0; mi < 2; mi++) {
      lv_travel_modal_info info;
      if (lv_travel_modal_damping_info(&in, masses[mi], &info, &e) != LV_OK)
        fail_msg("%s", e.message);
      print_message("%s N = %d: %zu nodes (finest %.2e m), error %.2e, %zu crossing intervals "
                    "(%.2e), %zu iterations\n",
                    files[fi] ? "passenger" : "lab", masses[mi], info.nodes, info.min_interval,
                    info.max_interp_error, info.crossing_intervals, info.crossing_error,
                    info.iterations);
      assert_true(info.max_interp_error <= LV_TRAVEL_MODAL_TOL);
      assert_int_equal(info.crossing_intervals, 0);
      assert_int_equal(info.modes, 4);
    }
  }
}

/* Whole travel, N = 50 (structured BDF), modal damping on: the energy
 * balance closes (the modal dissipation is integrated with the rest;
 * bound 1e-6 relative as for every travel), the modal damping dissipates
 * (more than the point dampers alone) and the mean cruise torque is the
 * point-damper value: the modal force has no rho component, its only
 * torque comes through the damping of the quasi-static drift of the
 * elongations (w_dot ~ m g v / EA ~ 3e-4 m/s, a small fraction of it modal):
 * bound 1e-4 relative (3e-3 N m), observed 2e-7. */
static void test_energy_n50(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  double dis[2], tq[2];
  for (int modal = 0; modal < 2; modal++) {
    lv_travel_options o = lv_travel_options_default();
    o.masses = 50;
    o.integrator = LV_TRAVEL_INTEGRATOR_BDF_STRUCT;
    o.rtol = 1e-9;
    o.modal_damping = modal;
    lv_travel_result r;
    lv_error e = {0};
    if (lv_travel_simulate(&in, &o, &r, &e) != LV_OK) fail_msg("simulate: %s", e.message);
    const lv_travel_summary *s = &r.summary;
    double t = 0.0;
    size_t c = 0;
    for (size_t k = 0; k < r.n; k++)
      if (r.t[k] >= s->t_cruise0 + 2.0 && r.t[k] <= s->t_cruise1) t += r.torque[k], c++;
    tq[modal] = t / (double)c;
    dis[modal] = s->dissipated;
    print_message("N = 50, modal %d: energy residual %.3g, dissipated %.6g J, cruise torque "
                  "%.6f N m, table %zu nodes (error %.2e), %ld steps\n",
                  modal, s->energy_residual_rel, s->dissipated, tq[modal], s->modal_nodes,
                  s->modal_interp_error, s->steps);
    assert_true(s->energy_residual_rel < 1e-6);
    if (modal) assert_true(s->modal_nodes > 0);
    lv_travel_result_free(&r);
  }
  assert_true(dis[1] > dis[0]);
  assert_close(tq[1], tq[0], 1e-4, 0.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_linear_ratio),
      cmocka_unit_test(test_modal_modes_key),
      cmocka_unit_test(test_table),
      cmocka_unit_test(test_energy_n50),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
