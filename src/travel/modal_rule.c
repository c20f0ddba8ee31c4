/* The modal damping rule that every travel model shares (docs/model-damping.md):
 * the extra damping a mode gets so that its total ratio is damping.modal_ratio,
 * and how many modes get it. The LPM/FE's table is netmech_modal.c, the
 * DPM's src/galerkin/mech.c. */
#include <math.h>

#include "liftvib/travel.h"

double lv_travel_modal_excess(const lv_installation *inst, double omega, double delta,
                              double v_car, double v_cw) {
  const double cpt = inst->damping.car_guides * v_car * v_car +
                     inst->damping.counterweight_guides * v_cw * v_cw +
                     inst->damping.sheave * delta * delta;
  return fmax(0.0, 2.0 * inst->damping.modal_ratio * omega - cpt);
}

size_t lv_travel_modal_count(const lv_installation *inst, size_t available) {
  const size_t k = inst->damping.modal_modes > 0 ? (size_t)inst->damping.modal_modes
                                                 : (size_t)LV_DAMPING_MODAL_MODES_DEFAULT;
  return k < available ? k : available;
}
