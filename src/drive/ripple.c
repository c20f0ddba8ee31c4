/* Torque ripple (thesis eq 5.10, generalised to any list of harmonics) and
 * the excitation frequencies it produces. Each harmonic is a function of the
 * rotor ANGLE, not of omega t: its frequency then follows the actual speed
 * through acceleration and speed ripple, as it does in the machine. */
#include <math.h>

#include "drive_internal.h"
#include "liftvib/drive.h"

double lv_drive_ripple(const lv_drive_params *par, double theta_m, double i_q, double t) {
  double theta_s = par->pole_pairs * theta_m; /* electrical angle, eq 5.1 integrated */
  double sum = 0.0;
  for (size_t k = 0; k < par->n_ripple; k++) {
    const lv_ripple_term *r = &par->ripple[k];
    double amp = r->proportional_to_iq ? r->per_ampere * i_q : r->amplitude;
    double ang = r->reference == LV_RIPPLE_ELECTRICAL ? theta_s : theta_m;
    sum += amp * sin(r->order * ang + r->phase);
  }
  if (par->ripple_signal) sum += lv_drive_table_eval(par->ripple_signal, t);
  return sum;
}

void lv_drive_excitation(const lv_drive_params *par, double v_car, double *f_m, double *f_s) {
  double fm = par->roping * fabs(v_car) / (2.0 * DRIVE_PI * par->sheave_radius);
  if (f_m) *f_m = fm;
  if (f_s) *f_s = par->pole_pairs * fm;
}

double lv_drive_ripple_frequency(const lv_drive_params *par, size_t k, double v_car) {
  if (k >= par->n_ripple) return NAN;
  double fm, fs;
  lv_drive_excitation(par, v_car, &fm, &fs);
  const lv_ripple_term *r = &par->ripple[k];
  return fabs(r->order) * (r->reference == LV_RIPPLE_ELECTRICAL ? fs : fm);
}
