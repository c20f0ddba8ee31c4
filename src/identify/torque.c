/* Machine torque from the three phase currents: Clarke and Park transforms, the electrical
 * angle from an encoder, a speed signal or the currents themselves (docs/measurements.md,
 * "Torque from phase currents"). */
#include <math.h>

#include "liftvib/drive.h"
#include "liftvib/identify.h"

void lv_identify_clarke(double a, double b, double c, double *alpha, double *beta) {
  *alpha = (2.0 / 3.0) * (a - 0.5 * (b + c));
  *beta = (b - c) / sqrt(3.0);
}

lv_status lv_identify_current_angle(const double *ia, const double *ib, const double *ic,
                                    size_t n, double *psi, lv_error *err) {
  double prev = 0.0;
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(ia[i]) || !isfinite(ib[i]) || !isfinite(ic[i]))
      return lv_error_set(err, LV_ERR_INPUT, "currents: sample %zu is not finite", i + 1);
    double al, be;
    lv_identify_clarke(ia[i], ib[i], ic[i], &al, &be);
    double p = atan2(be, al);
    /* unwrap: the step between samples is taken in (-pi, pi], which holds while the vector
     * turns by less than half a turn per sample (f_s < fs / 2) */
    if (i > 0) p += 2.0 * M_PI * round((prev - p) / (2.0 * M_PI));
    psi[i] = p;
    prev = p;
  }
  return LV_OK;
}

void lv_identify_integrate_speed(const double *omega, size_t n, double fs, double *theta) {
  if (n == 0) return;
  theta[0] = 0.0;
  for (size_t i = 1; i < n; i++) theta[i] = theta[i - 1] + 0.5 * (omega[i] + omega[i - 1]) / fs;
}

void lv_identify_park(const double *ia, const double *ib, const double *ic,
                      const double *theta_s, size_t n, double *i_d, double *i_q) {
  for (size_t i = 0; i < n; i++) lv_drive_abc_to_dq(theta_s[i], ia[i], ib[i], ic[i], &i_d[i], &i_q[i]);
}

double lv_identify_angle_offset(const double *i_d, const double *i_q, size_t n, int sign) {
  /* rotating the dq frame by phi turns (i_d + j i_q) into (i_d + j i_q) e^{-j phi}; the mean
   * vector must end on the +q (sign > 0) or -q axis */
  double sd = 0.0, sq = 0.0;
  for (size_t i = 0; i < n; i++) {
    sd += i_d[i];
    sq += i_q[i];
  }
  double phi = atan2(sq, sd) - (sign >= 0 ? 1.0 : -1.0) * M_PI / 2.0;
  return atan2(sin(phi), cos(phi));
}
