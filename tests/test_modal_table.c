/* The modal-damping table's force (src/travel/modal_table.c): with few
 * coordinates per mode (nz < 2 nm) it applies each node's operator
 * C = sum_k y_k y_k', otherwise the modes themselves. Both must give the
 * blend (1 - w) C_i v + w C_{i+1} v of the two nodes around rho and its power
 * v' C v, here computed in the test from the tabulated modes directly, at
 * random positions (inside, at nodes, outside the range) and rates, with and
 * without the caller's interval hint (a stale hint must not matter). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "test_support.h"
#include "travel/modal_table.h"

typedef struct {
  size_t nz, nm;
} toy;

/* A smooth family of modes and frequencies over rho in [0, 1]: rotating
 * vectors with a rho-dependent scale, well separated frequencies. */
static lv_status toy_point(void *ctx, double rho, double *y, double *omega, double *x,
                           double *znorm, lv_error *err) {
  (void)err;
  const toy *c = ctx;
  for (size_t k = 0; k < c->nm + 1; k++) {
    omega[k] = 10.0 * (double)(k + 1) * (1.0 + 0.2 * rho);
    znorm[k] = 1.0;
    for (size_t i = 0; i < c->nz; i++) {
      const double v = cos(0.7 * (double)(k + 1) * (double)(i + 1) + rho * (double)(k + 1));
      x[k * c->nz + i] = v;
      if (k < c->nm) y[k * c->nz + i] = (1.0 + 0.3 * rho) * v;
    }
  }
  return LV_OK;
}

/* The force and power from the modes, as the table defines them. */
static double reference(const trv_modal_table *t, double rho, const double *v, double *f) {
  const size_t nz = t->nz, nm = t->nm, nn = t->nodes;
  size_t i = 0;
  double w = 0.0;
  if (rho >= t->rho[nn - 1]) {
    i = nn - 2;
    w = 1.0;
  } else if (rho > t->rho[0]) {
    while (!(t->rho[i] <= rho && rho < t->rho[i + 1])) i++;
    w = (rho - t->rho[i]) / (t->rho[i + 1] - t->rho[i]);
  }
  double power = 0.0;
  memset(f, 0, nz * sizeof *f);
  for (int side = 0; side < 2; side++) {
    const double wgt = side ? w : 1.0 - w;
    for (size_t k = 0; k < nm; k++) {
      const double *y = t->y + ((i + (size_t)side) * nm + k) * nz;
      double a = 0.0;
      for (size_t j = 0; j < nz; j++) a += y[j] * v[j];
      power += wgt * a * a;
      for (size_t j = 0; j < nz; j++) f[j] -= wgt * a * y[j];
    }
  }
  return power;
}

static void check(size_t nz, size_t nm, bool operators) {
  toy c = {nz, nm};
  const trv_modal_source src = {&c, nz, nm, nm + 1, nm + 1, 0.05, toy_point};
  trv_modal_table *t = NULL;
  lv_error err = {0};
  assert_int_equal(trv_modal_table_build(&src, 0.0, 1.0, 1e-4, &t, &err), LV_OK);
  assert_true(t->nodes > 16);
  assert_int_equal(t->c != NULL, operators);
  srand(7u);
  size_t hint = 3;
  for (int trial = 0; trial < 2000; trial++) {
    double rho = -0.1 + 1.2 * rand() / (double)RAND_MAX, v[16], f[16], fr[16], fh[16];
    if (trial % 10 == 0) rho = t->rho[(size_t)trial % t->nodes]; /* on a node */
    for (size_t j = 0; j < nz; j++) v[j] = 2.0 * rand() / (double)RAND_MAX - 1.0;
    memset(f, 0, sizeof f);
    memset(fh, 0, sizeof fh);
    const double pr = reference(t, rho, v, fr);
    const double p = trv_modal_table_force(t, rho, v, f, NULL);
    const double ph = trv_modal_table_force(t, rho, v, fh, &hint);
    double scale = 0.0;
    for (size_t j = 0; j < nz; j++) scale = fmax(scale, fabs(fr[j]));
    for (size_t j = 0; j < nz; j++) {
      assert_true(fabs(f[j] - fr[j]) <= 1e-13 * scale);
      assert_true(fh[j] == f[j]);
    }
    assert_true(fabs(p - pr) <= 1e-13 * pr && ph == p && p >= 0.0);
  }
  trv_modal_table_free(t);
}

static void test_operators(void **state) {
  (void)state;
  check(4, 4, true); /* the 1:1 lab rig at N = 1: nz = nm = 4 */
  check(3, 2, true);
}

static void test_modes(void **state) {
  (void)state;
  check(9, 3, false);
  check(12, 2, false);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_operators),
      cmocka_unit_test(test_modes),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
