/* Compensation ropes as two more spans of a network (docs/model-reevings.md).
 *
 * Path, continuing the material coordinate s after the hoist rope's last span
 * (a second rope: s jumps nowhere in 1:1, where the hoist rope ends at the
 * car; in 2:1 it continues from the second anchor):
 *   car -span Lc1, down- tension pulley -span Lc2, up- counterweight.
 * The compensation hangs from the car and counterweight translations (in 2:1
 * the frames carrying their pulleys). With the bodies as points at heights
 * z_car, z_cw (relative to the sheave contacts) the tension pulley's centre is
 * at z_tp = (z_car + z_cw - Lc) / 2, so that Lc1 = z_car - z_tp and
 * Lc2 = z_cw - z_tp add up to compensation.length (wrap arc neglected).
 *
 * Coordinates: the tension pulley's centre y_tp (up positive; its mass
 * includes the guided frame) and its rotation phi, positive in the sense it
 * turns when the car goes up (the rule of every builder): then the rope under
 * the pulley runs from the counterweight side to the car side, so with the
 * kinematics of network_2to1.c (arriving end u = -y + r phi_f, leaving
 * u = y + r phi_f for phi_f = -phi) the ends at the pulley move
 *   car-side span (x down, arriving):        u = -y_tp - r phi
 *   counterweight-side span (x up, leaving): u = +y_tp - r phi
 * and at the bodies u = -y_car (x points down from the car) and u = +y_cw. */
#include <math.h>

#include "model/network_internal.h"

lv_status network_add_compensation(const lv_installation *inst, const lv_position *pos,
                                   lv_network *net, int car, int cw, double z_car, double z_cw,
                                   lv_error *err) {
  double l1, l2;
  lv_installation_compensation_spans(inst, pos, &l1, &l2);
  const double lc = inst->compensation.length;
  if (!(l1 > 0.0) || !(l2 > 0.0))
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "compensation.length",
                       "%g m leaves a compensation span of %g m at car rope %g m, counterweight "
                       "rope %g m: both spans (compensation.length +- (counterweight_rope - "
                       "car_rope)) / 2 must be > 0, so compensation.length must exceed "
                       "|car_rope - counterweight_rope| = %g m",
                       lc, fmin(l1, l2), pos->car_rope, pos->counterweight_rope,
                       fabs(pos->car_rope - pos->counterweight_rope));
  if (net->n_coords + 2 > LV_NETWORK_MAX_COORDS || net->n_spans + 2 > LV_NETWORK_MAX_SPANS)
    return lv_error_set(err, LV_ERR_INPUT, "the network has no room for the compensation");
  const double ea = inst->compensation.axial_stiffness, mu = inst->compensation.linear_density;
  const double r = inst->compensation.pulley.radius;
  const double z_tp = (z_car + z_cw - lc) / 2;
  int tp = lv_network_add_coord(net, "tension pulley", LV_COORD_TRANSLATION,
                                inst->compensation.pulley.mass);
  int tr = lv_network_add_coord(net, "tension pulley rotation", LV_COORD_ROTATION,
                                inst->compensation.pulley.inertia);
  double s = lv_network_path_length(net);
  int s1 = lv_network_add_span(net, "compensation car side", l1, ea, mu, s,
                               lv_span_end_one(car, -1.0), lv_span_end_two(tp, -1.0, tr, -r));
  int s2 = lv_network_add_span(net, "compensation counterweight side", l2, ea, mu, s + l1,
                               lv_span_end_two(tp, 1.0, tr, -r), lv_span_end_one(cw, 1.0));
  lv_network_place_span(net, s1, -1.0, z_car);
  lv_network_place_span(net, s2, 1.0, z_tp);
  lv_network_damp_coord(net, tp, inst->damping.compensation_pulley);
  return LV_OK;
}
