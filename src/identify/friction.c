/* Sheave friction from a constant-speed run (eq 6.2 as a power balance) and the detection of
 * the constant-speed stage of a run (docs/measurements.md). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/identify.h"
#include "liftvib/signal.h"

lv_status lv_identify_friction(const double *torque, const double *omega, size_t n,
                               double radius, int roping, double c_car, double c_cw,
                               double static_torque, lv_identify_friction_result *res,
                               lv_error *err) {
  memset(res, 0, sizeof *res);
  if (n < 2) return lv_error_set(err, LV_ERR_INPUT, "friction: %zu samples; need at least 2", n);
  if (!(radius > 0.0) || (roping != 1 && roping != 2) || !(c_car >= 0.0) || !(c_cw >= 0.0))
    return lv_error_set(err, LV_ERR_INPUT,
                        "friction: radius %g m must be > 0, roping 1 or 2 (got %d), guide "
                        "dampers >= 0 (got %g, %g kg/s)", radius, roping, c_car, c_cw);
  /* least squares of (tau - tau_s) = C r^2 omega through the origin: C = <tau w> / <w^2> r^-2 */
  double stw = 0.0, sww = 0.0, st = 0.0, sw = 0.0;
  for (size_t i = 0; i < n; i++) {
    double t = torque[i] - static_torque, w = omega[i];
    if (!isfinite(t) || !isfinite(w))
      return lv_error_set(err, LV_ERR_INPUT, "friction: sample %zu is not finite", i + 1);
    stw += t * w;
    sww += w * w;
    st += torque[i];
    sw += w;
  }
  if (!(sww > 0.0))
    return lv_error_set(err, LV_ERR_INPUT, "friction: the shaft does not turn (speed zero)");
  res->total_rim = stw / (sww * radius * radius);
  res->sheave_damper = res->total_rim - (c_car + c_cw) / (double)(roping * roping);
  res->mean_torque = st / (double)n;
  res->mean_speed = sw / (double)n;
  res->n = n;
  return LV_OK;
}

lv_status lv_identify_constant_speed(const double *omega, size_t n, double fs, double tol,
                                     size_t *i0, size_t *i1, lv_error *err) {
  if (!(fs > 0.0) || (double)n < fs)
    return lv_error_set(err, LV_ERR_INPUT,
                        "constant speed: the record is %g s long; need at least 1 s",
                        fs > 0.0 ? (double)n / fs : 0.0);
  if (!(tol > 0.0 && tol < 1.0))
    return lv_error_set(err, LV_ERR_INPUT, "constant speed: tolerance %g not in (0, 1)", tol);
  double *w = malloc(n * sizeof *w);
  if (!w) return lv_error_set(err, LV_ERR_NOMEM, "constant speed: out of memory");
  /* 2 Hz zero-phase low-pass: removes the ripple and the encoder noise, keeps the profile */
  lv_signal_sos sos = {0};
  lv_status st = LV_OK;
  if (2.0 < 0.45 * fs) {
    st = lv_signal_butter(2, LV_SIGNAL_LOWPASS, 2.0, 0.0, fs, &sos, err);
    if (st == LV_OK) st = lv_signal_filtfilt(&sos, omega, n, w, err);
    lv_signal_sos_free(&sos);
  } else {
    memcpy(w, omega, n * sizeof *w);
  }
  double wmax = 0.0;
  for (size_t i = 0; st == LV_OK && i < n; i++) wmax = fmax(wmax, fabs(w[i]));
  if (st == LV_OK && !(wmax > 0.0))
    st = lv_error_set(err, LV_ERR_INPUT, "constant speed: the shaft never turns");
  size_t best0 = 0, best1 = 0;
  for (size_t i = 0; st == LV_OK && i < n;) {
    if (fabs(w[i]) < (1.0 - tol) * wmax) {
      i++;
      continue;
    }
    size_t j = i;
    while (j < n && fabs(w[j]) >= (1.0 - tol) * wmax && (w[j] > 0) == (w[i] > 0)) j++;
    if (j - i > best1 - best0) {
      best0 = i;
      best1 = j;
    }
    i = j;
  }
  free(w);
  if (st != LV_OK) return st;
  *i0 = best0;
  *i1 = best1;
  return LV_OK;
}
