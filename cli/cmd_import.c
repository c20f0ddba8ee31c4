/* liftvib import: a recording to a liftvib time series (canonical column names, SI units,
 * a time column t in s), through a column mapping given on the command line or in a YAML
 * description (docs/measurements.md). Every analysis command then reads the result. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "liftvib/csv.h"
#include "liftvib/identify.h"

static const char *CMD = "import";

static const char *HELP =
    "usage: liftvib import [RECORDING.csv] (--map MAP.yaml | --map-column SPEC ...)\n"
    "                      [--time-column NAME [--time-unit s|ms] | --fs HZ] --csv OUT\n"
    "                      [--digits D]\n"
    "\n"
    "Converts a recording (CSV with a header row) into a liftvib time series: column t in s\n"
    "(from the time column, or sample / fs), the mapped signals under their canonical names in\n"
    "SI units, and every other column unchanged. Canonical names: a_car, a_cw, a_sheave (m/s^2),\n"
    "v_car (m/s), omega_m (rad/s), theta_m (rad), i_a, i_b, i_c (A), torque (N m).\n"
    "\n"
    "  --map MAP.yaml      YAML description: time_column and time_unit, or sampling_rate;\n"
    "                      optional file (the recording, relative to the YAML file); columns:\n"
    "                      {NAME: {column: COL, unit: UNIT, scale: F, offset: X}} or NAME: COL\n"
    "  --map-column SPEC   NAME=COLUMN[:UNIT][*SCALE], repeatable, e.g. a_car=Acc1:g or\n"
    "                      omega_m=Encoder:rpm*-1 (after --map, adds to it)\n"
    "  --time-column NAME  time column of the recording (default t)\n"
    "  --time-unit s|ms    its unit (default s)\n"
    "  --fs HZ             sampling rate instead of a time column\n"
    "  --csv OUT           the converted series ('-' for standard output)\n"
    "  --digits D          significant digits written (default 10)\n"
    "\n"
    "Units: m/s2, mm/s2, g, m/s, mm/s, rad/s, rpm, rps, Hz, rad, deg, rev, A, mA, kA, N m,\n"
    "kN m, m, mm, s, ms, 1. A statistics line per mapped column is printed on standard error.\n"
    "Exit codes: 0 success, 1 output failure, 2 bad input.\n";

int cmd_import(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    fputs(HELP, stdout);
    return CLI_OK;
  }
  lv_identify_map map;
  lv_identify_map_init(&map);
  const char *csv = NULL, *time_column = NULL, *time_unit = NULL;
  double fs = 0.0;
  long digits = LV_CSV_DEFAULT_DIGITS;
  int mapped = 0;
  lv_error err;
  lv_error_clear(&err);
  static const struct option longopts[] = {{"map", required_argument, 0, 'M'},
                                           {"map-column", required_argument, 0, 'C'},
                                           {"time-column", required_argument, 0, 'T'},
                                           {"time-unit", required_argument, 0, 'U'},
                                           {"fs", required_argument, 0, 'f'},
                                           {"csv", required_argument, 0, 'o'},
                                           {"digits", required_argument, 0, 'd'},
                                           {0, 0, 0, 0}};
  opterr = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
    bool ok = true;
    switch (c) {
    case 'M':
      if (mapped) {
        cli_error(CMD, "--map must come first, once");
        return CLI_BAD_INPUT;
      }
      if (lv_identify_map_load(optarg, &map, &err) != LV_OK) {
        cli_report(CMD, err.status, &err);
        return CLI_BAD_INPUT;
      }
      mapped = 1;
      break;
    case 'C':
      mapped = 1;
      if (lv_identify_map_add_spec(&map, optarg, &err) != LV_OK) {
        cli_report(CMD, err.status, &err);
        return CLI_BAD_INPUT;
      }
      break;
    case 'T': time_column = optarg; break;
    case 'U': time_unit = optarg; break;
    case 'f': ok = cli_parse_double(CMD, "--fs", optarg, 1e-6, 1e9, &fs); break;
    case 'o': csv = optarg; break;
    case 'd': ok = cli_parse_int(CMD, "--digits", optarg, 1, 17, &digits); break;
    default:
      cli_error(CMD, "unknown or incomplete option '%s' (liftvib import --help)", argv[optind - 1]);
      return CLI_BAD_INPUT;
    }
    if (!ok) return CLI_BAD_INPUT;
  }
  if (!mapped) {
    cli_error(CMD, "give the column mapping with --map MAP.yaml or --map-column NAME=COLUMN[:UNIT]");
    return CLI_BAD_INPUT;
  }
  if (!csv) {
    cli_error(CMD, "--csv OUT is required: where the converted series goes");
    return CLI_BAD_INPUT;
  }
  if (fs > 0.0 && time_column) {
    cli_error(CMD, "give either --time-column or --fs, not both");
    return CLI_BAD_INPUT;
  }
  if (fs > 0.0) {
    map.fs = fs;
    map.time_column[0] = '\0';
  } else if (time_column || (!map.time_column[0] && map.fs <= 0.0)) {
    snprintf(map.time_column, sizeof map.time_column, "%s", time_column ? time_column : "t");
    map.fs = 0.0;
  }
  if (time_unit) {
    if (strcmp(time_unit, "s") == 0) map.time_scale = 1.0;
    else if (strcmp(time_unit, "ms") == 0) map.time_scale = 1e-3;
    else {
      cli_error(CMD, "--time-unit: expected s or ms, got '%s'", time_unit);
      return CLI_BAD_INPUT;
    }
  }
  const char *file = optind < argc ? argv[optind] : (map.file[0] ? map.file : NULL);
  if (!file || optind < argc - 1) {
    cli_error(CMD, "expected one RECORDING.csv (or a file named in the YAML description)");
    return CLI_BAD_INPUT;
  }
  lv_table *raw = NULL, *out = NULL;
  lv_status st = lv_csv_read(file, NULL, &raw, &err);
  if (st == LV_OK) st = lv_identify_map_apply(&map, raw, file, &out, &err);
  lv_table_free(raw);
  if (st != LV_OK) {
    cli_report(CMD, st, &err);
    return CLI_BAD_INPUT;
  }
  for (size_t k = 0; k < map.n; k++) {
    const double *col = lv_table_column(out, map.entry[k].name);
    if (!col) continue;
    double lo = INFINITY, hi = -INFINITY, mean = 0.0;
    for (size_t i = 0; i < out->n_rows; i++) {
      lo = fmin(lo, col[i]);
      hi = fmax(hi, col[i]);
      mean += col[i] / (double)out->n_rows;
    }
    fprintf(stderr, "liftvib import: %-10s <- %-16s x %-10g min %-12g mean %-12g max %g\n",
            map.entry[k].name, map.entry[k].column, map.entry[k].scale, lo, mean, hi);
  }
  st = lv_csv_write_digits(csv, (const char *const *)out->names, (const double *const *)out->cols,
                           out->n_cols, out->n_rows, (int)digits, &err);
  lv_table_free(out);
  return cli_report(CMD, st, &err);
}
