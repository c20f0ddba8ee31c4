/* Reference velocity profile of a travel: the jerk-limited 7-segment
 * S-curve. The acceleration stage is jerk +j for t_j, constant acceleration
 * a_p for t_a, jerk -j for t_j; it reaches v_p = a_p (t_j + t_a) over a
 * distance v_p T / 2 (T = 2 t_j + t_a, the speed curve is point-symmetric
 * about the middle of the stage). Deceleration mirrors it, so the two cover
 * v_p T and the cruise at v_p covers the rest. Short trips reduce v_p, and
 * very short ones a_p as well; both are solved in closed form
 * (docs/drive.md). Positions are integrated exactly segment by segment. */
#include <math.h>

#include "liftvib/drive.h"

lv_status lv_drive_profile_init(lv_drive_profile *prof, double distance, double v, double a,
                                double j, double dwell, lv_error *err) {
  if (!prof) return lv_error_set(err, LV_ERR_INPUT, "profile: no output");
  if (!isfinite(distance) || distance < 0.0)
    return lv_error_set(err, LV_ERR_INPUT, "profile: travel distance %g must be >= 0", distance);
  if (!isfinite(v) || v <= 0.0)
    return lv_error_set(err, LV_ERR_INPUT, "profile: speed %g must be > 0", v);
  if (!isfinite(a) || a <= 0.0)
    return lv_error_set(err, LV_ERR_INPUT, "profile: acceleration %g must be > 0", a);
  if (!isfinite(j) || j <= 0.0)
    return lv_error_set(err, LV_ERR_INPUT, "profile: jerk %g must be > 0", j);
  if (!isfinite(dwell) || dwell < 0.0)
    return lv_error_set(err, LV_ERR_INPUT, "profile: dwell %g must be >= 0", dwell);

  prof->distance = distance;
  prof->direction = distance > 0.0 ? 1.0 : 0.0;
  prof->from_car_rope = 0.0;
  prof->speed_max = v;
  prof->accel_max = a;
  prof->jerk_max = j;
  prof->dwell = dwell;

  /* Peak acceleration and speed. Full-speed profile first: a_p = a unless
   * the rated speed is reached during the jerk phases (v < a^2/j), then
   * a_p = sqrt(v j). Its acceleration + deceleration distance is v_p T. */
  double vp, ap;
  if (v * j >= a * a) {
    ap = a;
    vp = v;
  } else {
    ap = sqrt(v * j);
    vp = v;
  }
  double T = vp / ap + ap / j; /* = 2 t_j + t_a with t_j = a_p/j, t_a = v_p/a_p - a_p/j */
  if (vp * T > distance) {
    /* Rated speed not reached. With a_p = a: D = v_p (v_p/a + a/j), the
     * positive root below; valid while v_p >= a^2/j (a constant-acceleration
     * segment remains). Else a_p < a with t_a = 0: v_p = a_p^2/j and
     * D = 2 a_p^3 / j^2. The two branches meet at D = 2 a^3 / j^2. */
    if (distance >= 2.0 * a * a * a / (j * j) && v * j >= a * a) {
      ap = a;
      double b = a * a / j;
      /* v_p^2 + b v_p - a D = 0; written to avoid cancellation for small D */
      vp = 2.0 * a * distance / (b + sqrt(b * b + 4.0 * a * distance));
    } else {
      ap = cbrt(0.5 * distance * j * j);
      vp = ap * ap / j;
    }
    if (vp > v) vp = v; /* rounding guard: never exceed the rated speed */
  }
  prof->speed_peak = vp;
  prof->accel_peak = ap;

  double tj = distance > 0.0 ? ap / j : 0.0;
  double ta = distance > 0.0 ? fmax(vp / ap - ap / j, 0.0) : 0.0;
  double tv = distance > 0.0 ? fmax((distance - vp * (2.0 * tj + ta)) / vp, 0.0) : 0.0;
  double dur[7] = {tj, ta, tj, tv, tj, ta, tj};
  double jerk[7] = {j, 0.0, -j, 0.0, -j, 0.0, j};
  if (distance == 0.0)
    for (int k = 0; k < 7; k++) jerk[k] = 0.0;

  prof->t_seg[0] = dwell;
  prof->s_seg[0] = prof->v_seg[0] = prof->a_seg[0] = 0.0;
  for (int k = 0; k < 7; k++) {
    double h = dur[k], s = prof->s_seg[k], vv = prof->v_seg[k], aa = prof->a_seg[k];
    prof->j_seg[k] = jerk[k];
    prof->t_seg[k + 1] = prof->t_seg[k] + h;
    prof->a_seg[k + 1] = aa + jerk[k] * h;
    prof->v_seg[k + 1] = vv + aa * h + jerk[k] * h * h / 2.0;
    prof->s_seg[k + 1] = s + vv * h + aa * h * h / 2.0 + jerk[k] * h * h * h / 6.0;
  }
  /* The phases above cancel exactly in exact arithmetic; the end state is set
   * to its exact value so that rounding (~1e-16 relative) cannot leave a
   * creeping residual speed after the stop. */
  prof->a_seg[7] = 0.0;
  prof->v_seg[7] = 0.0;
  prof->s_seg[7] = distance;
  prof->total_time = prof->t_seg[7] + dwell;
  return LV_OK;
}

lv_status lv_drive_profile_from_installation(const lv_installation *inst, lv_drive_profile *prof,
                                             lv_error *err) {
  if (!inst || !inst->has_travel)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "travel", "the installation has no travel block");
  double d = inst->travel.to_car_rope - inst->travel.from_car_rope;
  lv_status st = lv_drive_profile_init(prof, fabs(d), inst->travel.speed, inst->travel.acceleration,
                                       inst->travel.jerk, inst->travel.dwell, err);
  if (st != LV_OK) return st;
  /* Car up <=> the car-side rope shortens. */
  prof->direction = d < 0.0 ? 1.0 : (d > 0.0 ? -1.0 : 0.0);
  prof->from_car_rope = inst->travel.from_car_rope;
  return LV_OK;
}

void lv_drive_profile_eval(const lv_drive_profile *prof, double t, double *s, double *v, double *a,
                           double *jerk) {
  double ss, vv, aa, jj;
  if (t <= prof->t_seg[0]) {
    ss = vv = aa = jj = 0.0;
  } else if (t >= prof->t_seg[7]) {
    ss = prof->distance;
    vv = aa = jj = 0.0;
  } else {
    int k = 0;
    while (k < 6 && t >= prof->t_seg[k + 1]) k++;
    double h = t - prof->t_seg[k];
    jj = prof->j_seg[k];
    aa = prof->a_seg[k] + jj * h;
    vv = prof->v_seg[k] + prof->a_seg[k] * h + jj * h * h / 2.0;
    ss = prof->s_seg[k] + prof->v_seg[k] * h + prof->a_seg[k] * h * h / 2.0 + jj * h * h * h / 6.0;
  }
  if (s) *s = ss;
  if (v) *v = vv;
  if (a) *a = aa;
  if (jerk) *jerk = jj;
}

void lv_drive_profile_car(const lv_drive_profile *prof, double t, lv_drive_car_motion *m) {
  double s, v, a, j;
  lv_drive_profile_eval(prof, t, &s, &v, &a, &j);
  double dir = prof->direction;
  m->car_rope = prof->from_car_rope - dir * s;
  m->speed = dir * v;
  m->accel = dir * a;
  m->jerk = dir * j;
}
