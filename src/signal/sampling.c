/* The sampling rate of a time-stamped series as the analysis commands take it. */
#include <math.h>

#include "liftvib/signal.h"

lv_status lv_signal_sampling(const double *t, size_t n, double fs_given, const char *file,
                             const char *time_column, double *fs, double *t0, lv_error *err) {
  if (n < 2)
    return lv_error_set(err, LV_ERR_INPUT, "%s: %zu data rows; a time series needs at least 2",
                        file, n);
  if (fs_given > 0.0) {
    *fs = fs_given;
    *t0 = 0.0;
    return LV_OK;
  }
  /* The methods assume uniform sampling: the mean step gives fs, and every
   * step must agree with it to 1 % (time stamps printed with few digits
   * jitter a little; a missing sample is a 100 % deviation). */
  double dt = (t[n - 1] - t[0]) / (double)(n - 1);
  if (!(dt > 0.0))
    return lv_error_set(err, LV_ERR_INPUT, "%s: time column '%s' does not increase (%g to %g)",
                        file, time_column, t[0], t[n - 1]);
  for (size_t i = 1; i < n; i++)
    if (fabs((t[i] - t[i - 1]) - dt) > 0.01 * dt)
      return lv_error_set(err, LV_ERR_INPUT,
                          "%s: time column '%s' is not uniformly sampled: step %g s at data row "
                          "%zu (t = %g s), mean step %g s; resample the data or give --fs HZ",
                          file, time_column, t[i] - t[i - 1], i + 1, t[i], dt);
  *fs = 1.0 / dt;
  *t0 = t[0];
  return LV_OK;
}
