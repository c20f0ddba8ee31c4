/* ISO 18738-1 evaluation of one travel: offset removal, 10 Hz zero-phase low-pass, jerk, speed
 * with drift correction, travel and region detection from the signal itself, and the values in
 * each region. The definitions are explained step by step in docs/ride-quality.md. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/ride.h"
#include "liftvib/signal.h"
#include "liftvib/weighting.h"
#include "ride/ride_internal.h"

/* Below this peak of the low-passed acceleration the record holds no travel (m/s^2): far above
 * the noise of any accelerometer fit for ride measurements, far below any lift's acceleration. */
#define MIN_TRAVEL_ACC 0.05
/* Rest before/after the travel used to refine the offset, and the margin kept from the travel
 * (the zero-phase filter spreads the start over a few 1/(10 Hz)). */
#define REST_MIN_S 0.25
#define REST_GUARD_S 0.1
/* Plateau criterion of step 5 (fraction of the fall of a speed peak). */
#define PLATEAU_FALL 0.85

void lv_ride_options_default(lv_ride_options *o) {
  memset(o, 0, sizeof *o);
  o->axis = LV_RIDE_AXIS_Z;
  o->remove_offset = 1;
  o->lowpass_hz = 10.0;
  o->lowpass_poles = 4;
  o->motion_fraction = 0.1;
  o->constant_fraction = 0.95;
  o->hysteresis = 0.005;
  o->percentile = 95.0;
}

lv_status lv_ride_axis_parse(const char *name, lv_ride_axis *axis, lv_error *err) {
  if (name && strcmp(name, "z") == 0) *axis = LV_RIDE_AXIS_Z;
  else if (name && strcmp(name, "x") == 0) *axis = LV_RIDE_AXIS_X;
  else if (name && strcmp(name, "y") == 0) *axis = LV_RIDE_AXIS_Y;
  else
    return lv_error_set(err, LV_ERR_INPUT, "axis '%s': expected z (vertical), x or y",
                        name ? name : "(null)");
  return LV_OK;
}

const char *lv_ride_axis_name(lv_ride_axis axis) {
  return axis == LV_RIDE_AXIS_Z ? "z" : axis == LV_RIDE_AXIS_X ? "x" : "y";
}

void lv_ride_result_free(lv_ride_result *r) {
  if (!r) return;
  free(r->acc);
  free(r->acc_lp);
  free(r->jerk);
  free(r->speed);
  free(r->weighted);
  r->acc = r->acc_lp = r->jerk = r->speed = r->weighted = NULL;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(const double *x, size_t n, double *work) {
  memcpy(work, x, n * sizeof *work);
  qsort(work, n, sizeof *work, cmp_double);
  return n % 2 ? work[n / 2] : 0.5 * (work[n / 2 - 1] + work[n / 2]);
}

/* A saturated sensor returns to exactly its limit again and again: at least two separate runs
 * of >= 3 equal samples at the largest (or smallest) value. One run alone is not counted: a
 * simulated constant acceleration is a single exactly flat stretch. */
static void check_clipping(const double *a, size_t n, double fs, double t0, lv_ride_warnings *w) {
  double hi = a[0], lo = a[0];
  for (size_t i = 1; i < n; i++) {
    if (a[i] > hi) hi = a[i];
    if (a[i] < lo) lo = a[i];
  }
  if (hi == lo) return;
  for (int side = 0; side < 2; side++) {
    double v = side ? lo : hi;
    size_t count = 0, runs = 0, run = 0, first = 0;
    for (size_t i = 0; i <= n; i++) {
      if (i < n && a[i] == v) {
        run++;
        continue;
      }
      if (run >= 3) {
        if (runs == 0) first = i - run;
        runs++;
        count += run;
      }
      run = 0;
    }
    if (runs >= 2)
      lv_ride_warn(w, "clipping: %zu samples in %zu runs sit at the %s value %g (first at t = "
                   "%.6g s): the sensor may be saturated, values there are unreliable",
                   count, runs, side ? "smallest" : "largest", v, t0 + (double)first / fs);
  }
}

/* Start and stop sample of the travel: the zero crossings of the low-passed acceleration just
 * before its first and just after its last excursion beyond `th`. */
static void find_travel(const double *alp, size_t n, double th, size_t *i_start, size_t *i_stop) {
  size_t i1 = 0, i2 = n - 1;
  while (i1 < n && fabs(alp[i1]) < th) i1++;
  while (i2 > 0 && fabs(alp[i2]) < th) i2--;
  double s1 = alp[i1] > 0.0 ? 1.0 : -1.0, s2 = alp[i2] > 0.0 ? 1.0 : -1.0;
  while (i1 > 0 && s1 * alp[i1 - 1] > 0.0) i1--;
  while (i2 + 1 < n && s2 * alp[i2 + 1] > 0.0) i2++;
  *i_start = i1 > 0 ? i1 - 1 : 0; /* the last sample at or across zero */
  *i_stop = i2 + 1 < n ? i2 + 1 : n - 1;
}

/* Speed by the trapezoidal rule from i0, with the linear correction that makes it zero at i1
 * (a constant residual acceleration bias integrates to exactly such a ramp); zero outside. */
static double integrate_speed(const double *a, size_t n, double fs, size_t i0, size_t i1,
                              double *v) {
  for (size_t i = 0; i < n; i++) v[i] = 0.0;
  for (size_t i = i0 + 1; i <= i1; i++) v[i] = v[i - 1] + 0.5 * (a[i - 1] + a[i]) / fs;
  double drift = v[i1];
  for (size_t i = i0; i <= i1; i++) v[i] -= drift * (double)(i - i0) / (double)(i1 - i0);
  return drift;
}

/* Quadratic least-squares fit of y over [i0, i1] in tau in [-1, 1]; returns the tau^2
 * coefficient. */
static double curvature(const double *y, size_t i0, size_t i1) {
  double s[5] = {0}, r[3] = {0};
  double mid = 0.5 * (double)(i0 + i1), half = 0.5 * (double)(i1 - i0);
  for (size_t i = i0; i <= i1; i++) {
    double u = ((double)i - mid) / half, p = 1.0;
    for (int k = 0; k < 5; k++, p *= u) s[k] += p;
    r[0] += y[i];
    r[1] += u * y[i];
    r[2] += u * u * y[i];
  }
  /* normal equations [s0 s1 s2; s1 s2 s3; s2 s3 s4] c = r, by Cramer's rule (3 x 3) */
  double m[3][3] = {{s[0], s[1], s[2]}, {s[1], s[2], s[3]}, {s[2], s[3], s[4]}};
  double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
               m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
               m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  double d2 = m[0][0] * (m[1][1] * r[2] - r[1] * m[2][1]) - m[0][1] * (m[1][0] * r[2] - r[1] * m[2][0]) +
              r[0] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  return det != 0.0 ? d2 / det : 0.0;
}

/* Maximum and percentile of sign * x over [i0, i1]. */
static void region_stats(const double *x, double sign, size_t i0, size_t i1, double p,
                         double *work, double *max, double *pct) {
  size_t m = 0;
  double mx = -HUGE_VAL;
  for (size_t i = i0; i <= i1; i++) {
    work[m] = sign * x[i];
    if (work[m] > mx) mx = work[m];
    m++;
  }
  *max = mx;
  *pct = lv_ride_percentile(work, m, p);
}

static lv_status pk_pk_stats(const double *w, size_t i0, size_t i1, const lv_ride_options *o,
                             double fs, double *work, double *max, double *pct, size_t *count,
                             lv_ride_pkpk *where, lv_error *err) {
  lv_ride_pkpk *pp = NULL;
  size_t np = 0;
  lv_status st = lv_ride_pk_pk(w, i0, i1, fs, o->t0, o->hysteresis, &pp, &np, err);
  if (st != LV_OK) return st;
  *count = np;
  *max = *pct = NAN;
  memset(where, 0, sizeof *where);
  where->value = NAN;
  if (np > 0) {
    size_t best = 0;
    for (size_t k = 0; k < np; k++) {
      work[k] = pp[k].value;
      if (pp[k].value > pp[best].value) best = k;
    }
    *where = pp[best];
    *max = pp[best].value;
    *pct = lv_ride_percentile(work, np, o->percentile);
  }
  free(pp);
  return LV_OK;
}

static lv_status check_options(const lv_ride_options *o, double fs, size_t n, lv_error *err) {
  if (o->axis != LV_RIDE_AXIS_Z && o->axis != LV_RIDE_AXIS_X && o->axis != LV_RIDE_AXIS_Y)
    return lv_error_set(err, LV_ERR_INPUT, "ride: unknown axis %d", (int)o->axis);
  if (!(o->lowpass_hz > 0.0) || o->lowpass_poles < 1 || o->lowpass_poles > 16 ||
      !(o->motion_fraction > 0.0 && o->motion_fraction < 1.0) ||
      !(o->constant_fraction > 0.0 && o->constant_fraction < 1.0) || !(o->hysteresis >= 0.0) ||
      !(o->percentile > 0.0 && o->percentile <= 100.0) || !isfinite(o->t0))
    return lv_error_set(err, LV_ERR_INPUT,
                        "ride: options out of range (low-pass %g Hz, %d poles, motion fraction "
                        "%g, constant fraction %g, hysteresis %g, percentile %g)",
                        o->lowpass_hz, o->lowpass_poles, o->motion_fraction,
                        o->constant_fraction, o->hysteresis, o->percentile);
  if (!(fs >= LV_RIDE_MIN_FS) || !isfinite(fs))
    return lv_error_set(err, LV_ERR_INPUT,
                        "sampling rate %g Hz is too low: ride quality needs at least %g Hz (the "
                        "%g Hz low-pass of acceleration and jerk must lie well below fs/2; "
                        "ISO 18738-1 vibration needs the band up to 80-100 Hz, so record at "
                        "200 Hz or more)",
                        fs, LV_RIDE_MIN_FS, o->lowpass_hz);
  if (!(o->lowpass_hz < 0.25 * fs))
    return lv_error_set(err, LV_ERR_INPUT, "ride: low-pass %g Hz must be below fs/4 = %g Hz",
                        o->lowpass_hz, 0.25 * fs);
  if ((double)n < LV_RIDE_MIN_DURATION * fs)
    return lv_error_set(err, LV_ERR_INPUT,
                        "signal of %.3g s (%zu samples at %g Hz) is too short: ride quality "
                        "needs at least %g s holding the whole travel, with rest before and "
                        "after it",
                        (double)n / fs, n, fs, LV_RIDE_MIN_DURATION);
  return LV_OK;
}

lv_status lv_ride_evaluate(const double *a_in, size_t n, double fs, const lv_ride_options *opt,
                           lv_ride_result *out, lv_error *err) {
  memset(out, 0, sizeof *out);
  lv_ride_options o;
  if (opt)
    o = *opt;
  else
    lv_ride_options_default(&o);
  lv_status st = check_options(&o, fs, n, err);
  if (st != LV_OK) return st;
  int horizontal = o.axis != LV_RIDE_AXIS_Z;
  if (horizontal && !o.vertical)
    return lv_error_set(err, LV_ERR_INPUT,
                        "axis %s: the travel regions come from the vertical acceleration, "
                        "which must be given as well (the horizontal signal holds no travel)",
                        lv_ride_axis_name(o.axis));
  const double *a_vib = a_in;
  if (horizontal) a_in = o.vertical; /* a_in: the travel from here on */
  for (size_t i = 0; i < n; i++)
    if (!isfinite(a_in[i]) || !isfinite(a_vib[i]))
      return lv_error_set(err, LV_ERR_INPUT, "sample %zu (t = %g s) is not a finite number",
                          i + 1, o.t0 + (double)i / fs);
  out->fs = fs;
  out->t0 = o.t0;
  out->n = n;
  out->weighting = o.axis == LV_RIDE_AXIS_Z ? LV_WEIGHTING_WK : LV_WEIGHTING_WD;
  check_clipping(a_vib, n, fs, o.t0, &out->warnings);
  if (horizontal) check_clipping(a_in, n, fs, o.t0, &out->warnings);
  if (fs < 200.0)
    lv_ride_warn(&out->warnings,
                 "sampling rate %g Hz: the weighted vibration covers only 0.4-%g Hz (fs/2) of "
                 "the weighting's 0.4-100 Hz band",
                 fs, 0.5 * fs);

  double *acc = malloc(n * sizeof *acc), *alp = malloc(n * sizeof *alp),
         *jerk = malloc(n * sizeof *jerk), *v = malloc(n * sizeof *v),
         *w = malloc(n * sizeof *w), *work = malloc(n * sizeof *work);
  lv_signal_sos lp = {0};
  if (!acc || !alp || !jerk || !v || !w || !work) {
    st = lv_error_set(err, LV_ERR_NOMEM, "ride: out of memory");
    goto done;
  }
  double scale = o.units_g ? LV_RIDE_G : 1.0;
  for (size_t i = 0; i < n; i++) acc[i] = scale * a_in[i];

  /* 1. offset: the median first (robust: rest and constant speed, where the car acceleration is
   * zero, normally fill most of a record, and acceleration and deceleration lie on both sides) */
  double offset = o.remove_offset ? median(acc, n, work) : 0.0;
  for (size_t i = 0; i < n; i++) acc[i] -= offset;

  /* 2. zero-phase low-pass; each pass's cut-off is set so that the forward-backward magnitude
   * 1 / (1 + (f/fc)^(2N)) is 1/sqrt(2) at lowpass_hz */
  double fc = o.lowpass_hz / pow(M_SQRT2 - 1.0, 1.0 / (2.0 * o.lowpass_poles));
  out->lowpass_design_hz = fc;
  st = lv_signal_butter(o.lowpass_poles, LV_SIGNAL_LOWPASS, fc, 0.0, fs, &lp, err);
  if (st == LV_OK) st = lv_signal_filtfilt(&lp, acc, n, alp, err);
  if (st != LV_OK) goto done;

  /* 3. travel: start and stop */
  double peak = 0.0;
  for (size_t i = 0; i < n; i++)
    if (fabs(alp[i]) > peak) peak = fabs(alp[i]);
  if (peak < MIN_TRAVEL_ACC) {
    st = lv_error_set(err, LV_ERR_INPUT,
                      "no travel found: the low-passed acceleration never exceeds %g m/s^2 "
                      "(peak %.3g m/s^2); check --column and --units",
                      MIN_TRAVEL_ACC, peak);
    goto done;
  }
  double th = o.motion_fraction * peak;
  size_t is, ie;
  find_travel(alp, n, th, &is, &ie);
  /* refine the offset on the rest before and after the travel, when there is enough */
  if (o.remove_offset) {
    size_t guard = (size_t)ceil(REST_GUARD_S * fs), need = (size_t)ceil(REST_MIN_S * fs);
    double sum = 0.0;
    size_t cnt = 0;
    if (is > guard + need)
      for (size_t i = 0; i < is - guard; i++, cnt++) sum += acc[i];
    if (ie + guard + need < n)
      for (size_t i = ie + guard; i < n; i++, cnt++) sum += acc[i];
    if (cnt) {
      double d = sum / (double)cnt;
      offset += d;
      for (size_t i = 0; i < n; i++) {
        acc[i] -= d;
        alp[i] -= d; /* the low-pass has unit DC gain */
      }
      find_travel(alp, n, th, &is, &ie);
    } else
      lv_ride_warn(&out->warnings,
                   "less than %g s of rest before and after the travel: the offset is the "
                   "median of the whole record",
                   REST_MIN_S + REST_GUARD_S);
  }
  out->offset = offset;
  if (fabs(alp[0]) >= th || fabs(alp[n - 1]) >= th) {
    st = lv_error_set(err, LV_ERR_INPUT,
                      "the record %s during the travel (low-passed acceleration %.3g m/s^2 at "
                      "its %s): record the whole travel with rest before and after it",
                      fabs(alp[0]) >= th ? "starts" : "ends", fabs(alp[0]) >= th ? alp[0] : alp[n - 1],
                      fabs(alp[0]) >= th ? "first sample" : "last sample");
    goto done;
  }
  if (ie <= is + 2) {
    st = lv_error_set(err, LV_ERR_INPUT, "no travel found (start and stop coincide)");
    goto done;
  }

  /* 4. jerk (central differences of the low-passed acceleration) and speed */
  jerk[0] = (alp[1] - alp[0]) * fs;
  jerk[n - 1] = (alp[n - 1] - alp[n - 2]) * fs;
  for (size_t i = 1; i + 1 < n; i++) jerk[i] = 0.5 * (alp[i + 1] - alp[i - 1]) * fs;
  out->speed_drift = integrate_speed(alp, n, fs, is, ie, v);

  size_t imax = is;
  for (size_t i = is; i <= ie; i++)
    if (fabs(v[i]) > fabs(v[imax])) imax = i;
  double vmax = fabs(v[imax]), sgn = v[imax] >= 0.0 ? 1.0 : -1.0;
  /* a whole travel starts and ends at rest: the raw integral returns near zero (a sensor bias
   * of 0.01 m/s^2 over 20 s leaves 0.2 m/s); a record that starts or ends at speed does not */
  if (fabs(out->speed_drift) > 0.3 * vmax) {
    st = lv_error_set(err, LV_ERR_INPUT,
                      "the acceleration does not integrate back to rest (%.3g m/s left at the "
                      "stop, peak speed %.3g m/s after correction): the record holds only part "
                      "of a travel (starting or ending at speed?) or the offset is wrong; "
                      "record the whole travel with rest before and after it",
                      out->speed_drift, vmax);
    goto done;
  }
  out->direction = (int)sgn;
  out->speed_max = vmax;

  /* 5. constant-speed region: where |v| >= constant_fraction v_max, if the speed is flat there.
   * A parabola fitted to |v| over the region falls from its centre to the edges by about
   * (1 - fraction) v_max for a speed peak (0.047-0.048 v_max at fraction 0.95 for any
   * jerk-limited profile) and by less the longer a plateau lasts (0.042 v_max for 0.5 s,
   * 0.035 for 1 s, 0.025 for 2 s): a plateau is declared below 0.85 (1 - fraction) v_max,
   * i.e. plateaus shorter than about 0.5 s count as a speed peak. */
  size_t c1 = is, c2 = ie;
  while (c1 < ie && fabs(v[c1]) < o.constant_fraction * vmax) c1++;
  while (c2 > is && fabs(v[c2]) < o.constant_fraction * vmax) c2--;
  for (size_t i = c1; i <= c2; i++) work[i] = fabs(v[i]);
  double fall = c2 > c1 + 4 ? -curvature(work, c1, c2) : HUGE_VAL;
  out->has_constant_speed = fall < PLATEAU_FALL * (1.0 - o.constant_fraction) * vmax;
  lv_ride_regions *r = &out->regions;
  double t0 = o.t0;
  r->start = t0 + (double)is / fs;
  r->stop = t0 + (double)ie / fs;
  size_t ia_end, id_start;
  if (out->has_constant_speed) {
    ia_end = c1;
    id_start = c2;
    r->constant_start = t0 + (double)c1 / fs;
    r->constant_end = t0 + (double)c2 / fs;
  } else {
    ia_end = id_start = imax;
    r->constant_start = r->constant_end = NAN;
  }
  r->accel_end = t0 + (double)ia_end / fs;
  r->decel_start = t0 + (double)id_start / fs;
  out->travel_time = r->stop - r->start;

  /* 6. values per region */
  region_stats(alp, sgn, is, ia_end, o.percentile, work, &out->acceleration_max,
               &out->acceleration_a95);
  region_stats(alp, -sgn, id_start, ie, o.percentile, work, &out->deceleration_max,
               &out->deceleration_a95);
  double jm = 0.0;
  for (size_t i = is; i <= ie; i++)
    if (fabs(jerk[i]) > jm) jm = fabs(jerk[i]);
  out->jerk_max = jm;
  if (out->has_constant_speed) {
    for (size_t i = c1; i <= c2; i++) work[i - c1] = fabs(v[i]);
    out->speed_v95 = lv_ride_percentile(work, c2 - c1 + 1, o.percentile);
  } else
    out->speed_v95 = NAN;

  /* 7. weighted vibration: the offset-free (not low-passed) acceleration through Wk or Wd,
   * causally from the first sample, as a weighting instrument would. A horizontal signal gets
   * its own offset: its median (its rest level; horizontal travel accelerations are small) */
  if (horizontal) {
    double hoff = o.remove_offset ? scale * median(a_vib, n, work) : 0.0;
    for (size_t i = 0; i < n; i++) work[i] = scale * a_vib[i] - hoff;
    out->offset_vibration = hoff;
    st = lv_weighting_apply(out->weighting, fs, work, n, w, err);
  } else {
    out->offset_vibration = offset;
    st = lv_weighting_apply(out->weighting, fs, acc, n, w, err);
  }
  if (st != LV_OK) goto done;
  st = pk_pk_stats(w, is, ie, &o, fs, work, &out->vibration_travel_max_pk_pk,
                   &out->vibration_travel_a95_pk_pk, &out->n_pk_pk_travel,
                   &out->max_pk_pk_travel, err);
  if (st != LV_OK) goto done;
  if (out->has_constant_speed) {
    st = pk_pk_stats(w, c1, c2, &o, fs, work, &out->vibration_max_pk_pk,
                     &out->vibration_a95_pk_pk, &out->n_pk_pk, &out->max_pk_pk, err);
    if (st != LV_OK) goto done;
  } else {
    out->vibration_max_pk_pk = out->vibration_a95_pk_pk = NAN;
    out->max_pk_pk.value = NAN;
    lv_ride_warn(&out->warnings, "no constant-speed stage: the speed peaks at %.3g m/s without "
                 "holding it; vibration values are given for the whole travel only",
                 vmax);
  }
  if (out->has_constant_speed && out->n_pk_pk == 0)
    lv_ride_warn(&out->warnings, "no complete half-period of weighted vibration beyond the "
                 "hysteresis %g m/s^2 in the constant-speed region", o.hysteresis);

done:
  lv_signal_sos_free(&lp);
  free(work);
  if (st == LV_OK && o.keep_signals) {
    out->acc = acc;
    out->acc_lp = alp;
    out->jerk = jerk;
    out->speed = v;
    out->weighted = w;
  } else {
    free(acc);
    free(alp);
    free(jerk);
    free(v);
    free(w);
  }
  return st;
}
