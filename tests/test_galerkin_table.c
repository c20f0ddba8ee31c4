/* Checks of the adaptive modal table of the DPM Galerkin travel model
 * (src/galerkin/table.c, docs/model-travel-dpm.md section 5): the
 * interpolated quantities against a direct computation at random positions
 * (not the midpoints the refinement measured), the locality of the
 * refinement (spacing varying by a large factor where near-crossings need
 * it, coarse elsewhere), the consistency of the identity tracking of the
 * inserted nodes from both neighbours, and the interpolant's derivative. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "galerkin/galerkin_internal.h"
#include "liftvib/liftvib.h"
#include "test_support.h"

#define TOL 1e-6

static lv_galerkin_table *build(const lv_installation *in, int modes) {
  lv_galerkin_table *t = NULL;
  lv_error e = {0};
  const double l0 = in->travel.from_car_rope;
  if (lv_galerkin_table_build(in, modes, l0, -0.2, l0 - in->travel.to_car_rope + 0.2, TOL, &t,
                              &e) != LV_OK)
    fail_msg("table: %s", e.message);
  return t;
}

/* Offsets and sizes of the error groups (one vector or matrix of one side,
 * the modal damping, the frequencies), as the table's error measure. */
static size_t groups(const gk_layout *L, size_t *off, size_t *cnt) {
  size_t g = 0;
  for (int s = 0; s < 2; s++) {
    for (int w = 0; w < GK_NVEC; w++, g++) off[g] = gk_vec(L, s, w), cnt[g] = L->m;
    for (int w = 0; w < GK_NMAT; w++, g++) off[g] = gk_mat(L, s, w), cnt[g] = L->m * L->m;
  }
  off[g] = gk_cm(L), cnt[g++] = L->m;
  off[g] = gk_w(L), cnt[g++] = L->m;
  return g;
}

/* Largest relative error of the interpolant against the direct computation
 * at np random positions (fixed seed), relative to each group's largest
 * magnitude over the nodes (the table's own measure). */
static double random_error(const lv_galerkin_table *t, double lo, double hi, int np) {
  const gk_layout *L = gk_table_layout(t);
  const size_t len = L->len;
  double *ip = malloc((size_t)np * len * sizeof *ip), *dv = malloc((size_t)np * len * sizeof *dv);
  assert_non_null(ip);
  assert_non_null(dv);
  unsigned long long s = 20261212ULL;
  lv_error e = {0};
  for (int k = 0; k < np; k++) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u = (double)(s >> 11) / 9007199254740992.0;
    const double rho = lo + (hi - lo) * u;
    assert_int_equal(gk_table_eval(t, rho, ip + (size_t)k * len, NULL), 0);
    if (gk_table_direct(t, rho, dv + (size_t)k * len, &e) != LV_OK) fail_msg("direct: %s", e.message);
  }
  size_t off[2 * (GK_NVEC + GK_NMAT) + 2], cnt[2 * (GK_NVEC + GK_NMAT) + 2];
  const size_t ng = groups(L, off, cnt);
  const double *x;
  const size_t nn = gk_table_nodes(t, &x);
  double *nv = malloc(len * sizeof *nv), scale[2 * (GK_NVEC + GK_NMAT) + 2] = {0};
  assert_non_null(nv);
  for (size_t i = 0; i < nn; i++) {
    assert_int_equal(gk_table_eval(t, x[i], nv, NULL), 0); /* the node's values */
    for (size_t g = 0; g < ng; g++)
      for (size_t c = 0; c < cnt[g]; c++) scale[g] = fmax(scale[g], fabs(nv[off[g] + c]));
  }
  double worst = 0.0;
  for (size_t g = 0; g < ng; g++) {
    double d = 0.0;
    for (int k = 0; k < np; k++)
      for (size_t c = 0; c < cnt[g]; c++) {
        const size_t i = (size_t)k * len + off[g] + c;
        d = fmax(d, fabs(ip[i] - dv[i]));
      }
    if (scale[g] > 0.0) worst = fmax(worst, d / scale[g]);
  }
  free(nv);
  free(ip);
  free(dv);
  return worst;
}

/* The lab rig with n = 4 elastic modes (5 before issue 17 counted the rigid
 * body): its car-side rope modes cross counterweight-side ones. The basis
 * holds them as side modes with the sheave rim held (section 5, "Basis"),
 * smooth in rho, so the near-crossings need no refinement: no interval is
 * bisected below half the initial spacing (before the side modes, the
 * tracked eigenvectors with their diabatic blend windows needed intervals
 * down to 0.67 mm, 854 nodes), and the grid has at most twice n = 2's
 * nodes. Every inserted node is tracked to the same states from both
 * neighbours (overlap 1 to rounding; 0.999 excludes any change of
 * identity, sign or diabatic state, which gives <= 0.75). At 300 random
 * positions the interpolant agrees with the direct computation within 2 x
 * the tolerance: the refinement bounds the error at every interval
 * midpoint, where the quintic Hermite error kernel u^3 (1-u)^3 is largest,
 * but the node derivatives' own error (same order h^6) may put an
 * interval's maximum off the midpoint; a factor 2 allows that. */
static void test_lab_five(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  lv_galerkin_table *t = build(&in, 4);
  lv_galerkin_table_info info;
  lv_galerkin_table_get_info(t, &info);
  double hmin, hmax, agree;
  gk_table_grid(t, &hmin, &hmax, &agree);
  const double l0 = in.travel.from_car_rope;
  const double err = random_error(t, -0.2, l0 - in.travel.to_car_rope + 0.2, 300);
  printf("lab n = 4: %zu nodes, midpoint error %.3g, spacing %.3g..%.3g m (x%.0f), agree %.12f, "
         "random-position error %.3g\n",
         info.nodes, info.max_interp_error, hmin, hmax, hmax / hmin, agree, err);
  assert_true(info.max_interp_error <= TOL);
  assert_true(hmin >= 0.25 * hmax);
  assert_true(info.nodes <= 2 * 59);
  assert_true(agree > 0.999);
  assert_true(err <= 2.0 * TOL);
  lv_galerkin_table_free(t);
}

/* Lab rig with n = 2 elastic modes: no near-crossing among the tracked modes (the modes
 * 1-2 veering is wide and smooth), so no interval needs refining below the
 * initial spacing's half (the refinement is local, not global), and the
 * interpolant agrees with the direct computation as above. */
static void test_lab_three(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  lv_galerkin_table *t = build(&in, 2);
  lv_galerkin_table_info info;
  lv_galerkin_table_get_info(t, &info);
  double hmin, hmax, agree;
  gk_table_grid(t, &hmin, &hmax, &agree);
  const double l0 = in.travel.from_car_rope;
  const double err = random_error(t, -0.2, l0 - in.travel.to_car_rope + 0.2, 200);
  printf("lab n = 2: %zu nodes, midpoint error %.3g, spacing %.3g..%.3g m, random-position "
         "error %.3g\n", info.nodes, info.max_interp_error, hmin, hmax, err);
  assert_true(info.max_interp_error <= TOL);
  assert_true(hmin >= 0.25 * hmax);
  assert_true(agree > 0.999);
  assert_true(err <= 2.0 * TOL);
  lv_galerkin_table_free(t);
}

/* The passenger example with n = 4 elastic modes (its near-crossing pairs are strongly
 * coupled and followed by the eigenvector): tolerance met, interpolant
 * against the direct computation as above, and the interpolated and the
 * directly computed frequencies (lv_galerkin_table_frequencies) within the
 * tolerance relative to the highest one (the measure of the frequency
 * group). */
static void test_passenger_five(void **state) {
  (void)state;
  lv_installation in;
  lv_error e = {0};
  if (lv_installation_load(test_source_path("examples/passenger-1to1.yaml"), &in, &e) != LV_OK)
    fail_msg("load: %s", e.message);
  lv_galerkin_table *t = build(&in, 4);
  lv_galerkin_table_info info;
  lv_galerkin_table_get_info(t, &info);
  const double l0 = in.travel.from_car_rope, lo = -0.2, hi = l0 - in.travel.to_car_rope + 0.2;
  const double err = random_error(t, lo, hi, 150);
  printf("passenger n = 4: %zu nodes, midpoint error %.3g, random-position error %.3g\n",
         info.nodes, info.max_interp_error, err);
  assert_true(info.max_interp_error <= TOL);
  assert_true(err <= 2.0 * TOL);
  for (int k = 0; k <= 10; k++) {
    const double rho = lo + (hi - lo) * (k + 0.37) / 11.0;
    double fi[4], fd[4];
    assert_int_equal(lv_galerkin_table_frequencies(t, rho, fi, fd, &e), LV_OK);
    const double ftop = fmax(fmax(fd[0], fd[1]), fmax(fd[2], fd[3]));
    for (int j = 0; j < 4; j++)
      if (!(fabs(fi[j] - fd[j]) <= 2.0 * TOL * ftop))
        fail_msg("rho %g: mode %d %.9f Hz interpolated, %.9f direct", rho, j + 1, fi[j], fd[j]);
  }
  lv_galerkin_table_free(t);
}

/* Every mode count n = 1..12 (elastic modes) on the three plain 1:1
 * examples (the other 1:1 examples, with compensation ropes or a diverting
 * pulley, are not plain 1:1: lv_galerkin_supports excludes them by design),
 * over the simulation's whole range: the table builds with its error
 * control converged (midpoint error below the tolerance, every inserted
 * node tracked alike from both neighbours), and at random positions the
 * interpolant equals the direct modal solves (the tracked eigenvectors and
 * the held-rim side modes computed at that position, gk_table_direct)
 * within 2 x the tolerance (as above). Before the side-mode basis
 * (section 5, "Basis") the passenger and office lifts failed for n = 10..12
 * (a near-crossing pair whose coupling sat on the diabatic threshold, then
 * hundreds of near-crossings of the climbing car-side modes at the top:
 * 16 k nodes and 53 s for office n = 10). Then the windows where the
 * tracking of the eigenvectors was hardest: lab rho 0.75..1.0 m;
 * passenger 9.8..10.4 m (a strongly coupled veering of its modes 5-6 at
 * 124 Hz, 25 cm wide), 6.8..7.3 m and 4.9..5.6 m (strongly coupled
 * veerings narrower than the coarse step; a pair at 308/314 Hz whose
 * coupling, 2.0e-3, sits on the diabatic decision's threshold CPL_CRIT,
 * decided once per crossing: pair_diabatic); office 45.0..47.25 m (the end
 * of the travel). The tracked eigenvectors are the two body modes
 * (n >= 2), so these windows now test their tracking among the rope
 * modes. */
static void test_all_counts(void **state) {
  (void)state;
  lv_installation lab, pas, off;
  lv_error e = {0};
  lv_installation_default(&lab);
  if (lv_installation_load(test_source_path("examples/passenger-1to1.yaml"), &pas, &e) != LV_OK ||
      lv_installation_load(test_source_path("examples/office-45m-1to1.yaml"), &off, &e) != LV_OK)
    fail_msg("load: %s", e.message);
  struct {
    const char *name;
    const lv_installation *in;
    double lo, hi;
    int np;
  } cs[] = {{"lab", &lab, 0, 0, 24},          {"passenger", &pas, 0, 0, 24},
            {"office", &off, 0, 0, 24},       {"lab", &lab, 0.75, 1.0, 12},
            {"passenger", &pas, 9.8, 10.4, 12}, {"passenger", &pas, 6.8, 7.3, 12},
            {"passenger", &pas, 4.9, 5.6, 12}, {"office", &off, 45.0, 47.25, 12}};
  for (int c = 0; c < 3; c++) gk_dpm_table_range(cs[c].in, &cs[c].lo, &cs[c].hi);
  for (size_t c = 0; c < sizeof cs / sizeof cs[0]; c++)
    for (int n = 1; n <= LV_GALERKIN_MAX_MODES; n++) {
      lv_galerkin_table *t = NULL;
      if (lv_galerkin_table_build(cs[c].in, n, cs[c].in->travel.from_car_rope, cs[c].lo, cs[c].hi,
                                  TOL, &t, &e) != LV_OK)
        fail_msg("%s %g..%g n = %d: %s", cs[c].name, cs[c].lo, cs[c].hi, n, e.message);
      lv_galerkin_table_info info;
      lv_galerkin_table_get_info(t, &info);
      double agree;
      gk_table_grid(t, NULL, NULL, &agree);
      const double err = random_error(t, cs[c].lo, cs[c].hi, cs[c].np);
      printf("%s %g..%g n = %2d: %4zu nodes, midpoint error %.3g, random-position error %.3g, "
             "agree %.9f\n", cs[c].name, cs[c].lo, cs[c].hi, n, info.nodes, info.max_interp_error,
             err, agree);
      assert_true(info.max_interp_error <= TOL);
      assert_true(agree > 0.999);
      assert_true(err <= 2.0 * TOL);
      lv_galerkin_table_free(t);
    }
}

/* The mechanics use the interpolant's rho-derivative as the exact
 * derivative of its values (energy identity). Central differences of the
 * interpolated values with step h = 1e-6 m agree with it to their rounding,
 * eps |f| / h ~ 1e-10 of the largest magnitude, and truncation h^2 f'''/6
 * (negligible on the n = 3 grid's 8.6 cm intervals): bound 1e-8 of the
 * largest value or derivative magnitude (observed ~1e-10). */
static void test_derivative(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  lv_galerkin_table *t = build(&in, 2);
  const gk_layout *L = gk_table_layout(t);
  const size_t len = L->len;
  double *v = malloc(len * sizeof *v), *d = malloc(len * sizeof *d);
  double *vp = malloc(len * sizeof *vp), *vm = malloc(len * sizeof *vm);
  assert_true(v && d && vp && vm);
  const double hs = 1e-6;
  double worst = 0.0;
  for (int k = 0; k < 25; k++) {
    const double rho = -0.1 + 0.19 * k;
    assert_int_equal(gk_table_eval(t, rho, v, d), 0);
    assert_int_equal(gk_table_eval(t, rho + hs, vp, NULL), 0);
    assert_int_equal(gk_table_eval(t, rho - hs, vm, NULL), 0);
    double dmax = 0.0, fmax_ = 0.0;
    for (size_t c = 0; c < len; c++) dmax = fmax(dmax, fabs(d[c])), fmax_ = fmax(fmax_, fabs(v[c]));
    for (size_t c = 0; c < len; c++) {
      const double fd = (vp[c] - vm[c]) / (2.0 * hs);
      worst = fmax(worst, fabs(fd - d[c]) / (dmax + fmax_));
      if (!(fabs(fd - d[c]) <= 1e-8 * (dmax + fmax_)))
        fail_msg("rho %g component %zu: derivative %.12g, central difference %.12g", rho, c, d[c], fd);
    }
  }
  printf("derivative vs central difference: %.3g of the largest magnitude\n", worst);
  free(v);
  free(d);
  free(vp);
  free(vm);
  lv_galerkin_table_free(t);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_lab_five),
      cmocka_unit_test(test_lab_three),
      cmocka_unit_test(test_passenger_five),
      cmocka_unit_test(test_derivative),
      cmocka_unit_test(test_all_counts),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
