/* 1:1 roping as a rope network (thesis section 4.1, Fig. 4.2), optionally
 * over a diverting pulley and with compensation ropes (docs/model-reevings.md).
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
 * With a diverting pulley the counterweight side ends at it instead, and the
 * span L_d = diverting_pulley.span leads on to the sheave: counterweight -l_w,
 * up- diverter -L_d- sheave -l_c, down- car, with l_c + l_w = rope.length -
 * L_d. The diverter is fixed in space (a rotation psi only) and, like the
 * sheave, positive in the sense it turns when the car goes up, so the rope
 * at it moves u = -r_d psi. The span is inclined in a real machine room; only
 * its length enters the axial model, so it is placed horizontal at the height
 * of the sheave contacts (up = 0, height0 = 0). */
#include <math.h>

#include "model/network_internal.h"

static lv_status hoist_1to1(const lv_installation *inst, const lv_position *pos, lv_network *net,
                            int *car_out, int *cw_out, lv_error *err) {
  const bool div = inst->has_diverting_pulley;
  const double sum = lv_installation_hoist_sum(inst), ld = div ? inst->diverting_pulley.span : 0;
  const double lc = pos->car_rope, lw = pos->counterweight_rope;
  if (!(sum > 0.0) || !(lc > 0.0) || !(lw > 0.0) || !(fabs(lc + lw - sum) <= 1e-9 * sum))
    return lv_error_set(err, LV_ERR_INPUT,
                        "1:1 position: car rope %g m and counterweight rope %g m must be > 0 "
                        "and add up to %s = %g m",
                        lc, lw, div ? "rope.length - diverting_pulley.span" : "the rope length",
                        sum);
  const double ea = inst->rope.axial_stiffness, mu = inst->rope.linear_density;
  const double r = inst->sheave.radius, rd = div ? inst->diverting_pulley.radius : 0;
  lv_network_init(net);
  /* coordinates in the order the rope meets them */
  int cw = lv_network_add_coord(net, "counterweight", LV_COORD_TRANSLATION,
                                inst->counterweight.mass);
  int dp = div ? lv_network_add_coord(net, "diverting pulley", LV_COORD_ROTATION,
                                      inst->diverting_pulley.inertia)
               : -1;
  int sh = lv_network_add_coord(net, "sheave", LV_COORD_ROTATION, inst->sheave.inertia);
  int car = lv_network_add_coord(net, "car", LV_COORD_TRANSLATION, inst->car.mass);
  lv_span_end at_sheave = lv_span_end_one(sh, -r);
  int sw = lv_network_add_span(net, "counterweight side", lw, ea, mu, 0.0,
                               lv_span_end_one(cw, 1.0), div ? lv_span_end_one(dp, -rd) : at_sheave);
  /* heights relative to the sheave contacts: the counterweight side runs up
   * from the counterweight, the car side down from the sheave */
  lv_network_place_span(net, sw, 1.0, -lw);
  if (div) {
    int sd = lv_network_add_span(net, "diverter span", ld, ea, mu, lw, lv_span_end_one(dp, -rd),
                                 at_sheave);
    lv_network_place_span(net, sd, 0.0, 0.0);
    lv_network_damp_coord(net, dp, inst->damping.diverting_pulley * rd * rd);
  }
  int sc = lv_network_add_span(net, "car side", lc, ea, mu, lw + ld, at_sheave,
                               lv_span_end_one(car, -1.0));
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
  lv_status st = hoist_1to1(inst, pos, net, &car, &cw, err);
  if (st == LV_OK && inst->has_compensation)
    st = network_add_compensation(inst, pos, net, car, cw, -pos->car_rope,
                                  -pos->counterweight_rope, err);
  return st == LV_OK ? lv_network_check(net, err) : st;
}
