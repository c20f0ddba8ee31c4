/* Data windows, detrending and dB conversion used by the spectral estimators. */
#include <math.h>
#include <string.h>
#include <strings.h>

#include "liftvib/signal.h"
#include "signal/signal_internal.h"

lv_status lv_signal_window_fill(lv_signal_window type, int periodic, size_t n, double *w,
                                lv_error *err) {
  if (n == 0 || w == NULL) return lv_error_set(err, LV_ERR_INPUT, "window: length must be >= 1");
  if (n == 1) {
    w[0] = 1.0;
    return LV_OK;
  }
  /* Symmetric windows put both end points on the same phase (divide by n-1);
   * periodic ones are one period of length n, for spectral analysis with
   * exact overlap-add properties. */
  double den = periodic ? (double)n : (double)(n - 1);
  for (size_t i = 0; i < n; i++) {
    double ph = 2.0 * LV_PI * (double)i / den;
    switch (type) {
    case LV_SIGNAL_WINDOW_RECT: w[i] = 1.0; break;
    case LV_SIGNAL_WINDOW_HANN: w[i] = 0.5 - 0.5 * cos(ph); break;
    case LV_SIGNAL_WINDOW_HAMMING: w[i] = 0.54 - 0.46 * cos(ph); break;
    case LV_SIGNAL_WINDOW_BLACKMAN: w[i] = 0.42 - 0.5 * cos(ph) + 0.08 * cos(2.0 * ph); break;
    default: return lv_error_set(err, LV_ERR_INPUT, "window: unknown window type %d", (int)type);
    }
  }
  return LV_OK;
}

lv_status lv_signal_window_parse(const char *name, lv_signal_window *type, lv_error *err) {
  static const struct {
    const char *name;
    lv_signal_window type;
  } names[] = {{"rect", LV_SIGNAL_WINDOW_RECT},       {"rectangular", LV_SIGNAL_WINDOW_RECT},
               {"boxcar", LV_SIGNAL_WINDOW_RECT},     {"hann", LV_SIGNAL_WINDOW_HANN},
               {"hanning", LV_SIGNAL_WINDOW_HANN},    {"hamming", LV_SIGNAL_WINDOW_HAMMING},
               {"blackman", LV_SIGNAL_WINDOW_BLACKMAN}};
  for (size_t i = 0; name && i < sizeof names / sizeof names[0]; i++)
    if (strcasecmp(name, names[i].name) == 0) {
      *type = names[i].type;
      return LV_OK;
    }
  return lv_error_set(err, LV_ERR_INPUT,
                      "window '%s' unknown (valid: rect, hann, hamming, blackman)",
                      name ? name : "(null)");
}

void lv_signal_detrend_apply(lv_signal_detrend type, double *x, size_t n) {
  if (n == 0 || type == LV_SIGNAL_DETREND_NONE) return;
  double mean = 0.0;
  for (size_t i = 0; i < n; i++) mean += x[i];
  mean /= (double)n;
  if (type == LV_SIGNAL_DETREND_MEAN || n < 2) {
    for (size_t i = 0; i < n; i++) x[i] -= mean;
    return;
  }
  /* Least-squares line in the centred abscissa u = i - (n-1)/2, where the
   * normal equations decouple: slope = sum(u x) / sum(u^2). */
  double c = 0.5 * (double)(n - 1), sux = 0.0, suu = 0.0;
  for (size_t i = 0; i < n; i++) {
    double u = (double)i - c;
    sux += u * x[i];
    suu += u * u;
  }
  double slope = sux / suu;
  for (size_t i = 0; i < n; i++) x[i] -= mean + slope * ((double)i - c);
}

double lv_signal_db(double p) { return 10.0 * log10(p); }

void lv_signal_db_array(double *p, size_t n) {
  for (size_t i = 0; i < n; i++) p[i] = 10.0 * log10(p[i]);
}
