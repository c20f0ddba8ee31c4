/* The resonance list as columns (lv_resonance_table) and as MAT struct `resonance`
 * (liftvib resonance --mat): one n x 1 column per field of the JSON list (docs/cli.md), the
 * reference as `electrical` (1) or not (0). */
#include <stdlib.h>
#include <string.h>

#include "liftvib/mat.h"
#include "liftvib/resonance.h"

#define NCOL 10

static const char *const names[NCOL] = {"order", "electrical", "mode", "time", "car_rope",
                                        "car_speed", "excitation_hz", "natural_hz", "crossing",
                                        "separation"};
static const char *const units[NCOL] = {"1", "1", "1", "s", "m", "m/s", "Hz", "Hz", "1", "1"};

lv_status lv_resonance_table(const lv_resonance_map *map, lv_table **out, lv_error *err) {
  size_t n = map->n_resonances;
  lv_table *t = calloc(1, sizeof *t);
  if (t) {
    t->n_rows = n;
    t->names = calloc(NCOL, sizeof *t->names);
    t->cols = calloc(NCOL, sizeof *t->cols);
  }
  for (size_t j = 0; t && t->names && t->cols && j < NCOL; j++, t->n_cols++) {
    t->names[j] = strdup(names[j]);
    t->cols[j] = malloc((n ? n : 1) * sizeof *t->cols[j]);
    if (!t->names[j] || !t->cols[j]) break;
  }
  if (!t || t->n_cols < NCOL) {
    lv_table_free(t);
    *out = NULL;
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  for (size_t i = 0; i < n; i++) {
    const lv_resonance *r = &map->resonances[i];
    double v[NCOL] = {r->order, r->reference == LV_RIPPLE_ELECTRICAL, (double)r->mode, r->time,
                      r->car_rope, r->car_speed, r->excitation_hz, r->natural_hz, r->crossing,
                      r->separation};
    for (size_t j = 0; j < NCOL; j++) t->cols[j][i] = v[j];
  }
  *out = t;
  return LV_OK;
}

lv_status lv_resonance_write_mat(const char *path, const lv_resonance_map *map, lv_error *err) {
  lv_table *t;
  lv_status st = lv_resonance_table(map, &t, err);
  if (st != LV_OK) return st;
  lv_mat_struct s = {"resonance", (const char *const *)t->names, (const double *const *)t->cols,
                     units, NCOL, t->n_rows, NULL, LV_MAT_AUTO};
  st = lv_mat_write(path, &s, err);
  lv_table_free(t);
  return st;
}
