/* The guide friction law shared by every travel model (LPM network, 1:1 LPM, DPM): a constant
 * running resistance smoothed near zero speed so that the equations of motion stay smooth for
 * the implicit integrators (docs/model-damping.md, "Guide friction"). */
#include <math.h>

#include "liftvib/model.h"

double lv_guide_friction_force(double f0, double v) {
  return f0 > 0.0 ? f0 * tanh(v / LV_GUIDE_FRICTION_SPEED) : 0.0;
}
