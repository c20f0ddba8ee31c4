/* liftvib simulate: the electromechanical travel of a 1:1 lift (drive +
 * non-stationary rope model), time series to CSV, summary to JSON, figures. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "liftvib/limits.h"
#include "commands.h"
#include "liftvib/api.h"
#include "exchange_cli.h"
#include "progress.h"
#include "ride_cli.h"
#include "liftvib/io.h"
#include "liftvib/json.h"
#include "liftvib/ride.h"
#include "liftvib/travel.h"
#include "liftvib/galerkin.h"
#include "liftvib/uff.h"

/* apart: one string literal may hold at most 4095 characters */
static const char *HELP_DPM =
    "\nDPM time integration:\n"
    "  --quasi-static F        dpm: a tracked mode whose lowest frequency over the travel is\n"
    "                          above F times the highest excitation (ripple orders at the\n"
    "                          rated speed, control sample rate, dynamic modes) follows its\n"
    "                          static condition instead of its dynamics (default 3; 0: every\n"
    "                          mode dynamic, the exact model; docs/model-travel-dpm.md s. 8)\n";

static const char *HELP =
    "usage: liftvib simulate [FILE] [options]\n"
    "\n"
    "Simulates the travel of the installation FILE (default: the thesis's 1:1 laboratory\n"
    "rig) given by its travel block: drive (PMSM, speed and current PI, torque ripple) and\n"
    "the non-stationary rope model whose side lengths follow the sheave rotation.\n"
    "Equations: docs/model-travel.md, docs/model-travel-network.md (every reeving: 1:1,\n"
    "2:1, diverting pulley, compensation ropes; the DPM is 1:1 only).\n"
    "\n"
    "  --model lpm|dpm         discrete moving-rope model (default) or the distributed model\n"
    "                          by Galerkin on the tracked stationary modes (docs/model-travel-dpm.md)\n"
    "  --modes n               dpm: elastic modes (Galerkin terms as the thesis counts them),\n"
    "                          1..12; the rigid-body coordinate is always in (default 2)\n"
    "  --compare PREFIX        LPM (N = 1), DPM n = 2 and DPM n = 5 of the same travel overlaid:\n"
    "                          PREFIX-compare.png (car and counterweight acceleration;\n"
    "                          .svg or .pdf by PREFIX's extension, as --plot)\n"
    "  --lpm-masses N          interior rope nodes per side, 0..1000 (default 1: the 5 degrees\n"
    "                          of freedom of the thesis's 5-DOF model)\n"
    "  --rate HZ               output sampling rate (default 2048; dense output, any rate)\n"
    "  --csv OUT               time series (columns t, car_rope, counterweight_rope, v_ref,\n"
    "                          v_car, a_car, a_cw, a_sheave, torque, torque_ripple, i_d, i_q,\n"
    "                          i_a, i_b, i_c, omega_m, a_ref, v_cw, energy_residual); '-' stdout\n"
    "  --json OUT              summary object ('-' stdout)\n"
    "  --mat OUT.mat           the CSV's columns as struct 'simulate' with units and the\n"
    "                          summary (JSON text); MATLAB/Octave: load('OUT.mat')\n"
    "  --uff OUT.uff           the CSV's columns as UFF datasets 58b (--uff-ascii: ASCII 58)\n"
    "  --plot PREFIX           PREFIX-speed.png, PREFIX-accel.png, PREFIX-torque.png\n"
    "                          (PREFIX ending in .svg or .pdf: those formats, e.g.\n"
    "                          out/s.svg -> out/s-speed.svg)\n"
    "  --rtol TOL              integrator relative tolerance, 1e-13..1e-2 (default 1e-8)\n"
    "  --bdf-order K           highest BDF order 1..5 (default: 5 for N <= 2, else 2)\n"
    "  --integrator M          CVODE BDF with: bdf (dense Newton), bdf-structured (modified\n"
    "                          Newton on the structured O(N) matrix; the default with\n"
    "                          continuous control), bdf-gmres\n"
    "                          (GMRES with that matrix as preconditioner); dirk-structured\n"
    "                          (one-step ESDIRK on that matrix, crossing controller samples\n"
    "                          without a restart; the default for N > 2 with discrete\n"
    "                          control); or erk (explicit Runge-Kutta at its stability\n"
    "                          limit, N <= 2 only, ~2x faster for the 5-DOF model; the\n"
    "                          default for N <= 2 with discrete control,\n"
    "                          control.sample_rate > 0); dirk (ESDIRK, dense Newton).\n"
    "                          --model dpm: bdf, erk or dirk\n"
    "                          (default: erk with discrete control, else bdf)\n"
    "  --no-ripple             leave the installation's torque ripple out\n"
    "  --no-modal-damping      point dampers only (guides, sheave): leave out the modal\n"
    "                          ratio's excess, in both models (docs/model-damping.md)\n"
    "  --duration T            simulate T s instead of the whole travel\n"
    "  --digits D              significant digits in the CSV, 1..17 (default 10)\n"
    "  --ride-units m/s2|mg    units of the ride accelerations in the text (default m/s2)\n"
    "  --limit KEY=VALUE       ride limit (as `ride --limit`), beside the installation's\n"
    "                          ride_limits (a key given here replaces the file's)\n"
    "  --quiet                 no progress on standard error (shown for runs over 2 s:\n"
    "                          percentage, elapsed, time left)\n"
    "\n"
    "Without --json to stdout a short text summary is printed.\n"
    "Exit codes: 0 success, 1 numerical failure, 2 bad input.\n";

static void print_text(const lv_travel_result *r) {
  const lv_travel_summary *s = &r->summary;
  if (r->model == LV_TRAVEL_MODEL_DPM)
    printf("travel simulation, 1:1, DPM with %d elastic modes (and the rigid-body one), %zu samples "
           "at %g Hz\n",
           r->modes, r->n, r->rate);
  else
    printf("travel simulation, 1:1, LPM with %d rope node(s) per side, %zu samples at %g Hz\n",
           r->masses, r->n, r->rate);
  printf("travel time           %10.4f s (from %.4f s to %.4f s)\n", s->travel_time, s->t_start,
         s->t_stop);
  printf("constant speed        %10.4f m/s from %.4f s to %.4f s\n", s->speed_peak, s->t_cruise0,
         s->t_cruise1);
  printf("max speed error       %10.4g m/s\n", s->max_speed_error);
  printf("car accel (cruise)    %10.4g m/s^2 max, %.4g m/s^2 rms\n", s->a_car_max, s->a_car_rms);
  printf("cw accel (cruise)     %10.4g m/s^2 max, %.4g m/s^2 rms\n", s->a_cw_max, s->a_cw_rms);
  printf("static torque (start) %10.4f N m\n", s->torque_static_start);
  printf("energy: work %.6g J = kinetic %.6g + gravity %.6g + strain %.6g + dissipated %.6g J;\n"
         "        max residual %.3g J (%.3g relative)\n",
         s->work_motor, s->d_kinetic, s->d_gravity, s->d_strain, s->dissipated,
         s->energy_residual, s->energy_residual_rel);
  printf("solver: %ld steps, %ld RHS, %ld Jacobians, %zu states\n", s->steps, s->rhs_evals,
         s->jac_evals, s->n_states);
}

/* The summary object (--json, and the summary field of --mat). */
typedef struct {
  const double *limits; /* [LV_RIDE_LIMIT_COUNT]: the installation's and --limit */
  double profile_jerk;  /* the travel block's jerk */
} ride_check;

static void summary_object(lv_json *j, const lv_travel_result *r, const lv_ride_result *ride,
                           const lv_error *ride_err, const ride_check *rc) {
  lv_json_begin_object(j);
  lv_travel_result_json_checked(j, r, ride, ride_err->message, rc->limits, rc->profile_jerk);
  lv_json_end_object(j);
}

/* --mat / --uff: the CSV's columns, and the summary as JSON text in the MAT struct. */
static int write_exchange(const lv_travel_result *r, const lv_ride_result *ride,
                          const lv_error *ride_err, const ride_check *rck,
                          const cli_exchange *x) {
  const char *names[LV_TRAVEL_MAX_COLUMNS];
  const double *cols[LV_TRAVEL_MAX_COLUMNS];
  size_t nc = lv_travel_columns(r, names, cols);
  char *text = NULL;
  size_t len = 0;
  FILE *mem = open_memstream(&text, &len);
  lv_error err = {0};
  lv_json j;
  lv_json_init(&j, mem, 0);
  if (mem) summary_object(&j, r, ride, ride_err, rck);
  lv_status st = mem ? lv_json_finish(&j, &err) : lv_error_set(&err, LV_ERR_NOMEM, "out of memory");
  if (mem && fclose(mem) != 0 && st == LV_OK) st = lv_error_set(&err, LV_ERR_NOMEM, "out of memory");
  int rc = st == LV_OK ? cli_exchange_write("simulate", x, names, cols, NULL, nc, r->n, LV_UFF_TIME, text)
                       : cli_report("simulate", st, &err);
  free(text);
  return rc;
}

static int write_json(const lv_travel_result *r, const lv_ride_result *ride,
                      const lv_error *ride_err, const ride_check *rck, const char *path) {
  lv_error err = {0};
  lv_outfile out;
  lv_status st = lv_outfile_open(&out, path, &err);
  if (st != LV_OK) return cli_report("simulate", st, &err);
  lv_json j;
  lv_json_init(&j, out.fp ? out.fp : stdout, 2);
  summary_object(&j, r, ride, ride_err, rck);
  st = lv_json_finish(&j, &err);
  if (st != LV_OK) {
    lv_outfile_abort(&out);
    return cli_report("simulate", st, &err);
  }
  st = lv_outfile_commit(&out, &err);
  return st == LV_OK ? CLI_OK : cli_report("simulate", st, &err);
}

/* --compare: LPM N = 1, DPM n = 2 and n = 5 of the same travel, overlaid;
 * for reevings the DPM travel does not cover (2:1, diverting pulley,
 * compensation), LPM N = 1, 4 and 16: the discrete model's convergence. */
static int simulate_compare(const lv_installation *inst, const lv_travel_options *opt,
                            const char *prefix, cli_progress *prog) {
  lv_travel_result r[3];
  lv_error err = {0};
  bool five = true;
  const bool dpm = lv_galerkin_supports(inst);
  static const int lpm_n[3] = {1, 4, 16};
  char labels_buf[3][32];
  /* the same options, the model and its resolution changed; the integrator
   * is auto, bdf or erk (checked by the caller) */
  lv_travel_options o = *opt;
  o.model = LV_TRAVEL_MODEL_LPM;
  o.masses = 1;
  /* three runs, a third of the progress each */
  cli_progress_stage(prog, 0.0, 1.0 / 3.0, "LPM N = 1");
  lv_status st = lv_travel_simulate(inst, &o, &r[0], &err);
  if (dpm) o.model = LV_TRAVEL_MODEL_DPM;
  else o.integrator = LV_TRAVEL_INTEGRATOR_AUTO; /* erk is for N <= 2 */
  for (int k = 1; k < 3; k++) {
    o.modes = k == 1 ? 2 : 5;
    o.masses = lpm_n[k];
    char what[32];
    if (dpm) snprintf(what, sizeof what, "DPM n = %d", o.modes);
    else snprintf(what, sizeof what, "LPM N = %d", o.masses);
    cli_progress_stage(prog, k / 3.0, (k + 1) / 3.0, what);
    if (st == LV_OK) st = lv_travel_simulate(inst, &o, &r[k], &err);
    else memset(&r[k], 0, sizeof r[k]);
    if (dpm && k == 2 && st == LV_ERR_NUMERIC) {
      /* should the n = 5 table fail on some installation, compare with 3 */
      cli_warn("simulate", "DPM n = 5: %s; comparing with n = 3 instead", err.message);
      lv_travel_result_free(&r[k]);
      o.modes = 3;
      err = (lv_error){0};
      st = lv_travel_simulate(inst, &o, &r[k], &err);
      five = false;
    }
  }
  cli_progress_done(prog);
  for (int k = 0; k < 3; k++) {
    if (!dpm || k == 0) snprintf(labels_buf[k], sizeof labels_buf[k], "LPM N = %d", lpm_n[k]);
    else snprintf(labels_buf[k], sizeof labels_buf[k], "DPM n = %d", k == 1 ? 2 : five ? 5 : 3);
  }
  if (st == LV_OK) {
    const lv_travel_result *rp[3] = {&r[0], &r[1], &r[2]};
    const char *labels[3] = {labels_buf[0], labels_buf[1], labels_buf[2]};
    st = lv_galerkin_compare_plot_named(rp, labels, 3, inst->name, prefix, &err);
  }
  if (st == LV_OK)
    for (int k = 0; k < 3; k++)
      printf("%-10s car acceleration rms %.5f max %.5f m/s^2, counterweight rms %.5f max %.5f "
             "(constant speed)\n",
             labels_buf[k], r[k].summary.a_car_rms, r[k].summary.a_car_max, r[k].summary.a_cw_rms,
             r[k].summary.a_cw_max);
  for (int k = 0; k < 3; k++) lv_travel_result_free(&r[k]);
  return st == LV_OK ? CLI_OK : cli_report("simulate", st, &err);
}

int cmd_simulate(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    fputs(HELP, stdout);
    fputs(HELP_DPM, stdout);
    return CLI_OK;
  }
  static const struct option longopts[] = {
      {"model", required_argument, NULL, 'm'},   {"lpm-masses", required_argument, NULL, 'n'},
      {"modes", required_argument, NULL, 'M'},   {"rate", required_argument, NULL, 'r'},
      {"csv", required_argument, NULL, 'c'},     {"json", required_argument, NULL, 'j'},
      {"plot", required_argument, NULL, 'p'},    {"rtol", required_argument, NULL, 't'},
      {"bdf-order", required_argument, NULL, 'o'}, {"no-ripple", no_argument, NULL, 'R'},
      {"integrator", required_argument, NULL, 'I'}, {"quasi-static", required_argument, NULL, 'Q'},
      {"duration", required_argument, NULL, 'd'}, {"digits", required_argument, NULL, 'D'},
      {"compare", required_argument, NULL, 'C'},
      {"no-modal-damping", no_argument, NULL, 'P'}, {"quiet", no_argument, NULL, 'q'},
      {"ride-units", required_argument, NULL, 'U'}, {"limit", required_argument, NULL, 'L'},
      CLI_EXCHANGE_LONGOPTS, {NULL, 0, NULL, 0}};
  cli_exchange xch = {0};
  lv_travel_options opt = lv_travel_options_default();
  const char *csv = NULL, *json = NULL, *plot = NULL;
  long digits = LV_CSV_DEFAULT_DIGITS, lval;
  bool modes_given = false, quiet = false, qs_given = false;
  lv_ride_units units = LV_RIDE_UNITS_SI;
  double cli_limits[LV_RIDE_LIMIT_COUNT] = {0};
  const char *compare = NULL;
  int c;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
    switch (c) {
    case 'm':
      if (!lv_travel_model_parse(optarg, &opt.model)) {
        cli_error("simulate", "--model: expected lpm or dpm, got '%s'", optarg);
        return CLI_BAD_INPUT;
      }
      break;
    case 'M':
      modes_given = true;
      if (!cli_parse_int("simulate", "--modes", optarg, 1, LV_GALERKIN_MAX_MODES, &lval))
        return CLI_BAD_INPUT;
      opt.modes = (int)lval;
      break;
    case 'Q':
      qs_given = true;
      if (!cli_parse_double("simulate", "--quasi-static", optarg, 0.0, 1e6, &opt.quasi_static))
        return CLI_BAD_INPUT;
      break;
    case 'C': compare = optarg; break;
    case 'n':
      if (!cli_parse_int("simulate", "--lpm-masses", optarg, 0, LV_TRAVEL_MAX_MASSES, &lval))
        return CLI_BAD_INPUT;
      opt.masses = (int)lval;
      break;
    case 'r':
      if (!cli_parse_double("simulate", "--rate", optarg, 1.0, 1e6, &opt.rate))
        return CLI_BAD_INPUT;
      break;
    case 'c': csv = optarg; break;
    case 'j': json = optarg; break;
    case 'p': plot = optarg; break;
    case 't':
      if (!cli_parse_double("simulate", "--rtol", optarg, 1e-13, 1e-2, &opt.rtol))
        return CLI_BAD_INPUT;
      break;
    case 'I':
      if (!lv_travel_integrator_parse(optarg, &opt.integrator)) {
        cli_error("simulate",
                  "--integrator: expected bdf, bdf-gmres, bdf-structured, dirk-structured, "
                  "dirk or erk, got '%s'",
                  optarg);
        return CLI_BAD_INPUT;
      }
      break;
    case 'o':
      if (!cli_parse_int("simulate", "--bdf-order", optarg, 1, 5, &lval)) return CLI_BAD_INPUT;
      opt.max_order = (int)lval;
      break;
    case 'R': opt.ripple = false; break;
    case 'P': opt.modal_damping = false; break;
    case 'q': quiet = true; break;
    case 'U':
      if (!ride_cli_units_option("simulate", optarg, &units)) return CLI_BAD_INPUT;
      break;
    case 'L':
      if (!ride_cli_limit_option("simulate", optarg, cli_limits)) return CLI_BAD_INPUT;
      break;
    case 'd':
      if (!cli_parse_double("simulate", "--duration", optarg, 1e-3, 1e5, &opt.t_end))
        return CLI_BAD_INPUT;
      break;
    case 'D':
      if (!cli_parse_int("simulate", "--digits", optarg, 1, 17, &digits)) return CLI_BAD_INPUT;
      break;
    default:
      if (cli_exchange_option(&xch, c, optarg)) break;
      cli_error("simulate", "unknown or incomplete option '%s' (liftvib simulate --help)",
                argv[optind - 1]);
      return CLI_BAD_INPUT;
    }
  }
  const bool dpm = opt.model == LV_TRAVEL_MODEL_DPM;
  if (modes_given && !dpm) {
    cli_error("simulate", "--modes applies to --model dpm");
    return CLI_BAD_INPUT;
  }
  if (qs_given && !dpm && !compare) {
    cli_error("simulate", "--quasi-static applies to --model dpm");
    return CLI_BAD_INPUT;
  }
  if ((dpm || compare) && opt.integrator != LV_TRAVEL_INTEGRATOR_AUTO &&
      opt.integrator != LV_TRAVEL_INTEGRATOR_BDF && opt.integrator != LV_TRAVEL_INTEGRATOR_ERK &&
      opt.integrator != LV_TRAVEL_INTEGRATOR_DIRK) {
    cli_error("simulate",
              "--integrator %s needs the LPM's structured preconditioner; with %s use bdf, erk "
              "or dirk",
              lv_travel_integrator_name(opt.integrator), dpm ? "--model dpm" : "--compare");
    return CLI_BAD_INPUT;
  }
  if (optind + 1 < argc) {
    cli_error("simulate", "more than one installation file given ('%s', '%s')", argv[optind],
              argv[optind + 1]);
    return CLI_BAD_INPUT;
  }
  if (csv && json && strcmp(csv, "-") == 0 && strcmp(json, "-") == 0) {
    cli_error("simulate", "--csv and --json cannot both go to standard output");
    return CLI_BAD_INPUT;
  }
  lv_installation inst;
  int rc = cli_load_installation("simulate", optind < argc ? argv[optind] : NULL, &inst);
  if (rc != CLI_OK) return rc;
  lv_travel_result res;
  lv_error err = {0};
  cli_progress prog;
  cli_progress_init(&prog, "simulate", quiet);
  opt.progress = cli_progress_cb;
  opt.progress_ctx = &prog;
  if (compare) return simulate_compare(&inst, &opt, compare, &prog);
  char what[96];
  snprintf(what, sizeof what, "the time series of %.3g samples", lv_travel_result_samples(&inst, &opt));
  lv_status st = lv_mem_check(lv_travel_result_bytes(&inst, &opt), cli_max_memory, what, &err);
  if (st != LV_OK) return cli_report("simulate", st, &err);
  st = lv_travel_simulate(&inst, &opt, &res, &err);
  cli_progress_done(&prog);
  if (st != LV_OK) {
    lv_travel_result_free(&res);
    return cli_report("simulate", st, &err);
  }
  if (csv) {
    st = lv_travel_write_csv(&res, csv, (int)digits, &err);
    if (st != LV_OK) rc = cli_report("simulate", st, &err);
  }
  lv_ride_result ride_store;
  lv_error ride_err = {0};
  /* A run cut short by --duration holds no whole travel: no ride values then, and no
   * warning either (the JSON says why). */
  int evaluated = 0;
  lv_ride_result *ride = lv_api_simulate_ride(&res, &opt, &ride_store, &ride_err, &evaluated);
  if (!ride && evaluated) cli_warn("simulate", "no ride-quality values: %s", ride_err.message);
  double limits[LV_RIDE_LIMIT_COUNT]; /* a key on the command line replaces the file's */
  for (int k = 0; k < LV_RIDE_LIMIT_COUNT; k++)
    limits[k] = cli_limits[k] > 0.0 ? cli_limits[k] : inst.ride_limits[k];
  const ride_check rck = {limits, inst.travel.jerk};
  if (rc == CLI_OK && json) rc = write_json(&res, ride, &ride_err, &rck, json);
  if (rc == CLI_OK && cli_exchange_wanted(&xch))
    rc = write_exchange(&res, ride, &ride_err, &rck, &xch);
  if (rc == CLI_OK && plot) {
    st = lv_travel_plot_named(&res, inst.name, plot, &err);
    if (st != LV_OK) rc = cli_report("simulate", st, &err);
  }
  const bool stdout_used = (csv && strcmp(csv, "-") == 0) || (json && strcmp(json, "-") == 0);
  if (rc == CLI_OK && !stdout_used) {
    print_text(&res);
    if (ride) {
      lv_ride_options ro;
      lv_ride_options_default(&ro);
      printf("ride (ISO 18738-1):\n");
      ride_cli_print_values(ride, units, ro.hysteresis);
      const double jr = lv_ride_jerk_ratio(ride, inst.travel.jerk);
      if (jr > LV_RIDE_JERK_VIBRATION_FACTOR)
        printf("the jerk, %.3g m/s³, is %.3g x the profile's %g m/s³: it is vibration in the "
               "10 Hz low-pass band, not the motion profile (docs/ride-quality.md, \"Jerk\")\n",
               ride->jerk_max, jr, inst.travel.jerk);
      ride_cli_print_check(ride, limits, units);
    }
  }
  if (ride) lv_ride_result_free(ride);
  lv_travel_result_free(&res);
  return rc;
}
