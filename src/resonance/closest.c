/* Closest approach of each ripple order to each mode over the reference travel,
 * and the JSON of the resonance map. The crossings and near approaches of
 * campbell.c answer "where does something resonate"; this table answers "how
 * far from resonance is each pair at worst", the figure of merit of a machine
 * design that keeps its orders away from the natural frequencies. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "liftvib/resonance.h"

void lv_resonance_map_json(lv_json *j, const lv_resonance_map *m) {
  lv_json_kv_number(j, "margin", m->margin);
  lv_json_kv_number(j, "fmax_hz", m->fmax_hz);
  lv_json_key(j, "resonances");
  lv_json_begin_array(j);
  for (size_t i = 0; i < m->n_resonances; i++) {
    const lv_resonance *r = &m->resonances[i];
    lv_json_begin_object(j);
    lv_json_kv_number(j, "order", r->order);
    lv_json_kv_string(j, "reference", lv_installation_ripple_reference_str(r->reference));
    lv_json_kv_int(j, "mode", (long long)r->mode);
    lv_json_kv_number(j, "car_rope", r->car_rope);
    lv_json_kv_number(j, "time", r->time);
    lv_json_kv_number(j, "car_speed", r->car_speed);
    lv_json_kv_number(j, "excitation_hz", r->excitation_hz);
    lv_json_kv_number(j, "natural_hz", r->natural_hz);
    lv_json_kv_bool(j, "crossing", r->crossing);
    lv_json_kv_number(j, "separation", r->separation);
    lv_json_end_object(j);
  }
  lv_json_end_array(j);
}

static double lerp(double a, double b, double w) { return a + (b - a) * w; }

/* Constant speed: the samples at the reached speed (to rounding). */
static bool cruising(const lv_travel_frequencies *F, size_t i, double vmax) {
  return fabs(F->car_speed[i]) >= (1.0 - 1e-9) * vmax;
}

lv_status lv_resonance_closest_compute(const lv_installation *inst, const lv_resonance_map *map,
                                       size_t n_modes, bool cruise_only,
                                       lv_resonance_closest *out, lv_error *err) {
  const lv_travel_frequencies *F = &map->freq;
  double vmax = 0.0;
  for (size_t i = 0; i < F->n_times; i++)
    if (fabs(F->car_speed[i]) > vmax) vmax = fabs(F->car_speed[i]);
  if (F->n_orders > inst->n_ripple)
    return lv_error_set(err, LV_ERR_INPUT, "closest approach: the map is of another installation");
  if (n_modes < 1 || n_modes > 1000)
    return lv_error_set(err, LV_ERR_INPUT, "closest approach: modes %zu out of range [1, 1000]",
                        n_modes);
  /* the ripple list gives order and reference; the map keeps its labels only */
  for (size_t k = 0; k < F->n_orders; k++)
    for (size_t m = 0; m < n_modes; m++) {
      lv_resonance_closest *c = &out[k * n_modes + m];
      memset(c, 0, sizeof *c);
      c->order_index = k;
      c->order = inst->ripple[k].order;
      c->reference = inst->ripple[k].reference;
      c->mode = m + 2;
      c->separation = INFINITY;
      if (m >= F->n_modes) continue;
      for (size_t i = 0; i < F->n_times; i++) {
        double fn = F->natural_hz[i * F->n_modes + m], fe = F->excitation_hz[i * F->n_orders + k];
        if (isnan(fn) || (cruise_only && !cruising(F, i, vmax))) continue;
        double d = fe - fn, s = fabs(d) / fn;
        if (i > 0 && !c->crossing && (!cruise_only || cruising(F, i - 1, vmax))) {
          double fn0 = F->natural_hz[(i - 1) * F->n_modes + m];
          double d0 = F->excitation_hz[(i - 1) * F->n_orders + k] - fn0;
          /* a sign change between samples: the first crossing, as campbell.c locates it */
          if (!isnan(fn0) && ((d0 < 0.0 && d >= 0.0) || (d0 > 0.0 && d <= 0.0))) {
            double w = d0 / (d0 - d);
            c->crossing = 1;
            c->separation = 0.0;
            c->time = lerp(F->t[i - 1], F->t[i], w);
            c->car_rope = lerp(F->car_rope[i - 1], F->car_rope[i], w);
            c->car_speed = lerp(F->car_speed[i - 1], F->car_speed[i], w);
            c->natural_hz = c->excitation_hz = lerp(fn0, fn, w);
            c->found = 1;
            continue;
          }
        }
        if (!c->crossing && s < c->separation) {
          c->found = 1;
          c->separation = s;
          c->time = F->t[i];
          c->car_rope = F->car_rope[i];
          c->car_speed = F->car_speed[i];
          c->excitation_hz = fe;
          c->natural_hz = fn;
        }
      }
      if (!c->found) c->separation = 0.0;
    }
  return LV_OK;
}

void lv_resonance_closest_json(lv_json *j, const lv_resonance_closest *c, size_t n_orders,
                               size_t n_modes, const char *suffix) {
  char key[64];
  double worst = INFINITY;
  for (size_t i = 0; i < n_orders * n_modes; i++)
    if (c[i].found && c[i].separation < worst) worst = c[i].separation;
  snprintf(key, sizeof key, "min_separation%s", suffix);
  lv_json_key(j, key);
  lv_json_number_or_null(j, worst);
  snprintf(key, sizeof key, "closest%s", suffix);
  lv_json_key(j, key);
  lv_json_begin_object(j);
  for (size_t k = 0; k < n_orders; k++) {
    char label[64];
    snprintf(label, sizeof label, "%gx_%s", c[k * n_modes].order,
             lv_installation_ripple_reference_str(c[k * n_modes].reference));
    lv_json_key(j, label);
    lv_json_begin_object(j);
    for (size_t m = 0; m < n_modes; m++) {
      const lv_resonance_closest *p = &c[k * n_modes + m];
      double nan = NAN;
      char mode[32];
      snprintf(mode, sizeof mode, "mode_%zu", p->mode);
      lv_json_key(j, mode);
      lv_json_begin_object(j);
      lv_json_key(j, "separation");
      lv_json_number_or_null(j, p->found ? p->separation : nan);
      lv_json_key(j, "crossing");
      if (p->found) lv_json_bool(j, p->crossing); else lv_json_null(j);
      static const char *const names[] = {"time", "car_rope", "car_speed", "excitation_hz",
                                          "natural_hz"};
      const double v[] = {p->time, p->car_rope, p->car_speed, p->excitation_hz, p->natural_hz};
      for (size_t q = 0; q < 5; q++) {
        lv_json_key(j, names[q]);
        lv_json_number_or_null(j, p->found ? v[q] : nan);
      }
      lv_json_end_object(j);
    }
    lv_json_end_object(j);
  }
  lv_json_end_object(j);
}
