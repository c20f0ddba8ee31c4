/* An installation as YAML text: every field in the keys of
 * docs/installation-file.md, numbers in the shortest form that reads back
 * to the same double, so loading the text gives back the same values. Design studies (src/study)
 * edit this text when the study names no installation file. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/model.h"

typedef struct {
  char *p;
  size_t n, cap;
  int failed;
} ybuf;

static void put(ybuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(ybuf *b, const char *fmt, ...) {
  if (b->failed) return;
  for (;;) {
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(b->p ? b->p + b->n : NULL, b->p ? b->cap - b->n : 0, fmt, ap);
    va_end(ap);
    if (k < 0) {
      b->failed = 1;
      return;
    }
    if (b->p && b->n + (size_t)k < b->cap) {
      b->n += (size_t)k;
      return;
    }
    size_t nc = b->cap ? 2 * b->cap : 4096;
    while (nc < b->n + (size_t)k + 1) nc *= 2;
    char *q = realloc(b->p, nc);
    if (!q) {
      b->failed = 1;
      return;
    }
    b->p = q;
    b->cap = nc;
  }
}

/* The shortest of %.15g .. %.17g that reads back to v. */
static const char *shortest(double v, char *buf, size_t cap) {
  for (int d = 15; d <= 17; d++) {
    snprintf(buf, cap, "%.*g", d, v);
    if (strtod(buf, NULL) == v) break;
  }
  return buf;
}

static void num(ybuf *b, const char *indent, const char *key, double v) {
  char t[40];
  put(b, "%s%s: %s\n", indent, key, shortest(v, t, sizeof t));
}

static void pulley(ybuf *b, const lv_suspended *s) {
  if (!s->has_pulley) return;
  char r[40], i[40];
  put(b, "  pulley: {radius: %s, inertia: %s}\n", shortest(s->pulley.radius, r, sizeof r),
      shortest(s->pulley.inertia, i, sizeof i));
}

lv_status lv_installation_write_yaml(const lv_installation *in, char **text, size_t *len,
                                     lv_error *err) {
  ybuf b = {0};
  put(&b, "name: \"");
  for (const char *c = in->name; *c; c++) put(&b, (*c == '"' || *c == '\\') ? "\\%c" : "%c", *c);
  put(&b, "\"\nroping: \"%s\"\n", lv_installation_roping_str(in->roping));
  num(&b, "", "gravity", in->gravity);
  put(&b, "rope:\n");
  num(&b, "  ", "linear_density", in->rope.linear_density);
  num(&b, "  ", "axial_stiffness", in->rope.axial_stiffness);
  num(&b, "  ", "length", in->rope.length);
  put(&b, "car:\n");
  num(&b, "  ", "mass", in->car.mass);
  pulley(&b, &in->car);
  put(&b, "counterweight:\n");
  num(&b, "  ", "mass", in->counterweight.mass);
  pulley(&b, &in->counterweight);
  put(&b, "sheave:\n");
  num(&b, "  ", "radius", in->sheave.radius);
  num(&b, "  ", "inertia", in->sheave.inertia);
  if (in->roping == LV_ROPING_2TO1) num(&b, "  ", "height_above_anchors", in->sheave.height_above_anchors);
  put(&b, "damping:\n");
  num(&b, "  ", "modal_ratio", in->damping.modal_ratio);
  num(&b, "  ", "car_guides", in->damping.car_guides);
  num(&b, "  ", "counterweight_guides", in->damping.counterweight_guides);
  num(&b, "  ", "sheave", in->damping.sheave);
  if (in->damping.car_guide_friction > 0.0)
    num(&b, "  ", "car_guide_friction", in->damping.car_guide_friction);
  if (in->damping.counterweight_guide_friction > 0.0)
    num(&b, "  ", "counterweight_guide_friction", in->damping.counterweight_guide_friction);
  if (in->damping.modal_modes > 0) put(&b, "  modal_modes: %d\n", in->damping.modal_modes);
  if (in->has_motor) {
    put(&b, "motor:\n  pole_pairs: %d\n", in->motor.pole_pairs);
    if (in->motor.slots > 0) put(&b, "  slots: %d\n", in->motor.slots);
    num(&b, "  ", "resistance", in->motor.resistance);
    num(&b, "  ", "inductance_d", in->motor.inductance_d);
    num(&b, "  ", "inductance_q", in->motor.inductance_q);
    if (in->motor.torque_constant_given || !in->motor.flux_linkage_given)
      num(&b, "  ", "torque_constant", in->motor.torque_constant);
    if (in->motor.flux_linkage_given) num(&b, "  ", "flux_linkage_rms", in->motor.flux_linkage_rms);
    if (in->motor.dc_link_voltage > 0) num(&b, "  ", "dc_link_voltage", in->motor.dc_link_voltage);
  }
  if (in->has_control) {
    put(&b, "control:\n");
    if (in->control.speed_gains_given) {
      num(&b, "  ", "speed_kp", in->control.speed_kp);
      num(&b, "  ", "speed_ki", in->control.speed_ki);
    } else {
      num(&b, "  ", "speed_bandwidth", in->control.speed_bandwidth);
    }
    if (in->control.current_gains_given) {
      num(&b, "  ", "current_kp", in->control.current_kp);
      num(&b, "  ", "current_ki", in->control.current_ki);
    } else {
      num(&b, "  ", "current_bandwidth", in->control.current_bandwidth);
    }
    num(&b, "  ", "sample_rate", in->control.sample_rate);
  }
  if (in->n_ripple) put(&b, "ripple:\n");
  for (size_t k = 0; k < in->n_ripple; k++) {
    const lv_ripple_term *t = &in->ripple[k];
    char o[40], a[40], ph[40];
    put(&b, "  - {order: %s, reference: %s, %s: %s, phase: %s}\n", shortest(t->order, o, sizeof o),
        lv_installation_ripple_reference_str(t->reference),
        t->proportional_to_iq ? "per_ampere" : "amplitude",
        shortest(t->proportional_to_iq ? t->per_ampere : t->amplitude, a, sizeof a),
        shortest(t->phase, ph, sizeof ph));
  }
  bool any_limit = false;
  for (int k = 0; k < LV_RIDE_LIMIT_COUNT; k++) any_limit = any_limit || in->ride_limits[k] > 0.0;
  if (any_limit) {
    put(&b, "ride_limits:\n");
    for (int k = 0; k < LV_RIDE_LIMIT_COUNT; k++)
      if (in->ride_limits[k] > 0.0) num(&b, "  ", lv_ride_limit_names[k], in->ride_limits[k]);
  }
  if (in->has_travel) {
    put(&b, "travel:\n");
    num(&b, "  ", "from_car_rope", in->travel.from_car_rope);
    num(&b, "  ", "to_car_rope", in->travel.to_car_rope);
    num(&b, "  ", "speed", in->travel.speed);
    num(&b, "  ", "acceleration", in->travel.acceleration);
    num(&b, "  ", "jerk", in->travel.jerk);
    num(&b, "  ", "dwell", in->travel.dwell);
  }
  if (b.failed) {
    free(b.p);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  *text = b.p;
  *len = b.n;
  return LV_OK;
}

lv_status lv_installation_default_yaml(char **text, size_t *len, lv_error *err) {
  lv_installation in;
  lv_installation_default(&in);
  return lv_installation_write_yaml(&in, text, len, err);
}
