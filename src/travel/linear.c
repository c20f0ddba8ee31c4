/* The LPM/FE mechanics alone, on the installation's rope network at one
 * position (network_model.c): the static equilibrium, the small-vibration
 * frequencies about it (torque held) and the modal damping table's
 * description, for the tests that compare the travel model's stationary
 * limit with the modal solvers and for the identification. */
#include <string.h>

#include "liftvib/travel.h"
#include "network_model.h"

lv_status lv_travel_static(const lv_installation *inst, int masses, double car_rope,
                           double *torque, lv_error *err) {
  return trv_network_at_rest(inst, masses, car_rope, torque, NULL, NULL, err);
}

lv_status lv_travel_linear_frequencies(const lv_installation *inst, int masses, double car_rope,
                                       double *freq_hz, size_t *count, lv_error *err) {
  return trv_network_at_rest(inst, masses, car_rope, NULL, freq_hz, count, err);
}

lv_status lv_travel_modal_damping_info(const lv_installation *inst, int masses,
                                       lv_travel_modal_info *info, lv_error *err) {
  memset(info, 0, sizeof *info);
  if (!inst->has_travel)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "travel", "the table needs a travel block");
  trv_network *m = NULL;
  lv_status st = trv_network_create(inst, masses, true, &m, err);
  if (st != LV_OK) return st;
  if (m->mech.modal) trv_modal_table_info(m->mech.modal, info);
  trv_network_free(m);
  return LV_OK;
}
