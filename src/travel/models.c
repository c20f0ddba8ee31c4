/* The travel models the runner knows: the one place that maps
 * lv_travel_model to a model's table of operations (runner.h says how a
 * new model plugs in). */
#include <string.h>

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
