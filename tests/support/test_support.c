/* See test_support.h. */
#include "test_support.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdio.h>

const char *test_scratch_path(const char *name) {
  static char buf[8][4096];
  static int k;
  k = (k + 1) % 8;
  snprintf(buf[k], sizeof buf[k], "%s/%s", LIFTVIB_TEST_SCRATCH, name);
  return buf[k];
}

const char *test_source_path(const char *rel) {
  static char buf[8][4096];
  static int k;
  k = (k + 1) % 8;
  snprintf(buf[k], sizeof buf[k], "%s/%s", LIFTVIB_SOURCE_DIR, rel);
  return buf[k];
}

int test_close(double a, double b, double rel_tol, double abs_floor) {
  if (!isfinite(a) || !isfinite(b)) return 0;
  double scale = fabs(b) > abs_floor ? fabs(b) : abs_floor;
  return fabs(a - b) <= rel_tol * scale;
}

lv_modes test_solve_modes(const lv_network *net, lv_modal_model model, int elements, size_t count,
                          bool shapes) {
  lv_modal_options o = lv_modal_options_default();
  o.model = model;
  o.elements = elements;
  o.count = count;
  o.shapes = shapes;
  lv_modes m;
  lv_error e;
  lv_status st = lv_modal_solve(net, &o, &m, &e);
  if (st != LV_OK) fail_msg("%s", e.message);
  return m;
}

void test_richardson_agrees_with_dpm(const lv_network *net, size_t count, double rel_tol) {
  lv_modes d = test_solve_modes(net, LV_MODAL_DPM, 0, count, false);
  lv_modes f1 = test_solve_modes(net, LV_MODAL_FE, 200, count, false);
  lv_modes f2 = test_solve_modes(net, LV_MODAL_FE, 400, count, false);
  for (size_t i = 1; i < count; i++) {
    double rich = (4.0 * f2.frequency_hz[i] - f1.frequency_hz[i]) / 3.0;
    assert_close(rich, d.frequency_hz[i], rel_tol, 0.0);
  }
  lv_modal_modes_free(&d), lv_modal_modes_free(&f1), lv_modal_modes_free(&f2);
}

void test_fe_second_order(const lv_network *net, size_t count, int n_lo, int n_hi,
                          double order_tol) {
  assert_true(count <= 32);
  lv_modes d = test_solve_modes(net, LV_MODAL_DPM, 0, count, false);
  double prev[32] = {0};
  for (int n = n_lo; n <= n_hi; n *= 2) {
    lv_modes f = test_solve_modes(net, LV_MODAL_FE, n, count, false);
    for (size_t i = 1; i < count; i++) {
      double e = (f.frequency_hz[i] - d.frequency_hz[i]) / d.frequency_hz[i];
      assert_true(e > -1e-13); /* upper bound */
      if (n > n_lo && prev[i] > 1e-11) {
        double order = log2(prev[i] / e);
        if (fabs(order - 2.0) > order_tol) fail_msg("mode %zu N=%d: order %.3f", i + 1, n, order);
      }
      prev[i] = e;
    }
    lv_modal_modes_free(&f);
  }
  lv_modal_modes_free(&d);
}

void test_counts_step_at_roots(const lv_network *net, size_t count) {
  lv_modes m = test_solve_modes(net, LV_MODAL_DPM, 0, count, false);
  lv_error e;
  for (size_t i = 1; i < m.n_modes; i++) {
    double w = 2.0 * M_PI * m.frequency_hz[i];
    size_t below = 0, above = 0;
    assert_int_equal(lv_modal_dpm_count_below(net, w * (1 - 1e-9), &below, &e), LV_OK);
    assert_int_equal(lv_modal_dpm_count_below(net, w * (1 + 1e-9), &above, &e), LV_OK);
    assert_int_equal(below, i);
    assert_int_equal(above, i + 1);
  }
  lv_modal_modes_free(&m);
}

double test_brent(double (*f)(double, void *), void *p, double lo, double hi) {
  gsl_function F = {f, p};
  gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  assert_true(f(lo, p) * f(hi, p) < 0.0);
  gsl_root_fsolver_set(s, &F, lo, hi);
  double x = 0.5 * (lo + hi);
  for (int i = 0; i < 200; i++) {
    gsl_root_fsolver_iterate(s);
    x = gsl_root_fsolver_root(s);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 0,
                               1e-15) == GSL_SUCCESS)
      break;
  }
  gsl_root_fsolver_free(s);
  return x;
}
