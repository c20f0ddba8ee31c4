/* Optimised kernels for SUNDIALS serial vectors. Debian's
 * libsundials_nvecserial (6.4.1+dfsg1-3) is compiled without optimisation:
 * its N_VWSqrSumLocal_Serial keeps the running sum on the stack (a store and
 * a load per element) and its fused linear combination does the same. With
 * the travel models' small state vectors these loops were the largest
 * single cost: 26 % of the 5-DOF travel, 37 % of the N = 50 travel (perf,
 * docs/model-travel.md, "Time integration"). The kernels below replace the
 * element-wise operations of one vector's ops table; clones copy the table,
 * so every vector an integrator makes from it uses them too. The data layout
 * stays that of NVECTOR_SERIAL, so all other serial operations keep working.
 * Each kernel computes exactly what the serial one does (same operations in
 * the same order per element; tests/test_nvector_fast.c compares them). */
#include "core/nvector_fast.h"

#include <math.h>
#include <stdbool.h>

#include <nvector/nvector_serial.h>

#define LEN(v) ((size_t)NV_LENGTH_S(v))
#define DATA(v) NV_DATA_S(v)

static void k_linearsum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  const double *xd = DATA(x), *yd = DATA(y);
  double *zd = DATA(z);
  const size_t n = LEN(x);
  for (size_t i = 0; i < n; i++) zd[i] = a * xd[i] + b * yd[i];
}

static void k_const(double c, N_Vector z) {
  double *zd = DATA(z);
  const size_t n = LEN(z);
  for (size_t i = 0; i < n; i++) zd[i] = c;
}

static void k_prod(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = DATA(x), *yd = DATA(y);
  double *zd = DATA(z);
  const size_t n = LEN(x);
  for (size_t i = 0; i < n; i++) zd[i] = xd[i] * yd[i];
}

static void k_div(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = DATA(x), *yd = DATA(y);
  double *zd = DATA(z);
  const size_t n = LEN(x);
  for (size_t i = 0; i < n; i++) zd[i] = xd[i] / yd[i];
}

static void k_scale(double c, N_Vector x, N_Vector z) {
  const double *xd = DATA(x);
  double *zd = DATA(z);
  const size_t n = LEN(x);
  for (size_t i = 0; i < n; i++) zd[i] = c * xd[i];
}

static void k_abs(N_Vector x, N_Vector z) {
  const double *xd = DATA(x);
  double *zd = DATA(z);
  const size_t n = LEN(x);
  for (size_t i = 0; i < n; i++) zd[i] = fabs(xd[i]);
}

static void k_inv(N_Vector x, N_Vector z) {
  const double *xd = DATA(x);
  double *zd = DATA(z);
  const size_t n = LEN(x);
  for (size_t i = 0; i < n; i++) zd[i] = 1.0 / xd[i];
}

static void k_addconst(N_Vector x, double b, N_Vector z) {
  const double *xd = DATA(x);
  double *zd = DATA(z);
  const size_t n = LEN(x);
  for (size_t i = 0; i < n; i++) zd[i] = xd[i] + b;
}

static double k_dotprod(N_Vector x, N_Vector y) {
  const double *xd = DATA(x), *yd = DATA(y);
  const size_t n = LEN(x);
  double s = 0.0;
  for (size_t i = 0; i < n; i++) s += xd[i] * yd[i];
  return s;
}

static double k_maxnorm(N_Vector x) {
  const double *xd = DATA(x);
  const size_t n = LEN(x);
  double m = 0.0;
  for (size_t i = 0; i < n; i++)
    if (fabs(xd[i]) > m) m = fabs(xd[i]);
  return m;
}

static double k_wsqrsum(N_Vector x, N_Vector w) {
  const double *xd = DATA(x), *wd = DATA(w);
  const size_t n = LEN(x);
  double s = 0.0;
  for (size_t i = 0; i < n; i++) {
    const double p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}

static double k_wrmsnorm(N_Vector x, N_Vector w) {
  return sqrt(k_wsqrsum(x, w) / (double)LEN(x));
}

static double k_min(N_Vector x) {
  const double *xd = DATA(x);
  const size_t n = LEN(x);
  double m = xd[0];
  for (size_t i = 1; i < n; i++)
    if (xd[i] < m) m = xd[i];
  return m;
}

static void k_compare(double c, N_Vector x, N_Vector z) {
  const double *xd = DATA(x);
  double *zd = DATA(z);
  const size_t n = LEN(x);
  for (size_t i = 0; i < n; i++) zd[i] = fabs(xd[i]) >= c ? 1.0 : 0.0;
}

/* z = sum_j c_j X_j, element by element (z may be one of the X_j). */
static int k_linearcombination(int nv, double *c, N_Vector *X, N_Vector z) {
  double *zd = DATA(z);
  const size_t n = LEN(z);
  if (nv == 1) {
    k_scale(c[0], X[0], z);
    return 0;
  }
  if (nv == 2) {
    k_linearsum(c[0], X[0], c[1], X[1], z);
    return 0;
  }
  double *xs[64];
  if (nv > 64) return -1;
  bool z_is_later = false; /* z may be X[0] (SUNDIALS); a later X[j] is handled too */
  for (int j = 0; j < nv; j++) {
    xs[j] = DATA(X[j]);
    z_is_later |= j > 0 && xs[j] == zd;
  }
  if (!z_is_later) {
    /* one pass per vector (contiguous, vectorisable), the same sum per
     * element in the same order as the loop below */
    for (size_t i = 0; i < n; i++) zd[i] = c[0] * xs[0][i];
    for (int j = 1; j < nv; j++) {
      const double cj = c[j], *xj = xs[j];
      for (size_t i = 0; i < n; i++) zd[i] += cj * xj[i];
    }
    return 0;
  }
  for (size_t i = 0; i < n; i++) {
    double s = c[0] * xs[0][i];
    for (int j = 1; j < nv; j++) s += c[j] * xs[j][i];
    zd[i] = s;
  }
  return 0;
}

/* Z_j = a_j x + Y_j */
static int k_scaleaddmulti(int nv, double *a, N_Vector x, N_Vector *Y, N_Vector *Z) {
  const double *xd = DATA(x);
  const size_t n = LEN(x);
  for (int j = 0; j < nv; j++) {
    const double *yd = DATA(Y[j]);
    double *zd = DATA(Z[j]);
    const double aj = a[j];
    for (size_t i = 0; i < n; i++) zd[i] = aj * xd[i] + yd[i];
  }
  return 0;
}

void lv_nvec_use_fast_kernels(N_Vector v) {
  if (!v || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL) return;
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = k_linearsum;
  o->nvconst = k_const;
  o->nvprod = k_prod;
  o->nvdiv = k_div;
  o->nvscale = k_scale;
  o->nvabs = k_abs;
  o->nvinv = k_inv;
  o->nvaddconst = k_addconst;
  o->nvdotprod = k_dotprod;
  o->nvdotprodlocal = k_dotprod;
  o->nvmaxnorm = k_maxnorm;
  o->nvmaxnormlocal = k_maxnorm;
  o->nvwrmsnorm = k_wrmsnorm;
  o->nvwsqrsumlocal = k_wsqrsum;
  o->nvmin = k_min;
  o->nvminlocal = k_min;
  o->nvcompare = k_compare;
  o->nvlinearcombination = k_linearcombination;
  o->nvscaleaddmulti = k_scaleaddmulti;
}
