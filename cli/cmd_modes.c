/* liftvib modes: natural frequencies and mode shapes at one position. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "liftvib/api.h"
#include "liftvib/json.h"
#include "modal_cli.h"

static const char *HELP =
    "usage: liftvib modes [FILE] [--car-rope L | --counterweight-rope L] [options]\n"
    "\n"
    "Natural frequencies (ascending, rigid-body mode at 0 Hz first) and mode shapes of\n"
    "the installation FILE (default: the thesis's 1:1 laboratory rig) at one position\n"
    "(default: the start of the travel block's travel, travel.from_car_rope).\n"
    "\n"
    "  --car-rope L            car-side rope length, m (1:1: car to sheave; 2:1: l1)\n"
    "  --counterweight-rope L  counterweight-side rope length, m\n"
    "  --model dpm|lpm|fe      exact distributed model (default), lumped masses, finite elements\n"
    "  --lpm-masses N          lpm: lumped masses per span (default 1: the thesis's 5-DOF\n"
    "                          model for 1:1); fe: elements per span (default 20)\n"
    "  --count K               number of modes, rigid-body mode included (default 6)\n"
    "  --fmax HZ               instead of --count: every mode up to HZ\n"
    "  --json                  print a JSON object (with mode values at the bodies)\n"
    "  --plot FIG              mode shapes 2-5 along the rope, DPM with the discrete model\n"
    "                          (--compare, default lpm with --lpm-masses) as markers\n"
    "  --compare lpm|fe        discrete model drawn with the DPM in --plot\n"
    "\n"
    "FIG: a figure file, .png, .svg or .pdf (the format by its extension).\n"
    "Exit codes: 0 success, 1 numerical failure, 2 bad input.\n";

static void print_text(const lv_installation *inst, const lv_position *pos, const lv_network *net,
                       const lv_modes *m) {
  const char *roping = inst->roping == LV_ROPING_1TO1 ? "1:1" : "2:1";
  const char *name = inst->name[0] ? inst->name : "installation";
  /* the roping once: names often say it already ("Laboratory rig, 1:1 roping") */
  if (strstr(name, roping)) printf("%s, model %s", name, lv_modal_model_name(m->model));
  else printf("%s (%s roping), model %s", name, roping, lv_modal_model_name(m->model));
  if (m->model != LV_MODAL_DPM) printf(" (%d per span)", m->elements);
  printf("\ncar rope %.4f m, counterweight rope %.4f m\n\n", pos->car_rope, pos->counterweight_rope);
  printf("%5s %16s %14s", "mode", "frequency (Hz)", "modal mass(kg)");
  /* a rotation as the displacement of its rim (radius x rotation): metres like the
   * translations beside it, so the columns compare */
  for (size_t k = 0; k < net->n_coords; k++) {
    char head[64];
    const char *nm = net->coords[k].name;
    size_t n = strlen(nm);
    if (net->coords[k].kind == LV_COORD_ROTATION && n > 9 && strcmp(nm + n - 9, " rotation") == 0)
      n -= 9;
    snprintf(head, sizeof head, "%.*s%s", (int)n, nm,
             net->coords[k].kind == LV_COORD_ROTATION ? " rim" : "");
    printf(" %14s", head);
  }
  printf("\n");
  for (size_t i = 0; i < m->n_modes; i++) {
    printf("%5zu %16.10g %14.6g", i + 1, m->frequency_hz[i], m->modal_mass[i]);
    for (size_t k = 0; k < net->n_coords; k++)
      printf(" %14.6g", lv_modal_rim_radius(net, k) * m->coord_shape[i * net->n_coords + k]);
    printf("\n");
  }
  printf("\nShapes are mass-normalised displacements (m/sqrt(kg)); a rotation is shown as the\n"
         "displacement of its rim, radius x rotation (--json: the rotation in rad/sqrt(kg m²)\n"
         "and the radius). Modal mass is that of the shape scaled to a unit maximum rope\n"
         "displacement.\n");
}

static int print_json(const lv_installation *inst, const lv_position *pos, const lv_network *net,
                      const lv_modes *m) {
  lv_json j;
  lv_json_init(&j, stdout, 2);
  lv_api_modes_json(&j, inst, pos, net, m);
  lv_error err;
  lv_status st = lv_json_finish(&j, &err);
  return cli_report("modes", st, &err);
}

int cmd_modes(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    fputs(HELP, stdout);
    return CLI_OK;
  }
  modal_cli_args a;
  modal_cli_args_init(&a);
  const char *plot = NULL, *compare = "lpm";
  bool json = false;
  static const struct option longopts[] = {
      {"car-rope", required_argument, 0, 'c'},   {"counterweight-rope", required_argument, 0, 'w'},
      {"model", required_argument, 0, 'm'},      {"lpm-masses", required_argument, 0, 'n'},
      {"count", required_argument, 0, 'k'},      {"fmax", required_argument, 0, 'f'},
      {"json", no_argument, 0, 'j'},             {"plot", required_argument, 0, 'p'},
      {"compare", required_argument, 0, 'C'},    {0, 0, 0, 0}};
  opterr = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
    switch (c) {
    case 'j': json = true; break;
    case 'p': plot = optarg; if (!cli_check_plot("modes", "--plot", optarg)) return CLI_BAD_INPUT; break;
    case 'C': compare = optarg; break;
    case '?':
      cli_error("modes", "unknown or incomplete option '%s' (liftvib modes --help)", argv[optind - 1]);
      return CLI_BAD_INPUT;
    default:
      if (!modal_cli_option("modes", c, optarg, &a)) return CLI_BAD_INPUT;
    }
  }
  if (optind < argc - 1) {
    cli_error("modes", "more than one installation file given ('%s', '%s')", argv[optind], argv[optind + 1]);
    return CLI_BAD_INPUT;
  }
  lv_modal_model cmp_model;
  if (plot && (!lv_modal_model_parse(compare, &cmp_model) || cmp_model == LV_MODAL_DPM)) {
    cli_error("modes", "--compare: expected lpm or fe, got '%s'", compare);
    return CLI_BAD_INPUT;
  }
  lv_installation inst;
  int rc = cli_load_installation("modes", optind < argc ? argv[optind] : NULL, &inst);
  if (rc != CLI_OK) return rc;
  lv_position pos;
  lv_network net;
  rc = modal_cli_position("modes", &inst, &a, &pos, &net);
  if (rc != CLI_OK) return rc;
  lv_modal_options opt = modal_cli_options(&a, a.model);
  lv_modes m;
  lv_error err;
  lv_status st = lv_modal_solve(&net, &opt, &m, &err);
  if (st != LV_OK) return cli_report("modes", st, &err);
  rc = json ? print_json(&inst, &pos, &net, &m) : (print_text(&inst, &pos, &net, &m), CLI_OK);
  if (rc == CLI_OK && plot) rc = modal_cli_shape_plot("modes", &inst, &net, &pos, &a, cmp_model, plot);
  lv_modal_modes_free(&m);
  return rc;
}
