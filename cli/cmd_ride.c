/* liftvib ride FILE.csv [--column NAME] [--time-column NAME] [--units m/s2|g] [--axis z|x|y]
 * [--vertical-column NAME] [--json] [--plot FIG]: ISO 18738-1 ride quality of one travel
 * (src/ride, docs/ride-quality.md). Prints a summary (or the JSON with --json) and draws the
 * weighted vibration with the regions above acceleration, jerk and speed. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "liftvib/api.h"
#include "liftvib/csv.h"
#include "liftvib/json.h"
#include "liftvib/plot.h"
#include "liftvib/recording.h"
#include "liftvib/ride.h"
#include "liftvib/ride_plot.h"
#include "ride_cli.h"
#include "signal_cli.h"

static const char *CMD = "ride";

static void usage(FILE *out) {
  fprintf(out,
          "usage: liftvib ride FILE.csv [--column NAME] [--time-column NAME] [--units m/s2|g]\n"
          "                    [--axis z|x|y] [--vertical-column NAME] [--json] [--plot FIG]\n"
          "                    [--ride-units m/s2|mg] [--limit KEY=VALUE ...]\n\n"
          "Ride quality of one lift travel after ISO 18738-1: weighted vibration (Wk for z, Wd\n"
          "for x, y; maximum and A95 half-period peak-to-peak) in the constant-speed region and\n"
          "over the travel, maximum and A95 acceleration and deceleration, maximum jerk,\n"
          "maximum speed and V95, travel time. Regions are found from the signal itself.\n\n"
          "input:\n"
          "  --column NAME           acceleration column (default a_car)\n"
          "  --time-unit U           its unit: s, ms, us, min (default: from the header,\n"
          "                          'Time (ms)', or the UFF abscissa; else s)\n"
          "  --time-column NAME      time stamps in s (default t); irregular stamps are\n"
          "                          resampled with a warning\n"
          "  --units m/s2|g          unit of the acceleration (default m/s2)\n"
          "  --axis z|x|y            z vertical, up positive (default); x, y horizontal\n"
          "  --vertical-column NAME  for x and y: the vertical acceleration that gives the\n"
          "                          travel regions (required for x and y)\n"
          "  --no-offset             keep the signal's rest level (default: remove the rest\n"
          "                          level, e.g. gravity, found from the signal)\n"
          "evaluation (defaults are those of docs/ride-quality.md):\n"
          "  --constant-fraction F   constant speed where |v| >= F v_max (default 0.95)\n"
          "  --hysteresis A          zero-crossing hysteresis, m/s^2 (default 0.005)\n"
          "output:\n"
          "  --json                  JSON on standard output instead of the summary\n"
          "  --plot FIG              figure: weighted vibration (max and A95 pk-pk, limits),\n"
          "                          acceleration, jerk, speed\n"
          "  --ride-units m/s2|mg    units of the accelerations in the summary and the figure\n"
          "                          (default m/s2; mg = 1e-3 x 9.80665 m/s^2; JSON stays SI)\n"
          "  --limit KEY=VALUE       a limit on a value, KEY a field of the JSON (vibration_ may\n"
          "                          be left out: a95_pk_pk), VALUE in its SI unit; repeatable.\n"
          "                          Adds a pass/fail table and the verdict (exit code still 0)\n\n"
          "FIG: a figure file, .png, .svg or .pdf (the format by its extension).\n"
          "Exit codes: 0 success, 1 numerical or output failure, 2 bad input.\n");
}

static void write_json(FILE *fp, const lv_ride_result *r, const lv_ride_options *o,
                       const lv_ride_warnings *input_warnings, const char *file,
                       const char *column, int resampled, const double *limits,
                       lv_error *err_out, lv_status *st) {
  lv_json j;
  lv_json_init(&j, fp, 2);
  lv_api_ride_json(&j, r, o, input_warnings, file, column, resampled, limits);
  *st = lv_json_finish(&j, err_out);
}

static void print_summary(const lv_ride_result *r, lv_ride_units u, double hysteresis) {
  const lv_ride_regions *g = &r->regions;
  printf("travel %s, %.3f s (%.3f .. %.3f s), %s constant-speed stage\n",
         r->direction > 0 ? "up" : "down", r->travel_time, g->start, g->stop,
         r->has_constant_speed ? "with" : "without");
  if (r->has_constant_speed)
    printf("regions: acceleration %.3f-%.3f s, constant speed %.3f-%.3f s, deceleration "
           "%.3f-%.3f s\n",
           g->start, g->accel_end, g->constant_start, g->constant_end, g->decel_start, g->stop);
  else
    printf("regions: acceleration %.3f-%.3f s, deceleration %.3f-%.3f s\n", g->start,
           g->accel_end, g->decel_start, g->stop);
  ride_cli_print_values(r, u, hysteresis);
}

int cmd_ride(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    usage(stdout);
    return CLI_OK;
  }
  const char *column = "a_car", *time_column = "t", *vcolumn = NULL, *plot = NULL;
  int json = 0;
  double time_scale = 0.0;
  lv_ride_options o;
  lv_ride_options_default(&o);
  lv_error err;
  lv_error_clear(&err);
  static const struct option longopts[] = {{"column", required_argument, 0, 'c'},
                                           {"time-column", required_argument, 0, 't'},
                                           {"time-unit", required_argument, 0, 'T'},
                                           {"units", required_argument, 0, 'u'},
                                           {"axis", required_argument, 0, 'a'},
                                           {"vertical-column", required_argument, 0, 'v'},
                                           {"no-offset", no_argument, 0, 'n'},
                                           {"constant-fraction", required_argument, 0, 'f'},
                                           {"hysteresis", required_argument, 0, 'h'},
                                           {"json", no_argument, 0, 'j'},
                                           {"plot", required_argument, 0, 'p'},
                                           {"ride-units", required_argument, 0, 'U'},
                                           {"limit", required_argument, 0, 'L'},
                                           {0, 0, 0, 0}};
  lv_ride_units units = LV_RIDE_UNITS_SI;
  double limits[LV_RIDE_LIMIT_COUNT] = {0};
  opterr = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
    switch (c) {
    case 'c': column = optarg; break;
    case 't': time_column = optarg; break;
    case 'T':
      if (lv_recording_time_unit(optarg, &time_scale, &err) != LV_OK) {
        cli_error(CMD, "--time-unit: %s", err.message);
        return CLI_BAD_INPUT;
      }
      break;
    case 'v': vcolumn = optarg; break;
    case 'u':
      if (strcmp(optarg, "g") == 0) o.units_g = 1;
      else if (strcmp(optarg, "m/s2") == 0 || strcmp(optarg, "m/s^2") == 0) o.units_g = 0;
      else {
        cli_error(CMD, "--units: expected m/s2 or g, got '%s'", optarg);
        return CLI_BAD_INPUT;
      }
      break;
    case 'a':
      if (lv_ride_axis_parse(optarg, &o.axis, &err) != LV_OK) {
        cli_error(CMD, "--axis: %s", err.message);
        return CLI_BAD_INPUT;
      }
      break;
    case 'n': o.remove_offset = 0; break;
    case 'f':
      if (!cli_parse_double(CMD, "--constant-fraction", optarg, 0.5, 0.999, &o.constant_fraction))
        return CLI_BAD_INPUT;
      break;
    case 'h':
      if (!cli_parse_double(CMD, "--hysteresis", optarg, 0.0, 10.0, &o.hysteresis))
        return CLI_BAD_INPUT;
      break;
    case 'j': json = 1; break;
    case 'p': plot = optarg; if (!cli_check_plot("ride", "--plot", optarg)) return CLI_BAD_INPUT; break;
    case 'U':
      if (!ride_cli_units_option(CMD, optarg, &units)) return CLI_BAD_INPUT;
      break;
    case 'L':
      if (!ride_cli_limit_option(CMD, optarg, limits)) return CLI_BAD_INPUT;
      break;
    default:
      cli_error(CMD, "unknown or incomplete option '%s' (liftvib ride --help)", argv[optind - 1]);
      return CLI_BAD_INPUT;
    }
  }
  if (optind != argc - 1) {
    cli_error(CMD, optind >= argc ? "no input FILE.csv given (liftvib ride --help)"
                                  : "exactly one input FILE.csv expected");
    return CLI_BAD_INPUT;
  }
  const char *file = argv[optind];
  if (o.axis != LV_RIDE_AXIS_Z && !vcolumn) {
    cli_error(CMD, "--axis %s needs --vertical-column NAME: the travel regions come from the "
                   "vertical acceleration", lv_ride_axis_name(o.axis));
    return CLI_BAD_INPUT;
  }
  lv_table *tab = NULL;
  int rrc = signal_cli_read_table(CMD, file, time_column, time_scale, &tab);
  if (rrc != CLI_OK) return rrc;
  lv_status st = LV_OK;
  const double *x = NULL, *t = NULL, *vz = NULL;
  st = lv_table_require(tab, column, file, &x, &err);
  if (st == LV_OK) st = lv_table_require(tab, time_column, file, &t, &err);
  if (st == LV_OK && vcolumn) st = lv_table_require(tab, vcolumn, file, &vz, &err);
  double *y = NULL, *yv = NULL;
  size_t ny = 0, nyv = 0;
  double fs = 0.0, t0 = 0.0;
  lv_ride_warnings iw = {0}, dummy = {0};
  if (st == LV_OK) st = lv_ride_resample(t, x, tab->n_rows, cli_max_memory, &y, &ny, &fs, &t0, &iw, &err);
  if (st == LV_OK && vz) st = lv_ride_resample(t, vz, tab->n_rows, cli_max_memory, &yv, &nyv, &fs, &t0, &dummy, &err);
  if (st != LV_OK) {
    int rc = cli_report(CMD, st, &err);
    if (st == LV_ERR_INPUT && strstr(err.message, file) == NULL)
      fprintf(stderr, "  (in %s, column '%s', time column '%s')\n", file, column, time_column);
    free(y);
    free(yv);
    lv_table_free(tab);
    return rc;
  }
  int resampled = iw.n > 0;
  for (int i = 0; i < iw.n; i++) cli_warn(CMD, "%s: %s", file, iw.msg[i]);
  o.t0 = t0;
  o.vertical = yv;
  o.keep_signals = plot != NULL;
  lv_ride_result r;
  st = lv_ride_evaluate(y, ny, fs, &o, &r, &err);
  int rc = CLI_OK;
  if (st != LV_OK) {
    cli_error(CMD, "%s: %s", file, err.message);
    rc = lv_status_exit_code(st);
  } else {
    for (int i = 0; i < r.warnings.n; i++) cli_warn(CMD, "%s: %s", file, r.warnings.msg[i]);
    if (json) {
      lv_status js;
      write_json(stdout, &r, &o, &iw, file, column, resampled, limits, &err, &js);
      if (js != LV_OK) {
        cli_report(CMD, js, &err);
        rc = CLI_FAIL; /* stdout could not be written */
      }
    } else {
      print_summary(&r, units, o.hysteresis);
      ride_cli_print_check(&r, limits, units);
    }
    if (plot && rc == CLI_OK) {
      char title[300];
      snprintf(title, sizeof title, "Ride quality (ISO 18738-1): %s, column %s", file, column);
      if (lv_plot_ride(&r, units, limits, title, plot, &err) != LV_OK) {
        cli_report(CMD, err.status, &err);
        rc = CLI_FAIL;
      }
    }
    lv_ride_result_free(&r);
  }
  free(y);
  free(yv);
  lv_table_free(tab);
  return rc;
}
