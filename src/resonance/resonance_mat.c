/* The resonance list as MAT struct `resonance` (liftvib resonance --mat): one n x 1 column per
 * field of the JSON list (docs/cli.md), the reference as `electrical` (1) or not (0). */
#include <stdlib.h>

#include "liftvib/mat.h"
#include "liftvib/resonance.h"

#define NCOL 10

lv_status lv_resonance_write_mat(const char *path, const lv_resonance_map *map, lv_error *err) {
  size_t n = map->n_resonances;
  double *data = malloc((n ? n : 1) * NCOL * sizeof *data);
  if (!data) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  static const char *const names[NCOL] = {"order", "electrical", "mode", "time", "car_rope",
                                          "car_speed", "excitation_hz", "natural_hz", "crossing",
                                          "separation"};
  static const char *const units[NCOL] = {"1", "1", "1", "s", "m", "m/s", "Hz", "Hz", "1", "1"};
  const double *cols[NCOL];
  for (size_t j = 0; j < NCOL; j++) cols[j] = data + j * (n ? n : 1);
  for (size_t i = 0; i < n; i++) {
    const lv_resonance *r = &map->resonances[i];
    double v[NCOL] = {r->order, r->reference == LV_RIPPLE_ELECTRICAL, (double)r->mode, r->time,
                      r->car_rope, r->car_speed, r->excitation_hz, r->natural_hz, r->crossing,
                      r->separation};
    for (size_t j = 0; j < NCOL; j++) data[j * (n ? n : 1) + i] = v[j];
  }
  lv_mat_struct s = {"resonance", names, cols, units, NCOL, n, NULL, LV_MAT_AUTO};
  lv_status st = lv_mat_write(path, &s, err);
  free(data);
  return st;
}
