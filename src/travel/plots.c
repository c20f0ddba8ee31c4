/* Travel figures: speed and rope lengths (thesis Fig 5.8), car and
 * counterweight accelerations (Figs 5.10-5.11), machine torque. Long series
 * are reduced to a min/max envelope per pixel-sized bucket so that peaks
 * survive and the PNG stays quick to draw. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/plot.h"
#include "liftvib/travel.h"

#define MAX_PLOT_POINTS 8000

/* Envelope of y(t): per bucket the min and the max in time order. */
static size_t envelope(const double *t, const double *y, size_t n, double *tx, double *yx) {
  if (n <= MAX_PLOT_POINTS) {
    memcpy(tx, t, n * sizeof *t);
    memcpy(yx, y, n * sizeof *y);
    return n;
  }
  const size_t buckets = MAX_PLOT_POINTS / 2;
  size_t m = 0;
  for (size_t b = 0; b < buckets; b++) {
    size_t i0 = b * n / buckets, i1 = (b + 1) * n / buckets;
    size_t imin = i0, imax = i0;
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

static lv_status add_line(lv_panel *p, const lv_travel_result *r, const double *y, double *tx,
                          double *yx, lv_color color, lv_linestyle ls, const char *label) {
  size_t m = envelope(r->t, y, r->n, tx, yx);
  lv_line_style s = {0};
  s.color = color;
  s.line = ls;
  s.width = 1.5;
  s.label = label;
  return lv_panel_line(p, tx, yx, m, &s);
}

static void stages(lv_panel *p, const lv_travel_result *r) {
  const lv_travel_summary *s = &r->summary;
  if (s->t_cruise1 > s->t_cruise0)
    lv_panel_band(p, s->t_cruise0, s->t_cruise1, LV_COLOR_GREY, "constant speed");
}

static lv_status save(lv_figure *fig, const char *prefix, const char *what, lv_error *err) {
  char path[4096];
  lv_status st = lv_plot_prefix_path(prefix, what, path, sizeof path, err);
  return st == LV_OK ? lv_figure_save(fig, path, err) : st;
}

/* One series per panel, two panels stacked: PREFIX-WHAT.png. */
typedef struct {
  const char *ylabel, *title;
  const double *y;
  lv_color color;
} panel_spec;

static lv_status two_panels(const lv_travel_result *r, const char *title, const panel_spec sp[2],
                            const char *prefix, const char *what, double *tx, double *yx,
                            lv_error *err) {
  lv_figure *fig = lv_figure_create(2, 1, 1200, 900, err);
  if (!fig) return err ? err->status : LV_ERR_NOMEM;
  lv_figure_set_title(fig, title);
  for (int k = 0; k < 2; k++) {
    lv_panel *p = lv_figure_panel(fig, k);
    stages(p, r);
    lv_panel_set_labels(p, "time (s)", sp[k].ylabel, sp[k].title);
    add_line(p, r, sp[k].y, tx, yx, sp[k].color, LV_LINE_SOLID, NULL);
  }
  lv_status st = save(fig, prefix, what, err);
  lv_figure_free(fig);
  return st;
}

/* The vibration: the acceleration minus what the reference profile asks for (car: a_ref;
 * counterweight: -a_ref, it moves opposite at the same speed in every reeving), so that a
 * 0.05 m/s² vibration is not drawn under the 0.8 m/s² of the profile. */
lv_status lv_travel_vibration(const lv_travel_result *r, int counterweight, double *out) {
  if (!r || !r->a_ref || !(counterweight ? r->a_cw : r->a_car)) return LV_ERR_INPUT;
  for (size_t i = 0; i < r->n; i++)
    out[i] = counterweight ? r->a_cw[i] + r->a_ref[i] : r->a_car[i] - r->a_ref[i];
  return LV_OK;
}

lv_status lv_travel_plot(const lv_travel_result *r, const char *prefix, lv_error *err) {
  return lv_travel_plot_named(r, NULL, prefix, err);
}

/* Accelerations: raw (left) and with the travel profile removed (right). */
static lv_status accel_figure(const lv_travel_result *r, const char *title, const char *prefix,
                              double *tx, double *yx, lv_error *err) {
  double *vib = malloc(r->n * sizeof *vib);
  lv_figure *fig = vib ? lv_figure_create(2, 2, 1500, 900, err) : NULL;
  if (!fig) {
    free(vib);
    return vib ? (err ? err->status : LV_ERR_NOMEM)
               : lv_error_set(err, LV_ERR_NOMEM, "travel plot: out of memory");
  }
  lv_figure_set_title(fig, title);
  static const char *const who[2] = {"counterweight", "car"};
  const double *raw[2] = {r->a_cw, r->a_car};
  const lv_color col[2] = {LV_COLOR_GREEN, LV_COLOR_BLUE};
  for (int k = 0; k < 2; k++) {
    char t1[96], t2[96];
    snprintf(t1, sizeof t1, "%c) %s acceleration", k ? 'c' : 'a', who[k]);
    snprintf(t2, sizeof t2, "%c) %s vibration (travel profile removed)", k ? 'd' : 'b', who[k]);
    lv_panel *p = lv_figure_panel(fig, 2 * k);
    stages(p, r);
    lv_panel_set_labels(p, "time (s)", "acceleration (m/s²)", t1);
    add_line(p, r, raw[k], tx, yx, col[k], LV_LINE_SOLID, NULL);
    p = lv_figure_panel(fig, 2 * k + 1);
    stages(p, r);
    lv_panel_set_labels(p, "time (s)",
                        k ? "a_car − a_ref (m/s²)" : "a_cw + a_ref (m/s²)", t2);
    if (lv_travel_vibration(r, k == 0, vib) == LV_OK)
      add_line(p, r, vib, tx, yx, col[k], LV_LINE_SOLID, NULL);
  }
  free(vib);
  lv_status st = save(fig, prefix, "accel", err);
  lv_figure_free(fig);
  return st;
}

lv_status lv_travel_plot_named(const lv_travel_result *r, const char *name, const char *prefix,
                               lv_error *err) {
  if (!r || !r->t || !prefix) return lv_error_set(err, LV_ERR_INPUT, "travel plot: no data");
  double *tx = malloc(2 * (r->n > MAX_PLOT_POINTS ? MAX_PLOT_POINTS : r->n) * sizeof *tx);
  if (!tx) return lv_error_set(err, LV_ERR_NOMEM, "travel plot: out of memory");
  double *yx = tx + (r->n > MAX_PLOT_POINTS ? MAX_PLOT_POINTS : r->n);
  lv_status st = LV_OK;
  char title[512];
  const char *sep = name && name[0] ? ": " : "";
  if (!name) name = "";
  if (r->model == LV_TRAVEL_MODEL_DPM)
    snprintf(title, sizeof title, "%s%stravel simulation, DPM n = %d elastic modes", name, sep, r->modes);
  else
    snprintf(title, sizeof title, "%s%stravel simulation, LPM N = %d", name, sep, r->masses);
  if (!sep[0]) title[0] = 'T';

  /* speed and rope lengths */
  lv_figure *fig = lv_figure_create(2, 1, 1200, 900, err);
  if (!fig) {
    free(tx);
    return err ? err->status : LV_ERR_NOMEM;
  }
  lv_figure_set_title(fig, title);
  lv_panel *p = lv_figure_panel(fig, 0);
  stages(p, r);
  lv_panel_set_labels(p, "time (s)", "car speed (m/s)", "a) reference and actual speed");
  add_line(p, r, r->v_ref, tx, yx, LV_COLOR_BLACK, LV_LINE_DASHED, "reference");
  add_line(p, r, r->v_car, tx, yx, LV_COLOR_BLUE, LV_LINE_SOLID, "car");
  p = lv_figure_panel(fig, 1);
  stages(p, r);
  lv_panel_set_labels(p, "time (s)", "rope length (m)", "b) rope lengths");
  add_line(p, r, r->car_rope, tx, yx, LV_COLOR_BLUE, LV_LINE_SOLID, "car side");
  add_line(p, r, r->counterweight_rope, tx, yx, LV_COLOR_ORANGE, LV_LINE_SOLID,
           "counterweight side");
  st = save(fig, prefix, "speed", err);
  lv_figure_free(fig);

  /* accelerations (thesis Figs 5.10-5.11), torque */
  const panel_spec torque[2] = {
      {"torque (N m)", "a) machine air-gap torque", r->torque, LV_COLOR_RED},
      {"torque (N m)", "b) ripple part", r->torque_ripple, LV_COLOR_PURPLE}};
  if (st == LV_OK) st = accel_figure(r, title, prefix, tx, yx, err);
  if (st == LV_OK) st = two_panels(r, title, torque, prefix, "torque", tx, yx, err);
  free(tx);
  return st;
}
