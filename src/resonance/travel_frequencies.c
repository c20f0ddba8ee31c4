/* Natural and excitation frequencies along a travel (see resonance.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/drive.h"
#include "liftvib/modal.h"
#include "liftvib/resonance.h"

void lv_travel_frequencies_free(lv_travel_frequencies *f) {
  if (!f) return;
  free(f->t);
  free(f->car_rope);
  free(f->car_speed);
  free(f->natural_hz);
  free(f->excitation_hz);
  free(f->order_label);
  memset(f, 0, sizeof *f);
}

/* The elastic natural frequencies below fmax at one position. */
static lv_status modes_at(const lv_installation *inst, double car_rope, double fmax, double t,
                          lv_modes *m, lv_error *err) {
  lv_position pos;
  lv_network net;
  lv_status st = lv_position_from_car_rope(inst, car_rope, &pos, err);
  if (st != LV_OK)
    return lv_error_set(err, LV_ERR_INPUT, "at t = %g s: %s", t, err ? err->message : "bad position");
  st = lv_network_build(inst, &pos, &net, err);
  if (st != LV_OK) return st;
  lv_modal_options o = lv_modal_options_default();
  o.count = 0;
  o.fmax_hz = fmax;
  o.shapes = false;
  return lv_modal_solve(&net, &o, m, err);
}

lv_status lv_travel_frequencies_compute(const lv_installation *inst, const double *t,
                                        const double *car_rope, const double *car_speed,
                                        size_t n, double fmax_hz, lv_travel_frequencies *out,
                                        lv_error *err) {
  memset(out, 0, sizeof *out);
  if (n == 0) return lv_error_set(err, LV_ERR_INPUT, "no instants to evaluate");
  if (!(fmax_hz > 0.0) || !isfinite(fmax_hz))
    return lv_error_set(err, LV_ERR_INPUT, "frequency limit must be > 0 Hz (got %g)", fmax_hz);
  /* First pass: how many elastic modes ever fall below fmax. */
  size_t n_modes = 0;
  for (size_t i = 0; i < n; i++) {
    lv_modes m;
    lv_status st = modes_at(inst, car_rope[i], fmax_hz, t[i], &m, err);
    if (st != LV_OK) return st;
    size_t elastic = m.n_modes - m.n_rigid;
    if (elastic > n_modes) n_modes = elastic;
    lv_modal_modes_free(&m);
  }
  lv_drive_params par;
  size_t n_orders = 0;
  if (inst->has_motor) {
    lv_status st = lv_drive_params_from_installation(inst, 1.0, &par, err);
    if (st != LV_OK) return st;
    n_orders = par.n_ripple;
  }
  out->n_times = n;
  out->n_modes = n_modes;
  out->n_orders = n_orders;
  out->t = malloc(n * sizeof(double));
  out->car_rope = malloc(n * sizeof(double));
  out->car_speed = malloc(n * sizeof(double));
  out->natural_hz = malloc((n * n_modes + 1) * sizeof(double));
  out->excitation_hz = malloc((n * n_orders + 1) * sizeof(double));
  out->order_label = calloc(n_orders + 1, sizeof *out->order_label);
  if (!out->t || !out->car_rope || !out->car_speed || !out->natural_hz || !out->excitation_hz ||
      !out->order_label) {
    lv_travel_frequencies_free(out);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory for %zu instants", n);
  }
  for (size_t k = 0; k < n_orders; k++)
    snprintf(out->order_label[k], sizeof out->order_label[k], "%gx %s", par.ripple[k].order,
             par.ripple[k].reference == LV_RIPPLE_ELECTRICAL ? "electrical" : "mechanical");
  for (size_t i = 0; i < n; i++) {
    out->t[i] = t[i];
    out->car_rope[i] = car_rope[i];
    out->car_speed[i] = car_speed[i];
    lv_modes m;
    lv_status st = modes_at(inst, car_rope[i], fmax_hz, t[i], &m, err);
    if (st != LV_OK) {
      lv_travel_frequencies_free(out);
      return st;
    }
    for (size_t j = 0; j < n_modes; j++) {
      size_t idx = m.n_rigid + j;
      out->natural_hz[i * n_modes + j] = idx < m.n_modes ? m.frequency_hz[idx] : (double)NAN;
    }
    lv_modal_modes_free(&m);
    for (size_t k = 0; k < n_orders; k++)
      out->excitation_hz[i * n_orders + k] = lv_drive_ripple_frequency(&par, k, car_speed[i]);
  }
  return LV_OK;
}
