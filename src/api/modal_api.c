/* modes and sweep as library calls; the JSON of modes --json, the options and default range
 * of both (the CLI uses these). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api_internal.h"
#include "liftvib/modal.h"
#include "liftvib/network.h"

lv_modal_options lv_api_modal_options(lv_modal_model model, long lpm_masses, long count,
                                      double fmax_hz) {
  lv_modal_options o = lv_modal_options_default();
  o.model = model;
  o.elements = (int)(lpm_masses >= 0 ? lpm_masses : (model == LV_MODAL_FE ? 20 : 1));
  if (fmax_hz > 0.0 && count <= 0) {
    o.count = 0;
    o.fmax_hz = fmax_hz;
  } else {
    o.count = (size_t)(count > 0 ? count : 6);
  }
  return o;
}

void lv_api_modes_json(lv_json *j, const lv_installation *inst, const lv_position *pos,
                       const lv_network *net, const lv_modes *m) {
  lv_json_begin_object(j);
  lv_json_kv_string(j, "roping", inst->roping == LV_ROPING_1TO1 ? "1:1" : "2:1");
  lv_json_kv_string(j, "model", lv_modal_model_name(m->model));
  if (m->model != LV_MODAL_DPM) lv_json_kv_int(j, "elements_per_span", m->elements);
  lv_json_kv_number(j, "car_rope", pos->car_rope);
  lv_json_kv_number(j, "counterweight_rope", pos->counterweight_rope);
  lv_json_key(j, "modes");
  lv_json_begin_array(j);
  for (size_t i = 0; i < m->n_modes; i++) {
    lv_json_begin_object(j);
    lv_json_kv_int(j, "index", (long long)(i + 1));
    lv_json_kv_number(j, "frequency_hz", m->frequency_hz[i]);
    lv_json_kv_bool(j, "rigid_body", i < m->n_rigid);
    lv_json_kv_number(j, "modal_mass_kg", m->modal_mass[i]);
    lv_json_key(j, "shape");
    lv_json_begin_object(j);
    for (size_t k = 0; k < net->n_coords; k++)
      lv_json_kv_number(j, net->coords[k].name, m->coord_shape[i * net->n_coords + k]);
    lv_json_end_object(j);
    lv_json_end_object(j);
  }
  lv_json_end_array(j);
  lv_json_key(j, "coordinates");
  lv_json_begin_array(j);
  for (size_t k = 0; k < net->n_coords; k++) {
    lv_json_begin_object(j);
    lv_json_kv_string(j, "name", net->coords[k].name);
    lv_json_kv_string(j, "kind", net->coords[k].kind == LV_COORD_ROTATION ? "rotation" : "translation");
    lv_json_kv_string(j, "unit", net->coords[k].kind == LV_COORD_ROTATION ? "rad" : "m");
    if (net->coords[k].kind == LV_COORD_ROTATION)
      lv_json_kv_number(j, "rim_radius", lv_modal_rim_radius(net, k)); /* m: rim = r x shape */
    lv_json_end_object(j);
  }
  lv_json_end_array(j);
  lv_json_end_object(j);
}

static lv_status parse_model(const char *name, lv_modal_model *m, lv_error *err) {
  if (lv_modal_model_parse(api_or(name, "dpm"), m)) return LV_OK;
  return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "model", "expected dpm, lpm or fe, got '%s'", name);
}

lv_status lv_api_modes(const lv_installation *inst, double car_rope, double counterweight_rope,
                       const char *model, long lpm_masses, long count, double fmax_hz,
                       lv_api_result **out, lv_error *err) {
  *out = NULL;
  lv_modal_model mm;
  lv_status st = parse_model(model, &mm, err);
  if (st != LV_OK) return st;
  if (isnan(car_rope) == isnan(counterweight_rope))
    return lv_error_set(err, LV_ERR_INPUT,
                        "give exactly one of car_rope and counterweight_rope (m)");
  lv_position pos;
  lv_network net;
  st = !isnan(car_rope) ? lv_position_from_car_rope(inst, car_rope, &pos, err)
                        : lv_position_from_counterweight_rope(inst, counterweight_rope, &pos, err);
  if (st == LV_OK) st = lv_network_build(inst, &pos, &net, err);
  if (st != LV_OK) return st;
  lv_modal_options opt = lv_api_modal_options(mm, lpm_masses, count, fmax_hz);
  lv_modes m;
  st = lv_modal_solve(&net, &opt, &m, err);
  if (st != LV_OK) return st;
  lv_api_result *r = api_result_new(0, 0, err);
  api_json a;
  st = r ? api_json_begin(&a, err) : LV_ERR_NOMEM;
  if (st == LV_OK) {
    lv_api_modes_json(&a.j, inst, &pos, &net, &m);
    st = api_json_end(&a, r, err);
  }
  lv_modal_modes_free(&m);
  return api_result_return(r, st, out);
}

void lv_api_sweep_range(const lv_installation *inst, lv_sweep_axis by, double *from, double *to) {
  double sum = lv_installation_hoist_sum(inst);
  if (inst->has_travel) {
    double a = inst->travel.from_car_rope, b = inst->travel.to_car_rope;
    *from = by == LV_SWEEP_BY_CAR_ROPE ? a : sum - a;
    *to = by == LV_SWEEP_BY_CAR_ROPE ? b : sum - b;
  } else {
    /* 2 % .. 98 % of the valid positions: (0, hoist sum), narrowed by the
     * compensation ropes (lv_installation_position_range; symmetric about
     * half the hoist sum, so the same for either rope) */
    double lo, hi;
    lv_installation_position_range(inst, &lo, &hi);
    *from = lo + 0.02 * (hi - lo);
    *to = lo + 0.98 * (hi - lo);
  }
}

/* The message without the key, so that the CLI can prefix its option name; key "models". */
static lv_status models_error(lv_error *err, lv_status st) {
  if (err) snprintf(err->key, sizeof err->key, "models");
  return st;
}

lv_status lv_api_modal_models(const char *list, lv_modal_model *models, size_t max, size_t *n,
                              lv_error *err) {
  char buf[128];
  snprintf(buf, sizeof buf, "%s", list);
  *n = 0;
  char *save = NULL;
  for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
    if (*n == max || !lv_modal_model_parse(tok, &models[*n]))
      return models_error(err, lv_error_set(err, LV_ERR_INPUT,
                          "expected a comma-separated list of dpm, lpm, fe; got '%s'", list));
    for (size_t i = 0; i < *n; i++)
      if (models[i] == models[*n])
        return models_error(err, lv_error_set(err, LV_ERR_INPUT, "'%s' is listed twice", tok));
    (*n)++;
  }
  if (*n == 0) return models_error(err, lv_error_set(err, LV_ERR_INPUT, "empty list"));
  return LV_OK;
}

#define MAX_MODELS 3

lv_status lv_api_sweep(const lv_installation *inst, const char *by, double from, double to,
                       long points, const char *models, long lpm_masses, long count,
                       lv_api_result **out, lv_error *err) {
  *out = NULL;
  lv_sweep_axis axis = LV_SWEEP_BY_CAR_ROPE;
  if (by && strcmp(by, "counterweight-rope") == 0) axis = LV_SWEEP_BY_COUNTERWEIGHT_ROPE;
  else if (by && strcmp(by, "car-rope") != 0)
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "by",
                       "expected car-rope or counterweight-rope, got '%s'", by);
  if (points == 0) points = 200;
  if (points < 2 || points > 1000000)
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "points", "%ld is out of range [2, 1000000]",
                       points);
  lv_modal_model mm[MAX_MODELS];
  size_t nm = 0;
  lv_status st = lv_api_modal_models(api_or(models, "dpm,lpm"), mm, MAX_MODELS, &nm, err);
  if (st != LV_OK) return st;
  double d_from, d_to;
  lv_api_sweep_range(inst, axis, &d_from, &d_to);
  if (isnan(from)) from = d_from;
  if (isnan(to)) to = d_to;
  lv_sweep sw[MAX_MODELS];
  size_t done = 0;
  for (; done < nm && st == LV_OK; done++) {
    lv_modal_options o = lv_api_modal_options(mm[done], lpm_masses, count > 0 ? count : 6, 0.0);
    st = lv_modal_sweep(inst, axis, from, to, (size_t)points, &o, &sw[done], err);
    if (st != LV_OK) break;
  }
  lv_table *t = NULL;
  if (st == LV_OK) st = lv_modal_sweep_table(sw, mm, nm, &t, err);
  for (size_t i = 0; i < done && i < nm; i++) lv_modal_sweep_free(&sw[i]);
  return st == LV_OK ? api_result_adopt(t, out, err) : st;
}
