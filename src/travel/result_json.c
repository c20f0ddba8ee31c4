/* The per-travel JSON of `liftvib simulate --json`: the summary members and the
 * ISO 18738-1 ride values of the simulated car acceleration (with limits: also their check and
 * verdict, as ride --json). One function, so that the command, the library call and the
 * design studies (src/study) print the same object. */
#include "liftvib/ride.h"
#include "liftvib/travel.h"

lv_status lv_travel_ride(const lv_travel_result *r, lv_ride_result *ride, lv_error *err) {
  lv_ride_options o;
  lv_ride_options_default(&o);
  o.remove_offset = 0; /* absolute acceleration without gravity: no offset to remove */
  o.t0 = r->t[0];
  return lv_ride_evaluate(r->a_car, r->n, r->rate, &o, ride, err);
}

void lv_travel_result_json(lv_json *j, const lv_travel_result *r, const lv_ride_result *ride,
                           const char *ride_error) {
  lv_travel_result_json_checked(j, r, ride, ride_error, NULL, 0.0);
}

void lv_travel_result_json_checked(lv_json *j, const lv_travel_result *r,
                                   const lv_ride_result *ride, const char *ride_error,
                                   const double *limits, double profile_jerk) {
  lv_travel_summary_json(j, r);
  lv_json_key(j, "ride");
  if (ride) {
    lv_json_begin_object(j);
    lv_ride_result_json(j, ride);
    if (limits) { /* the members ride --json has beside the values */
      lv_ride_check_row rows[LV_RIDE_LIMIT_COUNT];
      int verdict;
      const size_t n = lv_ride_check(ride, limits, rows, &verdict);
      lv_ride_check_json(j, rows, n, verdict);
      lv_json_key(j, "jerk_over_profile");
      lv_json_number_or_null(j, lv_ride_jerk_ratio(ride, profile_jerk));
    }
    lv_json_end_object(j);
  } else {
    lv_json_null(j);
    lv_json_kv_string(j, "ride_error", ride_error ? ride_error : "");
  }
}
