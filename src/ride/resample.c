/* Time-stamped recordings (phones, data loggers) onto a uniform grid: repeated stamps, jitter,
 * gaps. The evaluation itself needs uniform sampling (filters, derivatives, integrals). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/limits.h"
#include "liftvib/ride.h"
#include "ride/ride_internal.h"

void lv_ride_warn(lv_ride_warnings *w, const char *fmt, ...) {
  if (!w || w->n >= LV_RIDE_MAX_WARNINGS) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(w->msg[w->n], sizeof w->msg[0], fmt, ap);
  va_end(ap);
  w->n++;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

lv_status lv_ride_resample(const double *t, const double *x, size_t n, size_t max_bytes, double **y,
                           size_t *ny, double *fs, double *t0, lv_ride_warnings *w,
                           lv_error *err) {
  *y = NULL;
  *ny = 0;
  if (n < 2) return lv_error_set(err, LV_ERR_INPUT, "%zu samples (%s): a time series needs at least 2", n,
                            n ? "a single row" : "no data");
  for (size_t i = 0; i < n; i++)
    if (!isfinite(t[i]) || !isfinite(x[i]))
      return lv_error_set(err, LV_ERR_INPUT, "sample %zu (t = %g): non-finite value", i + 1, t[i]);
  /* keep strictly increasing stamps; a repeated stamp keeps its first sample */
  double *tt = malloc(n * sizeof *tt), *xx = malloc(n * sizeof *xx), *d = malloc(n * sizeof *d);
  if (!tt || !xx || !d) {
    free(tt);
    free(xx);
    free(d);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  size_t m = 0, dup = 0;
  lv_status st = LV_OK;
  for (size_t i = 0; i < n; i++) {
    if (m > 0 && t[i] < tt[m - 1]) {
      st = lv_error_set(err, LV_ERR_INPUT,
                        "time stamps decrease at sample %zu (%.9g s after %.9g s): the time "
                        "column must increase",
                        i + 1, t[i], tt[m - 1]);
      break;
    }
    if (m > 0 && t[i] == tt[m - 1]) {
      dup++;
      continue;
    }
    tt[m] = t[i];
    xx[m++] = x[i];
  }
  if (st == LV_OK && m < 2)
    st = lv_error_set(err, LV_ERR_INPUT,
                      "all %zu time stamps are equal (%g s): a constant time column gives no "
                      "sampling rate", n, t[0]);
  if (st != LV_OK) {
    free(tt);
    free(xx);
    free(d);
    return st;
  }
  if (dup) lv_ride_warn(w, "%zu repeated time stamps: the later samples were dropped", dup);
  for (size_t i = 1; i < m; i++) d[i - 1] = tt[i] - tt[i - 1];
  qsort(d, m - 1, sizeof *d, cmp_double);
  double med = d[(m - 1) / 2];
  size_t irregular = 0, gaps = 0;
  double longest = 0.0, at = 0.0;
  for (size_t i = 1; i < m; i++) {
    double step = tt[i] - tt[i - 1];
    if (fabs(step - med) > 0.01 * med) irregular++;
    if (step > 5.0 * med) {
      gaps++;
      if (step > longest) {
        longest = step;
        at = tt[i - 1];
      }
    }
  }
  free(d);
  *t0 = tt[0];
  if (irregular == 0 && dup == 0) { /* uniform: keep the samples as they are */
    *fs = (double)(m - 1) / (tt[m - 1] - tt[0]);
    *y = xx;
    *ny = m;
    free(tt);
    return LV_OK;
  }
  if (gaps)
    lv_ride_warn(w, "%zu gaps longer than 5 sampling steps (longest %.3g s at t = %.6g s), filled "
                 "by linear interpolation: values there are not measured",
                 gaps, longest, at);
  /* Bounded before anything is allocated: the grid is computed as a double (hostile stamps give
   * 1e21 points, more than size_t holds), must stay mostly measured (at most 10 grid points
   * per distinct stamp: more means that over 90 % of it would be interpolated across gaps) and
   * within the memory budget. */
  double kd = floor((tt[m - 1] - tt[0]) / med + 1e-9) + 1.0;
  if (kd > 10.0 * (double)m) {
    double span = tt[m - 1] - tt[0];
    free(tt);
    free(xx);
    return lv_error_set(err, LV_ERR_INPUT,
                        "resampling %.6g s at the median step %.3g s would give %.3g samples from "
                        "%zu time stamps: over 90 %% of the series would be interpolated across "
                        "gaps, not measured (check the time column)",
                        span, med, kd, m);
  }
  char what[96];
  snprintf(what, sizeof what, "resampling to %.3g samples", kd);
  if ((st = lv_mem_check(kd * (double)sizeof(double), max_bytes, what, err)) != LV_OK) {
    free(tt);
    free(xx);
    return st;
  }
  size_t k = (size_t)kd;
  double *r = malloc(k * sizeof *r);
  if (!r) {
    free(tt);
    free(xx);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  size_t j = 0;
  for (size_t i = 0; i < k; i++) {
    double ti = tt[0] + (double)i * med;
    while (j + 2 < m && tt[j + 1] < ti) j++;
    double u = (ti - tt[j]) / (tt[j + 1] - tt[j]);
    if (u < 0.0) u = 0.0;
    if (u > 1.0) u = 1.0;
    r[i] = xx[j] + u * (xx[j + 1] - xx[j]);
  }
  if (irregular)
    lv_ride_warn(w, "irregular time stamps (%zu of %zu steps differ from the median step %.6g s "
                 "by more than 1 %%): resampled at %.6g Hz by linear interpolation",
                 irregular, m - 1, med, 1.0 / med);
  *fs = 1.0 / med;
  *y = r;
  *ny = k;
  free(tt);
  free(xx);
  return LV_OK;
}
