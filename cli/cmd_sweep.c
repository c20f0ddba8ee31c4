/* liftvib sweep: natural frequencies against position over the travel. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "liftvib/api.h"
#include "modal_cli.h"
#include "progress.h"

static const char *HELP =
    "usage: liftvib sweep [FILE] --from L0 --to L1 [options]\n"
    "\n"
    "Natural frequencies at evenly spaced positions between rope lengths L0 and L1 (m),\n"
    "for one or several models, written as CSV and plotted.\n"
    "\n"
    "  --from L0, --to L1      rope lengths (of the rope chosen by --by); default: the\n"
    "                          installation's travel, or 2 % .. 98 % of the valid range\n"
    "                          (the hoist length, narrowed by compensation ropes)\n"
    "  --by car-rope|counterweight-rope   which rope length the positions give (default\n"
    "                          car-rope: 1:1 car to sheave, 2:1 l1)\n"
    "  --points N              number of positions (default 200)\n"
    "  --model LIST            comma-separated models: dpm, lpm, fe (default dpm,lpm)\n"
    "  --lpm-masses N          lpm: masses per span (default 1); fe: elements (default 20)\n"
    "  --count K               modes per position, rigid-body mode included (default 6)\n"
    "  --csv OUT               CSV: car_rope, counterweight_rope, <model>_f<i> (Hz, i from 1)\n"
    "  --mat OUT.mat           the same columns as MATLAB/Octave struct 'sweep' with units\n"
    "  --plot FIG              frequencies against position, the models overlaid\n"
    "  --shapes-plot FIG       mode shapes 2-5 at --shapes-at (DPM with the first discrete\n"
    "  --shapes-at L           model of --model, or lpm), by default at the start position\n"
    "  --quiet                 no progress on standard error (shown for runs over 2 s)\n"
    "\n"
    "Without --csv, --mat and --plot the CSV goes to standard output.\n"
    "FIG: a figure file, .png, .svg or .pdf (the format by its extension).\n"
    "Exit codes: 0 success, 1 numerical failure, 2 bad input.\n";

#define MAX_MODELS 3

static int parse_models(const char *list, lv_modal_model *models, size_t *n) {
  lv_error err;
  if (lv_api_modal_models(list, models, MAX_MODELS, n, &err) == LV_OK) return CLI_OK;
  cli_error("sweep", "--model: %s", err.message);
  return CLI_BAD_INPUT;
}

int cmd_sweep(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    fputs(HELP, stdout);
    return CLI_OK;
  }
  modal_cli_args a;
  modal_cli_args_init(&a);
  const char *csv = NULL, *plot = NULL, *shapes_plot = NULL, *model_list = "dpm,lpm";
  double from = NAN, to = NAN, shapes_at = NAN;
  long points = 200;
  lv_sweep_axis by = LV_SWEEP_BY_CAR_ROPE;
  static const struct option longopts[] = {
      {"from", required_argument, 0, 'F'},        {"to", required_argument, 0, 'T'},
      {"points", required_argument, 0, 'P'},      {"by", required_argument, 0, 'B'},
      {"model", required_argument, 0, 'M'},       {"lpm-masses", required_argument, 0, 'n'},
      {"count", required_argument, 0, 'k'},       {"csv", required_argument, 0, 'o'},
      {"plot", required_argument, 0, 'p'},        {"shapes-plot", required_argument, 0, 's'},
      {"shapes-at", required_argument, 0, 'a'},   {"mat", required_argument, 0, 'm'},
      {"quiet", no_argument, 0, 'q'},             {0, 0, 0, 0}};
  bool quiet = false;
  const char *mat = NULL;
  opterr = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
    bool ok = true;
    switch (c) {
    case 'F': ok = cli_parse_double("sweep", "--from", optarg, 0.0, 1e5, &from); break;
    case 'T': ok = cli_parse_double("sweep", "--to", optarg, 0.0, 1e5, &to); break;
    case 'a': ok = cli_parse_double("sweep", "--shapes-at", optarg, 0.0, 1e5, &shapes_at); break;
    case 'P': ok = cli_parse_int("sweep", "--points", optarg, 2, 1000000, &points); break;
    case 'B':
      if (strcmp(optarg, "car-rope") == 0) by = LV_SWEEP_BY_CAR_ROPE;
      else if (strcmp(optarg, "counterweight-rope") == 0) by = LV_SWEEP_BY_COUNTERWEIGHT_ROPE;
      else {
        cli_error("sweep", "--by: expected car-rope or counterweight-rope, got '%s'", optarg);
        ok = false;
      }
      break;
    case 'M': model_list = optarg; break;
    case 'o': csv = optarg; break;
    case 'm': mat = optarg; break;
    case 'p': plot = optarg; if (!cli_check_plot("sweep", "--plot", optarg)) return CLI_BAD_INPUT; break;
    case 's': shapes_plot = optarg; if (!cli_check_plot("sweep", "--shapes-plot", optarg)) return CLI_BAD_INPUT; break;
    case 'q': quiet = true; break;
    case '?':
      cli_error("sweep", "unknown or incomplete option '%s' (liftvib sweep --help)", argv[optind - 1]);
      return CLI_BAD_INPUT;
    default: ok = modal_cli_option("sweep", c, optarg, &a);
    }
    if (!ok) return CLI_BAD_INPUT;
  }
  if (optind < argc - 1) {
    cli_error("sweep", "more than one installation file given ('%s', '%s')", argv[optind], argv[optind + 1]);
    return CLI_BAD_INPUT;
  }
  lv_modal_model models[MAX_MODELS];
  size_t n_models = 0;
  int rc = parse_models(model_list, models, &n_models);
  if (rc != CLI_OK) return rc;
  lv_installation inst;
  rc = cli_load_installation("sweep", optind < argc ? argv[optind] : NULL, &inst);
  if (rc != CLI_OK) return rc;
  double d_from, d_to;
  lv_api_sweep_range(&inst, by, &d_from, &d_to);
  if (!isnan(from) && !isnan(to) && from > to)
    cli_warn("sweep", "--from %g is above --to %g: the sweep runs downwards, from %g to %g", from,
             to, from, to);
  if (isnan(from)) from = d_from;
  if (isnan(to)) to = d_to;
  if (isnan(shapes_at)) shapes_at = from;

  lv_sweep sw[MAX_MODELS];
  const lv_sweep *swp[MAX_MODELS];
  char labels[MAX_MODELS][48];
  const char *lbl[MAX_MODELS];
  size_t done = 0;
  lv_error err;
  lv_status st = LV_OK;
  cli_progress prog;
  cli_progress_init(&prog, "sweep", quiet);
  for (; done < n_models && st == LV_OK; done++) {
    lv_modal_options o = modal_cli_options(&a, models[done]);
    if (o.count == 0) o.count = 6;
    /* one share per model */
    cli_progress_stage(&prog, (double)done / (double)n_models, (double)(done + 1) / (double)n_models,
                       lv_modal_model_name(models[done]));
    o.progress = cli_progress_cb;
    o.progress_ctx = &prog;
    st = lv_modal_sweep(&inst, by, from, to, (size_t)points, &o, &sw[done], &err);
    if (st != LV_OK) break;
    if (done + 1 == n_models) cli_progress_done(&prog);
    swp[done] = &sw[done];
    if (models[done] == LV_MODAL_DPM) snprintf(labels[done], sizeof labels[done], "DPM (exact)");
    else
      snprintf(labels[done], sizeof labels[done], "%s N=%d", models[done] == LV_MODAL_FE ? "FE" : "LPM",
               o.elements);
    lbl[done] = labels[done];
  }
  if (st == LV_OK && (csv || (!plot && !mat))) st = lv_modal_sweep_write_csv(csv ? csv : "-", sw, models, n_models, &err);
  if (st == LV_OK && mat) st = lv_modal_sweep_write_mat(mat, sw, models, n_models, &err);
  rc = cli_report("sweep", st, &err);
  if (rc == CLI_OK && plot) {
    char title[400];
    snprintf(title, sizeof title, "%s: natural frequencies over the travel",
             inst.name[0] ? inst.name : "installation");
    /* 2:1: the five lowest non-zero modes against l1 (thesis Fig 7.5). */
    bool two = inst.roping == LV_ROPING_2TO1;
    const char *xl = !two ? NULL
                     : by == LV_SWEEP_BY_CAR_ROPE ? "l1: car pulley to its rope anchor (m)"
                                                  : "l2: counterweight pulley to its rope anchor (m)";
    st = lv_plot_sweep_lowest(swp, lbl, n_models, by, two ? 5 : 2, xl, title, plot, &err);
    rc = cli_report("sweep", st, &err);
  }
  if (rc == CLI_OK && shapes_plot) {
    modal_cli_args pa = a;
    pa.car_rope = by == LV_SWEEP_BY_CAR_ROPE ? shapes_at : (double)NAN;
    pa.counterweight_rope = by == LV_SWEEP_BY_CAR_ROPE ? (double)NAN : shapes_at;
    lv_position pos;
    lv_network net;
    lv_modal_model cmp = LV_MODAL_LPM;
    for (size_t i = 0; i < n_models; i++)
      if (models[i] != LV_MODAL_DPM) {
        cmp = models[i];
        break;
      }
    rc = modal_cli_position("sweep", &inst, &pa, &pos, &net);
    if (rc == CLI_OK) rc = modal_cli_shape_plot("sweep", &inst, &net, &pos, &pa, cmp, shapes_plot);
  }
  for (size_t i = 0; i < done && i < n_models; i++) lv_modal_sweep_free(&sw[i]);
  return rc;
}
