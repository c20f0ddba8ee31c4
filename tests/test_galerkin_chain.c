/* The closed-form 1:1 modal solver of the DPM table (src/galerkin/chain.c)
 * against the general network solver (src/modal/dpm.c: Wittrick-Williams
 * count, Brent, SVD null space; an independent method) at random positions
 * of the three plain 1:1 examples: every frequency up to several kHz, the
 * count below a trial frequency, the span coefficients and the rim
 * displacement of the unit-modal-mass shapes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "galerkin/galerkin_internal.h"
#include "liftvib/liftvib.h"
#include "test_support.h"

static void check_example(const char *file, size_t nmodes) {
  lv_installation in;
  lv_error e = {0};
  if (lv_installation_load(test_source_path(file), &in, &e) != LV_OK) fail_msg("%s", e.message);
  unsigned long long s = 17ULL;
  double werr = 0.0, cerr = 0.0;
  for (int p = 0; p < 6; p++) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u = (double)(s >> 11) / 9007199254740992.0;
    const double lt = in.rope.length, lc = lt * (0.03 + 0.94 * u);
    lv_position pos;
    lv_network net;
    if (lv_position_from_car_rope(&in, lc, &pos, &e) != LV_OK ||
        lv_network_build(&in, &pos, &net, &e) != LV_OK)
      fail_msg("%s", e.message);
    lv_modal_options o = lv_modal_options_default();
    o.count = nmodes + 1;
    o.shapes = true;
    o.shape_points = 2;
    o.no_modal_mass = true;
    lv_modes md;
    if (lv_modal_solve(&net, &o, &md, &e) != LV_OK) fail_msg("%s", e.message);
    gk_chain ch;
    gk_chain_init(&ch, &in, pos.car_rope, pos.counterweight_rope);
    const int sh = lv_network_find_coord(&net, "sheave");
    double w = 0.0;
    for (size_t k = 1; k <= nmodes; k++) {
      const double wd = 2.0 * M_PI * md.frequency_hz[k];
      w = gk_chain_root(&ch, k, w);
      werr = fmax(werr, fabs(w - wd) / wd);
      /* the count just below and above the frequency */
      assert_int_equal(gk_chain_count_below(&ch, wd * (1.0 - 1e-9)), k - 1);
      assert_int_equal(gk_chain_count_below(&ch, wd * (1.0 + 1e-9)), k);
      double cf[4], delta;
      gk_chain_shape(&ch, w, cf, &delta);
      const double *ref = md.dpm_coef + k * 2 * md.n_spans;
      const double dref = in.sheave.radius * md.coord_shape[k * md.n_coords + (size_t)sh];
      /* relative to the shape's largest coefficient */
      double sc = fabs(dref);
      for (int j = 0; j < 4; j++) sc = fmax(sc, fabs(ref[j]));
      for (int j = 0; j < 4; j++) cerr = fmax(cerr, fabs(cf[j] - ref[j]) / sc);
      cerr = fmax(cerr, fabs(delta - dref) / sc);
    }
    lv_modal_modes_free(&md);
  }
  printf("%s: %zu modes, frequency error %.3g, shape error %.3g\n", file, nmodes, werr, cerr);
  /* both solvers converge to rounding (observed 1.2e-14 and 2.8e-12) */
  assert_true(werr < 1e-12);
  assert_true(cerr < 1e-9);
}

/* The side modes with the sheave rim held (gk_chain_side_root, the basis's
 * rope modes) against the general network solver on the installation with
 * the sheave inertia raised 1e12 times (the rim held to ~1e-12): its
 * elastic spectrum is the union of the two sides' spectra, so the first
 * nmodes of the two side lists merged by frequency equal its modes 1..nmodes
 * (bound 1e-9: the held rim's residual motion and both solvers' rounding;
 * observed in the printout). */
static void check_sides(const char *file, size_t nmodes) {
  lv_installation in;
  lv_error e = {0};
  if (lv_installation_load(test_source_path(file), &in, &e) != LV_OK) fail_msg("%s", e.message);
  lv_installation held = in;
  held.sheave.inertia *= 1e12;
  unsigned long long s = 29ULL;
  double werr = 0.0;
  for (int p = 0; p < 4; p++) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u = (double)(s >> 11) / 9007199254740992.0;
    const double lt = in.rope.length, lc = lt * (0.03 + 0.94 * u);
    lv_position pos;
    lv_network net;
    if (lv_position_from_car_rope(&held, lc, &pos, &e) != LV_OK ||
        lv_network_build(&held, &pos, &net, &e) != LV_OK)
      fail_msg("%s", e.message);
    lv_modal_options o = lv_modal_options_default();
    o.count = nmodes + 1;
    o.shapes = false;
    o.no_modal_mass = true;
    lv_modes md;
    if (lv_modal_solve(&net, &o, &md, &e) != LV_OK) fail_msg("%s", e.message);
    gk_chain ch;
    gk_chain_init(&ch, &in, pos.car_rope, pos.counterweight_rope);
    size_t r[2] = {1, 1};
    for (size_t k = 1; k <= nmodes; k++) {
      const double wc = gk_chain_side_root(&ch, 0, r[0]), ww = gk_chain_side_root(&ch, 1, r[1]);
      const int sd = ww < wc ? 1 : 0;
      const double w = sd ? ww : wc, wd = 2.0 * M_PI * md.frequency_hz[k];
      r[sd]++;
      werr = fmax(werr, fabs(w - wd) / wd);
    }
    lv_modal_modes_free(&md);
  }
  printf("%s: %zu held-rim side modes, frequency error %.3g\n", file, nmodes, werr);
  assert_true(werr < 1e-9);
}

static void test_sides(void **state) {
  (void)state;
  check_sides("examples/lab-1to1.yaml", 40);
  check_sides("examples/passenger-1to1.yaml", 120);
  check_sides("examples/office-45m-1to1.yaml", 120);
}

/* The closest approach of two eigenvalue curves (gk_chain_closest_approach,
 * the per-crossing diabatic decision of the table): the passenger lift's
 * modes 11 and 12 near rho = 7.08 m (the 308/314 Hz pair whose coupling sits
 * at the threshold 2e-3). From three starting points across the window the
 * minimiser finds the same value (1e-12 relative; the separation is a
 * difference of frequencies, each exact to ~4e-16, so its rounding is
 * ~2e-13 of it) and position (1e-6 m: at a flat minimum the position is
 * fixed only to about the square root of the value's rounding times the
 * approach's width, ~8 mm; observed 1.7e-8 m):
 * the decision is a property of the crossing, not of the point asking; and
 * the value is the least separation of a brute-force scan of 20001 points
 * over +-2 mm around it (not below it; above it by at most the scan's
 * quadratic miss, bound 1e-9 relative). */
static void test_closest_approach(void **state) {
  (void)state;
  lv_installation in;
  lv_error e = {0};
  if (lv_installation_load(test_source_path("examples/passenger-1to1.yaml"), &in, &e) != LV_OK)
    fail_msg("%s", e.message);
  const double l0 = in.travel.from_car_rope, lt = in.rope.length;
  const double x0[3] = {6.96, 7.08, 7.24};
  double rs[3], cs[3];
  for (int i = 0; i < 3; i++) {
    cs[i] = gk_chain_closest_approach(&in, l0, 11, 12, 6.95, x0[i], 7.25, &rs[i]);
    printf("from %.2f m: closest approach at rho = %.12f m, separation %.15g\n", x0[i], rs[i], cs[i]);
    assert_true(cs[i] > 0.0);
  }
  for (int i = 1; i < 3; i++) {
    assert_true(fabs(rs[i] - rs[0]) < 1e-6);
    assert_true(fabs(cs[i] - cs[0]) < 1e-12 * cs[0]);
  }
  double smin = INFINITY;
  for (int k = 0; k <= 20000; k++) {
    const double rho = rs[0] - 2e-3 + 4e-3 * k / 20000.0;
    gk_chain ch;
    gk_chain_init(&ch, &in, l0 - rho, lt - l0 + rho);
    const double w1 = gk_chain_root(&ch, 11, 0.0), w2 = gk_chain_root(&ch, 12, w1);
    smin = fmin(smin, (w2 * w2 - w1 * w1) / (2.0 * w1 * w2));
  }
  printf("scan minimum %.15g (%.2g above)\n", smin, smin / cs[0] - 1.0);
  assert_true(smin >= cs[0] * (1.0 - 1e-12));
  assert_true(smin <= cs[0] * (1.0 + 1e-9));
  /* the pair's coupling at its crossing, about the threshold (docs) */
  assert_true(cs[0] > 1.5e-3 && cs[0] < 2.5e-3);
}

static void test_lab(void **state) {
  (void)state;
  check_example("examples/lab-1to1.yaml", 40);
}

static void test_passenger(void **state) {
  (void)state;
  check_example("examples/passenger-1to1.yaml", 120);
}

static void test_office(void **state) {
  (void)state;
  check_example("examples/office-45m-1to1.yaml", 120);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_lab),
      cmocka_unit_test(test_passenger),
      cmocka_unit_test(test_office),
      cmocka_unit_test(test_sides),
      cmocka_unit_test(test_closest_approach),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
