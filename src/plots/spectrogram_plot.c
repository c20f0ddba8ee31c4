/* Spectrogram figure with the natural-frequency and excitation overlay. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "liftvib/plot.h"
#include "liftvib/plots.h"

/* Natural frequencies as thin dotted white lines (the ridge shows between the dots); each
 * order as short thick ticks inside the left and right frame at its highest frequency (the
 * cruise speed), so that the order's own ridge is not covered. */
static void draw_overlay(lv_panel *p, const lv_travel_frequencies *fr, double t0, double t1,
                         double f_top, double *y) {
  size_t nt = fr->n_times;
  for (size_t m = 0; m < fr->n_modes; m++) {
    for (size_t i = 0; i < nt; i++) y[i] = fr->natural_hz[i * fr->n_modes + m];
    lv_line_style ls = {LV_COLOR_WHITE, LV_LINE_DOTTED, 1.0, LV_MARKER_NONE, 0.0,
                        m == 0 ? "natural frequencies" : NULL};
    lv_panel_line(p, fr->t, y, nt, &ls);
  }
  double tick = 0.025 * (t1 - t0);
  for (size_t k = 0; k < fr->n_orders; k++) {
    double fk = 0.0;
    for (size_t i = 0; i < nt; i++) fk = fmax(fk, fr->excitation_hz[i * fr->n_orders + k]);
    if (!(fk > 0.0) || fk > f_top) continue;
    char lbl[96];
    snprintf(lbl, sizeof lbl, "%s: ticks at %.1f Hz (cruise)", fr->order_label[k], fk);
    lv_line_style ls = {LV_PALETTE(k + 1), LV_LINE_SOLID, 4.0, LV_MARKER_NONE, 0.0, lbl};
    double xs[5] = {t0, t0 + tick, (double)NAN, t1 - tick, t1}, ys[5] = {fk, fk, fk, fk, fk};
    lv_panel_line(p, xs, ys, 5, &ls);
  }
}

lv_status lv_plot_spectrogram(const lv_signal_spectrogram *s, const char *title,
                              const char *column, const lv_travel_frequencies *overlay,
                              double dynamic_range_db, const char *path, lv_error *err) {
  if (s->nt < 2 || s->nf < 2)
    return lv_error_set(err, LV_ERR_INPUT,
                        "a spectrogram heat map needs at least 2 blocks and 2 frequencies "
                        "(got %zu x %zu; a shorter block or more overlap gives more blocks)",
                        s->nt, s->nf);
  size_t m = s->nt * s->nf;
  size_t ny = overlay && overlay->n_times > 0 ? overlay->n_times : 1;
  double *db = malloc(m * sizeof *db), *y = malloc(ny * sizeof *y);
  if (!db || !y) {
    free(db), free(y);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory (%zu cells)", m);
  }
  for (size_t k = 0; k < m; k++) db[k] = lv_signal_db(s->psd[k]);
  /* colour range from the data: deep AR troughs must not compress the scale, nor colours be
   * spent below the data */
  double zlo = (double)NAN, zhi = (double)NAN;
  lv_plot_color_range(db, m, dynamic_range_db, &zlo, &zhi);
  lv_status st = LV_OK;
  lv_figure *fig = lv_figure_create(1, 1, 0, 0, err);
  if (!fig) st = err ? err->status : LV_ERR_NOMEM;
  if (fig) {
    lv_panel *p = lv_figure_panel(fig, 0);
    lv_panel_set_labels(p, "time (s)", "frequency (Hz)", title);
    char db_label[64], zlabel[80];
    lv_plot_psd_db_label(column, db_label, sizeof db_label);
    snprintf(zlabel, sizeof zlabel, "PSD (%s)", db_label);
    lv_panel_heatmap(p, s->t, s->nt, s->f, s->nf, db, zlo, zhi, zlabel);
    if (overlay) {
      double dt = (s->t[s->nt - 1] - s->t[0]) / (double)(s->nt - 1);
      draw_overlay(p, overlay, s->t[0] - dt / 2, s->t[s->nt - 1] + dt / 2, s->f[s->nf - 1], y);
      /* the legend in a blank band above the spectrogram, as tall as it needs (two columns),
       * so that it covers no ridge */
      lv_panel_set_ylim(p, 0.0, (double)NAN);
      lv_panel_set_legend(p, LV_LEGEND_ABOVE);
    }
    st = lv_figure_save_png(fig, path, err);
    lv_figure_free(fig);
  }
  free(db), free(y);
  return st;
}
