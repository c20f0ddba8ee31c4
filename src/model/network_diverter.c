/* 1:1 hoist rope over a diverting pulley (docs/model-reevings.md).
 *
 * Rope path, material coordinate s: counterweight (s = 0) -l_w, up- diverting
 * pulley -span L_d- traction sheave -l_c, down- car. The diverter is fixed in
 * space: one rotation coordinate psi (diverting_pulley.inertia). The span
 * between the two pulleys is inclined in a real machine room; in this axial
 * model only its length matters, so it is placed horizontal at the height of
 * the sheave contacts (up = 0, height0 = 0), both pulleys' contacts at 0.
 *
 * Coordinates in path order: counterweight y_w, diverting pulley psi, sheave
 * theta, car y_c. Every rotation is positive in the sense it turns when the
 * car goes up: for the sheave that is the machine-torque sign of the plain
 * 1:1 builder, and both pulleys then carry rope backwards along s (towards
 * the counterweight), so the rope at either pulley moves u = -r psi, -r theta.
 * (In 2:1 the same rule gives the network_2to1.c convention.) */
#include <math.h>

#include "model/network_internal.h"

lv_status network_hoist_diverter(const lv_installation *inst, const lv_position *pos,
                                 lv_network *net, int *car_out, int *cw_out, lv_error *err) {
  if (inst->roping != LV_ROPING_1TO1)
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "diverting_pulley",
                       "applies to 1:1 roping only");
  const double sum = lv_installation_hoist_sum(inst), ld = inst->diverting_pulley.span;
  const double lc = pos->car_rope, lw = pos->counterweight_rope;
  if (!(ld > 0.0) || !(sum > 0.0) || !(lc > 0.0) || !(lw > 0.0) ||
      !(fabs(lc + lw - sum) <= 1e-9 * sum))
    return lv_error_set(err, LV_ERR_INPUT,
                        "1:1 position with a diverting pulley: car rope %g m and counterweight "
                        "rope %g m must be > 0 and add up to rope.length - diverting_pulley.span "
                        "= %g m",
                        lc, lw, sum);
  const double ea = inst->rope.axial_stiffness, mu = inst->rope.linear_density;
  const double r = inst->sheave.radius, rd = inst->diverting_pulley.radius;
  lv_network_init(net);
  int cw = lv_network_add_coord(net, "counterweight", LV_COORD_TRANSLATION,
                                inst->counterweight.mass);
  int dp = lv_network_add_coord(net, "diverting pulley", LV_COORD_ROTATION,
                                inst->diverting_pulley.inertia);
  int sh = lv_network_add_coord(net, "sheave", LV_COORD_ROTATION, inst->sheave.inertia);
  int car = lv_network_add_coord(net, "car", LV_COORD_TRANSLATION, inst->car.mass);
  int sw = lv_network_add_span(net, "counterweight side", lw, ea, mu, 0.0,
                               lv_span_end_one(cw, 1.0), lv_span_end_one(dp, -rd));
  int sd = lv_network_add_span(net, "diverter span", ld, ea, mu, lw, lv_span_end_one(dp, -rd),
                               lv_span_end_one(sh, -r));
  int sc = lv_network_add_span(net, "car side", lc, ea, mu, lw + ld, lv_span_end_one(sh, -r),
                               lv_span_end_one(car, -1.0));
  lv_network_place_span(net, sw, 1.0, -lw);
  lv_network_place_span(net, sd, 0.0, 0.0);
  lv_network_place_span(net, sc, -1.0, 0.0);
  lv_network_damp_coord(net, cw, inst->damping.counterweight_guides);
  lv_network_damp_coord(net, dp, inst->damping.diverting_pulley * rd * rd);
  lv_network_damp_coord(net, sh, inst->damping.sheave * r * r);
  lv_network_damp_coord(net, car, inst->damping.car_guides);
  *car_out = car;
  *cw_out = cw;
  return LV_OK;
}
