/* Overlay figure of several travel results: car and counterweight
 * acceleration (thesis Figs 5.10-5.11, LPM against the DPM with n modes, both
 * with the same point and modal damping: docs/model-damping.md). */
#include <stdio.h>
#include <stdlib.h>

#include "liftvib/galerkin.h"
#include "liftvib/plot.h"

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

lv_status lv_galerkin_compare_plot(const lv_travel_result *const *res, const char *const *labels,
                                   size_t n, const char *prefix, lv_error *err) {
  static const lv_color colors[] = {LV_COLOR_BLACK, LV_COLOR_RED, LV_COLOR_BLUE, LV_COLOR_GREEN};
  char path[4096];
  lv_status pst = lv_plot_prefix_path(prefix, "compare", path, sizeof path, err);
  if (pst != LV_OK) return pst;
  lv_figure *fig = lv_figure_create(2, 1, 1200, 900, err);
  if (!fig) return LV_ERR_NOMEM;
  /* both models carry the same damping (docs/model-damping.md) */
  bool dpm = false;
  for (size_t k = 0; k < n; k++) dpm = dpm || res[k]->model == LV_TRAVEL_MODEL_DPM;
  lv_figure_set_title(fig, dpm ? "Car and counterweight acceleration: LPM and DPM (Galerkin), "
                                 "same damping"
                               : "Car and counterweight acceleration: LPM at several resolutions");
  double *tx = malloc(MAX_POINTS * sizeof *tx), *yx = malloc(MAX_POINTS * sizeof *yx);
  lv_status st = (tx && yx) ? LV_OK : lv_error_set(err, LV_ERR_NOMEM, "plot: out of memory");
  for (int pi = 0; st == LV_OK && pi < 2; pi++) {
    lv_panel *p = lv_figure_panel(fig, pi);
    lv_panel_set_labels(p, "time (s)", pi == 0 ? "car acceleration (m/s^2)"
                                               : "counterweight acceleration (m/s^2)", NULL);
    for (size_t k = 0; st == LV_OK && k < n; k++) {
      const lv_travel_result *r = res[k];
      size_t m = envelope(r->t, pi == 0 ? r->a_car : r->a_cw, r->n, tx, yx);
      lv_line_style s = {0};
      s.color = colors[k % 4];
      s.line = k == 0 ? LV_LINE_SOLID : LV_LINE_DASHED;
      s.width = 1.2;
      s.label = labels[k];
      st = lv_panel_line(p, tx, yx, m, &s);
    }
    lv_panel_set_legend(p, LV_LEGEND_AUTO);
  }
  if (st == LV_OK) st = lv_figure_save_png(fig, path, err);
  free(tx);
  free(yx);
  lv_figure_free(fig);
  return st;
}
