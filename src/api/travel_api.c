/* simulate as a library call: the time series' columns and the summary of simulate --json,
 * with the ride values the CLI adds. */
#include <stdio.h>

#include "api_internal.h"
#include "liftvib/galerkin.h"
#include "liftvib/limits.h"

lv_ride_result *lv_api_simulate_ride(const lv_travel_result *r, const lv_travel_options *opt,
                                     lv_ride_result *ride, lv_error *why, int *evaluated) {
  lv_error_clear(why);
  /* A run cut short by --duration holds no whole travel: no ride values, and the JSON
   * says why. */
  if (opt->t_end > 0.0 && opt->t_end < r->profile.total_time) {
    *evaluated = 0;
    lv_error_set(why, LV_ERR_INPUT, "the run stops at %g s, before the travel ends (--duration)",
                 opt->t_end);
    return NULL;
  }
  *evaluated = 1;
  return lv_travel_ride(r, ride, why) == LV_OK ? ride : NULL;
}

lv_status lv_api_simulate(const lv_installation *inst, const lv_travel_options *opt_in,
                          size_t max_bytes, lv_api_result **out, lv_error *err) {
  *out = NULL;
  lv_travel_options opt = opt_in ? *opt_in : lv_travel_options_default();
  char what[96];
  snprintf(what, sizeof what, "the time series of %.3g samples", lv_travel_result_samples(inst, &opt));
  lv_status st = lv_mem_check(lv_travel_result_bytes(inst, &opt),
                              max_bytes ? max_bytes : LV_MAX_MEMORY_DEFAULT, what, err);
  if (st != LV_OK) return st;
  lv_travel_result res;
  st = lv_travel_simulate(inst, &opt, &res, err);
  lv_api_result *r = st == LV_OK ? api_result_new(LV_TRAVEL_MAX_COLUMNS, res.n, err) : NULL;
  if (st == LV_OK && !r) st = LV_ERR_NOMEM;
  const char *names[LV_TRAVEL_MAX_COLUMNS];
  const double *cols[LV_TRAVEL_MAX_COLUMNS];
  if (st == LV_OK) st = api_result_columns(r, names, cols, lv_travel_columns(&res, names, cols), err);
  lv_ride_result store;
  lv_error why;
  int evaluated = 0;
  lv_ride_result *ride = st == LV_OK ? lv_api_simulate_ride(&res, &opt, &store, &why, &evaluated) : NULL;
  if (st == LV_OK && evaluated && !ride) {
    char msg[LV_ERROR_MSG_MAX + 64];
    snprintf(msg, sizeof msg, "no ride-quality values: %s", why.message);
    st = api_result_warn(r, msg, err);
  }
  api_json a;
  if (st == LV_OK) st = api_json_begin(&a, err);
  if (st == LV_OK) {
    lv_json_begin_object(&a.j);
    lv_travel_result_json_checked(&a.j, &res, ride, why.message, inst->ride_limits,
                                  inst->travel.jerk);
    lv_json_end_object(&a.j);
    st = api_json_end(&a, r, err);
  }
  if (ride) lv_ride_result_free(ride);
  lv_travel_result_free(&res);
  return api_result_return(r, st, out);
}

lv_status lv_api_simulate_with(const lv_installation *inst, const char *model, long masses,
                               long modes, double rate, double rtol, long max_order,
                               const char *integrator, int ripple, int modal_damping,
                               double duration, lv_api_result **out, lv_error *err) {
  *out = NULL;
  lv_travel_options o = lv_travel_options_default();
  if (model && !lv_travel_model_parse(model, &o.model))
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "model", "expected lpm or dpm, got '%s'", model);
  if (integrator && !lv_travel_integrator_parse(integrator, &o.integrator))
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "integrator",
                       "expected bdf, bdf-gmres, bdf-structured or erk, got '%s'", integrator);
  if (modes >= 0 && o.model != LV_TRAVEL_MODEL_DPM)
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "modes", "modes applies to model dpm");
  if (masses > LV_TRAVEL_MAX_MASSES)
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "lpm_masses", "%ld is out of range [0, %d]",
                       masses, LV_TRAVEL_MAX_MASSES);
  if (modes > LV_GALERKIN_MAX_MODES || (modes >= 0 && modes < 2))
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "modes", "%ld is out of range [2, %d]", modes,
                       LV_GALERKIN_MAX_MODES);
  if (max_order < 0 || max_order > 5)
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "bdf_order", "%ld is out of range [0, 5]",
                       max_order);
  if (masses >= 0) o.masses = (int)masses;
  if (modes >= 0) o.modes = (int)modes;
  if (rate > 0.0) o.rate = rate;
  if (rtol > 0.0) o.rtol = rtol;
  o.max_order = (int)max_order;
  o.ripple = ripple != 0;
  o.modal_damping = modal_damping != 0;
  if (duration > 0.0) o.t_end = duration;
  return lv_api_simulate(inst, &o, 0, out, err);
}
