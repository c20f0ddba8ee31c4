/* 1:1 roping as a rope network (thesis section 4.1, Fig. 4.2).
 *
 * Rope path: counterweight (s = 0) up to the sheave (s = l_w), over it, down to
 * the car (s = l_t). Coordinates, all "up positive" except the sheave angle,
 * which is positive when it lifts the car (the sign of the machine torque):
 *   counterweight y_w, sheave theta, car y_c.
 * Axial rope displacement along s (the thesis's u(s)):
 *   at s = 0:   u = +y_w        (s points up on the counterweight side)
 *   at s = l_w: u = -r theta    (lifting the car pulls rope from the cw side)
 *   at s = l_t: u = -y_c        (s points down on the car side)
 * The sheave is a rotation coordinate of inertia I; its equivalent rim mass is
 * I / r^2, the thesis's m_sh.
 *
 * With diverting_pulley the hoist rope runs over it (network_diverter.c), and
 * with compensation the compensation ropes are added (network_compensation.c;
 * docs/model-reevings.md). */
#include <math.h>

#include "model/network_internal.h"

static lv_status hoist_plain(const lv_installation *inst, const lv_position *pos,
                             lv_network *net, int *car_out, int *cw_out, lv_error *err) {
  const double lt = inst->rope.length;
  const double lc = pos->car_rope, lw = pos->counterweight_rope;
  if (!(lc > 0.0) || !(lw > 0.0) || fabs(lc + lw - lt) > 1e-9 * lt)
    return lv_error_set(err, LV_ERR_INPUT,
                        "1:1 position: car rope %g m and counterweight rope %g m must be > 0 "
                        "and add up to the rope length %g m",
                        lc, lw, lt);
  const double ea = inst->rope.axial_stiffness, mu = inst->rope.linear_density;
  const double r = inst->sheave.radius;
  lv_network_init(net);
  int cw = lv_network_add_coord(net, "counterweight", LV_COORD_TRANSLATION,
                                inst->counterweight.mass);
  int sh = lv_network_add_coord(net, "sheave", LV_COORD_ROTATION, inst->sheave.inertia);
  int car = lv_network_add_coord(net, "car", LV_COORD_TRANSLATION, inst->car.mass);
  int sw = lv_network_add_span(net, "counterweight side", lw, ea, mu, 0.0,
                               lv_span_end_one(cw, 1.0), lv_span_end_one(sh, -r));
  int sc = lv_network_add_span(net, "car side", lc, ea, mu, lw, lv_span_end_one(sh, -r),
                               lv_span_end_one(car, -1.0));
  /* heights relative to the sheave contacts: the counterweight side runs up
   * from the counterweight, the car side down from the sheave */
  lv_network_place_span(net, sw, 1.0, -lw);
  lv_network_place_span(net, sc, -1.0, 0.0);
  lv_network_damp_coord(net, cw, inst->damping.counterweight_guides);
  lv_network_damp_coord(net, sh, inst->damping.sheave * r * r);
  lv_network_damp_coord(net, car, inst->damping.car_guides);
  *car_out = car;
  *cw_out = cw;
  return LV_OK;
}

lv_status lv_network_build_1to1(const lv_installation *inst, const lv_position *pos,
                                lv_network *net, lv_error *err) {
  int car = -1, cw = -1;
  lv_status st = inst->has_diverting_pulley
                     ? network_hoist_diverter(inst, pos, net, &car, &cw, err)
                     : hoist_plain(inst, pos, net, &car, &cw, err);
  if (st == LV_OK && inst->has_compensation)
    st = network_add_compensation(inst, pos, net, car, cw, -pos->car_rope,
                                  -pos->counterweight_rope, err);
  return st == LV_OK ? lv_network_check(net, err) : st;
}
