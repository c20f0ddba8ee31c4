/* Spectrogram figure with the natural-frequency and excitation overlay. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "liftvib/plot.h"
#include "liftvib/plots.h"

static void draw_overlay(lv_panel *p, const lv_travel_frequencies *fr, double fmax, double *y) {
  size_t nt = fr->n_times;
  for (size_t m = 0; m < fr->n_modes; m++) {
    for (size_t i = 0; i < nt; i++) y[i] = fr->natural_hz[i * fr->n_modes + m];
    lv_line_style ls = {LV_COLOR_WHITE, LV_LINE_SOLID, 2.0, LV_MARKER_NONE, 0.0,
                        m == 0 ? "natural frequencies" : NULL};
    lv_panel_line(p, fr->t, y, nt, &ls);
  }
  for (size_t k = 0; k < fr->n_orders; k++) {
    size_t shown = 0;
    for (size_t i = 0; i < nt; i++) {
      double f = fr->excitation_hz[i * fr->n_orders + k];
      y[i] = f <= fmax ? f : (double)NAN; /* break the line outside the band */
      shown += f <= fmax;
    }
    if (!shown) continue;
    lv_line_style ls = {LV_PALETTE(k + 1), LV_LINE_DASHED, 1.5, LV_MARKER_NONE, 0.0,
                        fr->order_label[k]};
    lv_panel_line(p, fr->t, y, nt, &ls);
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
  double zmax = -INFINITY;
  for (size_t k = 0; k < m; k++) {
    db[k] = lv_signal_db(s->psd[k]);
    if (isfinite(db[k]) && db[k] > zmax) zmax = db[k];
  }
  /* colour range below the maximum, so that deep AR troughs do not compress the scale */
  double range = dynamic_range_db > 0.0 ? dynamic_range_db : 80.0;
  lv_status st = LV_OK;
  lv_figure *fig = lv_figure_create(1, 1, 0, 0, err);
  if (!fig) st = err ? err->status : LV_ERR_NOMEM;
  if (fig) {
    lv_panel *p = lv_figure_panel(fig, 0);
    lv_panel_set_labels(p, "time (s)", "frequency (Hz)", title);
    char db_label[64], zlabel[80];
    lv_plot_psd_db_label(column, db_label, sizeof db_label);
    snprintf(zlabel, sizeof zlabel, "PSD (%s)", db_label);
    lv_panel_heatmap(p, s->t, s->nt, s->f, s->nf, db, isfinite(zmax) ? zmax - range : nan(""),
                     isfinite(zmax) ? zmax : nan(""), zlabel);
    if (overlay) {
      draw_overlay(p, overlay, s->f[s->nf - 1], y);
      lv_panel_set_ylim(p, 0.0, s->f[s->nf - 1]);
    }
    st = lv_figure_save_png(fig, path, err);
    lv_figure_free(fig);
  }
  free(db), free(y);
  return st;
}
