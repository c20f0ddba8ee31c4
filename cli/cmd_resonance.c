/* liftvib resonance: where along the travel machine harmonics meet natural frequencies. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "commands.h"
#include "liftvib/api.h"
#include "liftvib/json.h"

static const char *HELP =
    "usage: liftvib resonance [FILE] [--margin F] [--fmax HZ] [--points N] [--json [--closest K]]\n"
    "                         [--plot FIG]\n"
    "\n"
    "Resonance (Campbell) map of the installation's reference travel (travel and motor\n"
    "blocks): the natural frequencies at each position (exact DPM) and the frequency of each\n"
    "torque-ripple order at the speed the car has there, with every crossing and every near\n"
    "approach closer than the margin.\n"
    "\n"
    "  --margin F     relative margin for near approaches (default 0.1 = 10 %)\n"
    "  --fmax HZ      highest natural frequency considered (default 1.25 x the highest\n"
    "                 ripple frequency at rated speed)\n"
    "  --points N     instants of the travel analysed (default 400)\n"
    "  --json         print the list as JSON (fields as summary.json's `resonances`)\n"
    "  --closest K    with --json: also the closest approach of each order to each of the\n"
    "                 lowest K elastic modes over the travel (`closest`, `min_separation`)\n"
    "                 and at constant speed (`closest_cruise`, `min_separation_cruise`)\n"
    "  --plot FIG     the map against the car-side rope length\n"
    "  --mat OUT.mat  the list as MATLAB/Octave struct 'resonance' (one vector per field)\n"
    "\n"
    "FIG: a figure file, .png, .svg or .pdf (the format by its extension).\n"
    "Exit codes: 0 success, 1 numerical failure, 2 bad input.\n";

static int print_json(const lv_installation *inst, const lv_resonance_map *m, long closest) {
  lv_json j;
  lv_error err;
  lv_json_init(&j, stdout, 2);
  lv_status st = lv_api_resonance_json(&j, inst, m, (size_t)closest, &err);
  if (st != LV_OK) return cli_report("resonance", st, &err);
  return cli_report("resonance", lv_json_finish(&j, &err), &err);
}

static void print_text(const lv_resonance_map *m) {
  printf("%zu crossings and near approaches (margin %.0f %%, natural frequencies up to %.1f Hz)\n\n",
         m->n_resonances, 100.0 * m->margin, m->fmax_hz);
  printf("%8s %10s %9s %-22s %5s %13s %12s %10s\n", "time (s)", "car rope", "speed", "order", "mode",
         "excitation", "natural", "kind");
  for (size_t i = 0; i < m->n_resonances; i++) {
    const lv_resonance *r = &m->resonances[i];
    char order[64];
    snprintf(order, sizeof order, "%gx %s", r->order, lv_installation_ripple_reference_str(r->reference));
    printf("%8.3f %8.3f m %5.3f m/s %-22s %5zu %10.3f Hz %9.3f Hz %s\n", r->time, r->car_rope,
           r->car_speed, order, r->mode, r->excitation_hz, r->natural_hz,
           r->crossing ? "crossing" : "near");
  }
}

int cmd_resonance(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    fputs(HELP, stdout);
    return CLI_OK;
  }
  double margin = 0.1, fmax = 0.0;
  long points = 400, closest = 0;
  const char *plot = NULL;
  bool json = false;
  static const struct option longopts[] = {{"margin", required_argument, 0, 'm'},
                                           {"fmax", required_argument, 0, 'f'},
                                           {"points", required_argument, 0, 'n'},
                                           {"json", no_argument, 0, 'j'},
                                           {"plot", required_argument, 0, 'p'},
                                           {"mat", required_argument, 0, 'M'},
                                           {"closest", required_argument, 0, 'k'},
                                           {0, 0, 0, 0}};
  const char *mat = NULL;
  opterr = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
    bool ok = true;
    switch (c) {
    case 'm': ok = cli_parse_double("resonance", "--margin", optarg, 0.0, 0.99, &margin); break;
    case 'f': ok = cli_parse_double("resonance", "--fmax", optarg, 1e-3, 1e6, &fmax); break;
    case 'n': ok = cli_parse_int("resonance", "--points", optarg, 3, 1000000, &points); break;
    case 'j': json = true; break;
    case 'k': ok = cli_parse_int("resonance", "--closest", optarg, 1, 1000, &closest); break;
    case 'p': plot = optarg; if (!cli_check_plot("resonance", "--plot", optarg)) return CLI_BAD_INPUT; break;
    case 'M': mat = optarg; break;
    default:
      cli_error("resonance", "unknown or incomplete option '%s' (liftvib resonance --help)",
                argv[optind - 1]);
      return CLI_BAD_INPUT;
    }
    if (!ok) return CLI_BAD_INPUT;
  }
  if (optind < argc - 1) {
    cli_error("resonance", "more than one installation file given");
    return CLI_BAD_INPUT;
  }
  if (closest > 0 && !json) {
    cli_error("resonance", "--closest goes with --json");
    return CLI_BAD_INPUT;
  }
  lv_installation inst;
  int rc = cli_load_installation("resonance", optind < argc ? argv[optind] : NULL, &inst);
  if (rc != CLI_OK) return rc;
  lv_resonance_map map;
  lv_error err;
  lv_status st = lv_resonance_map_compute(&inst, (size_t)points, fmax, margin, &map, &err);
  if (st != LV_OK) return cli_report("resonance", st, &err);
  rc = json ? print_json(&inst, &map, closest) : (print_text(&map), CLI_OK);
  if (rc == CLI_OK && plot) {
    char title[400];
    snprintf(title, sizeof title, "%s: resonance map", inst.name[0] ? inst.name : "installation");
    rc = cli_report("resonance", lv_plot_resonance_map(&map, title, plot, &err), &err);
  }
  if (rc == CLI_OK && mat) rc = cli_report("resonance", lv_resonance_write_mat(mat, &map, &err), &err);
  lv_resonance_map_free(&map);
  return rc;
}
