/* Installation file loader: the schema of docs/installation-file.md.
 *
 * Parses the YAML with libyaml's document API (every node keeps its line),
 * then walks the schema block by block: keys checked (unknown, duplicate),
 * required keys present, every value typed, finite and physical, and the
 * cross-field rules (2:1 geometry, diverting pulley span, travel inside the
 * rope and inside the compensation's range, control loop ordering, torque
 * constant vs flux). The first problem found is reported as one message
 * "FILE:LINE: dotted.key: text" with LV_ERR_INPUT. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/model.h"
#include "model/yaml_read.h"

#define TRY(x)                                                                                   \
  do {                                                                                          \
    lv_status st_ = (x);                                                                        \
    if (st_ != LV_OK) return st_;                                                               \
  } while (0)

/* Largest file accepted: an installation is a few kB; this only stops a
 * wrong path (a measurement file, a device) from being read whole. */

/* Torque constant vs flux linkage disagreement that triggers a warning. */
#define LV_KT_FLUX_TOLERANCE 0.02

static void add_warning(lv_installation *in, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void add_warning(lv_installation *in, const char *fmt, ...) {
  size_t cap = sizeof in->warnings / sizeof in->warnings[0];
  if (in->n_warnings >= cap) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(in->warnings[in->n_warnings], sizeof in->warnings[0], fmt, ap);
  va_end(ap);
  in->n_warnings++;
}

/* A required map-valued key. */
static lv_status get_block(lv_yr *r, const yaml_node_t *parent, const char *parent_path,
                           const char *key, bool required, const char *contents,
                           yaml_node_t **out, int *key_line) {
  char path[256];
  lv_yr_path(path, sizeof path, parent_path, key);
  *out = lv_yr_get(r, parent, key, key_line);
  if (!*out) {
    if (!required) return LV_OK;
    char what[256];
    snprintf(what, sizeof what, "(a map with %s)", contents);
    return lv_yr_missing(r, parent, path, what);
  }
  return lv_yr_expect_map(r, *out, path);
}

static lv_status load_roping(lv_yr *r, const yaml_node_t *root, lv_installation *in) {
  yaml_node_t *v = lv_yr_get(r, root, "roping", NULL);
  if (!v) return lv_yr_missing(r, root, "roping", "(\"1:1\" or \"2:1\")");
  char text[16];
  if (v->type != YAML_SCALAR_NODE || v->data.scalar.length >= sizeof text)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(v), "roping",
                       "must be \"1:1\" or \"2:1\", got %s", lv_yr_describe(v));
  TRY(lv_yr_string(r, v, "roping", text, sizeof text));
  if (strcmp(text, "1:1") == 0)
    in->roping = LV_ROPING_1TO1;
  else if (strcmp(text, "2:1") == 0)
    in->roping = LV_ROPING_2TO1;
  else
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(v), "roping",
                       "must be \"1:1\" or \"2:1\", got '%s'", text);
  return LV_OK;
}

static lv_status load_rope(lv_yr *r, const yaml_node_t *root, lv_installation *in) {
  static const char *const keys[] = {"linear_density", "axial_stiffness", "length", NULL};
  yaml_node_t *m;
  TRY(get_block(r, root, "", "rope", true, "linear_density, axial_stiffness, length", &m, NULL));
  TRY(lv_yr_check_keys(r, m, "rope", keys));
  TRY(lv_yr_field_number(r, m, "rope", "linear_density", true, LV_YR_POSITIVE, "kg/m",
                         &in->rope.linear_density, NULL, NULL));
  TRY(lv_yr_field_number(r, m, "rope", "axial_stiffness", true, LV_YR_POSITIVE, "N",
                         &in->rope.axial_stiffness, NULL, NULL));
  TRY(lv_yr_field_number(r, m, "rope", "length", true, LV_YR_POSITIVE, "m", &in->rope.length,
                         NULL, NULL));
  return LV_OK;
}

static lv_status load_pulley(lv_yr *r, const yaml_node_t *m, const char *path, lv_pulley *p) {
  static const char *const keys[] = {"radius", "inertia", NULL};
  TRY(lv_yr_expect_map(r, m, path));
  TRY(lv_yr_check_keys(r, m, path, keys));
  TRY(lv_yr_field_number(r, m, path, "radius", true, LV_YR_POSITIVE, "m", &p->radius, NULL,
                         NULL));
  TRY(lv_yr_field_number(r, m, path, "inertia", true, LV_YR_POSITIVE, "kg m^2", &p->inertia,
                         NULL, NULL));
  return LV_OK;
}

/* car or counterweight: a mass, and a pulley for 2:1 roping. */
static lv_status load_suspended(lv_yr *r, const yaml_node_t *root, const char *name,
                                lv_roping roping, lv_suspended *s) {
  static const char *const keys[] = {"mass", "pulley", NULL};
  yaml_node_t *m;
  TRY(get_block(r, root, "", name, true,
                roping == LV_ROPING_2TO1 ? "mass and pulley" : "mass", &m, NULL));
  TRY(lv_yr_check_keys(r, m, name, keys));
  TRY(lv_yr_field_number(r, m, name, "mass", true, LV_YR_POSITIVE, "kg", &s->mass, NULL, NULL));
  char path[64];
  lv_yr_path(path, sizeof path, name, "pulley");
  int key_line = 0;
  yaml_node_t *p = lv_yr_get(r, m, "pulley", &key_line);
  if (roping == LV_ROPING_1TO1) {
    if (p)
      return lv_error_at(r->err, LV_ERR_INPUT, r->file, key_line, path,
                         "applies to 2:1 roping only (roping is \"1:1\"); remove it");
    s->has_pulley = false;
    return LV_OK;
  }
  if (!p) return lv_yr_missing(r, m, path, "for 2:1 roping (a map with radius and inertia)");
  s->has_pulley = true;
  return load_pulley(r, p, path, &s->pulley);
}

static lv_status load_sheave(lv_yr *r, const yaml_node_t *root, lv_installation *in) {
  static const char *const keys[] = {"radius", "inertia", "height_above_anchors", NULL};
  yaml_node_t *m;
  TRY(get_block(r, root, "", "sheave", true, "radius and inertia", &m, NULL));
  TRY(lv_yr_check_keys(r, m, "sheave", keys));
  TRY(lv_yr_field_number(r, m, "sheave", "radius", true, LV_YR_POSITIVE, "m", &in->sheave.radius,
                         NULL, NULL));
  TRY(lv_yr_field_number(r, m, "sheave", "inertia", true, LV_YR_POSITIVE, "kg m^2",
                         &in->sheave.inertia, NULL, NULL));
  int key_line = 0;
  yaml_node_t *h = lv_yr_get(r, m, "height_above_anchors", &key_line);
  if (in->roping == LV_ROPING_1TO1) {
    if (h)
      return lv_error_at(r->err, LV_ERR_INPUT, r->file, key_line, "sheave.height_above_anchors",
                         "applies to 2:1 roping only (roping is \"1:1\"); remove it");
    in->sheave.height_above_anchors = 0;
    return LV_OK;
  }
  int line = 0;
  TRY(lv_yr_field_number(r, m, "sheave", "height_above_anchors", true, LV_YR_NONNEG, "m",
                         &in->sheave.height_above_anchors, NULL, &line));
  /* The hoist lengths l1 + l2 = (L - 2 h) / 2 must leave some rope. */
  double h2 = 2 * in->sheave.height_above_anchors;
  if (!(in->rope.length > h2))
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, line, "sheave.height_above_anchors",
                       "must be < rope.length / 2 = %g m: with 2:1 roping the hoist lengths are "
                       "l1 + l2 = (rope.length - 2 * height_above_anchors) / 2, got %g m",
                       in->rope.length / 2, in->sheave.height_above_anchors);
  return LV_OK;
}

/* diverting_pulley: {radius, inertia, span}, 1:1 only. */
static lv_status load_diverting_pulley(lv_yr *r, const yaml_node_t *root, lv_installation *in) {
  static const char *const keys[] = {"radius", "inertia", "span", NULL};
  yaml_node_t *m;
  int key_line = 0;
  TRY(get_block(r, root, "", "diverting_pulley", false, "", &m, &key_line));
  if (!m) return LV_OK;
  if (in->roping != LV_ROPING_1TO1)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, key_line, "diverting_pulley",
                       "applies to 1:1 roping only (roping is \"2:1\"); remove it");
  in->has_diverting_pulley = true;
  TRY(lv_yr_check_keys(r, m, "diverting_pulley", keys));
  TRY(lv_yr_field_number(r, m, "diverting_pulley", "radius", true, LV_YR_POSITIVE, "m",
                         &in->diverting_pulley.radius, NULL, NULL));
  TRY(lv_yr_field_number(r, m, "diverting_pulley", "inertia", true, LV_YR_POSITIVE, "kg m^2",
                         &in->diverting_pulley.inertia, NULL, NULL));
  int line = 0;
  TRY(lv_yr_field_number(r, m, "diverting_pulley", "span", true, LV_YR_POSITIVE, "m",
                         &in->diverting_pulley.span, NULL, &line));
  /* The hoist lengths car_rope + counterweight_rope = rope.length - span must
   * leave some rope. */
  if (!(in->diverting_pulley.span < in->rope.length))
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, line, "diverting_pulley.span",
                       "must be < rope.length = %g m: with a diverting pulley the hoist lengths "
                       "are car_rope + counterweight_rope = rope.length - span, got %g m",
                       in->rope.length, in->diverting_pulley.span);
  return LV_OK;
}

/* compensation: {linear_density, axial_stiffness, length, pulley: {mass,
 * radius, inertia}}, 1:1 or 2:1. Whether the length suits the positions is
 * checked where positions are made (travel here, lv_position_from_*). */
static lv_status load_compensation(lv_yr *r, const yaml_node_t *root, lv_installation *in) {
  static const char *const keys[] = {"linear_density", "axial_stiffness", "length", "pulley",
                                     NULL};
  static const char *const pulley_keys[] = {"mass", "radius", "inertia", NULL};
  yaml_node_t *m, *p;
  TRY(get_block(r, root, "", "compensation", false, "", &m, NULL));
  if (!m) return LV_OK;
  in->has_compensation = true;
  TRY(lv_yr_check_keys(r, m, "compensation", keys));
  TRY(lv_yr_field_number(r, m, "compensation", "linear_density", true, LV_YR_POSITIVE, "kg/m",
                         &in->compensation.linear_density, NULL, NULL));
  TRY(lv_yr_field_number(r, m, "compensation", "axial_stiffness", true, LV_YR_POSITIVE, "N",
                         &in->compensation.axial_stiffness, NULL, NULL));
  TRY(lv_yr_field_number(r, m, "compensation", "length", true, LV_YR_POSITIVE, "m",
                         &in->compensation.length, NULL, NULL));
  TRY(get_block(r, m, "compensation", "pulley", true, "mass, radius and inertia", &p, NULL));
  TRY(lv_yr_check_keys(r, p, "compensation.pulley", pulley_keys));
  TRY(lv_yr_field_number(r, p, "compensation.pulley", "mass", true, LV_YR_POSITIVE, "kg",
                         &in->compensation.pulley.mass, NULL, NULL));
  TRY(lv_yr_field_number(r, p, "compensation.pulley", "radius", true, LV_YR_POSITIVE, "m",
                         &in->compensation.pulley.radius, NULL, NULL));
  TRY(lv_yr_field_number(r, p, "compensation.pulley", "inertia", true, LV_YR_POSITIVE, "kg m^2",
                         &in->compensation.pulley.inertia, NULL, NULL));
  return LV_OK;
}

/* A damper on an optional part: an error when the part is absent. */
static lv_status part_damper(lv_yr *r, const yaml_node_t *m, const char *key, bool has_part,
                             const char *part, double *out) {
  int line = 0;
  bool present = false;
  TRY(lv_yr_field_number(r, m, "damping", key, false, LV_YR_NONNEG, "kg/s", out, &present,
                         &line));
  if (present && !has_part) {
    char path[64];
    lv_yr_path(path, sizeof path, "damping", key);
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, line, path,
                       "applies only with a %s block (there is none); remove it", part);
  }
  return LV_OK;
}

static lv_status load_damping(lv_yr *r, const yaml_node_t *root, lv_installation *in) {
  static const char *const keys[] = {"modal_ratio",      "car_guides",
                                     "counterweight_guides", "sheave",
                                     "diverting_pulley", "compensation_pulley",
                                     "modal_modes",      "car_guide_friction",
                                     "counterweight_guide_friction", NULL};
  yaml_node_t *m;
  in->damping.modal_modes = LV_DAMPING_MODAL_MODES_DEFAULT;
  TRY(get_block(r, root, "", "damping", false, "", &m, NULL));
  if (!m) return LV_OK;
  TRY(lv_yr_check_keys(r, m, "damping", keys));
  TRY(lv_yr_field_number(r, m, "damping", "modal_ratio", false, LV_YR_UNIT, "",
                         &in->damping.modal_ratio, NULL, NULL));
  TRY(lv_yr_field_number(r, m, "damping", "car_guides", false, LV_YR_NONNEG, "kg/s",
                         &in->damping.car_guides, NULL, NULL));
  TRY(lv_yr_field_number(r, m, "damping", "counterweight_guides", false, LV_YR_NONNEG, "kg/s",
                         &in->damping.counterweight_guides, NULL, NULL));
  TRY(lv_yr_field_number(r, m, "damping", "sheave", false, LV_YR_NONNEG, "kg/s",
                         &in->damping.sheave, NULL, NULL));
  TRY(lv_yr_field_number(r, m, "damping", "car_guide_friction", false, LV_YR_NONNEG, "N",
                         &in->damping.car_guide_friction, NULL, NULL));
  TRY(lv_yr_field_number(r, m, "damping", "counterweight_guide_friction", false, LV_YR_NONNEG, "N",
                         &in->damping.counterweight_guide_friction, NULL, NULL));
  TRY(part_damper(r, m, "diverting_pulley", in->has_diverting_pulley, "diverting_pulley",
                  &in->damping.diverting_pulley));
  TRY(part_damper(r, m, "compensation_pulley", in->has_compensation, "compensation",
                  &in->damping.compensation_pulley));
  long nm = LV_DAMPING_MODAL_MODES_DEFAULT;
  TRY(lv_yr_field_integer(r, m, "damping", "modal_modes", false, 1, LV_DAMPING_MODAL_MODES_MAX,
                          &nm, NULL, NULL));
  in->damping.modal_modes = (int)nm;
  return LV_OK;
}

static lv_status load_motor(lv_yr *r, const yaml_node_t *root, lv_installation *in) {
  static const char *const keys[] = {"pole_pairs",      "slots",          "resistance",
                                     "inductance_d",    "inductance_q",   "torque_constant",
                                     "flux_linkage_rms", "dc_link_voltage", NULL};
  yaml_node_t *m;
  TRY(get_block(r, root, "", "motor", false, "", &m, NULL));
  if (!m) return LV_OK;
  in->has_motor = true;
  TRY(lv_yr_check_keys(r, m, "motor", keys));
  long p = 0, slots = 0;
  TRY(lv_yr_field_integer(r, m, "motor", "pole_pairs", true, 1, 1000, &p, NULL, NULL));
  TRY(lv_yr_field_integer(r, m, "motor", "slots", false, 0, 100000, &slots, NULL, NULL));
  in->motor.pole_pairs = (int)p;
  in->motor.slots = (int)slots;
  TRY(lv_yr_field_number(r, m, "motor", "resistance", true, LV_YR_POSITIVE, "ohm",
                         &in->motor.resistance, NULL, NULL));
  TRY(lv_yr_field_number(r, m, "motor", "inductance_d", true, LV_YR_POSITIVE, "H",
                         &in->motor.inductance_d, NULL, NULL));
  TRY(lv_yr_field_number(r, m, "motor", "inductance_q", true, LV_YR_POSITIVE, "H",
                         &in->motor.inductance_q, NULL, NULL));
  int kt_line = 0;
  TRY(lv_yr_field_number(r, m, "motor", "torque_constant", false, LV_YR_POSITIVE, "N m/A",
                         &in->motor.torque_constant, &in->motor.torque_constant_given,
                         &kt_line));
  TRY(lv_yr_field_number(r, m, "motor", "flux_linkage_rms", false, LV_YR_POSITIVE, "Wb",
                         &in->motor.flux_linkage_rms, &in->motor.flux_linkage_given, NULL));
  TRY(lv_yr_field_number(r, m, "motor", "dc_link_voltage", false, LV_YR_NONNEG, "V",
                         &in->motor.dc_link_voltage, NULL, NULL));
  /* Surface-magnet dq model with amplitude-invariant Park transform:
   * T = 1.5 p Psi_peak i_q, Psi_peak = sqrt(2) Psi_rms (model-notes s. 3). */
  double k = 1.5 * (double)in->motor.pole_pairs * sqrt(2.0);
  if (!in->motor.torque_constant_given && !in->motor.flux_linkage_given)
    return lv_yr_missing(r, m, "motor.torque_constant",
                         "(torque_constant in N m/A or flux_linkage_rms in Wb, > 0)");
  if (!in->motor.torque_constant_given) {
    in->motor.torque_constant = k * in->motor.flux_linkage_rms;
  } else if (!in->motor.flux_linkage_given) {
    in->motor.flux_linkage_rms = in->motor.torque_constant / k;
  } else {
    double kt_flux = k * in->motor.flux_linkage_rms;
    double rel = fabs(kt_flux - in->motor.torque_constant) / in->motor.torque_constant;
    if (rel > LV_KT_FLUX_TOLERANCE)
      add_warning(in,
                  "%s:%d: motor.torque_constant: %g N m/A disagrees by %.1f %% with "
                  "1.5 * pole_pairs * sqrt(2) * flux_linkage_rms = %g N m/A; "
                  "torque_constant is used for the torque",
                  r->file, kt_line, in->motor.torque_constant, 100 * rel, kt_flux);
  }
  return LV_OK;
}

/* One loop of the cascade: a bandwidth, or an explicit kp/ki pair. */
static lv_status load_loop(lv_yr *r, const yaml_node_t *m, lv_installation *in,
                           const char *loop, const char *kp_unit, const char *ki_unit,
                           double *bandwidth, double *kp, double *ki, bool *gains_given,
                           bool *bw_given, int *bw_line) {
  char bw_key[32], kp_key[32], ki_key[32], path[64];
  snprintf(bw_key, sizeof bw_key, "%s_bandwidth", loop);
  snprintf(kp_key, sizeof kp_key, "%s_kp", loop);
  snprintf(ki_key, sizeof ki_key, "%s_ki", loop);
  bool has_kp = false, has_ki = false;
  TRY(lv_yr_field_number(r, m, "control", bw_key, false, LV_YR_POSITIVE, "Hz", bandwidth,
                         bw_given, bw_line));
  TRY(lv_yr_field_number(r, m, "control", kp_key, false, LV_YR_POSITIVE, kp_unit, kp, &has_kp,
                         NULL));
  TRY(lv_yr_field_number(r, m, "control", ki_key, false, LV_YR_NONNEG, ki_unit, ki, &has_ki,
                         NULL));
  if (has_kp != has_ki) {
    lv_yr_path(path, sizeof path, "control", has_kp ? ki_key : kp_key);
    return lv_yr_missing(r, m, path, has_kp ? "(given with the proportional gain)"
                                            : "(given with the integral gain)");
  }
  *gains_given = has_kp && has_ki;
  if (!*gains_given && !*bw_given) {
    char what[128];
    lv_yr_path(path, sizeof path, "control", bw_key);
    snprintf(what, sizeof what, "(Hz, > 0; or both %s and %s)", kp_key, ki_key);
    return lv_yr_missing(r, m, path, what);
  }
  if (*gains_given && *bw_given)
    add_warning(in, "%s:%d: control.%s: ignored because %s and %s are given", r->file, *bw_line,
                bw_key, kp_key, ki_key);
  return LV_OK;
}

static lv_status load_control(lv_yr *r, const yaml_node_t *root, lv_installation *in) {
  static const char *const keys[] = {"speed_bandwidth", "current_bandwidth", "speed_kp",
                                     "speed_ki",        "current_kp",        "current_ki",
                                     "sample_rate",     NULL};
  yaml_node_t *m;
  int key_line = 0;
  TRY(get_block(r, root, "", "control", false, "", &m, &key_line));
  if (!m) return LV_OK;
  in->has_control = true;
  if (!in->has_motor)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, key_line, "control",
                       "needs a motor block: the current loop is tuned on the motor's "
                       "resistance and inductances");
  TRY(lv_yr_check_keys(r, m, "control", keys));
  bool s_bw = false, c_bw = false;
  int s_line = 0, c_line = 0, fs_line = 0;
  TRY(load_loop(r, m, in, "speed", "N m s/rad", "N m/rad", &in->control.speed_bandwidth,
                &in->control.speed_kp, &in->control.speed_ki, &in->control.speed_gains_given,
                &s_bw, &s_line));
  TRY(load_loop(r, m, in, "current", "V/A", "V/(A s)", &in->control.current_bandwidth,
                &in->control.current_kp, &in->control.current_ki,
                &in->control.current_gains_given, &c_bw, &c_line));
  TRY(lv_yr_field_number(r, m, "control", "sample_rate", false, LV_YR_NONNEG, "Hz",
                         &in->control.sample_rate, NULL, &fs_line));
  bool s_used = !in->control.speed_gains_given, c_used = !in->control.current_gains_given;
  double fs = in->control.current_bandwidth, fsp = in->control.speed_bandwidth;
  /* The cascade only works when the inner loop is faster than the outer. */
  if (s_used && c_used) {
    if (!(fs > fsp))
      return lv_error_at(r->err, LV_ERR_INPUT, r->file, c_line, "control.current_bandwidth",
                         "must exceed control.speed_bandwidth (%g Hz): the inner current loop "
                         "of the cascade has to be faster than the speed loop, got %g Hz",
                         fsp, fs);
    if (fs < 5 * fsp)
      add_warning(in,
                  "%s:%d: control.current_bandwidth: only %.1f times speed_bandwidth; the "
                  "cascade tuning assumes decoupled loops (a factor of 10 or more)",
                  r->file, c_line, fs / fsp);
  }
  /* A discrete loop cannot have a bandwidth above the Nyquist frequency. */
  double fastest = c_used ? fs : (s_used ? fsp : 0);
  double rate = in->control.sample_rate;
  if (rate > 0 && fastest > 0) {
    if (!(rate > 2 * fastest))
      return lv_error_at(r->err, LV_ERR_INPUT, r->file, fs_line, "control.sample_rate",
                         "must be 0 (continuous-time) or > 2 * %s_bandwidth = %g Hz, got %g Hz",
                         c_used ? "current" : "speed", 2 * fastest, rate);
    if (rate < 10 * fastest)
      add_warning(in,
                  "%s:%d: control.sample_rate: %g Hz is less than 10 times the %g Hz loop "
                  "bandwidth; the sampled loop will have much less phase margin than designed",
                  r->file, fs_line, rate, fastest);
  }
  return LV_OK;
}

static lv_status load_ripple_term(lv_yr *r, const yaml_node_t *m, const char *path,
                                  lv_ripple_term *t) {
  static const char *const keys[] = {"order", "reference", "amplitude", "per_ampere", "phase",
                                     NULL};
  TRY(lv_yr_expect_map(r, m, path));
  TRY(lv_yr_check_keys(r, m, path, keys));
  TRY(lv_yr_field_number(r, m, path, "order", true, LV_YR_POSITIVE, "", &t->order, NULL, NULL));
  char rpath[96], text[32];
  lv_yr_path(rpath, sizeof rpath, path, "reference");
  yaml_node_t *ref = lv_yr_get(r, m, "reference", NULL);
  if (!ref) return lv_yr_missing(r, m, rpath, "(electrical or mechanical)");
  if (ref->type != YAML_SCALAR_NODE || ref->data.scalar.length >= sizeof text)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(ref), rpath,
                       "must be electrical or mechanical, got %s", lv_yr_describe(ref));
  TRY(lv_yr_string(r, ref, rpath, text, sizeof text));
  if (strcmp(text, "electrical") == 0)
    t->reference = LV_RIPPLE_ELECTRICAL;
  else if (strcmp(text, "mechanical") == 0)
    t->reference = LV_RIPPLE_MECHANICAL;
  else
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(ref), rpath,
                       "must be electrical or mechanical, got '%s'", text);
  bool has_a = false, has_k = false;
  int k_line = 0;
  TRY(lv_yr_field_number(r, m, path, "amplitude", false, LV_YR_NONNEG, "N m", &t->amplitude,
                         &has_a, NULL));
  TRY(lv_yr_field_number(r, m, path, "per_ampere", false, LV_YR_NONNEG, "N m/A", &t->per_ampere,
                         &has_k, &k_line));
  if (has_a && has_k) {
    char kpath[96];
    lv_yr_path(kpath, sizeof kpath, path, "per_ampere");
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, k_line, kpath,
                       "give exactly one of amplitude (N m, constant) and per_ampere "
                       "(N m/A, scales with i_q), not both");
  }
  if (!has_a && !has_k) {
    char apath[96];
    lv_yr_path(apath, sizeof apath, path, "amplitude");
    return lv_yr_missing(r, m, apath, "(amplitude in N m, or per_ampere in N m/A; >= 0)");
  }
  t->proportional_to_iq = has_k;
  t->phase = 0;
  TRY(lv_yr_field_number(r, m, path, "phase", false, LV_YR_ANY, "rad", &t->phase, NULL, NULL));
  return LV_OK;
}

static lv_status load_ripple(lv_yr *r, const yaml_node_t *root, lv_installation *in) {
  yaml_node_t *s = lv_yr_get(r, root, "ripple", NULL);
  if (!s) return LV_OK;
  if (s->type != YAML_SEQUENCE_NODE)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(s), "ripple",
                       "expected a list of torque harmonics ({order, reference, amplitude or "
                       "per_ampere, phase}), got %s",
                       lv_yr_describe(s));
  size_t i = 0;
  for (yaml_node_item_t *it = s->data.sequence.items.start; it < s->data.sequence.items.top;
       it++, i++) {
    yaml_node_t *m = yaml_document_get_node(r->doc, *it);
    char path[64];
    snprintf(path, sizeof path, "ripple[%zu]", i);
    if (i >= LV_RIPPLE_MAX)
      return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(m), path,
                         "at most %d ripple terms are supported", LV_RIPPLE_MAX);
    TRY(load_ripple_term(r, m, path, &in->ripple[i]));
  }
  in->n_ripple = i;
  return LV_OK;
}

/* A travel end point: a car-side rope length strictly inside the rope. */
static lv_status travel_position(lv_yr *r, const yaml_node_t *m, const char *key,
                                 const lv_installation *in, double *out, int *line) {
  char path[64];
  lv_yr_path(path, sizeof path, "travel", key);
  TRY(lv_yr_field_number(r, m, "travel", key, true, LV_YR_ANY, "m", out, NULL, line));
  double sum = lv_installation_hoist_sum(in);
  if (!(*out > 0 && *out < sum))
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, *line, path,
                       "must lie inside the rope, in the open interval (0, %g) m (%s), got %g m",
                       sum,
                       in->roping == LV_ROPING_2TO1
                           ? "2:1: l1 + l2 = (rope.length - 2 * sheave.height_above_anchors) / 2"
                       : in->has_diverting_pulley
                           ? "1:1: car_rope + counterweight_rope = rope.length - "
                             "diverting_pulley.span"
                           : "1:1: car_rope + counterweight_rope = rope.length",
                       *out);
  double lo, hi;
  lv_installation_position_range(in, &lo, &hi);
  if (!(*out > lo && *out < hi))
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, *line, path,
                       "must lie in the open interval (%g, %g) m, where both compensation spans "
                       "(compensation.length +- (counterweight_rope - car_rope)) / 2 are > 0 "
                       "with compensation.length = %g m; got %g m (lengthen "
                       "compensation.length or shorten the travel)",
                       lo, hi, in->compensation.length, *out);
  return LV_OK;
}

static lv_status load_travel(lv_yr *r, const yaml_node_t *root, lv_installation *in) {
  static const char *const keys[] = {"from_car_rope", "to_car_rope", "speed", "acceleration",
                                     "jerk",          "dwell",       NULL};
  yaml_node_t *m;
  TRY(get_block(r, root, "", "travel", false, "", &m, NULL));
  if (!m) return LV_OK;
  in->has_travel = true;
  TRY(lv_yr_check_keys(r, m, "travel", keys));
  int l0 = 0, l1 = 0;
  TRY(travel_position(r, m, "from_car_rope", in, &in->travel.from_car_rope, &l0));
  TRY(travel_position(r, m, "to_car_rope", in, &in->travel.to_car_rope, &l1));
  if (in->travel.from_car_rope == in->travel.to_car_rope)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, l1, "travel.to_car_rope",
                       "must differ from travel.from_car_rope (%g m): a travel needs a distance",
                       in->travel.from_car_rope);
  TRY(lv_yr_field_number(r, m, "travel", "speed", true, LV_YR_POSITIVE, "m/s",
                         &in->travel.speed, NULL, NULL));
  TRY(lv_yr_field_number(r, m, "travel", "acceleration", true, LV_YR_POSITIVE, "m/s^2",
                         &in->travel.acceleration, NULL, NULL));
  TRY(lv_yr_field_number(r, m, "travel", "jerk", true, LV_YR_POSITIVE, "m/s^3",
                         &in->travel.jerk, NULL, NULL));
  in->travel.dwell = LV_TRAVEL_DWELL_DEFAULT;
  TRY(lv_yr_field_number(r, m, "travel", "dwell", false, LV_YR_NONNEG, "s", &in->travel.dwell,
                         NULL, NULL));
  return LV_OK;
}

/* ride_limits: each key a ride JSON field (lv_ride_limit_names), each value > 0 in its SI unit. */
static lv_status load_ride_limits(lv_yr *r, const yaml_node_t *root, lv_installation *in) {
  static const char *const units[LV_RIDE_LIMIT_COUNT] = {
      "m/s^2", "m/s^2", "m/s^2", "m/s^2", "m/s^2", "m/s^2", "m/s^2", "m/s^2", "m/s^3", "m/s",
      "m/s", "s"};
  const char *keys[LV_RIDE_LIMIT_COUNT + 1];
  for (int k = 0; k < LV_RIDE_LIMIT_COUNT; k++) keys[k] = lv_ride_limit_names[k];
  keys[LV_RIDE_LIMIT_COUNT] = NULL;
  yaml_node_t *m;
  TRY(get_block(r, root, "", "ride_limits", false, "", &m, NULL));
  if (!m) return LV_OK;
  TRY(lv_yr_check_keys(r, m, "ride_limits", keys));
  for (int k = 0; k < LV_RIDE_LIMIT_COUNT; k++)
    TRY(lv_yr_field_number(r, m, "ride_limits", lv_ride_limit_names[k], false, LV_YR_POSITIVE,
                           units[k], &in->ride_limits[k], NULL, NULL));
  return LV_OK;
}

static lv_status load_root(lv_yr *r, const yaml_node_t *root, lv_installation *in) {
  static const char *const keys[] = {"name",    "roping",        "gravity",
                                     "rope",    "car",           "counterweight",
                                     "sheave",  "diverting_pulley", "compensation",
                                     "damping", "motor",         "control",
                                     "ripple",  "travel",        "ride_limits", NULL};
  if (!root)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, 0, "",
                       "the file is empty: expected a map with roping, rope, car, "
                       "counterweight and sheave");
  if (root->type != YAML_MAPPING_NODE)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(root), "",
                       "the top level must be a map of installation keys (roping, rope, car, "
                       "counterweight, sheave, ...), got %s",
                       lv_yr_describe(root));
  TRY(lv_yr_check_keys(r, root, "", keys));
  yaml_node_t *name = lv_yr_get(r, root, "name", NULL);
  if (name) TRY(lv_yr_string(r, name, "name", in->name, sizeof in->name));
  TRY(load_roping(r, root, in));
  in->gravity = LV_GRAVITY_DEFAULT;
  TRY(lv_yr_field_number(r, root, "", "gravity", false, LV_YR_GRAVITY, "m/s^2", &in->gravity,
                         NULL, NULL));
  TRY(load_rope(r, root, in));
  TRY(load_suspended(r, root, "car", in->roping, &in->car));
  TRY(load_suspended(r, root, "counterweight", in->roping, &in->counterweight));
  TRY(load_sheave(r, root, in));
  TRY(load_diverting_pulley(r, root, in));
  TRY(load_compensation(r, root, in));
  TRY(load_damping(r, root, in));
  TRY(load_motor(r, root, in));
  TRY(load_control(r, root, in));
  TRY(load_ripple(r, root, in));
  TRY(load_travel(r, root, in));
  TRY(load_ride_limits(r, root, in));
  return LV_OK;
}

lv_status lv_installation_load_string(const char *yaml, size_t len, const char *name,
                                      lv_installation *inst, lv_error *err) {
  lv_error_clear(err);
  const char *file = name ? name : "<string>";
  if (!yaml || !inst) return lv_error_set(err, LV_ERR_INPUT, "no installation text given");
  yaml_document_t doc;
  lv_status st = lv_yr_load_single(yaml, len, file, "an installation file", &doc, err);
  if (st != LV_OK) return st;
  if (st == LV_OK) {
    /* Parse into a scratch copy so that *inst is untouched on failure. */
    lv_installation *tmp = calloc(1, sizeof *tmp);
    if (!tmp) {
      st = lv_error_set(err, LV_ERR_NOMEM, "out of memory");
    } else {
      lv_yr r = {&doc, file, err};
      st = load_root(&r, yaml_document_get_root_node(&doc), tmp);
      if (st == LV_OK) *inst = *tmp;
      free(tmp);
    }
  }
  yaml_document_delete(&doc);
  return st;
}

lv_status lv_installation_load(const char *path, lv_installation *inst, lv_error *err) {
  lv_error_clear(err);
  if (!path || !path[0]) return lv_error_set(err, LV_ERR_IO, "no installation file name given");
  char *buf;
  size_t len;
  lv_status st = lv_yr_read_file(path, "installation file", &buf, &len, err);
  if (st == LV_OK) st = lv_installation_load_string(buf, len, path, inst, err);
  free(buf);
  return st;
}
