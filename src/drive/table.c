/* Interpolated time tables for the drive: a reference car speed read from a
 * CSV, or a measured ripple torque. GSL does the interpolation (linear or
 * Steffen's monotone cubic); this file adds what an ODE right-hand side
 * needs: evaluation without mutable state (no gsl_interp_accel), held end
 * values outside the table, and an O(log n) running integral from
 * precomputed knot integrals (gsl_interp_eval_integ alone is O(n) per call). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>

#include "liftvib/drive.h"

struct lv_drive_table {
  size_t n;
  double *t, *y;
  double *cum; /* integral of the interpolant from t[0] to t[i] */
  gsl_interp *interp;
};

void lv_drive_table_free(lv_drive_table *tab) {
  if (!tab) return;
  if (tab->interp) gsl_interp_free(tab->interp);
  free(tab->t);
  free(tab->y);
  free(tab->cum);
  free(tab);
}

lv_status lv_drive_table_create(const double *t, const double *y, size_t n, lv_drive_interp method,
                                lv_drive_table **out, lv_error *err) {
  if (!out) return lv_error_set(err, LV_ERR_INPUT, "drive table: no output pointer");
  *out = NULL;
  const gsl_interp_type *type =
      method == LV_DRIVE_INTERP_MONOTONE ? gsl_interp_steffen : gsl_interp_linear;
  size_t nmin = gsl_interp_type_min_size(type);
  if (!t || !y || n < nmin)
    return lv_error_set(err, LV_ERR_INPUT, "drive table: need at least %zu samples, got %zu", nmin,
                        n);
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(t[i]) || !isfinite(y[i]))
      return lv_error_set(err, LV_ERR_INPUT, "drive table: sample %zu is not finite", i + 1);
    if (i > 0 && !(t[i] > t[i - 1]))
      return lv_error_set(err, LV_ERR_INPUT,
                          "drive table: time must increase strictly (sample %zu: %g after %g)",
                          i + 1, t[i], t[i - 1]);
  }
  lv_drive_table *tab = calloc(1, sizeof *tab);
  if (!tab) return lv_error_set(err, LV_ERR_NOMEM, "drive table: out of memory");
  tab->n = n;
  tab->t = malloc(n * sizeof *tab->t);
  tab->y = malloc(n * sizeof *tab->y);
  tab->cum = malloc(n * sizeof *tab->cum);
  tab->interp = gsl_interp_alloc(type, n);
  if (!tab->t || !tab->y || !tab->cum || !tab->interp) {
    lv_drive_table_free(tab);
    return lv_error_set(err, LV_ERR_NOMEM, "drive table: out of memory");
  }
  memcpy(tab->t, t, n * sizeof *t);
  memcpy(tab->y, y, n * sizeof *y);
  if (gsl_interp_init(tab->interp, tab->t, tab->y, n) != GSL_SUCCESS) {
    lv_drive_table_free(tab);
    return lv_error_set(err, LV_ERR_NUMERIC, "drive table: interpolation set-up failed");
  }
  /* Integral knot by knot: each interval integrated exactly (trapezoid for
   * linear, the cubic itself for Steffen), then summed once here. */
  tab->cum[0] = 0.0;
  for (size_t i = 1; i < n; i++)
    tab->cum[i] = tab->cum[i - 1] +
                  gsl_interp_eval_integ(tab->interp, tab->t, tab->y, tab->t[i - 1], tab->t[i], NULL);
  *out = tab;
  return LV_OK;
}

double lv_drive_table_t_first(const lv_drive_table *tab) { return tab->t[0]; }
double lv_drive_table_t_last(const lv_drive_table *tab) { return tab->t[tab->n - 1]; }

double lv_drive_table_eval(const lv_drive_table *tab, double t) {
  if (t <= tab->t[0]) return tab->y[0];
  if (t >= tab->t[tab->n - 1]) return tab->y[tab->n - 1];
  return gsl_interp_eval(tab->interp, tab->t, tab->y, t, NULL);
}

double lv_drive_table_deriv(const lv_drive_table *tab, double t) {
  if (t < tab->t[0] || t > tab->t[tab->n - 1]) return 0.0;
  return gsl_interp_eval_deriv(tab->interp, tab->t, tab->y, t, NULL);
}

double lv_drive_table_deriv2(const lv_drive_table *tab, double t) {
  if (t < tab->t[0] || t > tab->t[tab->n - 1]) return 0.0;
  return gsl_interp_eval_deriv2(tab->interp, tab->t, tab->y, t, NULL);
}

double lv_drive_table_integral(const lv_drive_table *tab, double t) {
  size_t n = tab->n;
  if (t <= tab->t[0]) return (t - tab->t[0]) * tab->y[0];
  if (t >= tab->t[n - 1]) return tab->cum[n - 1] + (t - tab->t[n - 1]) * tab->y[n - 1];
  size_t i = gsl_interp_bsearch(tab->t, t, 0, n - 1); /* t[i] <= t < t[i+1] */
  return tab->cum[i] + gsl_interp_eval_integ(tab->interp, tab->t, tab->y, tab->t[i], t, NULL);
}

void lv_drive_table_car(const lv_drive_table *speed, double from_car_rope, double t,
                        lv_drive_car_motion *m) {
  /* Up positive speed shortens the car-side rope. */
  m->speed = lv_drive_table_eval(speed, t);
  m->accel = lv_drive_table_deriv(speed, t);
  m->jerk = lv_drive_table_deriv2(speed, t);
  m->car_rope = from_car_rope - lv_drive_table_integral(speed, t);
}
