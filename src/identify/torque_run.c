/* The torque analysis pipeline of a recording (lv_identify_torque_run in
 * include/liftvib/identify.h; method in docs/measurements.md). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/identify.h"

void lv_identify_torque_opts_default(lv_identify_torque_opts *o) {
  memset(o, 0, sizeof *o);
  o->source = LV_IDENTIFY_ANGLE_SPEED;
  o->auto_offset = 1;
  o->from = o->to = (double)NAN;
  lv_identify_harmonic_opts_default(&o->harmonics);
}

void lv_identify_torque_result_free(lv_identify_torque_result *r) {
  if (!r) return;
  free(r->t);
  free(r->theta_e);
  free(r->omega);
  free(r->i_d);
  free(r->i_q);
  free(r->torque);
  free(r->harmonics);
  free(r->spectrum_f);
  free(r->spectrum_amp);
  memset(r, 0, sizeof *r);
}

/* Central differences (one-sided at the ends) of x sampled at fs. */
static void differentiate(const double *x, size_t n, double fs, double *dx) {
  for (size_t i = 0; i < n; i++)
    dx[i] = (x[i < n - 1 ? i + 1 : i] - x[i > 0 ? i - 1 : i]) * fs / (double)((i < n - 1) + (i > 0));
}

/* Shaft angle theta_m (in r->theta_e for now) and speed. */
static lv_status shaft_angle(const double *ia, const double *ib, const double *ic, size_t n,
                             double fs, const lv_identify_torque_opts *o,
                             lv_identify_torque_result *r, lv_error *err) {
  double *th = r->theta_e, *w = r->omega;
  if (o->source == LV_IDENTIFY_ANGLE_ENCODER) {
    memcpy(th, o->aux, n * sizeof *th);
    differentiate(th, n, fs, w);
  } else if (o->source == LV_IDENTIFY_ANGLE_SPEED) {
    lv_identify_integrate_speed(o->aux, n, fs, th);
    memcpy(w, o->aux, n * sizeof *w);
  } else {
    lv_status st = lv_identify_current_angle(ia, ib, ic, n, th, err);
    if (st != LV_OK) return st;
    for (size_t i = 0; i < n; i++) th[i] /= (double)o->pole_pairs;
    differentiate(th, n, fs, w);
  }
  return LV_OK;
}

/* The constant-speed stage [i0, i1): given by from/to, or detected. */
static lv_status stage(size_t n, double fs, const lv_identify_torque_opts *o,
                       lv_identify_torque_result *r, lv_error *err) {
  r->i0 = 0;
  r->i1 = n;
  if (isfinite(o->from) || isfinite(o->to)) {
    if (isfinite(o->from)) r->i0 = (size_t)fmax(0.0, ceil((o->from - o->t0) * fs));
    if (isfinite(o->to)) r->i1 = (size_t)fmin((double)n, floor((o->to - o->t0) * fs) + 1);
    if (r->i1 <= r->i0 + 16)
      return lv_error_set(err, LV_ERR_INPUT, "from/to: fewer than 16 samples");
    return LV_OK;
  }
  lv_status st = lv_identify_constant_speed(r->omega, n, fs, 0.03, &r->i0, &r->i1, err);
  if (st == LV_OK && (double)(r->i1 - r->i0) < 0.5 * fs)
    st = lv_error_set(err, LV_ERR_INPUT,
                      "the constant-speed stage found lasts %g s; the ripple spectrum needs at "
                      "least 0.5 s (give the stage's from/to)", (double)(r->i1 - r->i0) / fs);
  return st;
}

lv_status lv_identify_torque_run(const double *ia, const double *ib, const double *ic, size_t n,
                                 double fs, const lv_identify_torque_opts *o,
                                 lv_identify_torque_result *r, lv_error *err) {
  memset(r, 0, sizeof *r);
  if (n < 2 || !(fs > 0) || o->pole_pairs <= 0 || !isfinite(o->torque_constant) ||
      (o->source != LV_IDENTIFY_ANGLE_CURRENTS && !o->aux))
    return lv_error_set(err, LV_ERR_INPUT,
                        "torque: need 2 or more samples, fs > 0, pole pairs > 0, K_t and the "
                        "angle or speed series of the angle source");
  r->n = n;
  double **arr[6] = {&r->t, &r->theta_e, &r->omega, &r->i_d, &r->i_q, &r->torque};
  for (int k = 0; k < 6; k++)
    if (!(*arr[k] = malloc(n * sizeof(double)))) {
      lv_identify_torque_result_free(r);
      return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
    }
  lv_status st = shaft_angle(ia, ib, ic, n, fs, o, r, err);
  if (st == LV_OK) {
    double wmean = 0.0;
    for (size_t i = 0; i < n; i++) wmean += r->omega[i];
    double dm = o->static_unbalance;
    int sign = o->torque_sign ? (o->torque_sign > 0 ? 1 : -1)
               : fabs(dm) > 1e-9 ? (dm > 0 ? 1 : -1)
                                 : (wmean >= 0 ? 1 : -1);
    double *th = r->theta_e, offset = o->angle_offset;
    int calibrate = o->auto_offset;
    for (size_t i = 0; i < n; i++) th[i] *= (double)o->pole_pairs;
    if (o->source == LV_IDENTIFY_ANGLE_CURRENTS) {
      /* the current vector leads the d axis by +pi/2 (i_q > 0) or -pi/2 (i_q < 0) */
      for (size_t i = 0; i < n; i++) th[i] -= sign * M_PI / 2.0;
      offset = 0.0;
      calibrate = 0;
    }
    if (calibrate) {
      lv_identify_park(ia, ib, ic, th, n, r->i_d, r->i_q);
      offset = lv_identify_angle_offset(r->i_d, r->i_q, n, sign);
    }
    for (size_t i = 0; i < n; i++) th[i] += offset;
    lv_identify_park(ia, ib, ic, th, n, r->i_d, r->i_q);
    for (size_t i = 0; i < n; i++) {
      r->torque[i] = o->torque_constant * r->i_q[i];
      r->t[i] = o->t0 + (double)i / fs;
    }
    r->angle_offset = offset;
    r->torque_sign = sign;
    st = stage(n, fs, o, r, err);
  }
  if (st == LV_OK) {
    size_t i0 = r->i0, i1 = r->i1;
    double wm = 0.0, tm = 0.0, rms = 0.0;
    for (size_t i = i0; i < i1; i++) {
      wm += r->omega[i];
      tm += r->torque[i];
    }
    wm /= (double)(i1 - i0);
    tm /= (double)(i1 - i0);
    for (size_t i = i0; i < i1; i++) rms += (r->torque[i] - tm) * (r->torque[i] - tm);
    r->shaft_speed = wm;
    r->mean_torque = tm;
    r->ripple_rms = sqrt(rms / (double)(i1 - i0));
    r->mechanical_hz = fabs(wm) / (2.0 * M_PI);
    r->electrical_hz = (double)o->pole_pairs * r->mechanical_hz;
    st = lv_identify_harmonics(r->torque + i0, i1 - i0, fs, &o->harmonics, r->electrical_hz,
                               r->mechanical_hz, &r->harmonics, &r->n_harmonics,
                               o->keep_spectrum ? &r->spectrum_f : NULL,
                               o->keep_spectrum ? &r->spectrum_amp : NULL, &r->n_spectrum, err);
  }
  if (st != LV_OK) lv_identify_torque_result_free(r);
  return st;
}
