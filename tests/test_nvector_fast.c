/* The optimised serial-vector kernels (src/core/nvector_fast.c) against
 * SUNDIALS' own NVECTOR_SERIAL operations on random data, including the
 * aliased calls the integrators make (result = an operand). The kernels do
 * the same operations per element; the serial library takes short cuts for
 * some coefficients (c (x + y) when a = b), so results may differ by
 * rounding: bound 4 eps times the sum of the magnitudes of the terms. */
#include <math.h>
#include <stdlib.h>

#include <nvector/nvector_serial.h>

#include "core/nvector_fast.h"
#include "test_support.h"

#define N 213 /* the N = 50 travel's state count */
#define EPS 2.220446049250313e-16

typedef struct {
  SUNContext ctx;
  N_Vector ref[6], fast[6];
} pair;

static double urand(unsigned *s) {
  *s = *s * 1103515245u + 12345u;
  return ((double)(*s >> 8) / 16777216.0) * 2.0 - 1.0;
}

static void setup(pair *p, unsigned seed) {
  assert_int_equal(SUNContext_Create(NULL, &p->ctx), 0);
  N_Vector proto = N_VNew_Serial(N, p->ctx);
  N_Vector fproto = N_VNew_Serial(N, p->ctx);
  lv_nvec_use_fast_kernels(fproto);
  for (int k = 0; k < 6; k++) {
    p->ref[k] = N_VClone(proto);
    p->fast[k] = N_VClone(fproto); /* clones inherit the kernels */
    double *a = N_VGetArrayPointer(p->ref[k]), *b = N_VGetArrayPointer(p->fast[k]);
    for (int i = 0; i < N; i++) a[i] = b[i] = urand(&seed) * pow(10.0, 3.0 * urand(&seed));
  }
  N_VDestroy(proto);
  N_VDestroy(fproto);
}

static void teardown(pair *p) {
  for (int k = 0; k < 6; k++) {
    N_VDestroy(p->ref[k]);
    N_VDestroy(p->fast[k]);
  }
  SUNContext_Free(&p->ctx);
}

/* every element of vector k agrees to rounding of terms of size 'scale';
 * then the fast copy is reset to the reference, so that differences do
 * not accumulate over a sequence of in-place calls */
static void same(const pair *p, int k, double scale) {
  const double *a = N_VGetArrayPointer(p->ref[k]);
  double *b = N_VGetArrayPointer(p->fast[k]);
  for (int i = 0; i < N; i++) {
    if (!(fabs(b[i] - a[i]) <= 4.0 * EPS * scale))
      fail_msg("vector %d element %d: %.17g, serial %.17g", k, i, b[i], a[i]);
    b[i] = a[i];
  }
}

static double maxabs(const pair *p) {
  double m = 0.0;
  for (int k = 0; k < 6; k++) m = fmax(m, N_VMaxNorm(p->ref[k]));
  return m;
}

static void test_elementwise(void **state) {
  (void)state;
  pair p;
  setup(&p, 7u);
  const double s = maxabs(&p);
  N_VLinearSum(0.3, p.ref[0], -1.7, p.ref[1], p.ref[2]);
  N_VLinearSum(0.3, p.fast[0], -1.7, p.fast[1], p.fast[2]);
  same(&p, 2, 2.0 * s);
  N_VLinearSum(2.5, p.ref[0], 2.5, p.ref[1], p.ref[1]); /* aliased, a = b short cut */
  N_VLinearSum(2.5, p.fast[0], 2.5, p.fast[1], p.fast[1]);
  same(&p, 1, 5.0 * s);
  N_VScale(-3.0, p.ref[3], p.ref[3]);
  N_VScale(-3.0, p.fast[3], p.fast[3]);
  same(&p, 3, 3.0 * s);
  N_VProd(p.ref[0], p.ref[4], p.ref[5]);
  N_VProd(p.fast[0], p.fast[4], p.fast[5]);
  same(&p, 5, s * s);
  N_VAbs(p.ref[5], p.ref[5]);
  N_VAbs(p.fast[5], p.fast[5]);
  N_VAddConst(p.ref[5], 1.0, p.ref[5]);
  N_VAddConst(p.fast[5], 1.0, p.fast[5]);
  N_VInv(p.ref[5], p.ref[4]);
  N_VInv(p.fast[5], p.fast[4]);
  same(&p, 4, 1.0);
  N_VDiv(p.ref[0], p.ref[5], p.ref[4]);
  N_VDiv(p.fast[0], p.fast[5], p.fast[4]);
  same(&p, 4, s);
  N_VCompare(0.5, p.ref[0], p.ref[3]);
  N_VCompare(0.5, p.fast[0], p.fast[3]);
  same(&p, 3, 0.0);
  N_VConst(4.25, p.ref[3]);
  N_VConst(4.25, p.fast[3]);
  same(&p, 3, 0.0);
  teardown(&p);
}

static void test_reductions(void **state) {
  (void)state;
  pair p;
  setup(&p, 11u);
  const double s = maxabs(&p);
  N_VAbs(p.ref[1], p.ref[1]);
  N_VAbs(p.fast[1], p.fast[1]);
  /* sums of N terms: rounding bound N eps of the sum of magnitudes */
  assert_close(N_VWrmsNorm(p.fast[0], p.fast[1]), N_VWrmsNorm(p.ref[0], p.ref[1]), N * EPS, 0.0);
  assert_close(N_VWSqrSumLocal(p.fast[0], p.fast[1]), N_VWSqrSumLocal(p.ref[0], p.ref[1]),
               N * EPS, 0.0);
  assert_true(fabs(N_VDotProd(p.fast[0], p.fast[2]) - N_VDotProd(p.ref[0], p.ref[2])) <=
              N * EPS * s * s);
  assert_true(N_VMaxNorm(p.fast[0]) == N_VMaxNorm(p.ref[0]));
  assert_true(N_VMin(p.fast[0]) == N_VMin(p.ref[0]));
  teardown(&p);
}

static void test_fused(void **state) {
  (void)state;
  pair p;
  setup(&p, 13u);
  const double s = maxabs(&p);
  double c[5] = {1.0, -0.25, 0.5, 3.0, -2.0};
  for (int nv = 1; nv <= 5; nv++) {
    /* z distinct, then z = X[0] (the integrators' in-place update) */
    N_VLinearCombination(nv, c, p.ref, p.ref[5]);
    N_VLinearCombination(nv, c, p.fast, p.fast[5]);
    same(&p, 5, 7.0 * s);
    N_VLinearCombination(nv, c, p.ref, p.ref[0]);
    N_VLinearCombination(nv, c, p.fast, p.fast[0]);
    same(&p, 0, 7.0 * s);
  }
  double a[3] = {0.5, -1.5, 2.0};
  N_VScaleAddMulti(3, a, p.ref[0], p.ref + 1, p.ref + 3);
  N_VScaleAddMulti(3, a, p.fast[0], p.fast + 1, p.fast + 3);
  for (int k = 3; k < 6; k++) same(&p, k, 3.0 * s);
  N_VScaleAddMulti(2, a, p.ref[0], p.ref + 1, p.ref + 1); /* in place */
  N_VScaleAddMulti(2, a, p.fast[0], p.fast + 1, p.fast + 1);
  for (int k = 1; k < 3; k++) same(&p, k, 3.0 * s);
  teardown(&p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_elementwise),
      cmocka_unit_test(test_reductions),
      cmocka_unit_test(test_fused),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
