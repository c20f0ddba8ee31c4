/* Natural frequencies over the travel: one network and one solve per position. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/modal.h"

lv_status lv_modal_position_by(const lv_installation *inst, lv_sweep_axis by, double length,
                         lv_position *pos, lv_error *err) {
  return by == LV_SWEEP_BY_CAR_ROPE ? lv_position_from_car_rope(inst, length, pos, err)
                                    : lv_position_from_counterweight_rope(inst, length, pos, err);
}

void lv_modal_sweep_free(lv_sweep *s) {
  if (!s) return;
  free(s->car_rope);
  free(s->counterweight_rope);
  free(s->frequency_hz);
  memset(s, 0, sizeof *s);
}

lv_status lv_modal_sweep(const lv_installation *inst, lv_sweep_axis by, double from, double to,
                         size_t n_points, const lv_modal_options *opt, lv_sweep *out,
                         lv_error *err) {
  memset(out, 0, sizeof *out);
  if (n_points < 2 || n_points > 10000000)
    return lv_error_set(err, LV_ERR_INPUT, "sweep points %zu out of range [2, 1e7]", n_points);
  if (opt->count == 0)
    return lv_error_set(err, LV_ERR_INPUT, "a sweep needs a number of modes >= 1");
  if (from == to) return lv_error_set(err, LV_ERR_INPUT, "sweep from and to are equal (%g m)", from);
  lv_modal_options o = *opt;
  o.shapes = false;
  lv_position pos;
  lv_status st = lv_modal_position_by(inst, by, from, &pos, err);
  if (st == LV_OK) st = lv_modal_position_by(inst, by, to, &pos, err);
  if (st != LV_OK) return st;
  out->n_points = n_points;
  out->n_modes = o.count;
  out->car_rope = malloc(n_points * sizeof(double));
  out->counterweight_rope = malloc(n_points * sizeof(double));
  out->frequency_hz = malloc(n_points * o.count * sizeof(double));
  if (!out->car_rope || !out->counterweight_rope || !out->frequency_hz) {
    lv_modal_sweep_free(out);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory for a sweep of %zu points", n_points);
  }
  for (size_t p = 0; p < n_points; p++) {
    double L = from + (to - from) * (double)p / (double)(n_points - 1);
    lv_network net;
    lv_modes m;
    st = lv_modal_position_by(inst, by, L, &pos, err);
    if (st == LV_OK) st = lv_network_build(inst, &pos, &net, err);
    if (st == LV_OK) st = lv_modal_solve(&net, &o, &m, err);
    if (st != LV_OK) {
      lv_modal_sweep_free(out);
      return st;
    }
    if (m.n_modes < out->n_modes) out->n_modes = m.n_modes; /* discrete model ran out of DOFs */
    out->car_rope[p] = pos.car_rope;
    out->counterweight_rope[p] = pos.counterweight_rope;
    for (size_t i = 0; i < out->n_modes; i++) out->frequency_hz[p * o.count + i] = m.frequency_hz[i];
    lv_modal_modes_free(&m);
    if (o.progress) o.progress(o.progress_ctx, (double)(p + 1) / (double)n_points);
  }
  /* Compact to the common number of modes. */
  if (out->n_modes < o.count)
    for (size_t p = 0; p < n_points; p++)
      memmove(out->frequency_hz + p * out->n_modes, out->frequency_hz + p * o.count,
              out->n_modes * sizeof(double));
  return LV_OK;
}
