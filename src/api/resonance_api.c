/* resonance as a library call: the JSON of resonance --json and the columns of --mat. */
#include <stdlib.h>

#include "api_internal.h"
#include "liftvib/resonance.h"

lv_status lv_api_resonance_json(lv_json *j, const lv_installation *inst,
                                const lv_resonance_map *m, size_t closest, lv_error *err) {
  lv_resonance_closest *c = NULL;
  size_t n = m->freq.n_orders * closest;
  if (closest > 0) { /* the whole travel, then the constant-speed stage */
    c = calloc(2 * n + 1, sizeof *c);
    if (!c) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
    lv_status st = lv_resonance_closest_compute(inst, m, closest, false, c, err);
    if (st == LV_OK) st = lv_resonance_closest_compute(inst, m, closest, true, c + n, err);
    if (st != LV_OK) {
      free(c);
      return st;
    }
  }
  lv_json_begin_object(j);
  lv_resonance_map_json(j, m);
  if (c) {
    lv_resonance_closest_json(j, c, m->freq.n_orders, closest, "");
    lv_resonance_closest_json(j, c + n, m->freq.n_orders, closest, "_cruise");
  }
  lv_json_end_object(j);
  free(c);
  return LV_OK;
}

lv_status lv_api_resonance(const lv_installation *inst, double margin, double fmax,
                           long points, long closest, lv_api_result **out, lv_error *err) {
  *out = NULL;
  if (margin < 0.0) margin = 0.1;
  if (points == 0) points = 400;
  if (margin > 0.99)
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "margin", "%g is out of range [0, 0.99]", margin);
  if (points < 3 || points > 1000000)
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "points", "%ld is out of range [3, 1000000]",
                       points);
  if (closest < 0 || closest > 1000)
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "closest", "%ld is out of range [0, 1000]",
                       closest);
  lv_resonance_map map;
  lv_status st = lv_resonance_map_compute(inst, (size_t)points, fmax > 0.0 ? fmax : 0.0, margin,
                                          &map, err);
  if (st != LV_OK) return st;
  lv_table *t = NULL;
  st = lv_resonance_table(&map, &t, err);
  lv_api_result *r = NULL;
  if (st == LV_OK) st = api_result_adopt(t, &r, err);
  api_json a;
  if (st == LV_OK) st = api_json_begin(&a, err);
  if (st == LV_OK) {
    st = lv_api_resonance_json(&a.j, inst, &map, (size_t)closest, err);
    if (st == LV_OK) st = api_json_end(&a, r, err);
    else api_json_abort(&a);
  }
  lv_resonance_map_free(&map);
  return api_result_return(r, st, out);
}
