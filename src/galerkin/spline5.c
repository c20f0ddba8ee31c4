/* Quintic Hermite interpolation of node data (galerkin_internal.h, gk_spline5):
 * on each interval the quintic that matches the values and the first and
 * second derivatives at both nodes, so the interpolant is C2 and its
 * derivatives are exact derivatives of it (what the Lagrangian structure of
 * the DPM needs: the mass matrix and its rho-derivative from one function).
 * Used by the modal table, the Lagrangian's coefficients and the
 * quasi-static constraint. */
#include <string.h>

#include "galerkin_internal.h"

/* gk_spline5_apply is the DPM travel's hottest loop (six streams of node
 * data per quantity, for every right-hand side and output sample): on
 * x86-64 GCC builds an AVX2 clone of it too, chosen at load time by the CPU
 * (ifunc); no FMA, so both clones give the same bits. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define SPLINE5_CLONES __attribute__((target_clones("avx2", "default")))
#endif
#endif
#ifndef SPLINE5_CLONES
#define SPLINE5_CLONES
#endif

/* Interval i with x_i <= x <= x_{i+1}: the hint if it holds x, else by
 * bisection; -1 outside the nodes (with a rounding margin at the ends). */
static long locate(const gk_spline5 *s, double x, size_t *hint) {
  const double *X = s->x;
  const size_t n = s->n;
  if (!(x >= X[0] - 1e-9 * (X[1] - X[0])) || !(x <= X[n - 1] + 1e-9 * (X[n - 1] - X[n - 2])))
    return -1;
  if (hint && *hint + 1 < n && x >= X[*hint] && x <= X[*hint + 1]) return (long)*hint;
  size_t lo = 0, hi = n - 1; /* X[lo] <= x < X[hi] unless x is at an end */
  while (hi - lo > 1) {
    const size_t mid = lo + (hi - lo) / 2;
    if (x >= X[mid]) lo = mid;
    else hi = mid;
  }
  if (hint) *hint = lo;
  return (long)lo;
}

int gk_spline5_locate(const gk_spline5 *s, double x, size_t *hint, gk_spline5_point *p) {
  const long i = locate(s, x, hint);
  if (i < 0) return -1;
  const double h = s->x[i + 1] - s->x[i], t = (x - s->x[i]) / h;
  const double t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t;
  /* basis of the value at 0 and 1, h * slope at 0 and 1, h^2 * curvature at
   * 0 and 1, and its first and second t-derivatives */
  const double B[3][6] = {
      {1 - 10 * t3 + 15 * t4 - 6 * t5, 10 * t3 - 15 * t4 + 6 * t5, t - 6 * t3 + 8 * t4 - 3 * t5,
       -4 * t3 + 7 * t4 - 3 * t5, 0.5 * (t2 - 3 * t3 + 3 * t4 - t5), 0.5 * (t3 - 2 * t4 + t5)},
      {-30 * t2 + 60 * t3 - 30 * t4, 30 * t2 - 60 * t3 + 30 * t4, 1 - 18 * t2 + 32 * t3 - 15 * t4,
       -12 * t2 + 28 * t3 - 15 * t4, 0.5 * (2 * t - 9 * t2 + 12 * t3 - 5 * t4),
       0.5 * (3 * t2 - 8 * t3 + 5 * t4)},
      {-60 * t + 180 * t2 - 120 * t3, 60 * t - 180 * t2 + 120 * t3, -36 * t + 96 * t2 - 60 * t3,
       -24 * t + 84 * t2 - 60 * t3, 0.5 * (2 - 18 * t + 36 * t2 - 20 * t3),
       0.5 * (6 * t - 24 * t2 + 20 * t3)}};
  p->i = (size_t)i;
  double sc = 1.0;
  for (int d = 0; d < 3; d++, sc /= h) {
    p->w[d][0] = sc * B[d][0];
    p->w[d][1] = sc * B[d][1];
    p->w[d][2] = sc * h * B[d][2];
    p->w[d][3] = sc * h * B[d][3];
    p->w[d][4] = sc * h * h * B[d][4];
    p->w[d][5] = sc * h * h * B[d][5];
  }
  return 0;
}

SPLINE5_CLONES
void gk_spline5_apply(const gk_spline5 *s, const gk_spline5_point *p, int d, size_t lo, size_t hi,
                      double *restrict out) {
  const size_t st = s->stride, o = p->i * st;
  const double *f0 = s->val + o, *f1 = f0 + st, *d0 = s->der + o, *d1 = d0 + st;
  const double *s0 = s->dd + o, *s1 = s0 + st;
  /* the weights in locals: a store through out could alias *p as far as the
   * compiler knows, which would keep the loop from being vectorised */
  const double w0 = p->w[d][0], w1 = p->w[d][1], w2 = p->w[d][2], w3 = p->w[d][3];
  const double w4 = p->w[d][4], w5 = p->w[d][5];
  for (size_t k = lo; k < hi; k++)
    out[k] = w0 * f0[k] + w1 * f1[k] + w2 * d0[k] + w3 * d1[k] + w4 * s0[k] + w5 * s1[k];
}
