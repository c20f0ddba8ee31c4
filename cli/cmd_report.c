/* liftvib report: the full analysis of an installation as a directory of figures,
 * summary.json and index.html. */
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "liftvib/galerkin.h"
#include "liftvib/report.h"
#include "progress.h"
#include "ride_cli.h"

static const char *HELP =
    "usage: liftvib report [FILE] --out DIR [options]\n"
    "\n"
    "Writes the analysis of the installation FILE (default: the thesis's 1:1 laboratory\n"
    "rig) into DIR: natural frequencies over the travel (DPM and LPM) and mode shapes at the\n"
    "start, middle and end; with motor and travel blocks also the resonance map of the\n"
    "machine harmonics against the natural frequencies, the simulated travel (speed,\n"
    "accelerations, torque; the other travel model or a finer LPM overlaid), the torque\n"
    "ripple spectrum, spectrograms of the car and counterweight accelerations with the\n"
    "natural and excitation frequencies traced, the simulated car acceleration at each\n"
    "resonance, and the ride quality (ISO 18738-1: figure, table, limits and verdict);\n"
    "with --rated-load the load cases. DIR/summary.json holds the numbers, DIR/index.html\n"
    "is the page to open in a browser (docs/report.md).\n"
    "\n"
    "  --out DIR            output directory (created if needed)\n"
    "  --margin F           relative margin of near approaches in the resonance map (0.1)\n"
    "  --model lpm|dpm      model of the simulated travel (default lpm)\n"
    "  --lpm-masses N       lpm: interior rope nodes per side, 0..1000 (default 1)\n"
    "  --modes n            dpm: elastic modes, 1..12 (default 2; the rigid-body\n"
    "                       coordinate is always in)\n"
    "  --rate HZ            output sampling rate of the simulations (default 2048)\n"
    "  --fmax HZ            upper end of the spectrograms (default: 15 % above the\n"
    "                       machine's orders at cruise speed and the lowest natural\n"
    "                       frequencies; at most half the rate)\n"
    "  --ride-units m/s2|mg units of the ride values and figures (default m/s2)\n"
    "  --limit KEY=VALUE    ride limit (as `ride --limit`; replaces the installation's\n"
    "                       ride_limits for that key); repeatable\n"
    "  --rated-load KG      load cases: empty car (car.mass as given) and full car (+ KG),\n"
    "                       each up and down: a table, ride and acceleration figures per\n"
    "                       case, the worst case named\n"
    "  --quiet              no progress on standard error\n"
    "  --mat                every CSV of the report also as a MAT file beside it\n"
    "                       (DIR/sweep.mat: struct 'sweep', as sweep --mat)\n"
    "\n"
    "Exit codes: 0 success, 1 numerical or output failure, 2 bad input.\n";

static void show_progress(void *ctx, double fraction, const char *what) {
  cli_progress *p = ctx;
  if (strcmp(p->text, what) != 0) cli_progress_text(p, "%s", what);
  cli_progress_update(p, fraction);
}

int cmd_report(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    fputs(HELP, stdout);
    return CLI_OK;
  }
  const char *out = NULL;
  bool quiet = false;
  lv_report_options opt;
  lv_report_options_default(&opt);
  static const struct option longopts[] = {{"out", required_argument, 0, 'o'},
                                           {"margin", required_argument, 0, 'm'},
                                           {"quiet", no_argument, 0, 'q'},
                                           {"model", required_argument, 0, 'M'},
                                           {"lpm-masses", required_argument, 0, 'n'},
                                           {"modes", required_argument, 0, 'k'},
                                           {"rate", required_argument, 0, 'r'},
                                           {"fmax", required_argument, 0, 'f'},
                                           {"ride-units", required_argument, 0, 'U'},
                                           {"limit", required_argument, 0, 'L'},
                                           {"rated-load", required_argument, 0, 'R'},
                                           {"mat", no_argument, 0, 'X'},
                                           {0, 0, 0, 0}};
  opterr = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
    if (c == 'o') {
      out = optarg;
    }
    else if (c == 'q') quiet = true;
    else if (c == 'M') {
      if (!lv_travel_model_parse(optarg, &opt.model)) {
        cli_error("report", "--model: expected lpm or dpm, got '%s'", optarg);
        return CLI_BAD_INPUT;
      }
    } else if (c == 'n' || c == 'k') {
      long v;
      if (!cli_parse_int("report", c == 'n' ? "--lpm-masses" : "--modes", optarg, c == 'n' ? 0 : 1,
                         c == 'n' ? LV_TRAVEL_MAX_MASSES : LV_GALERKIN_MAX_MODES, &v))
        return CLI_BAD_INPUT;
      if (c == 'n') opt.masses = (int)v;
      else opt.modes = (int)v;
    } else if (c == 'r') {
      if (!cli_parse_double("report", "--rate", optarg, 256.0, 1e6, &opt.rate)) return CLI_BAD_INPUT;
    } else if (c == 'f') {
      if (!cli_parse_double("report", "--fmax", optarg, 1.0, 5e5, &opt.spectrogram_fmax))
        return CLI_BAD_INPUT;
    } else if (c == 'U') {
      if (!ride_cli_units_option("report", optarg, &opt.ride_units)) return CLI_BAD_INPUT;
    } else if (c == 'L') {
      if (!ride_cli_limit_option("report", optarg, opt.ride_limits)) return CLI_BAD_INPUT;
    } else if (c == 'R') {
      if (!cli_parse_double("report", "--rated-load", optarg, 1.0, 1e6, &opt.rated_load))
        return CLI_BAD_INPUT;
    }
    else if (c == 'X') opt.mat = 1;
    else if (c == 'm') {
      if (!cli_parse_double("report", "--margin", optarg, 0.0, 0.99, &opt.margin)) return CLI_BAD_INPUT;
    } else {
      cli_error("report", "unknown or incomplete option '%s' (liftvib report --help)", argv[optind - 1]);
      return CLI_BAD_INPUT;
    }
  }
  if (!out) {
    cli_error("report", "--out DIR is required: the directory the report is written to");
    return CLI_BAD_INPUT;
  }
  if (optind < argc - 1) {
    cli_error("report", "more than one installation file given");
    return CLI_BAD_INPUT;
  }
  const char *file = optind < argc ? argv[optind] : NULL;
  lv_installation inst;
  int rc = cli_load_installation("report", file, &inst);
  if (rc != CLI_OK) return rc;
  if (file) opt.source = file;
  cli_progress prog;
  cli_progress_init(&prog, "report", quiet);
  opt.progress_fraction = show_progress;
  opt.progress_ctx = &prog;
  lv_error err;
  lv_status st = lv_report_write(&inst, out, &opt, &err);
  cli_progress_done(&prog);
  if (st != LV_OK) return cli_report("report", st, &err);
  printf("%s/index.html\n", out);
  return CLI_OK;
}
