/* Small dense solves the travel models share (runner.h): the border systems
 * of a few coordinates or modes in a right-hand side, where a LAPACK call's
 * overhead (row-major copies, checks) would cost more than the solve. */
#include <math.h>

#include "runner.h"

/* As the LDL' factorisation (no square roots, one division per pivot: a
 * coordinates' system of three is solved in every right-hand side). L is
 * kept below the diagonal of a, the inverse pivots on it. */
int trv_chol_solve(double *a, size_t n, double *b) {
  double c[64]; /* c_k = L_jk D_k of the row being factorised */
  if (n > 64) return -1;
  for (size_t j = 0; j < n; j++) {
    double *aj = a + j * n, d = aj[j];
    for (size_t k = 0; k < j; k++) {
      const double *ak = a + k * n;
      double v = aj[k];
      for (size_t m = 0; m < k; m++) v -= c[m] * ak[m];
      c[k] = v;
      aj[k] = v * a[k * n + k]; /* L_jk = c_k / D_k */
      d -= v * aj[k];
    }
    if (!(d > 0.0)) return -1;
    aj[j] = 1.0 / d;
  }
  for (size_t i = 0; i < n; i++) {
    double v = b[i];
    for (size_t k = 0; k < i; k++) v -= a[i * n + k] * b[k];
    b[i] = v;
  }
  for (size_t i = n; i-- > 0;) {
    double v = b[i] * a[i * n + i];
    for (size_t k = i + 1; k < n; k++) v -= a[k * n + i] * b[k];
    b[i] = v;
  }
  return 0;
}
