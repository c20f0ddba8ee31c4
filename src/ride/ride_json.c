/* JSON members of an ISO 18738-1 evaluation (the fields of docs/interfaces.md
 * `liftvib ride --json`), shared by `ride`, the `simulate` summary and the report. */
#include <math.h>

#include "liftvib/ride.h"

static void json_or_null(lv_json *j, const char *key, double x) {
  lv_json_key(j, key);
  lv_json_number_or_null(j, x);
}

void lv_ride_result_json(lv_json *j, const lv_ride_result *r) {
  json_or_null(j, "vibration_max_pk_pk", r->vibration_max_pk_pk);
  json_or_null(j, "vibration_a95_pk_pk", r->vibration_a95_pk_pk);
  json_or_null(j, "acceleration_max", r->acceleration_max);
  json_or_null(j, "acceleration_a95", r->acceleration_a95);
  json_or_null(j, "deceleration_max", r->deceleration_max);
  json_or_null(j, "deceleration_a95", r->deceleration_a95);
  json_or_null(j, "jerk_max", r->jerk_max);
  json_or_null(j, "speed_max", r->speed_max);
  json_or_null(j, "speed_v95", r->speed_v95);
  json_or_null(j, "travel_time", r->travel_time);
  json_or_null(j, "vibration_travel_max_pk_pk", r->vibration_travel_max_pk_pk);
  json_or_null(j, "vibration_travel_a95_pk_pk", r->vibration_travel_a95_pk_pk);
  lv_json_kv_int(j, "n_pk_pk", (long long)r->n_pk_pk);
  lv_json_kv_int(j, "n_pk_pk_travel", (long long)r->n_pk_pk_travel);
  lv_json_key(j, "max_pk_pk_at");
  if (isnan(r->max_pk_pk.value)) {
    lv_json_null(j);
  } else {
    lv_json_begin_object(j);
    lv_json_kv_number(j, "t1", r->max_pk_pk.t1);
    lv_json_kv_number(j, "value1", r->max_pk_pk.x1);
    lv_json_kv_number(j, "t2", r->max_pk_pk.t2);
    lv_json_kv_number(j, "value2", r->max_pk_pk.x2);
    lv_json_end_object(j);
  }
  lv_json_kv_string(j, "direction", r->direction > 0 ? "up" : "down");
  lv_json_kv_bool(j, "constant_speed_stage", r->has_constant_speed);
  lv_json_key(j, "regions");
  lv_json_begin_object(j);
  json_or_null(j, "start", r->regions.start);
  json_or_null(j, "accel_end", r->regions.accel_end);
  json_or_null(j, "constant_start", r->regions.constant_start);
  json_or_null(j, "constant_end", r->regions.constant_end);
  json_or_null(j, "decel_start", r->regions.decel_start);
  json_or_null(j, "stop", r->regions.stop);
  lv_json_end_object(j);
}
