/* Installation files: the examples load, the default equals examples/lab-1to1.yaml, and every
 * validation rule gives LV_ERR_INPUT with the right line, dotted key and wording. Most cases edit
 * one line of a minimal valid file (MIN below) so that the expected line number is obvious. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/liftvib.h"
#include "model/yaml_read.h"
#include "test_support.h"

/* Line numbers are part of the tests: keep this layout. */
static const char MIN[] = "roping: \"1:1\"\n"        /* 1 */
                          "rope:\n"                  /* 2 */
                          "  linear_density: 0.095\n" /* 3 */
                          "  axial_stiffness: 1.0e6\n" /* 4 */
                          "  length: 8.6\n"          /* 5 */
                          "car:\n"                   /* 6 */
                          "  mass: 70.5\n"           /* 7 */
                          "counterweight:\n"         /* 8 */
                          "  mass: 33\n"             /* 9 */
                          "sheave:\n"                /* 10 */
                          "  radius: 0.065\n"        /* 11 */
                          "  inertia: 0.3385\n";     /* 12 */

/* A minimal valid 2:1 file. */
static const char MIN21[] = "roping: \"2:1\"\n"                          /* 1 */
                            "rope: {linear_density: 0.095, axial_stiffness: 1.0e6, length: 23}\n"
                            "car:\n"                                     /* 3 */
                            "  mass: 94\n"                               /* 4 */
                            "  pulley: {radius: 0.08, inertia: 0.0029}\n" /* 5 */
                            "counterweight:\n"                           /* 6 */
                            "  mass: 94\n"                               /* 7 */
                            "  pulley: {radius: 0.08, inertia: 0.0029}\n" /* 8 */
                            "sheave:\n"                                  /* 9 */
                            "  radius: 0.08\n"                           /* 10 */
                            "  inertia: 0.3385\n"                        /* 11 */
                            "  height_above_anchors: 0.5\n";             /* 12 */

static char text_buf[16384];

/* base with the first occurrence of `from` replaced by `to`. */
static const char *edit(const char *base_in, const char *from, const char *to) {
  static char base[sizeof text_buf]; /* base_in may be text_buf itself */
  snprintf(base, sizeof base, "%s", base_in);
  const char *p = strstr(base, from);
  if (!p) fail_msg("'%s' not in the test text", from);
  size_t head = (size_t)(p - base);
  snprintf(text_buf, sizeof text_buf, "%.*s%s%s", (int)head, base, to, p + strlen(from));
  return text_buf;
}

/* base with extra text appended (new lines start at line 13). */
static const char *append(const char *base, const char *extra) {
  snprintf(text_buf, sizeof text_buf, "%s%s", base, extra);
  return text_buf;
}

static lv_status load(const char *yaml, lv_installation *in, lv_error *e) {
  return lv_installation_load_string(yaml, strlen(yaml), "t.yaml", in, e);
}

static void load_ok(const char *yaml, lv_installation *in) {
  lv_error e;
  lv_status st = load(yaml, in, &e);
  if (st != LV_OK) fail_msg("unexpected error: %s", e.message);
}

/* Asserts one input error at `line` for `key` whose message contains `text`. */
static void expect_error(const char *yaml, int line, const char *key, const char *text) {
  lv_installation in;
  lv_error e;
  lv_status st = load(yaml, &in, &e);
  if (st != LV_ERR_INPUT) fail_msg("expected LV_ERR_INPUT, got %d (%s)", (int)st, e.message);
  if (e.line != line) fail_msg("line %d expected, got %d: %s", line, e.line, e.message);
  if (strcmp(e.key, key) != 0) fail_msg("key '%s' expected, got '%s': %s", key, e.key, e.message);
  if (!strstr(e.message, text)) fail_msg("'%s' not in message: %s", text, e.message);
  if (strncmp(e.message, "t.yaml:", 7) != 0) fail_msg("message lacks the file: %s", e.message);
}

/* ---- files that load ---------------------------------------------------------------------- */

static void test_examples_load(void **state) {
  (void)state;
  const char *files[] = {"examples/lab-1to1.yaml",          "examples/lab-2to1.yaml",
                         "examples/passenger-1to1.yaml",    "examples/mrl-2to1.yaml",
                         "examples/highrise-1to1-comp.yaml", "examples/mr-1to1-diverter.yaml",
                         "examples/lab-1to1-as-built.yaml"};
  for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
    lv_installation in;
    lv_error e;
    lv_status st = lv_installation_load(test_source_path(files[i]), &in, &e);
    if (st != LV_OK) fail_msg("%s: %s", files[i], e.message);
    if (in.n_warnings) fail_msg("%s: unexpected warning %s", files[i], in.warnings[0]);
    assert_true(in.has_motor && in.has_control && in.has_travel);
    assert_true(in.n_ripple > 0);
    assert_true(in.name[0] != '\0');
  }
}

static void test_default_equals_lab_file(void **state) {
  (void)state;
  lv_installation d, f;
  lv_error e;
  lv_installation_default(&d);
  lv_status st = lv_installation_load(test_source_path("examples/lab-1to1.yaml"), &f, &e);
  if (st != LV_OK) fail_msg("%s", e.message);
  /* Exact equality: both hold the same decimal literals, parsed by the C compiler and by strtod
   * to the same nearest double; derived values are not involved since both constants are given. */
  assert_string_equal(d.name, f.name);
  assert_int_equal(d.roping, f.roping);
  assert_true(d.gravity == f.gravity);
  assert_true(d.rope.linear_density == f.rope.linear_density);
  assert_true(d.rope.axial_stiffness == f.rope.axial_stiffness);
  assert_true(d.rope.length == f.rope.length);
  assert_true(d.car.mass == f.car.mass);
  assert_int_equal(d.car.has_pulley, f.car.has_pulley);
  assert_true(d.counterweight.mass == f.counterweight.mass);
  assert_int_equal(d.counterweight.has_pulley, f.counterweight.has_pulley);
  assert_true(d.sheave.radius == f.sheave.radius);
  assert_true(d.sheave.inertia == f.sheave.inertia);
  assert_true(d.sheave.height_above_anchors == f.sheave.height_above_anchors);
  assert_false(d.has_diverting_pulley || f.has_diverting_pulley); /* the thesis's model */
  assert_false(d.has_compensation || f.has_compensation);
  assert_true(d.damping.diverting_pulley == 0 && f.damping.diverting_pulley == 0);
  assert_true(d.damping.compensation_pulley == 0 && f.damping.compensation_pulley == 0);
  assert_true(d.damping.modal_ratio == f.damping.modal_ratio);
  assert_true(d.damping.car_guides == f.damping.car_guides);
  assert_true(d.damping.counterweight_guides == f.damping.counterweight_guides);
  assert_true(d.damping.sheave == f.damping.sheave);
  assert_int_equal(d.damping.modal_modes, f.damping.modal_modes);
  assert_int_equal(d.has_motor, f.has_motor);
  assert_int_equal(d.motor.pole_pairs, f.motor.pole_pairs);
  assert_int_equal(d.motor.slots, f.motor.slots);
  assert_true(d.motor.resistance == f.motor.resistance);
  assert_true(d.motor.inductance_d == f.motor.inductance_d);
  assert_true(d.motor.inductance_q == f.motor.inductance_q);
  assert_true(d.motor.torque_constant == f.motor.torque_constant);
  assert_true(d.motor.flux_linkage_rms == f.motor.flux_linkage_rms);
  assert_int_equal(d.motor.torque_constant_given, f.motor.torque_constant_given);
  assert_int_equal(d.motor.flux_linkage_given, f.motor.flux_linkage_given);
  assert_true(d.motor.dc_link_voltage == f.motor.dc_link_voltage);
  assert_int_equal(d.has_control, f.has_control);
  assert_true(d.control.speed_bandwidth == f.control.speed_bandwidth);
  assert_true(d.control.current_bandwidth == f.control.current_bandwidth);
  assert_int_equal(d.control.speed_gains_given, f.control.speed_gains_given);
  assert_int_equal(d.control.current_gains_given, f.control.current_gains_given);
  assert_true(d.control.sample_rate == f.control.sample_rate);
  assert_int_equal(d.n_ripple, f.n_ripple);
  for (size_t i = 0; i < d.n_ripple; i++) {
    assert_true(d.ripple[i].order == f.ripple[i].order);
    assert_int_equal(d.ripple[i].reference, f.ripple[i].reference);
    assert_int_equal(d.ripple[i].proportional_to_iq, f.ripple[i].proportional_to_iq);
    assert_true(d.ripple[i].amplitude == f.ripple[i].amplitude);
    assert_true(d.ripple[i].per_ampere == f.ripple[i].per_ampere);
    assert_true(d.ripple[i].phase == f.ripple[i].phase);
  }
  assert_int_equal(d.has_travel, f.has_travel);
  assert_true(d.travel.from_car_rope == f.travel.from_car_rope);
  assert_true(d.travel.to_car_rope == f.travel.to_car_rope);
  assert_true(d.travel.speed == f.travel.speed);
  assert_true(d.travel.acceleration == f.travel.acceleration);
  assert_true(d.travel.jerk == f.travel.jerk);
  assert_true(d.travel.dwell == f.travel.dwell);
  assert_int_equal(d.n_warnings, 0);
  assert_int_equal(f.n_warnings, 0);
}

static void test_default_values(void **state) {
  (void)state;
  lv_installation d;
  lv_installation_default(&d);
  /* model-notes s. 2: equivalent sheave mass I/r^2 = 80.1 kg (printed to 3 digits). */
  assert_close(lv_installation_sheave_mass(&d), 80.1, 1e-3, 0);
  assert_close(lv_installation_hoist_sum(&d), 8.6, 1e-15, 0);
  /* Torque constant and flux agree within the 2 % threshold: 1.5 * 6 * sqrt(2) * 0.83. */
  double kt_flux = 1.5 * 6 * sqrt(2.0) * 0.83;
  assert_true(fabs(kt_flux - 10.44) / 10.44 < 0.02);
}

static void test_minimal_defaults(void **state) {
  (void)state;
  lv_installation in;
  load_ok(MIN, &in);
  assert_int_equal(in.roping, LV_ROPING_1TO1);
  assert_true(in.gravity == 9.81);
  assert_true(in.damping.modal_ratio == 0 && in.damping.car_guides == 0);
  assert_false(in.has_motor);
  assert_false(in.has_control);
  assert_false(in.has_travel);
  assert_int_equal(in.n_ripple, 0);
  assert_string_equal(in.name, "");
  assert_false(in.car.has_pulley);
}

/* The guide friction keys and the ride_limits block: loaded, validated (> 0, known keys, with
 * the file, line and key in the message), and written back by lv_installation_write_yaml. */
static void test_friction_and_ride_limits(void **state) {
  (void)state;
  lv_installation in;
  load_ok(append(MIN, "damping:\n  car_guide_friction: 300\n  counterweight_guide_friction: 200\n"
                      "ride_limits:\n  vibration_a95_pk_pk: 0.15\n  jerk_max: 2.0\n"),
          &in);
  assert_true(in.damping.car_guide_friction == 300.0);
  assert_true(in.damping.counterweight_guide_friction == 200.0);
  assert_true(in.ride_limits[lv_ride_limit_index("vibration_a95_pk_pk")] == 0.15);
  assert_true(in.ride_limits[lv_ride_limit_index("jerk_max")] == 2.0);
  assert_true(in.ride_limits[lv_ride_limit_index("travel_time")] == 0.0);
  char *text = NULL;
  size_t len = 0;
  lv_error e;
  assert_int_equal(lv_installation_write_yaml(&in, &text, &len, &e), LV_OK);
  lv_installation back;
  if (lv_installation_load_string(text, len, "back.yaml", &back, &e) != LV_OK)
    fail_msg("written file does not load: %s", e.message);
  free(text);
  assert_true(back.damping.car_guide_friction == 300.0);
  assert_true(back.ride_limits[1] == 0.15 && back.ride_limits[8] == 2.0);
  expect_error(append(MIN, "ride_limits:\n  vibration_a95_pk_pk: 0\n"), 14,
               "ride_limits.vibration_a95_pk_pk", "must be > 0");
  expect_error(append(MIN, "ride_limits:\n  a95: 0.1\n"), 14, "ride_limits.a95", "a95");
  expect_error(append(MIN, "damping:\n  car_guide_friction: -1\n"), 14,
               "damping.car_guide_friction", ">= 0");
  /* the short names of the vibration keys */
  assert_int_equal(lv_ride_limit_index("a95_pk_pk"), 1);
  assert_int_equal(lv_ride_limit_index("travel_max_pk_pk"), 2);
  assert_int_equal(lv_ride_limit_index("nonsense"), -1);
}

static void test_lab_2to1_geometry(void **state) {
  (void)state;
  lv_installation in;
  lv_error e;
  assert_int_equal(lv_installation_load(test_source_path("examples/lab-2to1.yaml"), &in, &e),
                   LV_OK);
  assert_int_equal(in.roping, LV_ROPING_2TO1);
  assert_true(in.car.has_pulley && in.counterweight.has_pulley);
  /* The thesis states l1 + l2 = 11 m for the 23 m rope with the sheave 0.5 m above the
   * anchors: (23 - 2 * 0.5) / 2. Exact in binary arithmetic. */
  assert_true(lv_installation_hoist_sum(&in) == 11.0);
  lv_position p;
  assert_int_equal(lv_position_from_car_rope(&in, 5.5, &p, &e), LV_OK);
  assert_true(p.car_rope == 5.5 && p.counterweight_rope == 5.5); /* "equal at 5.5 m" */
  /* Only the torque constant is given; the flux follows from K_t = 1.5 p sqrt(2) Psi_rms. */
  assert_false(in.motor.flux_linkage_given);
  assert_close(in.motor.flux_linkage_rms, 13.44 / (1.5 * 8 * sqrt(2.0)), 1e-14, 0);
  assert_int_equal(in.n_ripple, 2);
  assert_true(in.ripple[0].proportional_to_iq);
  assert_true(in.ripple[0].per_ampere == 0.0781);
  assert_false(in.ripple[1].proportional_to_iq);
}

static void test_minimal_2to1(void **state) {
  (void)state;
  lv_installation in;
  load_ok(MIN21, &in);
  assert_true(in.car.pulley.radius == 0.08 && in.counterweight.pulley.inertia == 0.0029);
  assert_true(in.sheave.height_above_anchors == 0.5);
}

/* ---- positions ---------------------------------------------------------------------------- */

static void test_positions(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  lv_position p;
  lv_error e;
  assert_int_equal(lv_position_from_car_rope(&in, 6.6, &p, &e), LV_OK);
  assert_close(p.counterweight_rope, 2.0, 1e-14, 0);
  assert_int_equal(lv_position_from_counterweight_rope(&in, 2.0, &p, &e), LV_OK);
  assert_close(p.car_rope, 6.6, 1e-14, 0);
  assert_true(p.counterweight_rope == 2.0);
  const double bad[] = {0.0, -1.0, 8.6, 9.0, NAN, INFINITY};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    assert_int_equal(lv_position_from_car_rope(&in, bad[i], &p, &e), LV_ERR_INPUT);
    assert_string_equal(e.key, "car_rope");
    assert_non_null(strstr(e.message, "open interval (0, 8.6) m"));
    assert_int_equal(lv_position_from_counterweight_rope(&in, bad[i], &p, &e), LV_ERR_INPUT);
    assert_string_equal(e.key, "counterweight_rope");
  }
  assert_string_equal(lv_installation_roping_str(LV_ROPING_2TO1), "2:1");
  assert_string_equal(lv_installation_ripple_reference_str(LV_RIPPLE_MECHANICAL), "mechanical");
}

static void test_edit_distance(void **state) {
  (void)state;
  /* Textbook values of the Levenshtein distance. */
  assert_int_equal(lv_yr_edit_distance("kitten", "sitting"), 3);
  assert_int_equal(lv_yr_edit_distance("lenght", "length"), 2);
  assert_int_equal(lv_yr_edit_distance("", "abc"), 3);
  assert_int_equal(lv_yr_edit_distance("same", "same"), 0);
}

/* ---- structural errors -------------------------------------------------------------------- */

static void test_missing_required(void **state) {
  (void)state;
  /* Reported at the line of the key owning the map ("rope:"), the top level at its first line. */
  expect_error(edit(MIN, "  length: 8.6\n", ""), 2, "rope.length", "missing required key");
  expect_error(edit(MIN, "  mass: 70.5\n", "  {}\n"), 6, "car.mass", "missing required key");
  expect_error(edit(MIN, "car:\n  mass: 70.5\n", ""), 1, "car", "missing required key");
  expect_error(edit(MIN, "roping: \"1:1\"\n", ""), 1, "roping", "\"1:1\" or \"2:1\"");
  expect_error(edit(MIN, "  inertia: 0.3385\n", ""), 10, "sheave.inertia", "> 0 kg m^2");
  expect_error(edit(MIN, "  axial_stiffness: 1.0e6\n", ""), 2, "rope.axial_stiffness", "> 0 N");
}

static void test_unknown_key_suggestion(void **state) {
  (void)state;
  expect_error(edit(MIN, "  length: 8.6", "  lenght: 8.6"), 5, "rope.lenght",
               "did you mean 'length'?");
  expect_error(edit(MIN, "  linear_density:", "  linear_densty:"), 3, "rope.linear_densty",
               "did you mean 'linear_density'?");
  expect_error(append(MIN, "motr:\n  pole_pairs: 6\n"), 13, "motr", "did you mean 'motor'?");
  expect_error(append(MIN, "damping:\n  modal_ration: 0.03\n"), 14, "damping.modal_ration",
               "did you mean 'modal_ratio'?");
  /* Nothing close: the valid names are listed instead. */
  expect_error(append(MIN, "colour: red\n"), 13, "colour", "valid keys here: name, roping");
}

static void test_duplicate_key(void **state) {
  (void)state;
  expect_error(edit(MIN, "  mass: 70.5\n", "  mass: 70.5\n  mass: 80\n"), 8, "car.mass",
               "duplicate key 'mass' (first given on line 7)");
}

static void test_wrong_types(void **state) {
  (void)state;
  expect_error(edit(MIN, "mass: 70.5", "mass: {value: 70.5}"), 7, "car.mass",
               "expected a number, got a map");
  expect_error(edit(MIN, "mass: 70.5", "mass: heavy"), 7, "car.mass",
               "expected a number, got the string 'heavy'");
  expect_error(edit(MIN, "mass: 70.5", "mass: \"70.5\""), 7, "car.mass", "quoted string");
  expect_error(edit(MIN, "mass: 70.5", "mass: [70.5]"), 7, "car.mass",
               "expected a number, got a list");
  expect_error(edit(MIN, "mass: 70.5", "mass: true"), 7, "car.mass",
               "expected a number, got a boolean");
  expect_error(edit(MIN, "mass: 70.5", "mass: yes"), 7, "car.mass", "a boolean");
  expect_error(edit(MIN, "mass: 70.5", "mass:"), 7, "car.mass", "got an empty value");
  expect_error(edit(MIN, "mass: 70.5", "mass: 70,5"), 7, "car.mass", "the string '70,5'");
  expect_error(edit(MIN, "mass: 70.5", "mass: 0x46"), 7, "car.mass", "the string '0x46'");
  /* A list where a map is expected. */
  expect_error(edit(MIN, "car:\n  mass: 70.5\n", "car: [70.5]\n"), 6, "car",
               "expected a map of keys, got a list");
  expect_error(edit(MIN, "car:\n  mass: 70.5\n", "car: 70.5\n"), 6, "car",
               "expected a map of keys, got a number");
  expect_error(edit(MIN, "roping: \"1:1\"", "roping: [1, 1]"), 1, "roping", "got a list");
  expect_error(append(MIN, "name: {a: 1}\n"), 13, "name", "expected a text");
}

static void test_nonfinite(void **state) {
  (void)state;
  expect_error(edit(MIN, "mass: 70.5", "mass: .nan"), 7, "car.mass", "finite");
  expect_error(edit(MIN, "mass: 70.5", "mass: .inf"), 7, "car.mass", "finite");
  expect_error(edit(MIN, "mass: 70.5", "mass: -.Inf"), 7, "car.mass", "finite");
  expect_error(edit(MIN, "length: 8.6", "length: 1e999"), 5, "rope.length", "overflows");
}

static void test_roping_values(void **state) {
  (void)state;
  expect_error(edit(MIN, "roping: \"1:1\"", "roping: \"3:1\""), 1, "roping",
               "must be \"1:1\" or \"2:1\", got '3:1'");
  expect_error(edit(MIN, "roping: \"1:1\"", "roping: 2"), 1, "roping", "got '2'");
  /* Unquoted 1:1 is the same text to libyaml (no YAML 1.1 sexagesimal number). */
  lv_installation in;
  load_ok(edit(MIN, "roping: \"1:1\"", "roping: 1:1"), &in);
  assert_int_equal(in.roping, LV_ROPING_1TO1);
}

/* ---- physical ranges ---------------------------------------------------------------------- */

static void test_nonphysical_values(void **state) {
  (void)state;
  expect_error(edit(MIN, "mass: 70.5", "mass: -70.5"), 7, "car.mass", "must be > 0 kg, got -70.5");
  expect_error(edit(MIN, "mass: 33", "mass: 0"), 9, "counterweight.mass", "must be > 0 kg");
  expect_error(edit(MIN, "length: 8.6", "length: 0"), 5, "rope.length", "must be > 0 m");
  expect_error(edit(MIN, "axial_stiffness: 1.0e6", "axial_stiffness: -1"), 4,
               "rope.axial_stiffness", "must be > 0 N");
  expect_error(edit(MIN, "linear_density: 0.095", "linear_density: 0"), 3,
               "rope.linear_density", "must be > 0 kg/m");
  expect_error(edit(MIN, "radius: 0.065", "radius: 0"), 11, "sheave.radius", "must be > 0 m");
  expect_error(edit(MIN, "inertia: 0.3385", "inertia: -0.1"), 12, "sheave.inertia",
               "must be > 0 kg m^2");
}

static void test_damping_ranges(void **state) {
  (void)state;
  expect_error(append(MIN, "damping:\n  car_guides: -1\n"), 14, "damping.car_guides",
               "must be >= 0 kg/s");
  expect_error(append(MIN, "damping:\n  modal_ratio: 1.0\n"), 14, "damping.modal_ratio",
               "must be in [0, 1)");
  expect_error(append(MIN, "damping:\n  modal_ratio: -0.01\n"), 14, "damping.modal_ratio",
               "[0, 1)");
  /* damping.modal_modes: a whole number >= 1, default 4 (also without a damping block) */
  expect_error(append(MIN, "damping:\n  modal_modes: 0\n"), 14, "damping.modal_modes",
               "must be a whole number in [1, 10000], got 0");
  expect_error(append(MIN, "damping:\n  modal_modes: 2.5\n"), 14, "damping.modal_modes",
               "whole number");
  expect_error(append(MIN, "damping:\n  modal_modes: many\n"), 14, "damping.modal_modes",
               "");
  lv_installation in;
  load_ok(append(MIN, "damping:\n  modal_ratio: 0\n  sheave: 3\n"), &in);
  assert_true(in.damping.sheave == 3 && in.damping.counterweight_guides == 0);
  assert_int_equal(in.damping.modal_modes, LV_DAMPING_MODAL_MODES_DEFAULT);
  load_ok(MIN, &in);
  assert_int_equal(in.damping.modal_modes, LV_DAMPING_MODAL_MODES_DEFAULT);
  load_ok(append(MIN, "damping:\n  modal_modes: 2\n"), &in);
  assert_int_equal(in.damping.modal_modes, 2);
}

static void test_gravity_range(void **state) {
  (void)state;
  expect_error(append(MIN, "gravity: 0\n"), 13, "gravity", "must be in (0, 100] m/s^2");
  expect_error(append(MIN, "gravity: 100.5\n"), 13, "gravity", "(0, 100]");
  lv_installation in;
  load_ok(append(MIN, "gravity: 1.62\n"), &in);
  assert_true(in.gravity == 1.62);
}

static const char MOTOR[] = "motor:\n"                  /* 13 */
                            "  pole_pairs: 6\n"         /* 14 */
                            "  slots: 72\n"             /* 15 */
                            "  resistance: 0.33\n"      /* 16 */
                            "  inductance_d: 8.5e-3\n"  /* 17 */
                            "  inductance_q: 11.7e-3\n" /* 18 */
                            "  torque_constant: 10.44\n"; /* 19 */

static const char *with_motor(const char *from, const char *to) {
  static char buf[8192];
  snprintf(buf, sizeof buf, "%s%s", MIN, MOTOR);
  return edit(buf, from, to);
}

static void test_motor_ranges(void **state) {
  (void)state;
  expect_error(with_motor("pole_pairs: 6", "pole_pairs: 2.5"), 14, "motor.pole_pairs",
               "whole number in [1, 1000]");
  expect_error(with_motor("pole_pairs: 6", "pole_pairs: 0"), 14, "motor.pole_pairs", "[1, 1000]");
  expect_error(with_motor("slots: 72", "slots: -1"), 15, "motor.slots", "[0, 100000]");
  expect_error(with_motor("resistance: 0.33", "resistance: 0"), 16, "motor.resistance",
               "must be > 0 ohm");
  expect_error(with_motor("inductance_d: 8.5e-3", "inductance_d: -8.5e-3"), 17,
               "motor.inductance_d", "must be > 0 H");
  expect_error(with_motor("inductance_q: 11.7e-3", "inductance_q: 0"), 18, "motor.inductance_q",
               "> 0 H");
  expect_error(with_motor("  pole_pairs: 6\n", ""), 13, "motor.pole_pairs", "missing");
  expect_error(with_motor("  torque_constant: 10.44\n", ""), 13, "motor.torque_constant",
               "torque_constant in N m/A or flux_linkage_rms in Wb");
  expect_error(with_motor("torque_constant: 10.44", "torque_constant: 10.44\n  dc_link_voltage: -5"),
               20, "motor.dc_link_voltage", ">= 0 V");
}

static void test_torque_constant_rule(void **state) {
  (void)state;
  lv_installation in;
  /* Only the flux: K_t = 1.5 p sqrt(2) Psi_rms. */
  load_ok(with_motor("torque_constant: 10.44", "flux_linkage_rms: 0.83"), &in);
  assert_false(in.motor.torque_constant_given);
  assert_close(in.motor.torque_constant, 1.5 * 6 * sqrt(2.0) * 0.83, 1e-14, 0);
  assert_int_equal(in.n_warnings, 0);
  /* Both, within 2 %: no warning. */
  load_ok(with_motor("torque_constant: 10.44", "torque_constant: 10.44\n  flux_linkage_rms: 0.83"),
          &in);
  assert_int_equal(in.n_warnings, 0);
  /* Both, the 2:1 rig's Table 7.2 values (9.5 vs 13.44): warning, torque constant kept. */
  load_ok(with_motor("pole_pairs: 6", "pole_pairs: 8"), &in);
  load_ok(edit(with_motor("pole_pairs: 6", "pole_pairs: 8"), "torque_constant: 10.44",
               "torque_constant: 13.44\n  flux_linkage_rms: 0.56"),
          &in);
  assert_int_equal(in.n_warnings, 1);
  assert_true(in.motor.torque_constant == 13.44);
  assert_true(in.motor.flux_linkage_rms == 0.56);
  assert_non_null(strstr(in.warnings[0], "motor.torque_constant"));
  assert_non_null(strstr(in.warnings[0], "torque_constant is used"));
  assert_non_null(strstr(in.warnings[0], "t.yaml:19"));
}

static const char CONTROL[] = "control:\n"                  /* 20 */
                              "  speed_bandwidth: 5\n"      /* 21 */
                              "  current_bandwidth: 500\n"  /* 22 */
                              "  sample_rate: 0\n";         /* 23 */

static const char *with_control(const char *from, const char *to) {
  static char buf[8192];
  snprintf(buf, sizeof buf, "%s%s%s", MIN, MOTOR, CONTROL);
  return edit(buf, from, to);
}

static void test_control_rules(void **state) {
  (void)state;
  lv_installation in;
  load_ok(with_control("sample_rate: 0", "sample_rate: 0"), &in);
  assert_true(in.has_control && !in.control.speed_gains_given);
  expect_error(with_control("current_bandwidth: 500", "current_bandwidth: 5"), 22,
               "control.current_bandwidth", "must exceed control.speed_bandwidth (5 Hz)");
  expect_error(with_control("speed_bandwidth: 5", "speed_bandwidth: 0"), 21,
               "control.speed_bandwidth", "must be > 0 Hz");
  expect_error(with_control("sample_rate: 0", "sample_rate: -1"), 23, "control.sample_rate",
               ">= 0 Hz");
  expect_error(with_control("sample_rate: 0", "sample_rate: 900"), 23, "control.sample_rate",
               "> 2 * current_bandwidth = 1000 Hz");
  /* Sampled but slower than 10x the loop: allowed with a warning. */
  load_ok(with_control("sample_rate: 0", "sample_rate: 2000"), &in);
  assert_int_equal(in.n_warnings, 1);
  assert_non_null(strstr(in.warnings[0], "control.sample_rate"));
  /* Explicit gains. */
  load_ok(with_control("  speed_bandwidth: 5\n", "  speed_kp: 200\n  speed_ki: 4000\n"), &in);
  assert_true(in.control.speed_gains_given && in.control.speed_kp == 200);
  expect_error(with_control("  speed_bandwidth: 5\n", "  speed_kp: 200\n"), 20,
               "control.speed_ki", "missing required key");
  expect_error(with_control("  speed_bandwidth: 5\n", ""), 20, "control.speed_bandwidth",
               "or both speed_kp and speed_ki");
  expect_error(with_control("  current_bandwidth: 500\n", ""), 20, "control.current_bandwidth",
               "missing");
  /* Gains and a bandwidth for the same loop: gains used, warning. */
  load_ok(with_control("  speed_bandwidth: 5\n", "  speed_bandwidth: 5\n  speed_kp: 200\n  speed_ki: 0\n"),
          &in);
  assert_int_equal(in.n_warnings, 1);
  assert_non_null(strstr(in.warnings[0], "control.speed_bandwidth: ignored"));
  /* Current loop only 4x faster than the speed loop: allowed, warning. */
  load_ok(with_control("current_bandwidth: 500", "current_bandwidth: 20"), &in);
  assert_int_equal(in.n_warnings, 1);
  assert_non_null(strstr(in.warnings[0], "t.yaml:22: control.current_bandwidth"));
  /* Control needs a motor. */
  expect_error(append(MIN, CONTROL), 13, "control", "needs a motor block");
}

/* ---- ripple ------------------------------------------------------------------------------- */

static const char RIPPLE[] = "ripple:\n"                                                /* 13 */
                             "  - {order: 6, reference: electrical, per_ampere: 0.1354}\n" /* 14 */
                             "  - {order: 12, reference: electrical, amplitude: 1.25}\n" /* 15 */
                             "  - {order: 1, reference: mechanical, amplitude: 2.0, phase: 0.5}\n";

static const char *with_ripple(const char *from, const char *to) {
  static char buf[8192];
  snprintf(buf, sizeof buf, "%s%s", MIN, RIPPLE);
  return edit(buf, from, to);
}

static void test_ripple_ok(void **state) {
  (void)state;
  lv_installation in;
  load_ok(with_ripple("phase: 0.5", "phase: 0.5"), &in);
  assert_int_equal(in.n_ripple, 3);
  assert_true(in.ripple[0].proportional_to_iq && in.ripple[0].per_ampere == 0.1354);
  assert_true(in.ripple[0].phase == 0); /* default */
  assert_true(!in.ripple[1].proportional_to_iq && in.ripple[1].amplitude == 1.25);
  assert_int_equal(in.ripple[2].reference, LV_RIPPLE_MECHANICAL);
  assert_true(in.ripple[2].phase == 0.5);
  load_ok(append(MIN, "ripple: []\n"), &in);
  assert_int_equal(in.n_ripple, 0);
}

static void test_ripple_errors(void **state) {
  (void)state;
  expect_error(with_ripple("order: 1,", "order: 0,"), 16, "ripple[2].order", "must be > 0");
  expect_error(with_ripple("reference: mechanical", "reference: magnetic"), 16,
               "ripple[2].reference", "electrical or mechanical, got 'magnetic'");
  expect_error(with_ripple("per_ampere: 0.1354}", "per_ampere: 0.1354, amplitude: 1}"), 14,
               "ripple[0].per_ampere", "exactly one of amplitude");
  expect_error(with_ripple(", amplitude: 1.25}", "}"), 15, "ripple[1].amplitude",
               "amplitude in N m, or per_ampere in N m/A");
  expect_error(with_ripple("amplitude: 1.25", "amplitude: -1.25"), 15, "ripple[1].amplitude",
               ">= 0 N m");
  expect_error(with_ripple("amplitude: 1.25}", "amplitude: 1.25, harmonic: 3}"), 15,
               "ripple[1].harmonic", "unknown key");
  expect_error(with_ripple("  - {order: 12, reference: electrical, amplitude: 1.25}\n",
                           "  - [12, electrical]\n"),
               15, "ripple[1]", "expected a map of keys, got a list");
  expect_error(with_ripple("{order: 6, reference: electrical, per_ampere: 0.1354}",
                           "{order: 6, reference: electrical, per_ampere: .nan}"),
               14, "ripple[0].per_ampere", "finite");
  expect_error(with_ripple("phase: 0.5", "phase: half"), 16, "ripple[2].phase",
               "expected a number");
  expect_error(append(MIN, "ripple: {order: 6}\n"), 13, "ripple", "expected a list");
  expect_error(with_ripple("reference: electrical, amplitude", "amplitude"), 15,
               "ripple[1].reference", "missing required key");
}

static void test_ripple_too_many(void **state) {
  (void)state;
  char buf[16384];
  size_t n = (size_t)snprintf(buf, sizeof buf, "%sripple:\n", MIN);
  for (int i = 0; i <= LV_RIPPLE_MAX; i++)
    n += (size_t)snprintf(buf + n, sizeof buf - n, "  - {order: %d, reference: electrical, "
                                                   "amplitude: 0.1}\n", i + 1);
  char key[32];
  snprintf(key, sizeof key, "ripple[%d]", LV_RIPPLE_MAX);
  expect_error(buf, 14 + LV_RIPPLE_MAX, key, "at most 64 ripple terms");
}

/* ---- travel ------------------------------------------------------------------------------- */

static const char TRAVEL[] = "travel:\n"                 /* 13 */
                             "  from_car_rope: 6.6\n"    /* 14 */
                             "  to_car_rope: 2.1\n"      /* 15 */
                             "  speed: 0.4\n"            /* 16 */
                             "  acceleration: 0.5\n"     /* 17 */
                             "  jerk: 1.0\n";            /* 18 */

static const char *with_travel(const char *base, const char *from, const char *to) {
  static char buf[8192];
  snprintf(buf, sizeof buf, "%s%s", base, TRAVEL);
  return edit(buf, from, to);
}

static void test_travel_rules(void **state) {
  (void)state;
  lv_installation in;
  load_ok(with_travel(MIN, "jerk: 1.0", "jerk: 1.0"), &in);
  assert_true(in.has_travel && in.travel.dwell == LV_TRAVEL_DWELL_DEFAULT);
  expect_error(with_travel(MIN, "from_car_rope: 6.6", "from_car_rope: 8.6"), 14,
               "travel.from_car_rope", "open interval (0, 8.6) m");
  expect_error(with_travel(MIN, "to_car_rope: 2.1", "to_car_rope: 0"), 15, "travel.to_car_rope",
               "must lie inside the rope");
  expect_error(with_travel(MIN, "to_car_rope: 2.1", "to_car_rope: 6.6"), 15, "travel.to_car_rope",
               "must differ from travel.from_car_rope");
  expect_error(with_travel(MIN, "speed: 0.4", "speed: 0"), 16, "travel.speed", "> 0 m/s");
  expect_error(with_travel(MIN, "acceleration: 0.5", "acceleration: -1"), 17,
               "travel.acceleration", "> 0 m/s^2");
  expect_error(with_travel(MIN, "jerk: 1.0", "jerk: 0"), 18, "travel.jerk", "> 0 m/s^3");
  expect_error(with_travel(MIN, "jerk: 1.0", "jerk: 1.0\n  dwell: -0.5"), 19, "travel.dwell",
               ">= 0 s");
  expect_error(with_travel(MIN, "  jerk: 1.0\n", ""), 13, "travel.jerk", "missing");
  /* 2:1: positions are l1 in (0, 11) m, not in (0, 23) m. */
  load_ok(with_travel(MIN21, "from_car_rope: 6.6", "from_car_rope: 8.5"), &in);
  expect_error(with_travel(MIN21, "from_car_rope: 6.6", "from_car_rope: 12"), 14,
               "travel.from_car_rope", "(0, 11) m (2:1");
}

/* ---- roping-specific keys ----------------------------------------------------------------- */

/* ---- diverting pulley and compensation ------------------------------------------------- */

/* A diverter block after MIN (lines 13-16). */
static const char DIV[] = "diverting_pulley:\n"   /* 13 */
                          "  radius: 0.065\n"      /* 14 */
                          "  inertia: 0.0066\n"    /* 15 */
                          "  span: 0.4\n";         /* 16 */

/* A compensation block after MIN (lines 13-20). */
static const char COMP[] = "compensation:\n"           /* 13 */
                           "  linear_density: 0.095\n" /* 14 */
                           "  axial_stiffness: 1.0e6\n" /* 15 */
                           "  length: 8.0\n"            /* 16 */
                           "  pulley:\n"                /* 17 */
                           "    mass: 20\n"             /* 18 */
                           "    radius: 0.065\n"        /* 19 */
                           "    inertia: 0.02\n";       /* 20 */

static const char *min_with(const char *block, const char *extra) {
  static char buf[4096];
  snprintf(buf, sizeof buf, "%s%s%s", MIN, block, extra ? extra : "");
  return buf;
}

static void test_diverting_pulley(void **state) {
  (void)state;
  lv_installation in;
  load_ok(min_with(DIV, NULL), &in);
  assert_true(in.has_diverting_pulley && !in.has_compensation);
  assert_true(in.diverting_pulley.radius == 0.065 && in.diverting_pulley.inertia == 0.0066);
  assert_true(in.diverting_pulley.span == 0.4);
  /* the span is of neither hoist length: 8.6 - 0.4 */
  assert_close(lv_installation_hoist_sum(&in), 8.2, 1e-15, 0);
  lv_position p;
  lv_error e;
  assert_int_equal(lv_position_from_car_rope(&in, 3.0, &p, &e), LV_OK);
  assert_close(p.counterweight_rope, 5.2, 1e-14, 0);
  assert_int_equal(lv_position_from_car_rope(&in, 8.3, &p, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "(0, 8.2) m (1:1: car_rope + counterweight_rope = "
                                    "rope.length - diverting_pulley.span)"));
  load_ok(min_with(DIV, "damping: {diverting_pulley: 5}\n"), &in);
  assert_true(in.damping.diverting_pulley == 5.0);
  assert_true(in.damping.compensation_pulley == 0.0);
  /* refused with 2:1, and every key checked */
  static char buf[4096];
  snprintf(buf, sizeof buf, "%s%s", MIN21, DIV);
  expect_error(buf, 13, "diverting_pulley", "applies to 1:1 roping only");
  expect_error(edit(min_with(DIV, NULL), "  span: 0.4\n", ""), 13, "diverting_pulley.span",
               "missing required key");
  expect_error(edit(min_with(DIV, NULL), "  radius: 0.065\n  inertia: 0.0066",
                    "  inertia: 0.0066"), 13,
               "diverting_pulley.radius", "missing required key");
  expect_error(edit(min_with(DIV, NULL), "span: 0.4", "spam: 0.4"), 16, "diverting_pulley.spam",
               "did you mean 'span'?");
  expect_error(edit(min_with(DIV, NULL), "radius: 0.065\n  inertia: 0.0066",
                    "radius: 0\n  inertia: 0.0066"), 14,
               "diverting_pulley.radius", "must be > 0 m, got 0");
  expect_error(edit(min_with(DIV, NULL), "inertia: 0.0066", "inertia: -1"), 15,
               "diverting_pulley.inertia", "must be > 0 kg m^2");
  expect_error(edit(min_with(DIV, NULL), "span: 0.4", "span: .nan"), 16, "diverting_pulley.span",
               "finite");
  expect_error(edit(min_with(DIV, NULL), "span: 0.4", "span: [0.4]"), 16,
               "diverting_pulley.span", "got a list");
  expect_error(edit(min_with(DIV, NULL), "span: 0.4", "span: 8.6"), 16, "diverting_pulley.span",
               "must be < rope.length = 8.6 m");
  expect_error(append(MIN, "diverting_pulley: 0.4\n"), 13, "diverting_pulley",
               "expected a map of keys, got a number");
  expect_error(append(MIN, "damping: {diverting_pulley: 5}\n"), 13, "damping.diverting_pulley",
               "applies only with a diverting_pulley block");
  expect_error(min_with(DIV, "damping: {diverting_pulley: -5}\n"), 17, "damping.diverting_pulley",
               ">= 0");
}

static void test_compensation(void **state) {
  (void)state;
  lv_installation in;
  load_ok(min_with(COMP, NULL), &in);
  assert_true(in.has_compensation && !in.has_diverting_pulley);
  assert_true(in.compensation.linear_density == 0.095 && in.compensation.axial_stiffness == 1e6);
  assert_true(in.compensation.length == 8.0 && in.compensation.pulley.mass == 20);
  assert_true(in.compensation.pulley.radius == 0.065 && in.compensation.pulley.inertia == 0.02);
  assert_true(in.damping.compensation_pulley == 0.0);
  assert_close(lv_installation_hoist_sum(&in), 8.6, 1e-15, 0); /* unchanged */
  double lo, hi;
  lv_installation_position_range(&in, &lo, &hi);
  assert_close(lo, 0.3, 1e-14, 0);
  assert_close(hi, 8.3, 1e-14, 0);
  /* spans (Lc +- (l_w - l_c)) / 2 */
  lv_position p = {2.0, 6.6};
  double a, b;
  lv_installation_compensation_spans(&in, &p, &a, &b);
  assert_close(a, 6.3, 1e-15, 0);
  assert_close(b, 1.7, 1e-15, 0);
  load_ok(min_with(COMP, "damping: {compensation_pulley: 1000}\n"), &in);
  assert_true(in.damping.compensation_pulley == 1000.0);
  /* with 2:1 and with the diverter */
  static char buf[4096];
  snprintf(buf, sizeof buf, "%s%s", MIN21, COMP);
  load_ok(buf, &in);
  assert_true(in.has_compensation && in.roping == LV_ROPING_2TO1);
  snprintf(buf, sizeof buf, "%s%s%s", MIN, DIV, COMP);
  load_ok(buf, &in);
  assert_true(in.has_compensation && in.has_diverting_pulley);
  /* each key */
  expect_error(edit(min_with(COMP, NULL), "  pulley:\n    mass: 20\n    radius: 0.065\n    "
                                         "inertia: 0.02\n", ""),
               13, "compensation.pulley", "missing required key");
  expect_error(edit(min_with(COMP, NULL), "  length: 8.0\n", ""), 13, "compensation.length",
               "missing required key");
  expect_error(edit(min_with(COMP, NULL), "    mass: 20\n", ""), 17, "compensation.pulley.mass",
               "missing required key");
  expect_error(edit(min_with(COMP, NULL), "    mass: 20", "    mass: 0"), 18,
               "compensation.pulley.mass", "must be > 0 kg, got 0");
  expect_error(edit(min_with(COMP, NULL), "    radius: 0.065", "    radious: 0.065"), 19,
               "compensation.pulley.radious", "did you mean 'radius'?");
  expect_error(edit(min_with(COMP, NULL), "    inertia: 0.02", "    inertia: -0.02"), 20,
               "compensation.pulley.inertia", "must be > 0 kg m^2");
  expect_error(edit(min_with(COMP, NULL), "  length: 8.0", "  length: long"), 16,
               "compensation.length", "the string 'long'");
  expect_error(edit(min_with(COMP, NULL), "1.0e6\n  length: 8.0", ".inf\n  length: 8.0"), 15, "compensation.axial_stiffness", "finite");
  expect_error(edit(min_with(COMP, NULL), "0.095\n  axial_stiffness: 1.0e6\n  length: 8.0",
                    "-1\n  axial_stiffness: 1.0e6\n  length: 8.0"), 14,
               "compensation.linear_density", "must be > 0 kg/m");
  expect_error(edit(min_with(COMP, NULL), "  length: 8.0", "  length: 8.0\n  mass: 3"), 17,
               "compensation.mass", "unknown key");
  expect_error(edit(min_with(COMP, NULL), "  pulley:\n    mass: 20\n    radius: 0.065\n    "
                                         "inertia: 0.02\n", "  pulley: [20]\n"),
               17, "compensation.pulley", "got a list");
  /* the travel must keep both compensation spans > 0: car_rope in (0.3, 8.3) m */
  expect_error(min_with(COMP, "travel: {from_car_rope: 8.4, to_car_rope: 2, speed: 0.4, "
                              "acceleration: 0.5, jerk: 1}\n"),
               21, "travel.from_car_rope", "open interval (0.3, 8.3) m");
  expect_error(min_with(COMP, "travel:\n  from_car_rope: 6\n  to_car_rope: 0.2\n  speed: 0.4\n"
                              "  acceleration: 0.5\n  jerk: 1\n"),
               23, "travel.to_car_rope", "compensation.length = 8 m");
  load_ok(min_with(COMP, "travel: {from_car_rope: 8.2, to_car_rope: 0.4, speed: 0.4, "
                         "acceleration: 0.5, jerk: 1}\n"),
          &in);
  /* the damper key */
  expect_error(append(MIN, "damping: {compensation_pulley: 5}\n"), 13,
               "damping.compensation_pulley", "applies only with a compensation block");
  expect_error(min_with(COMP, "damping: {compensation_pulley: -1}\n"), 21,
               "damping.compensation_pulley", ">= 0");
  expect_error(min_with(COMP, "damping: {compensation_pulley: .nan}\n"), 21,
               "damping.compensation_pulley", "finite");
}

static void test_roping_specific_keys(void **state) {
  (void)state;
  expect_error(edit(MIN, "  mass: 70.5\n", "  mass: 70.5\n  pulley: {radius: 0.08, inertia: 0.0029}\n"),
               8, "car.pulley", "applies to 2:1 roping only");
  expect_error(edit(MIN, "  inertia: 0.3385\n", "  inertia: 0.3385\n  height_above_anchors: 0.5\n"),
               13, "sheave.height_above_anchors", "applies to 2:1 roping only");
  expect_error(edit(MIN21, "  pulley: {radius: 0.08, inertia: 0.0029}\n", ""), 3, "car.pulley",
               "missing required key for 2:1 roping");
  expect_error(edit(MIN21, "  height_above_anchors: 0.5\n", ""), 9,
               "sheave.height_above_anchors", "missing required key");
  expect_error(edit(MIN21, "height_above_anchors: 0.5", "height_above_anchors: 11.5"), 12,
               "sheave.height_above_anchors", "must be < rope.length / 2 = 11.5 m");
  expect_error(edit(MIN21, "height_above_anchors: 0.5", "height_above_anchors: -0.5"), 12,
               "sheave.height_above_anchors", ">= 0 m");
  expect_error(edit(MIN21, "{radius: 0.08, inertia: 0.0029}\ncounterweight",
                    "{radius: 0, inertia: 0.0029}\ncounterweight"),
               5, "car.pulley.radius", "must be > 0 m");
  expect_error(edit(MIN21, "  mass: 94\n  pulley: {radius: 0.08, inertia: 0.0029}\nsheave",
                    "  mass: 94\n  pulley: {radius: 0.08, inertai: 0.0029}\nsheave"),
               8, "counterweight.pulley.inertai", "did you mean 'inertia'?");
}

/* ---- document-level errors ---------------------------------------------------------------- */

static void test_document_errors(void **state) {
  (void)state;
  expect_error("", 0, "", "the file is empty");
  expect_error("# only a comment\n\n", 0, "", "the file is empty");
  expect_error("- 1\n- 2\n", 1, "", "the top level must be a map");
  expect_error("just text\n", 1, "", "the top level must be a map");
  /* Malformed YAML: the parser's problem and line. */
  expect_error(edit(MIN, "  length: 8.6\n", "  length: [8.6\n"), 6, "", "YAML syntax error");
  expect_error(edit(MIN, "  mass: 33\n", "  mass: 33\n   bad: indent\n"), 10, "",
               "YAML syntax error");
  expect_error(append(MIN, "---\nroping: \"2:1\"\n"), 14, "", "a second YAML document");
  expect_error("roping: \"1:1\"\n\xff\xfe\n", 2, "", "not valid YAML text");
}

static void test_file_errors(void **state) {
  (void)state;
  lv_installation in;
  lv_error e;
  const char *path = test_scratch_path("does-not-exist.yaml");
  remove(path);
  assert_int_equal(lv_installation_load(path, &in, &e), LV_ERR_IO);
  assert_non_null(strstr(e.message, path));
  /* A file read from disk reports its own name. */
  const char *bad = test_scratch_path("model-bad.yaml");
  FILE *fp = fopen(bad, "w");
  assert_non_null(fp);
  fputs(edit(MIN, "length: 8.6", "lenght: 8.6"), fp);
  fclose(fp);
  assert_int_equal(lv_installation_load(bad, &in, &e), LV_ERR_INPUT);
  char expect[4200];
  snprintf(expect, sizeof expect, "%s:5: rope.lenght: unknown key", bad);
  if (!strstr(e.message, expect)) fail_msg("got %s", e.message);
  /* A directory is not a file. */
  assert_int_equal(lv_installation_load(LIFTVIB_TEST_SCRATCH, &in, &e), LV_ERR_IO);
}

static void test_unchanged_on_failure(void **state) {
  (void)state;
  lv_installation in, copy;
  lv_installation_default(&in);
  copy = in;
  lv_error e;
  assert_int_equal(load(edit(MIN, "mass: 33", "mass: -1"), &in, &e), LV_ERR_INPUT);
  assert_memory_equal(&in, &copy, sizeof in);
  /* NULL error report is allowed. */
  assert_int_equal(load(edit(MIN, "mass: 33", "mass: -1"), &in, NULL), LV_ERR_INPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_examples_load),
      cmocka_unit_test(test_default_equals_lab_file),
      cmocka_unit_test(test_default_values),
      cmocka_unit_test(test_minimal_defaults),
      cmocka_unit_test(test_lab_2to1_geometry),
      cmocka_unit_test(test_minimal_2to1),
      cmocka_unit_test(test_positions),
      cmocka_unit_test(test_edit_distance),
      cmocka_unit_test(test_missing_required),
      cmocka_unit_test(test_unknown_key_suggestion),
      cmocka_unit_test(test_duplicate_key),
      cmocka_unit_test(test_wrong_types),
      cmocka_unit_test(test_nonfinite),
      cmocka_unit_test(test_roping_values),
      cmocka_unit_test(test_nonphysical_values),
      cmocka_unit_test(test_damping_ranges),
      cmocka_unit_test(test_gravity_range),
      cmocka_unit_test(test_motor_ranges),
      cmocka_unit_test(test_torque_constant_rule),
      cmocka_unit_test(test_control_rules),
      cmocka_unit_test(test_ripple_ok),
      cmocka_unit_test(test_ripple_errors),
      cmocka_unit_test(test_ripple_too_many),
      cmocka_unit_test(test_travel_rules),
      cmocka_unit_test(test_diverting_pulley),
      cmocka_unit_test(test_compensation),
      cmocka_unit_test(test_roping_specific_keys),
      cmocka_unit_test(test_document_errors),
      cmocka_unit_test(test_file_errors),
      cmocka_unit_test(test_unchanged_on_failure),
      cmocka_unit_test(test_friction_and_ride_limits),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
