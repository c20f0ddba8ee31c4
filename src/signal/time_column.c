/* The time column of a recording checked once for every command that reads one, so that a
 * degenerate column is refused with its cause (include/liftvib/signal.h) instead of a
 * symptom further on (a zero sampling rate, an all-zero window, a division by zero). */
#include <math.h>
#include <stddef.h>

#include "liftvib/signal.h"

lv_status lv_signal_time_check(const double *t, size_t n, size_t min_n, double uniform_tol,
                               const char *file, const char *column, lv_error *err) {
  const char *f = file ? file : "input", *c = column ? column : "t";
  if (min_n < 2) min_n = 2;
  if (n < min_n)
    return lv_error_at(err, LV_ERR_INPUT, f, 0, NULL,
                       "time column '%s': %zu data rows (%s); a time series needs at least %zu",
                       c, n, n == 0 ? "no data" : n == 1 ? "a single row" : "too few samples",
                       min_n);
  for (size_t i = 0; i < n; i++)
    if (!isfinite(t[i]))
      return lv_error_at(err, LV_ERR_INPUT, f, 0, NULL,
                         "time column '%s': data row %zu is %g, not a time stamp", c, i + 1,
                         t[i]);
  size_t i = 1;
  while (i < n && t[i] == t[0]) i++;
  if (i == n)
    return lv_error_at(err, LV_ERR_INPUT, f, 0, NULL,
                       "time column '%s': all %zu time stamps are equal (%g s): a constant "
                       "time column gives no sampling rate", c, n, t[0]);
  for (i = 1; i < n; i++) {
    if (t[i] > t[i - 1]) continue;
    if (t[i] == t[i - 1])
      return lv_error_at(err, LV_ERR_INPUT, f, 0, NULL,
                         "time column '%s' does not increase at data row %zu: time stamp %g s "
                         "repeated", c, i + 1, t[i]);
    if (t[n - 1] < t[0]) {
      size_t k = 1;
      while (k < n && t[k] < t[k - 1]) k++;
      if (k == n)
        return lv_error_at(err, LV_ERR_INPUT, f, 0, NULL,
                           "time column '%s' does not increase: it decreases from %g to %g s "
                           "(rows in reverse order?)", c, t[0], t[n - 1]);
    }
    return lv_error_at(err, LV_ERR_INPUT, f, 0, NULL,
                       "time column '%s' does not increase at data row %zu: time goes back "
                       "(%.9g s after %.9g s)", c, i + 1, t[i], t[i - 1]);
  }
  if (uniform_tol > 0.0) {
    double dt = (t[n - 1] - t[0]) / (double)(n - 1);
    for (i = 1; i < n; i++)
      if (fabs((t[i] - t[i - 1]) - dt) > uniform_tol * dt)
        return lv_error_at(err, LV_ERR_INPUT, f, 0, NULL,
                           "time column '%s' is not uniformly sampled: step %g s at data row "
                           "%zu (t = %g s), mean step %g s", c, t[i] - t[i - 1], i + 1, t[i], dt);
  }
  return LV_OK;
}
