/* The guide friction law shared by every travel model (LPM network, 1:1 LPM, DPM): a constant
 * running resistance smoothed near zero speed so that the equations of motion stay smooth for
 * the implicit integrators (docs/model-damping.md, "Guide friction"). */
#include <math.h>

#include "liftvib/model.h"

double lv_guide_friction_force(double f0, double v) {
  return f0 > 0.0 ? f0 * tanh(v / LV_GUIDE_FRICTION_SPEED) : 0.0;
}

double lv_installation_guide_drag_ratio(const lv_installation *in) {
  if (!in->has_travel) return (double)NAN;
  const double drag = (in->damping.car_guides + in->damping.counterweight_guides) * in->travel.speed;
  const double oob = fabs(in->car.mass - in->counterweight.mass) * in->gravity;
  if (drag == 0.0) return 0.0;
  return oob > 0.0 ? drag / oob : (double)INFINITY;
}
