/* Ride values by name, their display units (SI or milli-g), the check against limits and the
 * jerk criterion (docs/ride-quality.md, "Limits and units", "Jerk"). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "liftvib/ride.h"

double lv_ride_value(const lv_ride_result *r, int k) {
  const double v[LV_RIDE_LIMIT_COUNT] = {
      r->vibration_max_pk_pk,        r->vibration_a95_pk_pk, r->vibration_travel_max_pk_pk,
      r->vibration_travel_a95_pk_pk, r->acceleration_max,    r->acceleration_a95,
      r->deceleration_max,           r->deceleration_a95,    r->jerk_max,
      r->speed_max,                  r->speed_v95,           r->travel_time};
  return k >= 0 && k < LV_RIDE_LIMIT_COUNT ? v[k] : (double)NAN;
}

bool lv_ride_units_parse(const char *text, lv_ride_units *u) {
  if (!text) return false;
  if (strcmp(text, "mg") == 0) *u = LV_RIDE_UNITS_MG;
  else if (strcmp(text, "m/s2") == 0 || strcmp(text, "m/s^2") == 0 || strcmp(text, "si") == 0)
    *u = LV_RIDE_UNITS_SI;
  else return false;
  return true;
}

/* values 0-7 are accelerations, 8 jerk, 9-10 speeds, 11 a time */
double lv_ride_display_scale(int k, lv_ride_units u) {
  return u == LV_RIDE_UNITS_MG && k >= 0 && k < 8 ? LV_RIDE_MG_PER_MS2 : 1.0;
}

const char *lv_ride_display_unit(int k, lv_ride_units u) {
  if (k >= 0 && k < 8) return u == LV_RIDE_UNITS_MG ? "mg" : "m/s²";
  if (k == 8) return "m/s³";
  if (k == 9 || k == 10) return "m/s";
  return "s";
}

size_t lv_ride_check(const lv_ride_result *r, const double *limits, lv_ride_check_row *rows,
                     int *verdict) {
  size_t n = 0;
  int pass = 1, any = 0;
  for (int k = 0; k < LV_RIDE_LIMIT_COUNT; k++) {
    if (!(limits[k] > 0.0)) continue;
    lv_ride_check_row *w = &rows[n++];
    w->index = k;
    w->limit = limits[k];
    w->value = lv_ride_value(r, k);
    w->verdict = isnan(w->value) ? -1 : w->value <= w->limit ? 1 : 0;
    if (w->verdict >= 0) any = 1;
    if (w->verdict == 0) pass = 0;
  }
  *verdict = any ? pass : -1;
  return n;
}

void lv_ride_check_json(lv_json *j, const lv_ride_check_row *rows, size_t n, int verdict) {
  lv_json_key(j, "limits");
  lv_json_begin_array(j);
  for (size_t i = 0; i < n; i++) {
    lv_json_begin_object(j);
    lv_json_kv_string(j, "key", lv_ride_limit_names[rows[i].index]);
    lv_json_key(j, "value");
    lv_json_number_or_null(j, rows[i].value);
    lv_json_kv_number(j, "limit", rows[i].limit);
    lv_json_key(j, "pass");
    if (rows[i].verdict < 0) lv_json_null(j);
    else lv_json_bool(j, rows[i].verdict == 1);
    lv_json_end_object(j);
  }
  lv_json_end_array(j);
  lv_json_key(j, "verdict");
  if (verdict < 0) lv_json_null(j);
  else lv_json_string(j, verdict ? "pass" : "fail");
}

const char *lv_ride_vibration_na(const lv_ride_result *r, int which, double hysteresis, char *buf,
                                 size_t cap) {
  const double v = which ? r->vibration_travel_max_pk_pk : r->vibration_max_pk_pk;
  if (!isnan(v)) return NULL;
  if (!which && !r->has_constant_speed) snprintf(buf, cap, "n/a (no constant-speed stage)");
  else snprintf(buf, cap, "n/a (below the %g m/s² hysteresis)", hysteresis);
  return buf;
}

double lv_ride_jerk_ratio(const lv_ride_result *r, double reference_jerk) {
  if (!(reference_jerk > 0.0) || !isfinite(reference_jerk) || !(r->jerk_max > 0.0) ||
      !isfinite(r->jerk_max))
    return NAN;
  return r->jerk_max / reference_jerk;
}
