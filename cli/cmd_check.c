/* liftvib check [FILE] [--json]: validates an installation file (or takes the
 * built-in default) and prints what liftvib derived from it, so that a user
 * sees the model before running any analysis: masses, rope totals, sheave
 * equivalent mass, the hoist-length sum that bounds positions, the travel,
 * the motor constants and the ripple terms with their frequencies at the
 * travel speed. Warnings go to stderr (and into the JSON). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "liftvib/json.h"
#include "liftvib/travel.h"

static const char *CMD = "check";

static const double PI = 3.14159265358979323846;

static void usage(FILE *out) {
  fprintf(out,
          "usage: liftvib check [FILE] [--json]\n\n"
          "Validates the installation FILE (YAML; docs/installation-file.md) or, without\n"
          "FILE, the built-in default (the thesis's 1:1 laboratory rig) and prints a summary\n"
          "of the model and its derived quantities.\n\n"
          "  --json   print the summary as one JSON object instead of text\n\n"
          "Exit codes: 0 valid, 2 invalid or unreadable file (one message on stderr naming\n"
          "the file, line, key and valid range).\n");
}

/* Rope speed at the sheave for a car speed: twice the car speed for 2:1. */
/* damping.modal_modes as both travel models read it (the rule's own count,
 * 0 meaning the default) */
static int modal_modes(const lv_installation *in) {
  return (int)lv_travel_modal_count(in, SIZE_MAX);
}

static double rope_speed(const lv_installation *in, double car_speed) {
  return in->roping == LV_ROPING_2TO1 ? 2 * car_speed : car_speed;
}

/* Frequency of a ripple term at a car speed, Hz. */
static double ripple_hz(const lv_installation *in, const lv_ripple_term *t, double car_speed) {
  double fm = rope_speed(in, car_speed) / (2 * PI * in->sheave.radius);
  double p = in->has_motor ? (double)in->motor.pole_pairs : nan("");
  return t->order * (t->reference == LV_RIPPLE_MECHANICAL ? fm : p * fm);
}

static void print_text(const lv_installation *in, const char *source) {
  double sum = lv_installation_hoist_sum(in);
  printf("installation:   %s\n", source);
  printf("name:           %s\n", in->name[0] ? in->name : "(none)");
  printf("roping:         %s\n", lv_installation_roping_str(in->roping));
  printf("gravity:        %g m/s^2\n", in->gravity);
  printf("car:            %g kg\n", in->car.mass);
  printf("counterweight:  %g kg\n", in->counterweight.mass);
  printf("rope:           length %g m, %g kg/m, EA %g N; total mass %.4g kg\n", in->rope.length,
         in->rope.linear_density, in->rope.axial_stiffness,
         in->rope.linear_density * in->rope.length);
  printf("sheave:         r %g m, I %g kg m^2, equivalent mass I/r^2 %.4g kg\n",
         in->sheave.radius, in->sheave.inertia, lv_installation_sheave_mass(in));
  if (in->roping == LV_ROPING_2TO1) {
    const lv_pulley *c = &in->car.pulley, *w = &in->counterweight.pulley;
    printf("car pulley:     r %g m, I %g kg m^2, I/r^2 %.4g kg\n", c->radius, c->inertia,
           c->inertia / (c->radius * c->radius));
    printf("cw pulley:      r %g m, I %g kg m^2, I/r^2 %.4g kg\n", w->radius, w->inertia,
           w->inertia / (w->radius * w->radius));
    printf("hoist sum:      l1 + l2 = %g m = (rope length %g - 2 * height_above_anchors %g) / 2\n",
           sum, in->rope.length, in->sheave.height_above_anchors);
  } else if (in->has_diverting_pulley) {
    const double rd = in->diverting_pulley.radius;
    printf("diverting pulley: r %g m, I %g kg m^2, I/r^2 %.4g kg, span to the sheave %g m\n", rd,
           in->diverting_pulley.inertia, in->diverting_pulley.inertia / (rd * rd),
           in->diverting_pulley.span);
    printf("hoist sum:      car_rope + counterweight_rope = %g m = rope length %g - "
           "diverting_pulley.span %g\n",
           sum, in->rope.length, in->diverting_pulley.span);
  } else {
    printf("hoist sum:      car_rope + counterweight_rope = %g m (the rope length)\n", sum);
  }
  if (in->has_compensation) {
    double lo, hi;
    lv_installation_position_range(in, &lo, &hi);
    const double rt = in->compensation.pulley.radius;
    printf("compensation:   length %g m, %g kg/m, EA %g N; total mass %.4g kg\n",
           in->compensation.length, in->compensation.linear_density,
           in->compensation.axial_stiffness,
           in->compensation.linear_density * in->compensation.length);
    printf("tension pulley: %g kg, r %g m, I %g kg m^2, I/r^2 %.4g kg\n",
           in->compensation.pulley.mass, rt, in->compensation.pulley.inertia,
           in->compensation.pulley.inertia / (rt * rt));
    printf("positions:      car_rope in (%g, %g) m (both compensation spans > 0)\n", lo, hi);
  }
  printf("damping:        modal ratio %g on the lowest %d elastic modes, car guides %g kg/s, "
         "counterweight guides %g kg/s, sheave %g kg/s",
         in->damping.modal_ratio, modal_modes(in), in->damping.car_guides,
         in->damping.counterweight_guides, in->damping.sheave);
  if (in->has_diverting_pulley) printf(", diverting pulley %g kg/s", in->damping.diverting_pulley);
  if (in->has_compensation)
    printf(", tension pulley %g kg/s", in->damping.compensation_pulley);
  printf("\n");
  if (in->has_motor) {
    printf("motor:          %d pole pairs, %d slots, R %g ohm, Ld %g H, Lq %g H\n",
           in->motor.pole_pairs, in->motor.slots, in->motor.resistance, in->motor.inductance_d,
           in->motor.inductance_q);
    printf("                torque constant %g N m/A (%s), flux linkage %g Wb rms (%s)\n",
           in->motor.torque_constant, in->motor.torque_constant_given ? "given" : "derived",
           in->motor.flux_linkage_rms, in->motor.flux_linkage_given ? "given" : "derived");
    if (in->motor.dc_link_voltage > 0)
      printf("                DC link %g V\n", in->motor.dc_link_voltage);
    else
      printf("                DC link: no voltage limit\n");
  } else {
    printf("motor:          (none)\n");
  }
  if (in->has_control) {
    printf("control:        speed loop ");
    if (in->control.speed_gains_given)
      printf("kp %g, ki %g", in->control.speed_kp, in->control.speed_ki);
    else
      printf("%g Hz", in->control.speed_bandwidth);
    printf(", current loop ");
    if (in->control.current_gains_given)
      printf("kp %g, ki %g", in->control.current_kp, in->control.current_ki);
    else
      printf("%g Hz", in->control.current_bandwidth);
    if (in->control.sample_rate > 0)
      printf(", sampled at %g Hz\n", in->control.sample_rate);
    else
      printf(", continuous-time\n");
  } else {
    printf("control:        (none)\n");
  }
  double v = in->has_travel ? in->travel.speed : nan("");
  printf("ripple:         %zu term%s", in->n_ripple, in->n_ripple == 1 ? "" : "s");
  if (in->n_ripple && in->has_travel) printf(" (frequencies at %g m/s)", v);
  printf("\n");
  for (size_t i = 0; i < in->n_ripple; i++) {
    const lv_ripple_term *t = &in->ripple[i];
    printf("  %5g x %-10s ", t->order, lv_installation_ripple_reference_str(t->reference));
    if (t->proportional_to_iq)
      printf("%g N m/A * i_q", t->per_ampere);
    else
      printf("%g N m", t->amplitude);
    printf(", phase %g rad", t->phase);
    double f = ripple_hz(in, t, v);
    if (isfinite(f)) printf(", %.4g Hz", f);
    printf("\n");
  }
  if (in->has_travel) {
    double a = in->travel.from_car_rope, b = in->travel.to_car_rope;
    printf("travel:         car rope %g m -> %g m (counterweight rope %g m -> %g m): %g m %s\n",
           a, b, sum - a, sum - b, fabs(a - b), b < a ? "up" : "down");
    printf("                %g m/s, %g m/s^2, %g m/s^3, dwell %g s", v,
           in->travel.acceleration, in->travel.jerk, in->travel.dwell);
    double fm = rope_speed(in, v) / (2 * PI * in->sheave.radius);
    printf("; shaft %.4g Hz", fm);
    if (in->has_motor) printf(", electrical %.4g Hz", in->motor.pole_pairs * fm);
    printf(" at full speed\n");
  } else {
    printf("travel:         (none)\n");
  }
  printf("warnings:       %zu\n", in->n_warnings);
  for (size_t i = 0; i < in->n_warnings; i++) printf("  %s\n", in->warnings[i]);
}

static int print_json(const lv_installation *in, const char *source) {
  lv_json j;
  lv_json_init(&j, stdout, 2);
  lv_json_begin_object(&j);
  lv_json_kv_string(&j, "source", source);
  lv_json_kv_string(&j, "name", in->name);
  lv_json_kv_string(&j, "roping", lv_installation_roping_str(in->roping));
  lv_json_kv_number(&j, "gravity", in->gravity);
  lv_json_kv_number(&j, "car_mass", in->car.mass);
  lv_json_kv_number(&j, "counterweight_mass", in->counterweight.mass);
  lv_json_key(&j, "rope");
  lv_json_begin_object(&j);
  lv_json_kv_number(&j, "linear_density", in->rope.linear_density);
  lv_json_kv_number(&j, "axial_stiffness", in->rope.axial_stiffness);
  lv_json_kv_number(&j, "length", in->rope.length);
  lv_json_kv_number(&j, "total_mass", in->rope.linear_density * in->rope.length);
  lv_json_end_object(&j);
  lv_json_key(&j, "sheave");
  lv_json_begin_object(&j);
  lv_json_kv_number(&j, "radius", in->sheave.radius);
  lv_json_kv_number(&j, "inertia", in->sheave.inertia);
  lv_json_kv_number(&j, "equivalent_mass", lv_installation_sheave_mass(in));
  if (in->roping == LV_ROPING_2TO1)
    lv_json_kv_number(&j, "height_above_anchors", in->sheave.height_above_anchors);
  lv_json_end_object(&j);
  if (in->roping == LV_ROPING_2TO1) {
    const lv_pulley *ps[2] = {&in->car.pulley, &in->counterweight.pulley};
    const char *names[2] = {"car_pulley", "counterweight_pulley"};
    for (int k = 0; k < 2; k++) {
      lv_json_key(&j, names[k]);
      lv_json_begin_object(&j);
      lv_json_kv_number(&j, "radius", ps[k]->radius);
      lv_json_kv_number(&j, "inertia", ps[k]->inertia);
      lv_json_kv_number(&j, "equivalent_mass", ps[k]->inertia / (ps[k]->radius * ps[k]->radius));
      lv_json_end_object(&j);
    }
  }
  lv_json_key(&j, "diverting_pulley");
  if (in->has_diverting_pulley) {
    const double rd = in->diverting_pulley.radius;
    lv_json_begin_object(&j);
    lv_json_kv_number(&j, "radius", rd);
    lv_json_kv_number(&j, "inertia", in->diverting_pulley.inertia);
    lv_json_kv_number(&j, "equivalent_mass", in->diverting_pulley.inertia / (rd * rd));
    lv_json_kv_number(&j, "span", in->diverting_pulley.span);
    lv_json_end_object(&j);
  } else {
    lv_json_null(&j);
  }
  lv_json_key(&j, "compensation");
  if (in->has_compensation) {
    const double rt = in->compensation.pulley.radius;
    lv_json_begin_object(&j);
    lv_json_kv_number(&j, "linear_density", in->compensation.linear_density);
    lv_json_kv_number(&j, "axial_stiffness", in->compensation.axial_stiffness);
    lv_json_kv_number(&j, "length", in->compensation.length);
    lv_json_kv_number(&j, "total_mass",
                      in->compensation.linear_density * in->compensation.length);
    lv_json_key(&j, "pulley");
    lv_json_begin_object(&j);
    lv_json_kv_number(&j, "mass", in->compensation.pulley.mass);
    lv_json_kv_number(&j, "radius", rt);
    lv_json_kv_number(&j, "inertia", in->compensation.pulley.inertia);
    lv_json_kv_number(&j, "equivalent_mass", in->compensation.pulley.inertia / (rt * rt));
    lv_json_end_object(&j);
    lv_json_end_object(&j);
  } else {
    lv_json_null(&j);
  }
  lv_json_kv_number(&j, "hoist_sum", lv_installation_hoist_sum(in));
  {
    double lo, hi;
    lv_installation_position_range(in, &lo, &hi);
    lv_json_key(&j, "car_rope_range");
    lv_json_begin_array(&j);
    lv_json_number(&j, lo);
    lv_json_number(&j, hi);
    lv_json_end_array(&j);
  }
  lv_json_key(&j, "damping");
  lv_json_begin_object(&j);
  lv_json_kv_number(&j, "modal_ratio", in->damping.modal_ratio);
  lv_json_kv_int(&j, "modal_modes", modal_modes(in));
  lv_json_kv_number(&j, "car_guides", in->damping.car_guides);
  lv_json_kv_number(&j, "counterweight_guides", in->damping.counterweight_guides);
  lv_json_kv_number(&j, "sheave", in->damping.sheave);
  if (in->has_diverting_pulley)
    lv_json_kv_number(&j, "diverting_pulley", in->damping.diverting_pulley);
  if (in->has_compensation)
    lv_json_kv_number(&j, "compensation_pulley", in->damping.compensation_pulley);
  lv_json_end_object(&j);
  lv_json_key(&j, "motor");
  if (in->has_motor) {
    lv_json_begin_object(&j);
    lv_json_kv_int(&j, "pole_pairs", in->motor.pole_pairs);
    lv_json_kv_int(&j, "slots", in->motor.slots);
    lv_json_kv_number(&j, "resistance", in->motor.resistance);
    lv_json_kv_number(&j, "inductance_d", in->motor.inductance_d);
    lv_json_kv_number(&j, "inductance_q", in->motor.inductance_q);
    lv_json_kv_number(&j, "torque_constant", in->motor.torque_constant);
    lv_json_kv_number(&j, "flux_linkage_rms", in->motor.flux_linkage_rms);
    lv_json_kv_bool(&j, "torque_constant_given", in->motor.torque_constant_given);
    lv_json_kv_bool(&j, "flux_linkage_given", in->motor.flux_linkage_given);
    lv_json_kv_number(&j, "dc_link_voltage", in->motor.dc_link_voltage);
    lv_json_end_object(&j);
  } else {
    lv_json_null(&j);
  }
  lv_json_key(&j, "control");
  if (in->has_control) {
    lv_json_begin_object(&j);
    if (in->control.speed_gains_given) {
      lv_json_kv_number(&j, "speed_kp", in->control.speed_kp);
      lv_json_kv_number(&j, "speed_ki", in->control.speed_ki);
    } else {
      lv_json_kv_number(&j, "speed_bandwidth", in->control.speed_bandwidth);
    }
    if (in->control.current_gains_given) {
      lv_json_kv_number(&j, "current_kp", in->control.current_kp);
      lv_json_kv_number(&j, "current_ki", in->control.current_ki);
    } else {
      lv_json_kv_number(&j, "current_bandwidth", in->control.current_bandwidth);
    }
    lv_json_kv_number(&j, "sample_rate", in->control.sample_rate);
    lv_json_end_object(&j);
  } else {
    lv_json_null(&j);
  }
  lv_json_key(&j, "ripple");
  lv_json_begin_array(&j);
  for (size_t i = 0; i < in->n_ripple; i++) {
    const lv_ripple_term *t = &in->ripple[i];
    lv_json_begin_object(&j);
    lv_json_kv_number(&j, "order", t->order);
    lv_json_kv_string(&j, "reference", lv_installation_ripple_reference_str(t->reference));
    if (t->proportional_to_iq)
      lv_json_kv_number(&j, "per_ampere", t->per_ampere);
    else
      lv_json_kv_number(&j, "amplitude", t->amplitude);
    lv_json_kv_number(&j, "phase", t->phase);
    if (in->has_travel) {
      lv_json_key(&j, "frequency_hz");
      lv_json_number_or_null(&j, ripple_hz(in, t, in->travel.speed));
    }
    lv_json_end_object(&j);
  }
  lv_json_end_array(&j);
  lv_json_key(&j, "travel");
  if (in->has_travel) {
    double sum = lv_installation_hoist_sum(in);
    lv_json_begin_object(&j);
    lv_json_kv_number(&j, "from_car_rope", in->travel.from_car_rope);
    lv_json_kv_number(&j, "to_car_rope", in->travel.to_car_rope);
    lv_json_kv_number(&j, "from_counterweight_rope", sum - in->travel.from_car_rope);
    lv_json_kv_number(&j, "to_counterweight_rope", sum - in->travel.to_car_rope);
    lv_json_kv_number(&j, "distance", fabs(in->travel.from_car_rope - in->travel.to_car_rope));
    lv_json_kv_string(&j, "direction",
                      in->travel.to_car_rope < in->travel.from_car_rope ? "up" : "down");
    lv_json_kv_number(&j, "speed", in->travel.speed);
    lv_json_kv_number(&j, "acceleration", in->travel.acceleration);
    lv_json_kv_number(&j, "jerk", in->travel.jerk);
    lv_json_kv_number(&j, "dwell", in->travel.dwell);
    lv_json_end_object(&j);
  } else {
    lv_json_null(&j);
  }
  lv_json_key(&j, "warnings");
  lv_json_begin_array(&j);
  for (size_t i = 0; i < in->n_warnings; i++) lv_json_string(&j, in->warnings[i]);
  lv_json_end_array(&j);
  lv_json_end_object(&j);
  lv_error err;
  lv_status st = lv_json_finish(&j, &err);
  if (st != LV_OK) {
    cli_report(CMD, st, &err);
    return CLI_FAIL; /* writing stdout failed: an output error */
  }
  return CLI_OK;
}

int cmd_check(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    usage(stdout);
    return CLI_OK;
  }
  const char *path = NULL;
  bool json = false;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--json") == 0) {
      json = true;
    } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
      cli_error(CMD, "unknown option '%s' (liftvib check --help lists the options)", argv[i]);
      return CLI_BAD_INPUT;
    } else if (path) {
      cli_error(CMD, "one installation file expected, got '%s' and '%s'", path, argv[i]);
      return CLI_BAD_INPUT;
    } else {
      path = argv[i];
    }
  }
  lv_installation in;
  if (path) {
    /* Loaded here rather than by cli_load_installation: an unreadable input
     * file (LV_ERR_IO) is bad input for check, exit 2, not an output error. */
    lv_error err;
    lv_status st = lv_installation_load(path, &in, &err);
    if (st != LV_OK) {
      cli_report(CMD, st, &err);
      return st == LV_ERR_INPUT || st == LV_ERR_IO ? CLI_BAD_INPUT : CLI_FAIL;
    }
  } else {
    lv_installation_default(&in);
  }
  for (size_t i = 0; i < in.n_warnings; i++) cli_warn(CMD, "%s", in.warnings[i]);
  const double drag = lv_installation_guide_drag_ratio(&in);
  if (drag > LV_GUIDE_DRAG_WARN_FRACTION)
    cli_warn(CMD, "the viscous guide drag (%g + %g kg/s at %g m/s: %.0f N) is %.0f %% of the static "
                  "out-of-balance force |m_car - m_cw| g, more than %.0f %%: real guides resist with "
                  "a roughly constant force (damping.car_guide_friction, "
                  "damping.counterweight_guide_friction, N), docs/installation-file.md",
             in.damping.car_guides, in.damping.counterweight_guides, in.travel.speed,
             (in.damping.car_guides + in.damping.counterweight_guides) * in.travel.speed,
             100.0 * drag, 100.0 * LV_GUIDE_DRAG_WARN_FRACTION);
  const char *source = path ? path : "built-in default (1:1 laboratory rig)";
  if (json) return print_json(&in, source);
  print_text(&in, source);
  return CLI_OK;
}
