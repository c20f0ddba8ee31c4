/* 2:1 roping as a rope network (thesis chapter 7, Fig. 7.1; docs/model-2to1.md).
 *
 * Rope path (wrap arcs neglected, as in the thesis), material coordinate s:
 *   anchor 1 (fixed, s = 0) -span 1, l1, down- car pulley -span 2, l1 + h, up-
 *   sheave -span 3, l2 + h, down- counterweight pulley -span 4, l2, up- anchor 2
 * with h = sheave.height_above_anchors. Each span's axis x runs along the path.
 *
 * Coordinates (translations up positive):
 *   car y1 (car.mass, pulley included), car pulley phi1 (car.pulley.inertia),
 *   sheave theta (sheave.inertia), counterweight y2, counterweight pulley phi2.
 * Rotations are positive when the rim carries rope forward along the path
 * (from span 1 towards span 4). For the sheave that is the direction that
 * pulls rope off the car side: it lifts the car, the sign of the machine
 * torque, as in 1:1.
 *
 * Kinematics of a rigid pulley (centre y, angle phi, radius r) with the rope
 * arriving on one side and leaving on the other, no slip: the arriving tangent
 * point moves y - r phi vertically, the leaving one y + r phi. The arriving
 * span runs down (x points down) and the leaving span up, so the axial
 * displacements along the spans' own axes are
 *   arriving end:  u = -y + r phi,     leaving end:  u = +y + r phi.
 * (In the thesis's vertical frame: y = mean of the two tangent-point
 * displacements, r phi = half their difference, eqs 7.1, 7.4.) At the fixed
 * sheave both spans move with the rim: u = +r theta at the end of span 2 and
 * at the start of span 3. Anchors: u = 0.
 *
 * With compensation the compensation ropes hang from the car and the
 * counterweight (network_compensation.c, docs/model-reevings.md), their
 * bodies taken at the pulley centres, heights -h - l1 and -h - l2. */
#include <math.h>

#include "model/network_internal.h"

lv_status lv_network_build_2to1(const lv_installation *inst, const lv_position *pos,
                                lv_network *net, lv_error *err) {
  if (!inst->car.has_pulley || !inst->counterweight.has_pulley)
    return lv_error_set(err, LV_ERR_INPUT,
                        "2:1 roping needs car.pulley and counterweight.pulley (radius, inertia)");
  if (inst->has_diverting_pulley)
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "diverting_pulley",
                       "applies to 1:1 roping only (roping is \"2:1\")");
  const double h = inst->sheave.height_above_anchors;
  const double sum = lv_installation_hoist_sum(inst);
  const double l1 = pos->car_rope, l2 = pos->counterweight_rope;
  if (!(h >= 0.0) || !(sum > 0.0) || !(l1 > 0.0) || !(l2 > 0.0) ||
      !(fabs(l1 + l2 - sum) <= 1e-9 * sum))
    return lv_error_set(err, LV_ERR_INPUT,
                        "2:1 position: l1 (car rope) %g m and l2 (counterweight rope) %g m must "
                        "be > 0 and add up to (rope.length - 2 * sheave.height_above_anchors) / 2 "
                        "= %g m",
                        l1, l2, sum);
  const double ea = inst->rope.axial_stiffness, mu = inst->rope.linear_density;
  const double r = inst->sheave.radius;
  const double r1 = inst->car.pulley.radius, r2 = inst->counterweight.pulley.radius;
  lv_network_init(net);
  /* Coordinates in the order the rope meets them: the FE/LPM assembly numbers
   * degrees of freedom along the path, which keeps the band narrow. */
  int car = lv_network_add_coord(net, "car", LV_COORD_TRANSLATION, inst->car.mass);
  int cp = lv_network_add_coord(net, "car pulley", LV_COORD_ROTATION, inst->car.pulley.inertia);
  int sh = lv_network_add_coord(net, "sheave", LV_COORD_ROTATION, inst->sheave.inertia);
  int cw = lv_network_add_coord(net, "counterweight", LV_COORD_TRANSLATION,
                                inst->counterweight.mass);
  int wp = lv_network_add_coord(net, "counterweight pulley", LV_COORD_ROTATION,
                                inst->counterweight.pulley.inertia);
  double s = 0.0;
  int s1 = lv_network_add_span(net, "car anchor side", l1, ea, mu, s, lv_span_end_fixed(),
                               lv_span_end_two(car, -1.0, cp, r1));
  s += l1;
  int s2 = lv_network_add_span(net, "car sheave side", l1 + h, ea, mu, s,
                               lv_span_end_two(car, 1.0, cp, r1), lv_span_end_one(sh, r));
  s += l1 + h;
  int s3 = lv_network_add_span(net, "counterweight sheave side", l2 + h, ea, mu, s,
                               lv_span_end_one(sh, r), lv_span_end_two(cw, -1.0, wp, r2));
  s += l2 + h;
  int s4 = lv_network_add_span(net, "counterweight anchor side", l2, ea, mu, s,
                               lv_span_end_two(cw, 1.0, wp, r2), lv_span_end_fixed());
  /* heights relative to the sheave contacts (anchors h below them) */
  lv_network_place_span(net, s1, -1.0, -h);
  lv_network_place_span(net, s2, 1.0, -h - l1);
  lv_network_place_span(net, s3, -1.0, 0.0);
  lv_network_place_span(net, s4, 1.0, -h - l2);
  lv_network_damp_coord(net, car, inst->damping.car_guides);
  lv_network_damp_coord(net, sh, inst->damping.sheave * r * r);
  lv_network_damp_coord(net, cw, inst->damping.counterweight_guides);
  if (inst->has_compensation) {
    lv_status st = network_add_compensation(inst, pos, net, car, cw, -h - l1, -h - l2, err);
    if (st != LV_OK) return st;
  }
  return lv_network_check(net, err);
}
