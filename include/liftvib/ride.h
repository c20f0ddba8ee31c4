/* Ride quality of a lift travel after ISO 18738-1: from the car-floor acceleration of one travel,
 * the weighted vibration (maximum and A95 half-period peak-to-peak, Wk vertical or Wd
 * horizontal, in the constant-speed region and over the whole travel), the maximum and A95
 * acceleration and deceleration, the maximum jerk, the maximum speed and V95, the travel time,
 * and the boundaries of the regions these are taken in. Every definition and choice is in
 * docs/ride-quality.md; the choices that can be changed are the fields of lv_ride_options and
 * are reported back (the CLI writes them into its JSON).
 *
 * Typical use (the simulator, with its absolute car acceleration a_car sampled at fs):
 *
 *   lv_ride_options o;
 *   lv_ride_options_default(&o);
 *   o.remove_offset = 0;              // a_car is absolute: no gravity offset to remove
 *   lv_ride_result r;
 *   if (lv_ride_evaluate(a_car, n, fs, &o, &r, err) == LV_OK) { ... r.vibration_max_pk_pk ... }
 *   lv_ride_result_free(&r);
 *
 * Recordings with time stamps (phones, data loggers) go through lv_ride_resample first. */
#ifndef LIFTVIB_RIDE_H
#define LIFTVIB_RIDE_H

#include <stddef.h>

#include "liftvib/json.h"
#include "liftvib/model.h"
#include "liftvib/status.h"
#include "liftvib/weighting.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LV_RIDE_G 9.80665      /* standard gravity, m/s^2, for inputs in g */
#define LV_RIDE_MIN_FS 40.0    /* lowest sampling rate: the 10 Hz low-pass and the jerk need it */
#define LV_RIDE_MIN_DURATION 2.0 /* s: shortest signal evaluated */
#define LV_RIDE_MAX_WARNINGS 12

typedef enum { LV_RIDE_AXIS_Z = 0, LV_RIDE_AXIS_X, LV_RIDE_AXIS_Y } lv_ride_axis;

/* Parses "z", "x", "y". */
lv_status lv_ride_axis_parse(const char *name, lv_ride_axis *axis, lv_error *err);
const char *lv_ride_axis_name(lv_ride_axis axis);

/* Warnings about the input and the evaluation (not errors: the values are still computed). */
typedef struct {
  int n;
  char msg[LV_RIDE_MAX_WARNINGS][256];
} lv_ride_warnings;

typedef struct {
  lv_ride_axis axis;        /* z (default, Wk) or x, y (Wd) */
  int units_g;              /* nonzero: input in g, multiplied by LV_RIDE_G */
  int remove_offset;        /* nonzero (default): remove the rest level (gravity, sensor bias) */
  double lowpass_hz;        /* 10: -3 dB frequency of the zero-phase low-pass for acc/jerk/speed */
  int lowpass_poles;        /* 4: Butterworth poles per pass (forward and backward) */
  double motion_fraction;   /* 0.1: travel found where |a_lp| exceeds this fraction of its peak */
  double constant_fraction; /* 0.95: constant-speed region where |v| >= this fraction of v_max */
  double hysteresis;        /* 0.005 m/s^2: a zero crossing counts once the weighted signal
                               has passed this level on the other side */
  double percentile;        /* 95: the "95" of A95 and V95 */
  double t0;                /* time of the first sample (s): reported times are in this base */
  int keep_signals;         /* nonzero: keep the evaluated signals in the result (for plots) */
  /* Horizontal axes (x, y): the travel (regions, acceleration, jerk, speed) is found from the
   * vertical acceleration, n samples at the same fs in the same units, given here; the
   * evaluated signal a is then only weighted (Wd). Required for x and y, ignored for z. */
  const double *vertical;
} lv_ride_options;

void lv_ride_options_default(lv_ride_options *o);

/* Region boundaries, s (in the t0 time base). Without a constant-speed stage the constant_*
 * fields are NaN and accel_end = decel_start = the time of the maximum speed. */
typedef struct {
  double start, accel_end, constant_start, constant_end, decel_start, stop;
} lv_ride_regions;

/* A half-period peak-to-peak value: the two consecutive opposite peaks it joins. */
typedef struct {
  double value;         /* |x1 - x2| */
  double t1, x1, t2, x2;
} lv_ride_pkpk;

typedef struct {
  /* ISO 18738-1 values (m/s^2, m/s^3, m/s, s); NaN when the region does not exist */
  double vibration_max_pk_pk, vibration_a95_pk_pk; /* weighted, constant-speed region */
  double vibration_travel_max_pk_pk, vibration_travel_a95_pk_pk; /* weighted, start..stop */
  size_t n_pk_pk, n_pk_pk_travel;                  /* peak-to-peak values found */
  lv_ride_pkpk max_pk_pk, max_pk_pk_travel;        /* where the maxima are */
  double acceleration_max, acceleration_a95;       /* acceleration region, direction of travel */
  double deceleration_max, deceleration_a95;       /* deceleration region, positive numbers */
  double jerk_max;                                 /* |jerk|, start..stop */
  double speed_max, speed_v95;                     /* |v|; V95 in the constant-speed region */
  double travel_time;                              /* stop - start */
  int direction;                                   /* +1 up, -1 down */
  int has_constant_speed;
  lv_ride_regions regions;
  /* how the signal was treated */
  double fs;
  lv_weighting_type weighting;
  double offset;            /* removed rest level of the travel signal, m/s^2 */
  double offset_vibration;  /* of the weighted signal (= offset for z) */
  double speed_drift;       /* the integrated speed at stop before the correction, m/s */
  double lowpass_design_hz; /* cut-off of each pass giving -3 dB at lowpass_hz overall */
  lv_ride_warnings warnings;
  /* keep_signals: n samples at fs from t0: the offset-free travel acceleration (vertical), its
   * low-pass, jerk, speed and the weighted acceleration of the evaluated axis (malloc'ed,
   * lv_ride_result_free) */
  size_t n;
  double t0;
  double *acc, *acc_lp, *jerk, *speed, *weighted;
} lv_ride_result;

/* Evaluates one travel a[0..n-1] sampled at fs (absolute acceleration along the axis, up
 * positive for z, in m/s^2 or g). The record must hold the whole travel with (ideally) some rest
 * before and after. LV_ERR_INPUT with a sentence saying what is needed when fs < LV_RIDE_MIN_FS,
 * the signal is shorter than LV_RIDE_MIN_DURATION, holds no travel, starts or ends in the middle
 * of the travel, or holds non-finite values. Clipping (runs of samples at the extreme values) is
 * reported as a warning. */
lv_status lv_ride_evaluate(const double *a, size_t n, double fs, const lv_ride_options *opt,
                           lv_ride_result *out, lv_error *err);
void lv_ride_result_free(lv_ride_result *r);

/* Writes the values, where the maximum peak-to-peak lies, the direction and the
 * region boundaries as members of an open JSON object (NaN as null). */
void lv_ride_result_json(lv_json *j, const lv_ride_result *r);

/* Puts a time-stamped series t[0..n-1], x[0..n-1] (t in s) onto a uniform grid for
 * lv_ride_evaluate. Steps within 1 % of the median step count as uniform: then x is copied and
 * fs = 1 / mean step. Otherwise the series is resampled by linear interpolation at the median
 * step (warning). Repeated time stamps are dropped (warning), a decreasing time stamp is an
 * error; steps longer than 5 median steps are reported as gaps (warning, filled by the linear
 * interpolation). *y (malloc'ed, free it), *ny, *fs and *t0 (the first time stamp) receive the
 * result; warnings are appended to *w. Bounded before allocating: a grid of more than 10 points
 * per distinct time stamp (over 90 % interpolated) or beyond max_bytes (0: LV_MAX_MEMORY_DEFAULT)
 * is refused (LV_ERR_INPUT). */
lv_status lv_ride_resample(const double *t, const double *x, size_t n, size_t max_bytes, double **y,
                           size_t *ny, double *fs, double *t0, lv_ride_warnings *w,
                           lv_error *err);

/* Half-period peak-to-peak values of x[i0..i1] sampled at fs (time of sample i: t0 + i / fs):
 * the signal is cut at its zero crossings (with hysteresis h: after a crossing the sign changes
 * again only once x passes -h or +h), each complete half-period gives its extreme, and each pair
 * of consecutive extremes gives one value |x1 - x2|. Half-periods cut by i0 or i1 are left out.
 * *pp (malloc'ed, free it; NULL when *npp = 0) receives the values in time order. */
lv_status lv_ride_pk_pk(const double *x, size_t i0, size_t i1, double fs, double t0, double h,
                        lv_ride_pkpk **pp, size_t *npp, lv_error *err);

/* The p-th percentile (0 < p <= 100) of v[0..n-1] by the nearest-rank method: the smallest value
 * such that at least p % of the values are <= it (sorted ascending: v[ceil(p n / 100) - 1]).
 * NaN for n = 0. v is not modified. */
double lv_ride_percentile(const double *v, size_t n, double p);

/* ---- values by name, units, limits (src/ride/limits.c) ----------------------------- */

/* The value k (lv_ride_limit_names order, include/liftvib/model.h) of a result, SI. */
double lv_ride_value(const lv_ride_result *r, int k);

/* Display units of ride values: SI, or milli-g for the accelerations (vibration,
 * acceleration, deceleration: 1 mg = 1e-3 x 9.80665 m/s^2, as vibration analysers report);
 * jerk, speed and time stay in m/s^3, m/s and s. */
typedef enum { LV_RIDE_UNITS_SI = 0, LV_RIDE_UNITS_MG } lv_ride_units;
/* Parses "m/s2" (also "m/s^2", "si") or "mg". */
bool lv_ride_units_parse(const char *text, lv_ride_units *u);
/* Factor from SI to the display unit of value k, and that unit's name ("m/s²", "mg", ...). */
double lv_ride_display_scale(int k, lv_ride_units u);
const char *lv_ride_display_unit(int k, lv_ride_units u);
/* The same for the weighted vibration and accelerations (k = 0). */
#define LV_RIDE_MG_PER_MS2 (1000.0 / LV_RIDE_G)

/* One row of the check against limits. */
typedef struct {
  int index;         /* into lv_ride_limit_names */
  double value;      /* SI; NaN when the region does not exist or nothing was found */
  double limit;      /* SI */
  int verdict;       /* 1 pass (value <= limit), 0 fail, -1 not available (value NaN) */
} lv_ride_check_row;

/* Checks r against limits[LV_RIDE_LIMIT_COUNT] (0: none): one row per limit set, in index
 * order, into rows (room for LV_RIDE_LIMIT_COUNT). Returns the number of rows; *verdict is 1
 * when every available value passes, 0 when one fails, -1 without rows or available values. */
size_t lv_ride_check(const lv_ride_result *r, const double *limits, lv_ride_check_row *rows,
                     int *verdict);
/* The rows as a JSON array member "limits" and the verdict "verdict" ("pass", "fail", null)
 * of an open object. */
void lv_ride_check_json(lv_json *j, const lv_ride_check_row *rows, size_t n, int verdict);

/* Why a vibration value is NaN, for text outputs: "no constant-speed stage" or "below the
 * 0.005 m/s² hysteresis" (no half-period passed the zero-crossing hysteresis); NULL when it is
 * not NaN. which: 0 constant speed, 1 whole travel. */
const char *lv_ride_vibration_na(const lv_ride_result *r, int which, double hysteresis, char *buf,
                                 size_t cap);

/* Jerk dominated by vibration in the pass band (docs/ride-quality.md, "Jerk"): the 10 Hz
 * low-pass of the standard keeps vibration below 10 Hz (and part of it above) in the jerk, so
 * a car vibrating at a few hertz shows a jerk far above the motion profile's. The criterion:
 * jerk_max > LV_RIDE_JERK_VIBRATION_FACTOR x the reference profile's jerk. Returns the ratio
 * jerk_max / reference_jerk (NaN when either is not positive and finite). */
#define LV_RIDE_JERK_VIBRATION_FACTOR 1.5
double lv_ride_jerk_ratio(const lv_ride_result *r, double reference_jerk);

#ifdef __cplusplus
}
#endif
#endif
