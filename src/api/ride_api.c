/* ride as a library call on a table: the JSON of ride --json and the evaluated signals. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api_internal.h"

void lv_api_ride_json(lv_json *j, const lv_ride_result *r, const lv_ride_options *o,
                      const lv_ride_warnings *input_warnings, const char *file,
                      const char *column, int resampled, const double *limits) {
  static const double none[LV_RIDE_LIMIT_COUNT];
  lv_json_begin_object(j);
  lv_ride_result_json(j, r);
  lv_ride_check_row rows[LV_RIDE_LIMIT_COUNT];
  int verdict;
  const size_t nrows = lv_ride_check(r, limits ? limits : none, rows, &verdict);
  lv_ride_check_json(j, rows, nrows, verdict);
  lv_json_key(j, "settings");
  lv_json_begin_object(j);
  lv_json_kv_string(j, "file", file);
  lv_json_kv_string(j, "column", column);
  lv_json_kv_string(j, "axis", lv_ride_axis_name(o->axis));
  lv_json_kv_string(j, "weighting", lv_weighting_name(r->weighting));
  lv_json_kv_string(j, "units", o->units_g ? "g" : "m/s2");
  lv_json_kv_number(j, "sampling_rate_hz", r->fs);
  lv_json_kv_bool(j, "resampled", resampled);
  lv_json_kv_bool(j, "offset_removed", o->remove_offset);
  lv_json_kv_number(j, "offset", r->offset);
  lv_json_kv_number(j, "offset_vibration", r->offset_vibration);
  lv_json_kv_number(j, "lowpass_hz", o->lowpass_hz);
  lv_json_kv_int(j, "lowpass_poles_per_pass", o->lowpass_poles);
  lv_json_kv_number(j, "lowpass_design_hz", r->lowpass_design_hz);
  lv_json_kv_string(j, "lowpass", "Butterworth, forward-backward (zero phase), -3 dB at lowpass_hz");
  lv_json_kv_string(j, "jerk", "central difference of the low-passed acceleration");
  lv_json_kv_string(j, "speed", "trapezoidal integral of the low-passed acceleration from start, "
                                "linear drift correction to zero at stop");
  lv_json_kv_number(j, "speed_drift_corrected", r->speed_drift);
  lv_json_kv_number(j, "motion_fraction", o->motion_fraction);
  lv_json_kv_number(j, "constant_fraction", o->constant_fraction);
  lv_json_kv_number(j, "hysteresis", o->hysteresis);
  lv_json_kv_number(j, "percentile", o->percentile);
  lv_json_kv_string(j, "pk_pk", "half-period: consecutive extremes between zero crossings");
  lv_json_end_object(j);
  lv_json_key(j, "warnings");
  lv_json_begin_array(j);
  for (int i = 0; i < input_warnings->n; i++) lv_json_string(j, input_warnings->msg[i]);
  for (int i = 0; i < r->warnings.n; i++) lv_json_string(j, r->warnings.msg[i]);
  lv_json_end_array(j);
  lv_json_end_object(j);
}

/* The evaluated signals on their grid as columns. */
static lv_status ride_columns(const lv_ride_result *rr, lv_api_result **out, lv_error *err) {
  lv_api_result *r = api_result_new(5, rr->n, err);
  if (!r) return LV_ERR_NOMEM;
  double *t = malloc((rr->n ? rr->n : 1) * sizeof *t);
  lv_status st = t ? LV_OK : lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  for (size_t i = 0; t && i < rr->n; i++) t[i] = rr->t0 + (double)i / rr->fs;
  static const char *const names[5] = {"t", "weighted", "acc_lp", "jerk", "speed"};
  const double *cols[5] = {t, rr->weighted, rr->acc_lp, rr->jerk, rr->speed};
  if (st == LV_OK) st = api_result_columns(r, names, cols, 5, err);
  free(t);
  return api_result_return(r, st, out);
}

lv_status lv_api_ride(const lv_api_result *in, const char *file, const char *column,
                      const char *time_column, const char *vertical_column,
                      const lv_ride_options *o_in, lv_api_result **out, lv_error *err) {
  *out = NULL;
  column = api_or(column, "a_car");
  time_column = api_or(time_column, "t");
  lv_ride_options o;
  if (o_in) o = *o_in;
  else lv_ride_options_default(&o);
  if (o.axis != LV_RIDE_AXIS_Z && !vertical_column)
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "vertical_column",
                       "axis %s needs the vertical acceleration column: the travel regions "
                       "come from it", lv_ride_axis_name(o.axis));
  const char *name = file ? lv_csv_display_name(file) : NULL;
  const lv_table *tab = in->table;
  const double *x = NULL, *t = NULL, *vz = NULL;
  lv_status st = lv_table_require(tab, column, name, &x, err);
  if (st == LV_OK) st = lv_table_require(tab, time_column, name, &t, err);
  if (st == LV_OK && vertical_column) st = lv_table_require(tab, vertical_column, name, &vz, err);
  double *y = NULL, *yv = NULL, fs = 0.0, t0 = 0.0;
  size_t ny = 0, nyv = 0;
  lv_ride_warnings iw = {0}, dummy = {0};
  if (st == LV_OK) st = lv_ride_resample(t, x, tab->n_rows, 0, &y, &ny, &fs, &t0, &iw, err);
  if (st == LV_OK && vz) st = lv_ride_resample(t, vz, tab->n_rows, 0, &yv, &nyv, &fs, &t0, &dummy, err);
  lv_ride_result rr;
  int evaluated = 0;
  if (st == LV_OK) {
    o.t0 = t0;
    o.vertical = yv;
    o.keep_signals = 1;
    st = lv_ride_evaluate(y, ny, fs, &o, &rr, err);
    evaluated = st == LV_OK;
  }
  lv_api_result *r = NULL;
  if (st == LV_OK) st = ride_columns(&rr, &r, err);
  for (int i = 0; st == LV_OK && i < iw.n; i++) st = api_result_warn(r, iw.msg[i], err);
  for (int i = 0; st == LV_OK && i < rr.warnings.n; i++) st = api_result_warn(r, rr.warnings.msg[i], err);
  api_json a;
  if (st == LV_OK) st = api_json_begin(&a, err);
  if (st == LV_OK) {
    lv_api_ride_json(&a.j, &rr, &o, &iw, file ? file : "", column, iw.n > 0, NULL);
    st = api_json_end(&a, r, err);
  }
  if (evaluated) lv_ride_result_free(&rr);
  free(y);
  free(yv);
  return api_result_return(r, st, out);
}

lv_status lv_api_ride_with(const lv_api_result *in, const char *file, const char *column,
                           const char *time_column, const char *vertical_column,
                           const char *units, const char *axis, int remove_offset,
                           double constant_fraction, double hysteresis, lv_api_result **out,
                           lv_error *err) {
  *out = NULL;
  lv_ride_options o;
  lv_ride_options_default(&o);
  if (units && strcmp(units, "g") == 0) o.units_g = 1;
  else if (units && strcmp(units, "m/s2") != 0 && strcmp(units, "m/s^2") != 0)
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "units", "expected m/s2 or g, got '%s'", units);
  if (axis && lv_ride_axis_parse(axis, &o.axis, err) != LV_OK) {
    if (err) snprintf(err->key, sizeof err->key, "axis");
    return LV_ERR_INPUT;
  }
  o.remove_offset = remove_offset != 0;
  if (constant_fraction >= 0.0) {
    if (constant_fraction < 0.5 || constant_fraction > 0.999)
      return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "constant_fraction",
                         "%g is out of range [0.5, 0.999]", constant_fraction);
    o.constant_fraction = constant_fraction;
  }
  if (hysteresis >= 0.0) {
    if (hysteresis > 10.0)
      return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "hysteresis", "%g is out of range [0, 10]",
                         hysteresis);
    o.hysteresis = hysteresis;
  }
  return lv_api_ride(in, file, column, time_column, vertical_column, &o, out, err);
}
