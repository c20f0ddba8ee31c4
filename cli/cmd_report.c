/* liftvib report: the full analysis of an installation as a directory of figures,
 * summary.json and index.html. */
#include <getopt.h>
#include <stdio.h>

#include "cli.h"
#include "commands.h"
#include "liftvib/report.h"

static const char *HELP =
    "usage: liftvib report [FILE] --out DIR [--margin F] [--mat]\n"
    "\n"
    "Writes the analysis of the installation FILE (default: the thesis's 1:1 laboratory\n"
    "rig) into DIR: natural frequencies over the travel (DPM and LPM), mode shapes at the\n"
    "start, middle and end, the resonance map of machine harmonics against natural\n"
    "frequencies, DIR/summary.json with the numbers and DIR/index.html to open in a browser.\n"
    "\n"
    "  --out DIR    output directory (created if needed)\n"
    "  --margin F   relative margin of near approaches in the resonance map (default 0.1)\n"
    "  --mat        every CSV of the report also as a MAT file beside it (DIR/sweep.mat:\n"
    "               struct 'sweep', the columns of sweep.csv with units, as sweep --mat)\n"
    "\n"
    "Exit codes: 0 success, 1 numerical or output failure, 2 bad input.\n";

static void show_progress(int step, int total, const char *what, void *ctx) {
  (void)ctx;
  fprintf(stderr, "liftvib report: [%d/%d] %s\n", step, total, what);
}

int cmd_report(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    fputs(HELP, stdout);
    return CLI_OK;
  }
  const char *out = NULL;
  lv_report_options opt;
  lv_report_options_default(&opt);
  static const struct option longopts[] = {{"out", required_argument, 0, 'o'},
                                           {"margin", required_argument, 0, 'm'},
                                           {"mat", no_argument, 0, 'M'},
                                           {0, 0, 0, 0}};
  opterr = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
    if (c == 'o') out = optarg;
    else if (c == 'M') opt.mat = 1;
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
  opt.progress = show_progress;
  lv_error err;
  lv_status st = lv_report_write(&inst, out, &opt, &err);
  if (st != LV_OK) return cli_report("report", st, &err);
  printf("%s/index.html\n", out);
  return CLI_OK;
}
