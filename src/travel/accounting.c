/* Energy bookkeeping and the summary of a travel result: the runner's, for
 * every model (runner.h). */
#include <math.h>

#include "runner.h"

void trv_energy_record(lv_travel_result *r, size_t k, double kinetic, double gravity,
                       double strain, double work, double dissipated, trv_energy_track *et) {
  const double e = kinetic + gravity + strain;
  if (k == 0) {
    et->e0 = e;
    et->kin0 = kinetic;
    et->grav0 = gravity;
    et->strain0 = strain;
  }
  const double res = work - dissipated - (e - et->e0);
  if (r->energy_residual) r->energy_residual[k] = res;
  if (fabs(res) > et->res_max) et->res_max = fabs(res);
  if (fabs(work) > et->work_max) et->work_max = fabs(work);
  if (kinetic > et->kin_max) et->kin_max = kinetic;
  lv_travel_summary *s = &r->summary;
  s->work_motor = work;
  s->dissipated = dissipated;
  s->d_kinetic = kinetic - et->kin0;
  s->d_gravity = gravity - et->grav0;
  s->d_strain = strain - et->strain0;
}

void trv_summarise(lv_travel_result *r, const trv_energy_track *et) {
  lv_travel_summary *s = &r->summary;
  const lv_drive_profile *p = &r->profile;
  s->t_start = p->t_seg[0];
  s->t_stop = p->t_seg[7];
  s->travel_time = p->t_seg[7] - p->t_seg[0];
  s->t_cruise0 = p->t_seg[3];
  s->t_cruise1 = p->t_seg[4];
  s->speed_peak = p->speed_peak;
  double sc = 0, sw = 0;
  size_t nc = 0;
  for (size_t k = 0; k < r->n; k++) {
    const double ev = fabs(r->v_car[k] - r->v_ref[k]);
    if (ev > s->max_speed_error) s->max_speed_error = ev;
    if (r->t[k] >= s->t_cruise0 && r->t[k] <= s->t_cruise1 && s->t_cruise1 > s->t_cruise0) {
      /* minus the transport acceleration (zero at constant speed, kept for clarity) */
      const double ac = r->a_car[k] - r->a_ref[k], aw = r->a_cw[k] + r->a_ref[k];
      if (fabs(ac) > s->a_car_max) s->a_car_max = fabs(ac);
      if (fabs(aw) > s->a_cw_max) s->a_cw_max = fabs(aw);
      sc += ac * ac;
      sw += aw * aw;
      nc++;
    }
  }
  if (nc) {
    s->a_car_rms = sqrt(sc / (double)nc);
    s->a_cw_rms = sqrt(sw / (double)nc);
  }
  s->energy_residual = et->res_max;
  s->energy_scale = et->work_max + et->kin_max + fabs(s->dissipated);
  s->energy_residual_rel = s->energy_scale > 0.0 ? s->energy_residual / s->energy_scale : 0.0;
}
