/* Option handling shared by `liftvib modes` and `liftvib sweep`. */
#include "modal_cli.h"

#include <math.h>
#include <stdio.h>

#include "liftvib/api.h"

void modal_cli_args_init(modal_cli_args *a) {
  a->model = LV_MODAL_DPM;
  a->model_set = false;
  a->elements = -1;
  a->count = -1;
  a->fmax_hz = 0.0;
  a->car_rope = NAN;
  a->counterweight_rope = NAN;
}

bool modal_cli_option(const char *cmd, int c, const char *arg, modal_cli_args *a) {
  switch (c) {
  case 'c': return cli_parse_double(cmd, "--car-rope", arg, 0.0, 1e5, &a->car_rope);
  case 'w': return cli_parse_double(cmd, "--counterweight-rope", arg, 0.0, 1e5, &a->counterweight_rope);
  case 'n': return cli_parse_int(cmd, "--lpm-masses", arg, 0, 100000, &a->elements);
  case 'k': return cli_parse_int(cmd, "--count", arg, 1, 10000, &a->count);
  case 'f': return cli_parse_double(cmd, "--fmax", arg, 1e-6, 1e7, &a->fmax_hz);
  case 'm':
    if (!lv_modal_model_parse(arg, &a->model)) {
      cli_error(cmd, "--model: expected dpm, lpm or fe, got '%s'", arg);
      return false;
    }
    a->model_set = true;
    return true;
  }
  cli_error(cmd, "internal: unhandled option");
  return false;
}

lv_modal_options modal_cli_options(const modal_cli_args *a, lv_modal_model model) {
  return lv_api_modal_options(model, a->elements, a->count, a->fmax_hz);
}

int modal_cli_position(const char *cmd, const lv_installation *inst, const modal_cli_args *a,
                       lv_position *pos, lv_network *net) {
  bool has_c = !isnan(a->car_rope), has_w = !isnan(a->counterweight_rope);
  if (has_c && has_w) {
    cli_error(cmd, "give only one of --car-rope L and --counterweight-rope L (m)");
    return CLI_BAD_INPUT;
  }
  double car_rope = a->car_rope;
  if (!has_c && !has_w) { /* no position: where the travel block's travel starts */
    if (!inst->has_travel) {
      cli_error(cmd, "give --car-rope L or --counterweight-rope L (m): the installation has no "
                     "travel block whose start could be used");
      return CLI_BAD_INPUT;
    }
    car_rope = inst->travel.from_car_rope;
    has_c = true;
  }
  lv_error err;
  lv_status st = has_c ? lv_position_from_car_rope(inst, car_rope, pos, &err)
                       : lv_position_from_counterweight_rope(inst, a->counterweight_rope, pos, &err);
  if (st == LV_OK) st = lv_network_build(inst, pos, net, &err);
  return cli_report(cmd, st, &err);
}

int modal_cli_shape_plot(const char *cmd, const lv_installation *inst, const lv_network *net,
                         const lv_position *pos, const modal_cli_args *a, lv_modal_model cmp,
                         const char *path) {
  lv_modal_options oe = modal_cli_options(a, LV_MODAL_DPM), od = modal_cli_options(a, cmp);
  oe.count = od.count = 5;
  oe.fmax_hz = od.fmax_hz = 0.0;
  oe.shapes = od.shapes = true;
  lv_modes exact, disc;
  lv_error err;
  lv_status st = lv_modal_solve(net, &oe, &exact, &err);
  if (st != LV_OK) return cli_report(cmd, st, &err);
  st = lv_modal_solve(net, &od, &disc, &err);
  if (st != LV_OK) {
    lv_modal_modes_free(&exact);
    return cli_report(cmd, st, &err);
  }
  char title[400], label[64];
  snprintf(title, sizeof title, "%s: mode shapes at car rope %.3f m, counterweight rope %.3f m",
           inst->name[0] ? inst->name : "installation", pos->car_rope, pos->counterweight_rope);
  snprintf(label, sizeof label, "%s N=%d", cmp == LV_MODAL_FE ? "FE" : "LPM", od.elements);
  size_t first = exact.n_rigid < exact.n_modes ? exact.n_rigid : 0;
  st = lv_plot_mode_shapes(net, &exact, &disc, label, first, 4, title, path, &err);
  lv_modal_modes_free(&exact);
  lv_modal_modes_free(&disc);
  return cli_report(cmd, st, &err);
}
