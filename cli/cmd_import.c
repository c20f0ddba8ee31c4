/* liftvib import: a recording to a liftvib time series (canonical column names, SI units,
 * a time column t in s), through a column mapping given on the command line or in a YAML
 * description (docs/measurements.md). Every analysis command then reads the result. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "exchange_cli.h"
#include "liftvib/csv.h"
#include "liftvib/identify.h"
#include "liftvib/recording.h"
#include "liftvib/uff.h"

static const char *CMD = "import";

static const char *HELP =
    "usage: liftvib import [RECORDING] [--map MAP.yaml | --map-column SPEC ...]\n"
    "                      [--time-column NAME [--time-unit U] | --fs HZ]\n"
    "                      [--csv OUT] [--mat OUT.mat] [--uff OUT.uff] [--digits D] [--list]\n"
    "\n"
    "Converts a recording into a liftvib time series: column t in s (from the time column,\n"
    "or sample / fs), the mapped signals under their canonical names in SI units, and every\n"
    "other column in SI where its unit is known. Canonical names: a_car, a_cw, a_sheave\n"
    "(m/s^2), v_car (m/s), omega_m (rad/s), theta_m (rad), i_a, i_b, i_c (A), torque (N m).\n"
    "\n"
    "RECORDING: CSV with a header row (',' ';' or tab separated; decimal comma with ';' or\n"
    "tab; units in the header as 'Accel Z (g)' or 'Time [ms]'); a Universal File (.uff,\n"
    ".unv) whose datasets 58 that are time responses become columns named by their ID line\n"
    "1, t their abscissa, values in SI by their ordinate units label; or a MAT file (.mat)\n"
    "whose numeric vectors (variables or struct fields) become columns under their names.\n"
    "A CSV recording needs a mapping; UFF and MAT do not.\n"
    "\n"
    "  --map MAP.yaml      YAML description: time_column and time_unit, or sampling_rate;\n"
    "                      optional file (the recording, relative to the YAML file); columns:\n"
    "                      {NAME: {column: COL, unit: UNIT, scale: F, offset: X}} or NAME: COL\n"
    "  --map-column SPEC   NAME=COLUMN[:UNIT][*SCALE], repeatable, e.g. a_car=Acc1:g or\n"
    "                      omega_m=Encoder:rpm*-1 (after --map, adds to it); a UNIT given\n"
    "                      here overrides the unit in the file\n"
    "  --time-column NAME  time column of the recording (default t)\n"
    "  --time-unit U       its unit: s, ms, us, min (default: from the file, else s)\n"
    "  --fs HZ             sampling rate instead of a time column\n"
    "  --csv OUT           the converted series ('-' for standard output)\n"
    "  --digits D          significant digits written (default 10)\n"
    "  --list              print the columns, datasets or variables found and stop\n";

static void print_list(const char *file, const lv_recording *rec) {
  printf("%s: %zu item(s)\n", file, rec->n_items);
  for (size_t i = 0; i < rec->n_items; i++) {
    const lv_recording_item *it = &rec->items[i];
    printf("  %-28s %-24s unit %-12s %8zu values%s%s\n", it->source, it->name,
           it->unit[0] ? it->unit : "-", it->n, it->note[0] ? "  not used: " : "", it->note);
  }
}

int cmd_import(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    fputs(HELP, stdout);
    cli_exchange_usage(stdout);
    fputs("\nUnits: m/s2 (m/s^2, m/s\xc2\xb2), mm/s2, g, m/s, mm/s, rad/s, rpm, rps, Hz, rad, deg, rev,\n"
          "A, mA, kA, N m, kN m, N, kN, m, mm, s, ms, us, min, V, 1. A statistics line per mapped\n"
          "column is printed on standard error. Exit codes: 0 success, 1 output failure, 2 bad\n"
          "input.\n", stdout);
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
                                           {"list", no_argument, 0, 'l'},
                                           CLI_EXCHANGE_LONGOPTS,
                                           {0, 0, 0, 0}};
  cli_exchange xch = {0};
  int list = 0;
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
    case 'l': list = 1; break;
    default:
      if (cli_exchange_option(&xch, c, optarg)) break;
      cli_error(CMD, "unknown or incomplete option '%s' (liftvib import --help)", argv[optind - 1]);
      return CLI_BAD_INPUT;
    }
    if (!ok) return CLI_BAD_INPUT;
  }
  if (!csv && !cli_exchange_wanted(&xch) && !list) {
    cli_error(CMD, "--csv OUT (or --mat, --uff) is required: where the converted series goes");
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
    if (lv_recording_time_unit(time_unit, &map.time_scale, &err) != LV_OK) {
      cli_error(CMD, "--time-unit: %s", err.message);
      return CLI_BAD_INPUT;
    }
    map.time_unit_given = 1;
  }
  const char *file = optind < argc ? argv[optind] : (map.file[0] ? map.file : NULL);
  if (!file || optind < argc - 1) {
    cli_error(CMD, "expected one RECORDING (or a file named in the YAML description)");
    return CLI_BAD_INPUT;
  }
  lv_recording rec;
  lv_recording_options ro = {0};
  ro.time_column = map.time_column[0] ? map.time_column : "t";
  lv_table *out = NULL;
  lv_status st = lv_recording_read(file, &ro, &rec, &err);
  if (list && rec.n_items) { /* also when none of them can be a column */
    print_list(file, &rec);
    lv_recording_free(&rec);
    return CLI_OK;
  }
  for (size_t i = 0; i < rec.n_warnings; i++) cli_warn(CMD, "%s", rec.warnings[i]);
  if (st == LV_OK && !mapped && rec.format == LV_RECORDING_CSV) {
    lv_recording_free(&rec);
    cli_error(CMD, "give the column mapping with --map MAP.yaml or --map-column NAME=COLUMN[:UNIT]");
    return CLI_BAD_INPUT;
  }
  if (st == LV_OK) st = lv_recording_map(&map, &rec, file, &out, &err);
  lv_recording_free(&rec);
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
  int rc = CLI_OK;
  if (csv) {
    st = lv_csv_write_digits(csv, (const char *const *)out->names, (const double *const *)out->cols,
                             out->n_cols, out->n_rows, (int)digits, &err);
    rc = cli_report(CMD, st, &err);
  }
  if (rc == CLI_OK && cli_exchange_wanted(&xch))
    rc = cli_exchange_write(CMD, &xch, (const char *const *)out->names,
                            (const double *const *)out->cols, NULL, out->n_cols, out->n_rows,
                            LV_UFF_TIME, NULL);
  lv_table_free(out);
  return rc;
}
