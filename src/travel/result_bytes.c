/* Memory estimate of a travel simulation's results, for a budget check before it runs. */
#include <math.h>

#include "liftvib/drive.h"
#include "liftvib/travel.h"

/* Columns of lv_travel_result: 16 interface columns, a_ref, v_cw, energy_residual. */
#define RESULT_COLUMNS 19

double lv_travel_result_samples(const lv_installation *inst, const lv_travel_options *opt) {
  double t_total = opt->t_end;
  if (!(t_total > 0.0)) {
    lv_drive_profile prof;
    if (lv_drive_profile_from_installation(inst, &prof, NULL) != LV_OK) return 0.0;
    t_total = prof.total_time;
  }
  return floor(t_total * opt->rate + 1e-9) + 1.0;
}

double lv_travel_result_bytes(const lv_installation *inst, const lv_travel_options *opt) {
  return lv_travel_result_samples(inst, opt) * RESULT_COLUMNS * (double)sizeof(double);
}
