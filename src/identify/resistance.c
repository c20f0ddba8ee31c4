/* Running resistance (Coulomb guide friction and viscous losses) from constant-speed runs at
 * two or more speeds: the least-squares fit of the mean torque against the speed
 * (docs/measurements.md, "Running resistance"). */
#include <math.h>
#include <string.h>

#include "liftvib/identify.h"

lv_status lv_identify_running_resistance(const double *omega, const double *dtau, size_t n,
                                         double radius, int roping, double c_car, double c_cw,
                                         lv_identify_resistance_result *res, lv_error *err) {
  memset(res, 0, sizeof *res);
  if (n < 2)
    return lv_error_set(err, LV_ERR_INPUT,
                        "running resistance: %zu run(s); need constant-speed runs at two or "
                        "more speeds", n);
  if (!(radius > 0.0) || (roping != 1 && roping != 2))
    return lv_error_set(err, LV_ERR_INPUT,
                        "running resistance: radius %g m must be > 0, roping 1 or 2 (got %d)",
                        radius, roping);
  double wmin = INFINITY, wmax = 0.0;
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(omega[i]) || !isfinite(dtau[i]) || omega[i] == 0.0)
      return lv_error_set(err, LV_ERR_INPUT,
                          "running resistance: run %zu has speed %g rad/s and torque %g N m; "
                          "need a finite, non-zero speed", i + 1, omega[i], dtau[i]);
    wmin = fmin(wmin, fabs(omega[i]));
    wmax = fmax(wmax, fabs(omega[i]));
  }
  if (!(wmax > 1.05 * wmin))
    return lv_error_set(err, LV_ERR_INPUT,
                        "running resistance: the runs' speeds %g .. %g rad/s differ by less than "
                        "5 %%; the constant and the viscous part cannot be told apart", wmin, wmax);
  /* normal equations of dtau = a s + b w, s = sgn(w): [n, sum|w|; sum|w|, sum w^2] */
  double saa = (double)n, sab = 0.0, sbb = 0.0, ya = 0.0, yb = 0.0;
  for (size_t i = 0; i < n; i++) {
    const double s = omega[i] > 0.0 ? 1.0 : -1.0;
    sab += s * omega[i];
    sbb += omega[i] * omega[i];
    ya += s * dtau[i];
    yb += omega[i] * dtau[i];
  }
  const double det = saa * sbb - sab * sab;
  const double a = (sbb * ya - sab * yb) / det, b = (saa * yb - sab * ya) / det;
  double ss = 0.0;
  for (size_t i = 0; i < n; i++) {
    const double e = dtau[i] - a * (omega[i] > 0.0 ? 1.0 : -1.0) - b * omega[i];
    ss += e * e;
  }
  res->coulomb_torque = a;
  res->coulomb_force = a * (double)roping / radius;
  res->viscous_rim = b / (radius * radius);
  res->sheave_damper = res->viscous_rim - (c_car + c_cw) / (double)(roping * roping);
  res->rms_residual = n > 2 ? sqrt(ss / (double)(n - 2)) : 0.0;
  res->n_runs = n;
  return LV_OK;
}
