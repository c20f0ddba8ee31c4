/* Figures of stationary modal results: frequency sweeps and mode shapes. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/plot.h"
#include "liftvib/plots.h"

static const lv_linestyle model_line[] = {LV_LINE_SOLID, LV_LINE_DASHED, LV_LINE_DOTTED};

/* Draws sweeps[s0 .. n-1], modes first_mode .. last_mode-1; *ymax grows to
 * the largest frequency drawn. */
static void plot_sweep_panel(lv_panel *p, const lv_sweep *const sweeps[],
                             const char *const labels[], size_t s0, size_t n, lv_sweep_axis by,
                             size_t first_mode, size_t last_mode, double *ymax) {
  double *y = NULL;
  for (size_t s = s0; s < n; s++) {
    const lv_sweep *sw = sweeps[s];
    const double *x = by == LV_SWEEP_BY_CAR_ROPE ? sw->car_rope : sw->counterweight_rope;
    y = realloc(y, sw->n_points * sizeof *y);
    if (!y) return;
    size_t last = last_mode < sw->n_modes ? last_mode : sw->n_modes;
    for (size_t m = first_mode; m < last; m++) {
      for (size_t k = 0; k < sw->n_points; k++) {
        y[k] = sw->frequency_hz[k * sw->n_modes + m];
        if (y[k] > *ymax) *ymax = y[k];
      }
      lv_line_style st = {LV_PALETTE(s), model_line[s % 3], 2.0, LV_MARKER_NONE, 0.0,
                          m == first_mode ? labels[s] : NULL};
      lv_panel_line(p, x, y, sw->n_points, &st);
    }
  }
  free(y);
}

lv_status lv_plot_sweep_lowest(const lv_sweep *const sweeps[], const char *const labels[],
                               size_t n, lv_sweep_axis by, size_t n_low, const char *x_label,
                               const char *title, const char *path, lv_error *err) {
  return lv_plot_sweep_range(sweeps, labels, n, by, n_low, 0.0, x_label, title, path, err);
}

lv_status lv_plot_sweep_range(const lv_sweep *const sweeps[], const char *const labels[],
                              size_t n, lv_sweep_axis by, size_t n_low, double fmax,
                              const char *x_label, const char *title, const char *path,
                              lv_error *err) {
  if (n == 0) return lv_error_set(err, LV_ERR_INPUT, "nothing to plot");
  if (n_low == 0) return lv_error_set(err, LV_ERR_INPUT, "the lower panel needs >= 1 mode");
  lv_figure *fig = lv_figure_create(2, 1, 1200, 1000, err);
  if (!fig) return err ? err->status : LV_ERR_NOMEM;
  lv_figure_set_title(fig, title);
  const char *xl = x_label ? x_label
                   : by == LV_SWEEP_BY_CAR_ROPE ? "car-side rope length (m)"
                                                : "counterweight-side rope length (m)";
  lv_panel *top = lv_figure_panel(fig, 0), *bottom = lv_figure_panel(fig, 1);
  char top_title[96];
  if (fmax > 0.0)
    snprintf(top_title, sizeof top_title, "All modes up to %g Hz (legend below)", fmax);
  else
    snprintf(top_title, sizeof top_title, "All computed modes (legend below)");
  lv_panel_set_labels(top, xl, "natural frequency (Hz)", top_title);
  /* the same lines as the lower panel, whose legend names them: a legend here would hide
   * modes in every corner */
  lv_panel_set_legend(top, LV_LEGEND_NONE);
  double ymax = 0.0, yfirst = 0.0;
  /* The y range follows the first model (normally the exact one): a coarse
   * lumped model's top mode can be orders of magnitude off near the ends. */
  plot_sweep_panel(top, sweeps, labels, 0, 1, by, 0, (size_t)-1, &yfirst);
  plot_sweep_panel(top, sweeps, labels, 1, n, by, 0, (size_t)-1, &ymax);
  lv_panel_set_ylim(top, 0.0, fmax > 0.0 ? fmax : yfirst * 1.05);
  /* Bottom: the rigid-body mode and the lowest n_low non-zero modes, where the
   * machine harmonics of a lift usually are (thesis Fig 4.7 for 1:1 with two,
   * Fig 7.5 for 2:1 with five). The range follows the first model too. */
  double ylow = 0.0, yother = 0.0;
  plot_sweep_panel(bottom, sweeps, labels, 0, 1, by, 0, n_low + 1, &ylow);
  plot_sweep_panel(bottom, sweeps, labels, 1, n, by, 0, n_low + 1, &yother);
  size_t shown = n_low + 1 < sweeps[0]->n_modes ? n_low + 1 : sweeps[0]->n_modes;
  char sub[96];
  snprintf(sub, sizeof sub, "Modes 1-%zu (rigid-body mode at 0 Hz)", shown);
  lv_panel_set_labels(bottom, xl, "natural frequency (Hz)", sub);
  lv_panel_set_ylim(bottom, 0.0, ylow * 1.15);
  lv_status st = lv_figure_save_png(fig, path, err);
  lv_figure_free(fig);
  return st;
}

/* Samples of one mode along the rope path: s (m) and u, scaled by `scale`. */
static size_t path_samples(const lv_network *net, const lv_modes *m, size_t mode, double scale,
                           double *s, double *u) {
  size_t k = 0;
  for (size_t sp = 0; sp < m->n_spans; sp++) {
    const lv_span_shape *sh = &m->spans[sp];
    for (size_t j = 0; j < sh->n_points; j++, k++) {
      s[k] = net->spans[sp].path_start + sh->x[j];
      u[k] = scale * sh->u[mode * sh->n_points + j];
    }
  }
  return k;
}

static double max_abs(const lv_modes *m, size_t mode) {
  double mx = 0.0;
  for (size_t sp = 0; sp < m->n_spans; sp++)
    for (size_t j = 0; j < m->spans[sp].n_points; j++)
      mx = fmax(mx, fabs(m->spans[sp].u[mode * m->spans[sp].n_points + j]));
  return mx;
}

/* Draws a path sampling span by span: the rope displacement jumps across a
 * pulley (its wrap arc is not modelled, docs/model-2to1.md), so consecutive
 * spans are not joined. Only the first span carries the legend label. */
static void span_lines(lv_panel *p, const lv_modes *m, const double *s, const double *u,
                       const lv_line_style *style) {
  lv_line_style st = *style;
  size_t k = 0;
  for (size_t sp = 0; sp < m->n_spans; sp++) {
    lv_panel_line(p, s + k, u + k, m->spans[sp].n_points, &st);
    k += m->spans[sp].n_points;
    st.label = NULL;
  }
}

/* Name of the body at the start of span sp: its rotation coordinate if it has
 * one (sheave, pulley), else its first coordinate; NULL at a fixed point. */
static const char *boundary_body(const lv_network *net, size_t sp) {
  const lv_span_end *e = &net->spans[sp].end[0];
  if (e->n_terms == 0) return NULL;
  for (int t = 0; t < e->n_terms; t++)
    if (net->coords[e->coord[t]].kind == LV_COORD_ROTATION) return net->coords[e->coord[t]].name;
  return net->coords[e->coord[0]].name;
}

static size_t discrete_count(const lv_modes *d) { return d ? d->n_modes : 0; }

/* Samples exact modes first..first+count-1 and every discrete mode at the discrete model's
 * path points and pairs them by MAC (lv_modal_mac_pair). */
static lv_status pair_shapes(const lv_network *net, const lv_modes *exact,
                             const lv_modes *discrete, size_t first, size_t count, size_t *pair,
                             double *mac, lv_error *err) {
  size_t len = 0;
  for (size_t sp = 0; sp < discrete->n_spans; sp++) len += discrete->spans[sp].n_points;
  /* elastic exact modes are matched with elastic discrete modes only: a rigid-body mode has
   * no shape to compare with */
  size_t d0 = first >= exact->n_rigid ? discrete->n_rigid : 0;
  size_t nd = discrete->n_modes > d0 ? discrete->n_modes - d0 : 0;
  double *a = malloc((count * len + 1) * sizeof *a), *b = malloc((nd * len + 1) * sizeof *b);
  if (!a || !b) {
    free(a), free(b);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  int finite = 1;
  for (size_t i = 0; i < count; i++)
    for (size_t sp = 0, k = 0; sp < discrete->n_spans; sp++)
      for (size_t j = 0; j < discrete->spans[sp].n_points; j++, k++) {
        double v = lv_modal_dpm_displacement(exact, net, first + i, sp, discrete->spans[sp].x[j]);
        finite = finite && isfinite(v);
        a[i * len + k] = v;
      }
  for (size_t m = 0; m < nd; m++)
    for (size_t sp = 0, k = 0; sp < discrete->n_spans; sp++)
      for (size_t j = 0; j < discrete->spans[sp].n_points; j++, k++)
        b[m * len + k] = discrete->spans[sp].u[(d0 + m) * discrete->spans[sp].n_points + j];
  if (finite) {
    lv_modal_mac_pair(a, count, b, nd, len, pair, mac);
    for (size_t i = 0; i < count; i++)
      if (pair[i] != (size_t)-1) pair[i] += d0;
  } else { /* the exact model cannot be evaluated there: by index */
    for (size_t i = 0; i < count; i++) {
      pair[i] = first + i < nd ? first + i : (size_t)-1;
      mac[i] = (double)NAN;
    }
  }
  free(a), free(b);
  return LV_OK;
}

lv_status lv_plot_mode_shapes(const lv_network *net, const lv_modes *exact,
                              const lv_modes *discrete, const char *discrete_label, size_t first,
                              size_t count, const char *title, const char *path, lv_error *err) {
  if (!exact->spans || (discrete && !discrete->spans))
    return lv_error_set(err, LV_ERR_INPUT, "mode shapes were not computed");
  if (first >= exact->n_modes) return lv_error_set(err, LV_ERR_INPUT, "no such mode");
  if (first + count > exact->n_modes) count = exact->n_modes - first;
  int cols = count > 1 ? 2 : 1, rows = (int)((count + 1) / 2);
  lv_figure *fig = lv_figure_create(rows, cols, 1200, 380 * rows + 120, err);
  if (!fig) return err ? err->status : LV_ERR_NOMEM;
  lv_figure_set_title(fig, title);
  /* Buffers for the longer of the two path samplings (the discrete one can
   * have more points than the exact one, e.g. FE with 200 elements). */
  size_t npts = 0, npd = 0;
  for (size_t sp = 0; sp < exact->n_spans; sp++) npts += exact->spans[sp].n_points;
  if (discrete)
    for (size_t sp = 0; sp < discrete->n_spans; sp++) npd += discrete->spans[sp].n_points;
  if (npd > npts) npts = npd;
  double *s = malloc(npts * sizeof *s), *u = malloc(npts * sizeof *u);
  double *s2 = malloc(npts * sizeof *s2), *u2 = malloc(npts * sizeof *u2);
  lv_status st = (s && u && s2 && u2) ? LV_OK : lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  /* The x label names the bodies at the dotted span boundaries, in path order
   * (1:1: the sheave; 2:1: car pulley, sheave, counterweight pulley; the
   * compensation rope continues the path after the hoist rope, so its
   * boundaries are the car (2:1: the second anchor's end) and the tension
   * pulley, docs/model-reevings.md). */
  char xlabel[256];
  size_t len = (size_t)snprintf(xlabel, sizeof xlabel, "rope path s (m)");
  bool named = false;
  for (size_t sp = 1; sp < net->n_spans && len < sizeof xlabel; sp++) {
    const char *body = boundary_body(net, sp);
    if (!body) continue;
    /* "counterweight" spelled "cw" to fit the label under a half-width panel,
     * and a pulley named by its body ("tension pulley rotation": the
     * compensation's tension pulley, docs/model-reevings.md) */
    bool cw = strncmp(body, "counterweight", 13) == 0;
    const char *name = cw ? body + 13 : body;
    size_t n = strlen(name);
    if (n > 9 && strcmp(name + n - 9, " rotation") == 0) n -= 9;
    len += (size_t)snprintf(xlabel + len, sizeof xlabel - len, "%s%s%.*s",
                            named ? ", " : "; dotted: ", cw ? "cw" : "", (int)n, name);
    named = true;
  }
  /* The discrete mode drawn with each exact one is the one of the same shape (MAC on the
   * discrete model's sample points), not the one of the same index: a coarse model orders its
   * modes differently where the exact model's frequencies cross. */
  size_t pair[LV_FIGURE_MAX_PANELS];
  double mac[LV_FIGURE_MAX_PANELS];
  if (count > LV_FIGURE_MAX_PANELS) count = LV_FIGURE_MAX_PANELS;
  if (st == LV_OK && discrete) st = pair_shapes(net, exact, discrete, first, count, pair, mac, err);
  for (size_t i = 0; st == LV_OK && i < count; i++) {
    size_t mode = first + i;
    lv_panel *p = lv_figure_panel(fig, (int)i);
    char ttl[160];
    snprintf(ttl, sizeof ttl, "Mode %zu: %.2f Hz", mode + 1, exact->frequency_hz[mode]);
    lv_panel_set_labels(p, xlabel, "axial displacement (normalised)", ttl);
    double mx = max_abs(exact, mode);
    path_samples(net, exact, mode, mx > 0 ? 1.0 / mx : 1.0, s, u);
    lv_line_style ex = {LV_COLOR_BLUE, LV_LINE_SOLID, 2.0, LV_MARKER_NONE, 0.0, "DPM (exact)"};
    span_lines(p, exact, s, u, &ex);
    size_t dm = discrete ? pair[i] : (size_t)-1;
    if (dm < discrete_count(discrete)) {
      double md = max_abs(discrete, dm);
      size_t n2 = path_samples(net, discrete, dm, md > 0 ? 1.0 / md : 1.0, s2, u2);
      /* sign: agree with the exact shape on the path */
      double dot = 0.0;
      for (size_t sp = 0, k = 0; sp < discrete->n_spans; sp++)
        for (size_t j = 0; j < discrete->spans[sp].n_points; j++, k++) {
          double ue = lv_modal_dpm_displacement(exact, net, mode, sp, discrete->spans[sp].x[j]);
          if (isfinite(ue)) dot += ue * u2[k];
        }
      if (dot < 0.0)
        for (size_t k = 0; k < n2; k++) u2[k] = -u2[k];
      char lbl[128];
      /* below 0.5 the "pair" is only the least unlike shape left: said so */
      snprintf(lbl, sizeof lbl, "%s mode %zu: %.2f Hz, MAC %.2f%s",
               discrete_label ? discrete_label : "discrete", dm + 1, discrete->frequency_hz[dm],
               mac[i], mac[i] < 0.5 ? " (no match)" : "");
      lv_line_style ds = {LV_COLOR_ORANGE, LV_LINE_DASHED, 1.5, LV_MARKER_CIRCLE, 1.0, lbl};
      span_lines(p, discrete, s2, u2, &ds);
    }
    for (size_t sp = 1; sp < net->n_spans; sp++) {
      lv_line_style vl = {LV_COLOR_GREY, LV_LINE_DOTTED, 1.0, LV_MARKER_NONE, 0.0, NULL};
      lv_panel_vline(p, net->spans[sp].path_start, &vl);
    }
    /* the top automatic: raised for the legend when it would hide a shape */
    lv_panel_set_ylim(p, -1.1, (double)NAN);
  }
  if (st == LV_OK) st = lv_figure_save_png(fig, path, err);
  lv_figure_free(fig);
  free(s), free(u), free(s2), free(u2);
  return st;
}
