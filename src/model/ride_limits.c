/* The ride_limits block of an installation file: limits on the ISO 18738-1 values, keyed by
 * the ride JSON field names (docs/installation-file.md). */
#include <string.h>

#include "liftvib/model.h"

const char *const lv_ride_limit_names[LV_RIDE_LIMIT_COUNT] = {
    "vibration_max_pk_pk", "vibration_a95_pk_pk", "vibration_travel_max_pk_pk",
    "vibration_travel_a95_pk_pk", "acceleration_max", "acceleration_a95",
    "deceleration_max", "deceleration_a95", "jerk_max", "speed_max", "speed_v95",
    "travel_time"};

int lv_ride_limit_index(const char *name) {
  if (!name) return -1;
  for (int k = 0; k < LV_RIDE_LIMIT_COUNT; k++) {
    const char *full = lv_ride_limit_names[k];
    if (strcmp(name, full) == 0) return k;
    if (strncmp(full, "vibration_", 10) == 0 && strcmp(name, full + 10) == 0) return k;
  }
  return -1;
}
