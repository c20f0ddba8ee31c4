/* Small dense solves the travel models share (runner.h): the border systems
 * of a few coordinates or modes in a right-hand side, where a LAPACK call's
 * overhead (row-major copies, checks) would cost more than the solve. */
#include <math.h>

#include "runner.h"

int trv_chol_solve(double *a, size_t n, double *b) {
  for (size_t j = 0; j < n; j++) {
    double d = a[j * n + j];
    for (size_t k = 0; k < j; k++) d -= a[j * n + k] * a[j * n + k];
    if (!(d > 0.0)) return -1;
    d = sqrt(d);
    a[j * n + j] = d;
    for (size_t i = j + 1; i < n; i++) {
      double v = a[i * n + j];
      for (size_t k = 0; k < j; k++) v -= a[i * n + k] * a[j * n + k];
      a[i * n + j] = v / d;
    }
  }
  for (size_t i = 0; i < n; i++) {
    double v = b[i];
    for (size_t k = 0; k < i; k++) v -= a[i * n + k] * b[k];
    b[i] = v / a[i * n + i];
  }
  for (size_t i = n; i-- > 0;) {
    double v = b[i];
    for (size_t k = i + 1; k < n; k++) v -= a[k * n + i] * b[k];
    b[i] = v / a[i * n + i];
  }
  return 0;
}
