/* Permanent magnet synchronous machine in the rotor (dq) frame, d axis on
 * the magnet flux, thesis eqs 5.2-5.8:
 *   v_d = R i_d + L_d di_d/dt - p w L_q i_q
 *   v_q = R i_q + L_q di_q/dt + p w (L_d i_d + Psi_pm)
 *   tau = 1.5 p (Psi_d i_q - Psi_q i_d) = 1.5 p (Psi_pm i_q + (L_d - L_q) i_d i_q)
 * in the amplitude-invariant convention (dq magnitudes equal phase peak
 * values, hence the factor 1.5 in power and torque), with the power balance
 * that makes the torque formula consistent, and the dq <-> abc transforms. */
#include <math.h>

#include "liftvib/drive.h"
#include "drive_internal.h"

void lv_drive_pmsm_derivatives(const lv_drive_params *par, double i_d, double i_q, double v_d,
                               double v_q, double omega_m, double *did, double *diq) {
  double we = par->pole_pairs * omega_m; /* eq 5.1 */
  *did = (v_d - par->resistance * i_d + we * par->inductance_q * i_q) / par->inductance_d;
  *diq = (v_q - par->resistance * i_q - we * (par->inductance_d * i_d + par->flux_pm)) /
         par->inductance_q;
}

double lv_drive_pmsm_torque(const lv_drive_params *par, double i_d, double i_q) {
  return 1.5 * par->pole_pairs *
         (par->flux_pm * i_q + (par->inductance_d - par->inductance_q) * i_d * i_q);
}

void lv_drive_pmsm_power(const lv_drive_params *par, double i_d, double i_q, double v_d, double v_q,
                         double omega_m, lv_drive_power *pw) {
  double did, diq;
  lv_drive_pmsm_derivatives(par, i_d, i_q, v_d, v_q, omega_m, &did, &diq);
  pw->input = 1.5 * (v_d * i_d + v_q * i_q);
  pw->copper = 1.5 * par->resistance * (i_d * i_d + i_q * i_q);
  pw->magnetic = 1.5 * (par->inductance_d * i_d * did + par->inductance_q * i_q * diq);
  pw->mechanical = lv_drive_pmsm_torque(par, i_d, i_q) * omega_m;
}

void lv_drive_dq_to_abc(double theta_s, double d, double q, double *a, double *b, double *c) {
  const double s3 = 2.0 * DRIVE_PI / 3.0;
  *a = d * cos(theta_s) - q * sin(theta_s);
  *b = d * cos(theta_s - s3) - q * sin(theta_s - s3);
  *c = d * cos(theta_s + s3) - q * sin(theta_s + s3);
}

void lv_drive_abc_to_dq(double theta_s, double a, double b, double c, double *d, double *q) {
  const double s3 = 2.0 * DRIVE_PI / 3.0;
  *d = (2.0 / 3.0) * (a * cos(theta_s) + b * cos(theta_s - s3) + c * cos(theta_s + s3));
  *q = -(2.0 / 3.0) * (a * sin(theta_s) + b * sin(theta_s - s3) + c * sin(theta_s + s3));
}
