/* Figure of the resonance (Campbell) map. */
#include <math.h>
#include <stdlib.h>

#include "liftvib/plot.h"
#include "liftvib/plots.h"

lv_status lv_plot_resonance_map(const lv_resonance_map *map, const char *title, const char *path,
                                lv_error *err) {
  const lv_travel_frequencies *F = &map->freq;
  lv_figure *fig = lv_figure_create(1, 1, 1200, 800, err);
  if (!fig) return err ? err->status : LV_ERR_NOMEM;
  lv_figure_set_title(fig, title);
  lv_panel *p = lv_figure_panel(fig, 0);
  lv_panel_set_labels(p, "car-side rope length (m)", "frequency (Hz)",
                      "Natural frequencies and machine excitation orders over the reference travel");
  double *y = malloc(F->n_times * sizeof *y);
  if (!y) {
    lv_figure_free(fig);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  for (size_t m = 0; m < F->n_modes; m++) {
    for (size_t i = 0; i < F->n_times; i++) y[i] = F->natural_hz[i * F->n_modes + m];
    lv_line_style ls = {LV_COLOR_BLACK, LV_LINE_SOLID, 2.0, LV_MARKER_NONE, 0.0,
                        m == 0 ? "natural frequencies" : NULL};
    lv_panel_line(p, F->car_rope, y, F->n_times, &ls);
  }
  for (size_t k = 0; k < F->n_orders; k++) {
    size_t shown = 0;
    for (size_t i = 0; i < F->n_times; i++) {
      double f = F->excitation_hz[i * F->n_orders + k];
      y[i] = f <= map->fmax_hz ? f : (double)NAN;
      shown += f <= map->fmax_hz;
    }
    if (!shown) continue;
    /* order k in the colour it has in the spectrograms and the ripple spectrum */
    lv_line_style ls = {LV_PALETTE(k + 1), LV_LINE_DASHED, 1.5, LV_MARKER_NONE, 0.0, F->order_label[k]};
    lv_panel_line(p, F->car_rope, y, F->n_times, &ls);
  }
  int first_cross = 1, first_near = 1;
  for (size_t r = 0; r < map->n_resonances; r++) {
    const lv_resonance *res = &map->resonances[r];
    lv_line_style ms = {res->crossing ? LV_COLOR_BLUE : LV_COLOR_GREY, LV_LINE_NONE, 0.0,
                        res->crossing ? LV_MARKER_CIRCLE : LV_MARKER_TRIANGLE, 1.4, NULL};
    if (res->crossing && first_cross) ms.label = "crossing", first_cross = 0;
    if (!res->crossing && first_near) ms.label = "near approach", first_near = 0;
    lv_panel_point(p, res->car_rope, res->excitation_hz, &ms);
  }
  /* the legend in a band above the highest frequency, so that it hides no crossing */
  lv_panel_set_ylim(p, 0.0, map->fmax_hz);
  lv_panel_set_legend(p, LV_LEGEND_ABOVE);
  free(y);
  lv_status st = lv_figure_save_png(fig, path, err);
  lv_figure_free(fig);
  return st;
}
