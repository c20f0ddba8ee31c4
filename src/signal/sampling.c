/* The sampling rate of a time-stamped series as the analysis commands take it. */
#include <math.h>

#include "liftvib/signal.h"

lv_status lv_signal_sampling(const double *t, size_t n, double fs_given, const char *file,
                             const char *time_column, double *fs, double *t0, lv_error *err) {
  if (fs_given > 0.0) {
    if (n < 2)
      return lv_error_set(err, LV_ERR_INPUT,
                          "%s: column '%s': %zu data rows (%s); a time series needs at least 2",
                          file, time_column, n, n ? "a single row" : "no data");
    *fs = fs_given;
    *t0 = 0.0;
    return LV_OK;
  }
  /* The methods assume uniform sampling: the mean step gives fs, and every
   * step must agree with it to 1 % (time stamps printed with few digits
   * jitter a little; a missing sample is a 100 % deviation). */
  lv_status st = lv_signal_time_check(t, n, 2, 0.01, file, time_column, err);
  if (st != LV_OK) return st;
  const double dt = (t[n - 1] - t[0]) / (double)(n - 1);
  *fs = 1.0 / dt;
  *t0 = t[0];
  return LV_OK;
}
