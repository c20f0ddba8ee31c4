/* The travel models the runner knows: the one place that maps
 * lv_travel_model to a model's table of operations (runner.h says how a
 * new model plugs in). */
#include <string.h>

#include "network_model.h"
#include "runner.h"

static const struct {
  lv_travel_model model;
  const trv_model_ops *ops;
} models[] = {
    {LV_TRAVEL_MODEL_LPM, &trv_network_ops},
    {LV_TRAVEL_MODEL_DPM, &gk_dpm_ops},
};

const trv_model_ops *trv_model_ops_of(lv_travel_model m) {
  for (size_t k = 0; k < sizeof models / sizeof models[0]; k++)
    if (models[k].model == m) return models[k].ops;
  return NULL;
}

/* The LPM on a plain 1:1 installation runs on the 1:1 moving-rope model
 * (mechanics.c): the same equations as the network model's (tested to 1e-10
 * at random states, tests/test_travel_network.c) in an O(N) form that is
 * still 1.14-1.52x faster than the general network's in instructions
 * (docs/benchmarks.md, travel_network): above issue 13's 20 % for N = 1.
 * Every other reeving runs on the network model. */
const trv_model_ops *trv_model_ops_for(const lv_installation *inst, lv_travel_model m) {
  if (m == LV_TRAVEL_MODEL_LPM && lv_installation_is_plain_1to1(inst)) return &trv_lpm_ops;
  return trv_model_ops_of(m);
}

const char *lv_travel_model_name(lv_travel_model m) {
  const trv_model_ops *ops = trv_model_ops_of(m);
  return ops ? ops->name : "unknown";
}

bool lv_travel_model_parse(const char *name, lv_travel_model *m) {
  for (size_t k = 0; k < sizeof models / sizeof models[0]; k++)
    if (name && strcmp(name, models[k].ops->name) == 0) {
      *m = models[k].model;
      return true;
    }
  return false;
}
