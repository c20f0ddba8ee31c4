/* Overlay figure of several travel results: car and counterweight
 * acceleration (thesis Figs 5.10-5.11, LPM against the DPM with n modes, both
 * with the same point and modal damping: docs/model-damping.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "liftvib/galerkin.h"
#include "liftvib/plot.h"
#include "liftvib/travel.h"

#define MAX_POINTS 8000

/* min/max envelope per bucket, so that peaks survive the reduction */
static size_t envelope(const double *t, const double *y, size_t n, double *tx, double *yx) {
  if (n <= MAX_POINTS) {
    for (size_t i = 0; i < n; i++) tx[i] = t[i], yx[i] = y[i];
    return n;
  }
  const size_t buckets = MAX_POINTS / 2;
  size_t m = 0;
  for (size_t b = 0; b < buckets; b++) {
    size_t i0 = b * n / buckets, i1 = (b + 1) * n / buckets, imin = i0, imax = i0;
    for (size_t i = i0; i < i1; i++) {
      if (y[i] < y[imin]) imin = i;
      if (y[i] > y[imax]) imax = i;
    }
    size_t a = imin < imax ? imin : imax, c = imin < imax ? imax : imin;
    tx[m] = t[a];
    yx[m++] = y[a];
    tx[m] = t[c];
    yx[m++] = y[c];
  }
  return m;
}

/* Value of series y of r at time t (linear interpolation; the results may differ in rate). */
static double value_at(const lv_travel_result *r, const double *y, double t) {
  double p = (t - r->t[0]) * r->rate;
  if (!(p >= 0.0) || p > (double)(r->n - 1)) return (double)NAN;
  size_t i = (size_t)p;
  if (i + 1 >= r->n) return y[r->n - 1];
  return y[i] + (y[i + 1] - y[i]) * (p - (double)i);
}

lv_status lv_galerkin_compare_plot(const lv_travel_result *const *res, const char *const *labels,
                                   size_t n, const char *prefix, lv_error *err) {
  return lv_galerkin_compare_plot_named(res, labels, n, NULL, prefix, err);
}

/* Left: the vibrations (travel profile removed) overlaid; right: each result minus the first,
 * with its rms against the first's, so that a difference of a few per cent is seen. */
lv_status lv_galerkin_compare_plot_named(const lv_travel_result *const *res,
                                         const char *const *labels, size_t n, const char *name,
                                         const char *prefix, lv_error *err) {
  static const lv_color colors[] = {LV_COLOR_BLACK, LV_COLOR_RED, LV_COLOR_BLUE, LV_COLOR_GREEN};
  char path[4096];
  lv_status pst = lv_plot_prefix_path(prefix, "compare", path, sizeof path, err);
  if (pst != LV_OK) return pst;
  if (n == 0) return lv_error_set(err, LV_ERR_INPUT, "compare plot: no results");
  lv_figure *fig = lv_figure_create(2, 2, 1500, 900, err);
  if (!fig) return LV_ERR_NOMEM;
  /* both models carry the same damping (docs/model-damping.md) */
  bool dpm = false;
  for (size_t k = 0; k < n; k++) dpm = dpm || res[k]->model == LV_TRAVEL_MODEL_DPM;
  char title[512];
  snprintf(title, sizeof title, "%s%s%s", name && name[0] ? name : "", name && name[0] ? ": " : "",
           dpm ? "LPM and DPM (Galerkin), same damping" : "LPM at several resolutions");
  lv_figure_set_title(fig, title);
  size_t nmax = 0;
  for (size_t k = 0; k < n; k++) nmax = res[k]->n > nmax ? res[k]->n : nmax;
  double *tx = malloc(MAX_POINTS * sizeof *tx), *yx = malloc(MAX_POINTS * sizeof *yx);
  double *v0 = malloc(nmax * sizeof *v0), *vk = malloc(nmax * sizeof *vk);
  double *d = malloc(nmax * sizeof *d);
  lv_status st = (tx && yx && v0 && vk && d) ? LV_OK
                                             : lv_error_set(err, LV_ERR_NOMEM, "plot: out of memory");
  static const char *const who[2] = {"car", "counterweight"};
  for (int pi = 0; st == LV_OK && pi < 2; pi++) {
    lv_panel *p = lv_figure_panel(fig, 2 * pi), *q = lv_figure_panel(fig, 2 * pi + 1);
    char t1[96], t2[96];
    snprintf(t1, sizeof t1, "%c) %s vibration (travel profile removed)", pi ? 'c' : 'a', who[pi]);
    snprintf(t2, sizeof t2, "%c) %s: difference to %s", pi ? 'd' : 'b', who[pi], labels[0]);
    lv_panel_set_labels(p, "time (s)", pi == 0 ? "a_car − a_ref (m/s²)" : "a_cw + a_ref (m/s²)", t1);
    lv_panel_set_labels(q, "time (s)", "difference (m/s²)", t2);
    const lv_travel_result *r0 = res[0];
    if (lv_travel_vibration(r0, pi, v0) != LV_OK)
      st = lv_error_set(err, LV_ERR_INPUT, "compare plot: a result has no reference profile");
    double rms0 = 0.0;
    for (size_t i = 0; st == LV_OK && i < r0->n; i++) rms0 += v0[i] * v0[i];
    rms0 = sqrt(rms0 / (double)r0->n);
    for (size_t k = 0; st == LV_OK && k < n; k++) {
      const lv_travel_result *r = res[k];
      if (lv_travel_vibration(r, pi, vk) != LV_OK) {
        st = lv_error_set(err, LV_ERR_INPUT, "compare plot: a result has no reference profile");
        break;
      }
      size_t m = envelope(r->t, vk, r->n, tx, yx);
      lv_line_style s = {0};
      s.color = colors[k % 4];
      s.line = k == 0 ? LV_LINE_SOLID : LV_LINE_DASHED;
      s.width = 1.2;
      s.label = labels[k];
      st = lv_panel_line(p, tx, yx, m, &s);
      if (k == 0 || st != LV_OK) continue;
      /* on the first result's instants */
      double sum = 0.0;
      size_t cnt = 0;
      for (size_t i = 0; i < r0->n; i++) {
        d[i] = value_at(r, vk, r0->t[i]) - v0[i];
        if (isfinite(d[i])) sum += d[i] * d[i], cnt++;
      }
      double rms = cnt ? sqrt(sum / (double)cnt) : (double)NAN;
      char lbl[160];
      snprintf(lbl, sizeof lbl, "%s − %s: rms %.3g m/s² (%.2g %% of %.3g)", labels[k], labels[0],
               rms, rms0 > 0 ? 100.0 * rms / rms0 : (double)NAN, rms0);
      m = envelope(r0->t, d, r0->n, tx, yx);
      lv_line_style ds = {0};
      ds.color = colors[k % 4];
      ds.width = 1.2;
      ds.label = lbl;
      st = lv_panel_line(q, tx, yx, m, &ds);
    }
    lv_panel_set_legend(p, LV_LEGEND_AUTO);
  }
  if (st == LV_OK) st = lv_figure_save(fig, path, err);
  free(tx), free(yx), free(v0), free(vk), free(d);
  lv_figure_free(fig);
  return st;
}
