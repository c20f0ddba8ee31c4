/* Half-period peak-to-peak values (ISO 18738-1) and nearest-rank percentiles (A95, V95). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/ride.h"

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

double lv_ride_percentile(const double *v, size_t n, double p) {
  if (n == 0 || !(p > 0.0 && p <= 100.0)) return NAN;
  double *s = malloc(n * sizeof *s);
  if (!s) return NAN;
  memcpy(s, v, n * sizeof *s);
  qsort(s, n, sizeof *s, cmp_double);
  /* nearest rank: the guard keeps p n / 100 = 19 from rounding up to rank 20 */
  double rank = ceil(p * (double)n / 100.0 - 1e-9);
  size_t k = rank < 1.0 ? 0 : (size_t)rank - 1;
  if (k > n - 1) k = n - 1;
  double r = s[k];
  free(s);
  return r;
}

lv_status lv_ride_pk_pk(const double *x, size_t i0, size_t i1, double fs, double t0, double h,
                        lv_ride_pkpk **pp, size_t *npp, lv_error *err) {
  *pp = NULL;
  *npp = 0;
  if (i1 < i0 || !(fs > 0.0) || !(h >= 0.0))
    return lv_error_set(err, LV_ERR_INPUT, "ride: bad peak-to-peak range [%zu, %zu]", i0, i1);
  /* extremes of the complete half-periods: at most one per sample */
  size_t cap = 16, ne = 0;
  double *ev = malloc(cap * sizeof *ev);
  size_t *ei = malloc(cap * sizeof *ei);
  if (!ev || !ei) {
    free(ev);
    free(ei);
    return lv_error_set(err, LV_ERR_NOMEM, "ride: out of memory");
  }
  int sign = 0, complete = 0; /* current half-period: its sign, and whether it began in range */
  double ext = 0.0;
  size_t ext_i = i0;
  for (size_t i = i0; i <= i1; i++) {
    double v = x[i];
    int flip = (sign > 0 && v < -h) || (sign < 0 && v > h);
    if (sign == 0 && fabs(v) > h) { /* the first half-period began before i0: not counted */
      sign = v > 0.0 ? 1 : -1;
      ext = v;
      ext_i = i;
      continue;
    }
    if (flip) {
      if (complete) {
        if (ne == cap) {
          cap *= 2;
          double *nv = realloc(ev, cap * sizeof *ev);
          if (nv) ev = nv;
          size_t *ni = realloc(ei, cap * sizeof *ei);
          if (ni) ei = ni;
          if (!nv || !ni) {
            free(ev);
            free(ei);
            return lv_error_set(err, LV_ERR_NOMEM, "ride: out of memory");
          }
        }
        ev[ne] = ext;
        ei[ne++] = ext_i;
      }
      sign = -sign;
      complete = 1;
      ext = v;
      ext_i = i;
    } else if (sign != 0 && ((sign > 0 && v > ext) || (sign < 0 && v < ext))) {
      ext = v;
      ext_i = i;
    }
  }
  /* the half-period running at i1 is cut by the range end: dropped */
  if (ne >= 2) {
    *pp = malloc((ne - 1) * sizeof **pp);
    if (!*pp) {
      free(ev);
      free(ei);
      return lv_error_set(err, LV_ERR_NOMEM, "ride: out of memory");
    }
    for (size_t k = 0; k + 1 < ne; k++)
      (*pp)[k] = (lv_ride_pkpk){fabs(ev[k] - ev[k + 1]), t0 + (double)ei[k] / fs, ev[k],
                                t0 + (double)ei[k + 1] / fs, ev[k + 1]};
    *npp = ne - 1;
  }
  free(ev);
  free(ei);
  return LV_OK;
}
