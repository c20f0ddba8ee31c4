/* The ride-quality figure (include/liftvib/ride_plot.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "liftvib/plot.h"
#include "liftvib/ride_plot.h"

/* A limit line at lim (and at -lim when both); lim 0: none. */
static void limit_lines(lv_panel *p, double lim, double scale, bool both, const char *label) {
  if (!(fabs(lim) > 0.0)) return;
  lv_line_style ls = {.color = LV_COLOR_RED, .line = LV_LINE_DASHED, .width = 1.0, .label = label};
  lv_panel_hline(p, lim * scale, &ls);
  ls.label = NULL;
  if (both) lv_panel_hline(p, -lim * scale, &ls);
}

lv_status lv_plot_ride(const lv_ride_result *r, lv_ride_units u, const double *limits,
                       const char *title, const char *path, lv_error *err) {
  const size_t n = r->n;
  if (!r->weighted || n < 2)
    return lv_error_set(err, LV_ERR_INPUT, "ride figure: the result holds no signals");
  double *buf = malloc(3 * n * sizeof *buf);
  if (!buf) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  double *t = buf, *wv = buf + n, *al = buf + 2 * n;
  const double sa = lv_ride_display_scale(0, u);
  const char *ua = lv_ride_display_unit(0, u);
  for (size_t i = 0; i < n; i++) {
    t[i] = r->t0 + (double)i / r->fs;
    wv[i] = sa * r->weighted[i];
    al[i] = sa * r->acc_lp[i];
  }
  lv_figure *fig = lv_figure_create(4, 1, 1200, 1100, err);
  if (!fig) {
    free(buf);
    return err ? err->status : LV_ERR_NOMEM;
  }
  lv_figure_set_title(fig, title);
  const lv_ride_regions *g = &r->regions;
  for (int k = 0; k < 4; k++) {
    lv_panel *p = lv_figure_panel(fig, k);
    lv_panel_band(p, g->start, g->accel_end, LV_COLOR_ORANGE, k == 0 ? "acceleration" : NULL);
    if (r->has_constant_speed)
      lv_panel_band(p, g->constant_start, g->constant_end, LV_COLOR_GREEN,
                    k == 0 ? "constant speed" : NULL);
    lv_panel_band(p, g->decel_start, g->stop, LV_COLOR_BLUE, k == 0 ? "deceleration" : NULL);
  }
  char ylab[64], lab[128], alab[128];
  lv_panel *p0 = lv_figure_panel(fig, 0);
  snprintf(ylab, sizeof ylab, "%s-weighted (%s)", lv_weighting_name(r->weighting), ua);
  lv_panel_set_labels(p0, NULL, ylab, "Weighted vibration");
  lv_line_style ws = {.color = LV_COLOR_BLACK, .width = 1.0};
  lv_panel_line(p0, t, wv, n, &ws);
  /* the constant-speed values, or the whole travel's where those do not exist */
  const bool cs = r->has_constant_speed && !isnan(r->max_pk_pk.value);
  const lv_ride_pkpk *m = cs ? &r->max_pk_pk : &r->max_pk_pk_travel;
  if (!isnan(m->value)) {
    snprintf(lab, sizeof lab, "max pk-pk %.3g %s%s", sa * m->value, ua,
             cs ? " (constant speed)" : " (travel)");
    lv_line_style ms = {.color = LV_COLOR_RED, .line = LV_LINE_SOLID, .marker = LV_MARKER_CIRCLE,
                        .marker_size = 1.5, .width = 2.0, .label = lab};
    double xs[2] = {m->t1, m->t2}, ys[2] = {sa * m->x1, sa * m->x2};
    lv_panel_line(p0, xs, ys, 2, &ms);
  }
  const double a95 = cs ? r->vibration_a95_pk_pk : r->vibration_travel_a95_pk_pk;
  if (!isnan(a95)) {
    snprintf(alab, sizeof alab, "A95 pk-pk %.3g %s, drawn at +-A95/2", sa * a95, ua);
    lv_line_style as = {.color = LV_COLOR_PURPLE, .line = LV_LINE_DOTTED, .width = 1.5,
                        .label = alab};
    lv_panel_hline(p0, 0.5 * sa * a95, &as);
    as.label = NULL;
    lv_panel_hline(p0, -0.5 * sa * a95, &as);
  }
  char llab[4][96];
  if (limits) {
    const int kv = cs ? 0 : 2; /* max pk-pk limit of the region drawn */
    if (limits[kv] > 0.0) {
      snprintf(llab[0], sizeof llab[0], "limit max pk-pk %.3g %s (at +-L/2)", sa * limits[kv], ua);
      limit_lines(p0, 0.5 * limits[kv], sa, true, llab[0]);
    }
    if (limits[kv + 1] > 0.0) {
      snprintf(llab[1], sizeof llab[1], "limit A95 %.3g %s (at +-L/2)", sa * limits[kv + 1], ua);
      limit_lines(p0, 0.5 * limits[kv + 1], sa, true, llab[1]);
    }
  }
  lv_panel *p1 = lv_figure_panel(fig, 1);
  snprintf(ylab, sizeof ylab, "acceleration (%s)", ua);
  lv_panel_set_labels(p1, NULL, ylab, "Acceleration, 10 Hz low-pass");
  lv_panel_plot(p1, t, al, n, NULL);
  if (limits) {
    const double up = r->direction > 0 ? limits[4] : limits[6];  /* acceleration is along travel */
    const double dn = r->direction > 0 ? limits[6] : limits[4];
    if (up > 0.0) limit_lines(p1, up, sa, false, "limit");
    if (dn > 0.0) limit_lines(p1, -dn, sa, false, up > 0.0 ? NULL : "limit");
  }
  lv_panel *p2 = lv_figure_panel(fig, 2);
  lv_panel_set_labels(p2, NULL, "jerk (m/s³)", "Jerk");
  lv_panel_plot(p2, t, r->jerk, n, NULL);
  if (limits) limit_lines(p2, limits[8], 1.0, true, "limit");
  lv_panel *p3 = lv_figure_panel(fig, 3);
  lv_panel_set_labels(p3, "time (s)", "speed (m/s)", "Speed");
  lv_panel_plot(p3, t, r->speed, n, NULL);
  lv_status st = lv_figure_save_png(fig, path, err);
  lv_figure_free(fig);
  free(buf);
  return st;
}
