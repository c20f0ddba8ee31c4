/* Derived geometry of an installation: the hoist-length sum that bounds every
 * position, positions from either rope side, and the sheave's equivalent mass.
 *
 * 2:1 geometry (docs/installation-file.md): one rope runs
 *   anchor -l1- car pulley -(l1 + h)- sheave -(l2 + h)- cw pulley -l2- anchor
 * with the sheave centre h above both anchors and the wrap arcs on the pulleys
 * and sheave neglected, so rope.length = 2 l1 + 2 l2 + 2 h and
 * l1 + l2 = (rope.length - 2 h) / 2 (the thesis rig: 23 m, h = 0.5 m -> 11 m). */
#include <math.h>

#include "liftvib/model.h"

double lv_installation_hoist_sum(const lv_installation *inst) {
  if (inst->roping == LV_ROPING_2TO1)
    return (inst->rope.length - 2 * inst->sheave.height_above_anchors) / 2;
  /* 1:1 with a diverting pulley: the sheave-to-diverter span is part of the
   * rope but of neither hoist length */
  if (inst->has_diverting_pulley) return inst->rope.length - inst->diverting_pulley.span;
  return inst->rope.length;
}

void lv_installation_position_range(const lv_installation *inst, double *lo, double *hi) {
  double sum = lv_installation_hoist_sum(inst);
  *lo = 0.0;
  *hi = sum;
  if (!inst->has_compensation) return;
  /* car_rope - counterweight_rope = 2 car_rope - S must stay inside (-Lc, Lc) */
  double lc = inst->compensation.length;
  if (lc < sum) {
    *lo = (sum - lc) / 2;
    *hi = (sum + lc) / 2;
  }
}

void lv_installation_compensation_spans(const lv_installation *inst, const lv_position *pos,
                                        double *car_side, double *counterweight_side) {
  double lc = inst->compensation.length, d = pos->counterweight_rope - pos->car_rope;
  *car_side = (lc + d) / 2;
  *counterweight_side = (lc - d) / 2;
}

/* The rule behind the hoist sum, for messages. */
static const char *hoist_rule(const lv_installation *inst) {
  if (inst->roping == LV_ROPING_2TO1)
    return "2:1: l1 + l2 = (rope.length - 2 * sheave.height_above_anchors) / 2";
  if (inst->has_diverting_pulley)
    return "1:1: car_rope + counterweight_rope = rope.length - diverting_pulley.span";
  return "1:1: car_rope + counterweight_rope = rope.length";
}

static lv_status position_from(const lv_installation *inst, double len, const char *key,
                               bool car_side, lv_position *pos, lv_error *err) {
  double sum = lv_installation_hoist_sum(inst);
  if (!isfinite(len) || !(len > 0 && len < sum))
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, key,
                       "%g m is outside the rope: it must lie in the open interval (0, %g) m "
                       "(%s)",
                       len, sum, hoist_rule(inst));
  double lo, hi;
  lv_installation_position_range(inst, &lo, &hi);
  if (!(len > lo && len < hi))
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, key,
                       "%g m leaves a compensation span of zero length: with "
                       "compensation.length = %g m it must lie in the open interval (%g, %g) m "
                       "(both compensation spans (compensation.length +- (counterweight_rope - "
                       "car_rope)) / 2 > 0)",
                       len, inst->compensation.length, lo, hi);
  pos->car_rope = car_side ? len : sum - len;
  pos->counterweight_rope = car_side ? sum - len : len;
  return LV_OK;
}

lv_status lv_position_from_car_rope(const lv_installation *inst, double car_rope,
                                    lv_position *pos, lv_error *err) {
  return position_from(inst, car_rope, "car_rope", true, pos, err);
}

lv_status lv_position_from_counterweight_rope(const lv_installation *inst, double cw_rope,
                                              lv_position *pos, lv_error *err) {
  return position_from(inst, cw_rope, "counterweight_rope", false, pos, err);
}

double lv_installation_sheave_mass(const lv_installation *inst) {
  return inst->sheave.inertia / (inst->sheave.radius * inst->sheave.radius);
}

const char *lv_installation_roping_str(lv_roping roping) {
  return roping == LV_ROPING_2TO1 ? "2:1" : "1:1";
}

const char *lv_installation_ripple_reference_str(lv_ripple_reference ref) {
  return ref == LV_RIPPLE_MECHANICAL ? "mechanical" : "electrical";
}

bool lv_installation_is_plain_1to1(const lv_installation *inst) {
  return inst->roping == LV_ROPING_1TO1 && !inst->has_diverting_pulley && !inst->has_compensation;
}
