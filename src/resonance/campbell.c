/* Resonance (Campbell) map: where along the reference travel a machine ripple
 * order meets a natural frequency of the lift.
 *
 * The reference travel (S-curve of the travel block) gives the car-side rope
 * length and the car speed at each instant; the natural frequencies follow the
 * rope lengths, the excitation frequencies the speed. For each (order, mode)
 * pair d(t) = f_exc(t) - f_nat(t) is scanned: a sign change is a crossing
 * (located by linear interpolation between samples), a local minimum of
 * |d| / f_nat below the margin without a sign change a near approach. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/drive.h"
#include "liftvib/resonance.h"

void lv_resonance_map_free(lv_resonance_map *map) {
  if (!map) return;
  lv_travel_frequencies_free(&map->freq);
  free(map->resonances);
  memset(map, 0, sizeof *map);
}

static int push(lv_resonance_map *m, size_t *cap, const lv_resonance *r) {
  if (m->n_resonances == *cap) {
    size_t nc = *cap ? 2 * *cap : 16;
    lv_resonance *p = realloc(m->resonances, nc * sizeof *p);
    if (!p) return -1;
    m->resonances = p;
    *cap = nc;
  }
  m->resonances[m->n_resonances++] = *r;
  return 0;
}

static int by_time(const void *a, const void *b) {
  double ta = ((const lv_resonance *)a)->time, tb = ((const lv_resonance *)b)->time;
  return (ta > tb) - (ta < tb);
}

static double lerp(double a, double b, double w) { return a + (b - a) * w; }

lv_status lv_resonance_map_compute(const lv_installation *inst, size_t n_points, double fmax_hz,
                                   double margin, lv_resonance_map *out, lv_error *err) {
  memset(out, 0, sizeof *out);
  if (!inst->has_motor || !inst->has_travel)
    return lv_error_set(err, LV_ERR_INPUT,
                        "a resonance map needs the motor and travel blocks of the installation");
  if (n_points < 3 || n_points > 1000000)
    return lv_error_set(err, LV_ERR_INPUT, "resonance map points %zu out of range [3, 1e6]", n_points);
  if (!(margin >= 0.0 && margin < 1.0))
    return lv_error_set(err, LV_ERR_INPUT, "margin %g out of range [0, 1)", margin);
  lv_drive_profile prof;
  lv_status st = lv_drive_profile_from_installation(inst, &prof, err);
  if (st != LV_OK) return st;
  lv_drive_params par;
  st = lv_drive_params_from_installation(inst, 1.0, &par, err);
  if (st != LV_OK) return st;
  if (!(fmax_hz > 0.0)) {
    double top = 0.0;
    for (size_t k = 0; k < par.n_ripple; k++) {
      double f = lv_drive_ripple_frequency(&par, k, prof.speed_peak);
      if (f > top) top = f;
    }
    fmax_hz = top > 0.0 ? 1.25 * top : 100.0;
  }
  double *t = malloc(n_points * sizeof *t), *rope = malloc(n_points * sizeof *rope);
  double *v = malloc(n_points * sizeof *v);
  if (!t || !rope || !v) {
    free(t), free(rope), free(v);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  double t0 = prof.t_seg[0], t1 = prof.t_seg[7];
  for (size_t i = 0; i < n_points; i++) {
    lv_drive_car_motion m;
    t[i] = t0 + (t1 - t0) * (double)i / (double)(n_points - 1);
    lv_drive_profile_car(&prof, t[i], &m);
    rope[i] = m.car_rope;
    v[i] = m.speed;
  }
  st = lv_travel_frequencies_compute(inst, t, rope, v, n_points, fmax_hz, &out->freq, err);
  free(t), free(rope), free(v);
  if (st != LV_OK) return st;
  out->margin = margin;
  out->fmax_hz = fmax_hz;
  const lv_travel_frequencies *F = &out->freq;
  size_t cap = 0;
  for (size_t k = 0; k < F->n_orders; k++)
    for (size_t m = 0; m < F->n_modes; m++) {
      for (size_t i = 0; i + 1 < F->n_times; i++) {
        double fn0 = F->natural_hz[i * F->n_modes + m], fn1 = F->natural_hz[(i + 1) * F->n_modes + m];
        double fe0 = F->excitation_hz[i * F->n_orders + k], fe1 = F->excitation_hz[(i + 1) * F->n_orders + k];
        if (isnan(fn0) || isnan(fn1)) continue;
        double d0 = fe0 - fn0, d1 = fe1 - fn1;
        lv_resonance r = {k, par.ripple[k].order, par.ripple[k].reference, m + 2, 0, 0, 0, 0, 0, 0, 0};
        if ((d0 < 0.0 && d1 >= 0.0) || (d0 > 0.0 && d1 <= 0.0)) {
          double w = d0 / (d0 - d1);
          r.crossing = 1;
          r.time = lerp(F->t[i], F->t[i + 1], w);
          r.car_rope = lerp(F->car_rope[i], F->car_rope[i + 1], w);
          r.car_speed = lerp(F->car_speed[i], F->car_speed[i + 1], w);
          r.natural_hz = lerp(fn0, fn1, w);
          r.excitation_hz = r.natural_hz;
          if (push(out, &cap, &r)) goto nomem;
        } else if (i > 0) {
          /* near approach: interior local minimum of the relative separation */
          double fnp = F->natural_hz[(i - 1) * F->n_modes + m];
          double fep = F->excitation_hz[(i - 1) * F->n_orders + k];
          if (isnan(fnp)) continue;
          double sp = fabs(fep - fnp) / fnp, s0 = fabs(d0) / fn0, s1 = fabs(d1) / fn1;
          int same_side = (fep - fnp) * d0 > 0.0;
          if (same_side && s0 < sp && s0 <= s1 && s0 <= margin) {
            r.time = F->t[i];
            r.car_rope = F->car_rope[i];
            r.car_speed = F->car_speed[i];
            r.natural_hz = fn0;
            r.excitation_hz = fe0;
            r.separation = s0;
            if (push(out, &cap, &r)) goto nomem;
          }
        }
      }
    }
  if (out->n_resonances) qsort(out->resonances, out->n_resonances, sizeof *out->resonances, by_time);
  return LV_OK;
nomem:
  lv_resonance_map_free(out);
  return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
}
