/* Travel results out: CSV columns in the order of docs/interfaces.md (then
 * the extras), and the JSON summary members. */
#include <string.h>

#include "liftvib/csv.h"
#include "liftvib/travel.h"
#include "driver.h"

size_t lv_travel_columns(const lv_travel_result *r, const char *names[], const double *cols[]) {
  const struct {
    const char *name;
    const double *col;
  } c[] = {{"t", r->t},
           {"car_rope", r->car_rope},
           {"counterweight_rope", r->counterweight_rope},
           {"v_ref", r->v_ref},
           {"v_car", r->v_car},
           {"a_car", r->a_car},
           {"a_cw", r->a_cw},
           {"a_sheave", r->a_sheave},
           {"torque", r->torque},
           {"torque_ripple", r->torque_ripple},
           {"i_d", r->i_d},
           {"i_q", r->i_q},
           {"i_a", r->i_a},
           {"i_b", r->i_b},
           {"i_c", r->i_c},
           {"omega_m", r->omega_m},
           {"a_ref", r->a_ref},
           {"v_cw", r->v_cw},
           {"energy_residual", r->energy_residual}};
  size_t n = 0;
  for (size_t k = 0; k < sizeof c / sizeof c[0] && n < LV_TRAVEL_MAX_COLUMNS; k++) {
    if (!c[k].col) continue;
    names[n] = c[k].name;
    cols[n] = c[k].col;
    n++;
  }
  for (size_t k = 0; k < r->n_extra && k < LV_TRAVEL_MAX_EXTRA && n < LV_TRAVEL_MAX_COLUMNS; k++) {
    names[n] = r->extra_name[k];
    cols[n] = r->extra[k];
    n++;
  }
  return n;
}

lv_status lv_travel_write_csv(const lv_travel_result *res, const char *path, int digits,
                              lv_error *err) {
  if (!res || !res->t) return lv_error_set(err, LV_ERR_INPUT, "travel: no result to write");
  const char *names[LV_TRAVEL_MAX_COLUMNS];
  const double *cols[LV_TRAVEL_MAX_COLUMNS];
  size_t nc = lv_travel_columns(res, names, cols);
  return lv_csv_write_digits(path, names, cols, nc, res->n, digits, err);
}

void lv_travel_summary_json(lv_json *j, const lv_travel_result *res) {
  const lv_travel_summary *s = &res->summary;
  lv_json_kv_string(j, "roping", "1:1");
  const bool dpm = res->model == LV_TRAVEL_MODEL_DPM;
  lv_json_kv_string(j, "model", lv_travel_model_name(res->model));
  lv_json_kv_int(j, dpm ? "dpm_modes" : "lpm_masses", dpm ? res->modes : res->masses);
  /* of those, the quasi-static ones (docs/model-travel-dpm.md section 8) */
  if (dpm) lv_json_kv_int(j, "dpm_quasi_static_modes", (long long)s->quasi_static_modes);
  lv_json_kv_number(j, "rate_hz", res->rate);
  lv_json_kv_int(j, "samples", (long long)res->n);
  lv_json_kv_number(j, "duration", res->n ? res->t[res->n - 1] : 0.0);
  lv_json_kv_number(j, "travel_time", s->travel_time);
  lv_json_kv_number(j, "t_start", s->t_start);
  lv_json_kv_number(j, "t_stop", s->t_stop);
  lv_json_kv_number(j, "constant_speed_from", s->t_cruise0);
  lv_json_kv_number(j, "constant_speed_to", s->t_cruise1);
  lv_json_kv_number(j, "speed_peak", s->speed_peak);
  lv_json_kv_number(j, "max_speed_error", s->max_speed_error);
  lv_json_kv_number(j, "car_acceleration_max", s->a_car_max);
  lv_json_kv_number(j, "car_acceleration_rms", s->a_car_rms);
  lv_json_kv_number(j, "counterweight_acceleration_max", s->a_cw_max);
  lv_json_kv_number(j, "counterweight_acceleration_rms", s->a_cw_rms);
  lv_json_kv_number(j, "torque_static_start", s->torque_static_start);
  lv_json_key(j, "energy");
  lv_json_begin_object(j);
  lv_json_kv_number(j, "work_motor", s->work_motor);
  lv_json_kv_number(j, "delta_kinetic", s->d_kinetic);
  lv_json_kv_number(j, "delta_gravity", s->d_gravity);
  lv_json_kv_number(j, "delta_strain", s->d_strain);
  lv_json_kv_number(j, "dissipated", s->dissipated);
  lv_json_kv_number(j, "residual_max", s->energy_residual);
  lv_json_kv_number(j, "scale", s->energy_scale);
  lv_json_kv_number(j, "residual_relative", s->energy_residual_rel);
  lv_json_end_object(j);
  lv_json_kv_number(j, "energy_balance_residual", s->energy_residual_rel);
  /* the modal-damping table of the LPM (docs/model-damping.md); 0 nodes: none */
  lv_json_key(j, "modal_damping");
  lv_json_begin_object(j);
  lv_json_kv_int(j, "table_nodes", (long long)s->modal_nodes);
  lv_json_kv_number(j, "interpolation_error", s->modal_interp_error);
  lv_json_end_object(j);
  lv_json_key(j, "solver");
  lv_json_begin_object(j);
  /* a result filled elsewhere (integrator AUTO = 0) came from the original method */
  lv_json_kv_string(j, "method", trv_integ_method(res->integrator == LV_TRAVEL_INTEGRATOR_AUTO
                                                      ? LV_TRAVEL_INTEGRATOR_BDF
                                                      : (int)res->integrator));
  lv_json_kv_string(j, "integrator", lv_travel_integrator_name(
                                         res->integrator == LV_TRAVEL_INTEGRATOR_AUTO
                                             ? LV_TRAVEL_INTEGRATOR_BDF
                                             : res->integrator));
  lv_json_kv_int(j, "restarts", (long long)res->restarts);
  lv_json_kv_int(j, "states", (long long)s->n_states);
  lv_json_kv_int(j, "steps", s->steps);
  lv_json_kv_int(j, "rhs_evals", s->rhs_evals);
  lv_json_kv_int(j, "jacobian_evals", s->jac_evals);
  lv_json_kv_int(j, "newton_iters", s->newton_iters);
  lv_json_kv_int(j, "newton_fails", s->newton_fails);
  lv_json_kv_int(j, "error_test_fails", s->error_test_fails);
  lv_json_kv_number(j, "last_step", s->last_step);
  lv_json_end_object(j);
}
