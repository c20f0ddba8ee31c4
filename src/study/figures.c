/* Figures of a study's results (docs/study.md): a metric against one variable
 * (one line per combination of the other variables), a heat map over two
 * variables and the histogram of a metric. Drawn after the cases, on the
 * calling thread (PLplot is not thread-safe). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/plot.h"
#include "study/study_internal.h"

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Distinct sorted finite values of column key over the rows. */
static size_t distinct(const lv_study_flat *rows, size_t n, const char *key, double *out) {
  size_t m = 0;
  for (size_t r = 0; r < n; r++) {
    double v = st_row_value(&rows[r], key);
    if (isfinite(v)) out[m++] = v;
  }
  qsort(out, m, sizeof *out, cmp_double);
  size_t k = 0;
  for (size_t i = 0; i < m; i++)
    if (k == 0 || out[i] != out[k - 1]) out[k++] = out[i];
  return k;
}

static size_t index_of(const double *v, size_t n, double x) {
  for (size_t i = 0; i < n; i++)
    if (v[i] == x) return i;
  return n;
}

static bool is_var(const lv_study *s, const char *key) {
  for (size_t v = 0; v < s->n_vars; v++)
    if (strcmp(s->vars[v].key, key) == 0) return true;
  return false;
}

/* The unit of a results.csv column (docs/file-formats.md, "Study results"), for the axis
 * labels and legends: the installation keys by their last part, the metrics by their kind.
 * "" when unknown; "-" for a relative (dimensionless) value. */
static const char *key_unit(const char *key) {
  static const struct {
    const char *suffix, *unit;
  } KEYS[] = {{".mass", "kg"}, {"axial_stiffness", "N"}, {"linear_density", "kg/m"},
              {".radius", "m"}, {".inertia", "kg m^2"}, {"car_rope", "m"}, {".length", "m"},
              {"travel.speed", "m/s"}, {"travel.acceleration", "m/s^2"}, {"travel.jerk", "m/s^3"},
              {"_guides", "kg/s"}, {"damping.sheave", "kg/s"}, {"modal_ratio", "-"},
              {"separation", "-"}, {"separation_cruise", "-"}, {"margin", "-"}, {"_hz", "Hz"},
              {"vibration_a95_pk_pk", "m/s^2"}, {"vibration_max_pk_pk", "m/s^2"},
              {"jerk_max", "m/s^3"}, {"_rms", "m/s^2"}, {"_max", "m/s^2"}, {".time", "s"},
              {"car_speed", "m/s"}};
  size_t n = strlen(key);
  if (strncmp(key, "modes.", 6) == 0) return "Hz"; /* modes.<car_rope>.f<i> */
  for (size_t k = 0; k < sizeof KEYS / sizeof KEYS[0]; k++) {
    size_t m = strlen(KEYS[k].suffix);
    if (n >= m && strcmp(key + n - m, KEYS[k].suffix) == 0) {
      /* accelerations only: a _max or _rms of a torque or a speed has its own unit */
      if ((strcmp(KEYS[k].suffix, "_rms") == 0 || strcmp(KEYS[k].suffix, "_max") == 0) &&
          !strstr(key, "acceleration"))
        return "";
      return KEYS[k].unit;
    }
  }
  return "";
}

/* "key (unit)" into buf. */
static void key_label(const char *key, char *buf, size_t cap) {
  const char *u = key_unit(key);
  if (u[0]) snprintf(buf, cap, "%s (%s)", key, u);
  else snprintf(buf, cap, "%s", key);
}

static lv_status line_figure(const lv_study *s, const lv_study_figure *g, const lv_study_flat *rows,
                             size_t n, lv_panel *p) {
  double *x = malloc((n + 1) * sizeof *x), *y = malloc((n + 1) * sizeof *y);
  bool *used = calloc(n + 1, sizeof *used);
  lv_status st = LV_OK;
  if (!x || !y || !used) {
    st = LV_ERR_NOMEM;
    goto done;
  }
  bool grid = s->design == LV_STUDY_GRID;
  size_t groups = 0;
  /* rows with the same values of the other variables form one line */
  for (size_t r0 = 0; r0 < n; r0++) {
    if (used[r0]) continue;
    size_t m = 0;
    char label[256] = "";
    size_t ln = 0;
    for (size_t r = r0; r < n; r++) {
      bool same = true;
      for (size_t v = 0; v < s->n_vars && grid; v++) {
        if (strcmp(s->vars[v].key, g->x) == 0) continue;
        if (st_row_value(&rows[r], s->vars[v].key) != st_row_value(&rows[r0], s->vars[v].key))
          same = false;
      }
      if (!same || used[r]) continue;
      used[r] = true;
      double xv = st_row_value(&rows[r], g->x), yv = st_row_value(&rows[r], g->y);
      if (isfinite(xv) && isfinite(yv)) {
        /* keep x ascending: insertion into the sorted prefix */
        size_t k = m++;
        while (k > 0 && x[k - 1] > xv) {
          x[k] = x[k - 1];
          y[k] = y[k - 1];
          k--;
        }
        x[k] = xv;
        y[k] = yv;
      }
    }
    for (size_t v = 0; v < s->n_vars && grid && ln < sizeof label; v++)
      if (strcmp(s->vars[v].key, g->x) != 0)
        ln += (size_t)snprintf(label + ln, sizeof label - ln, "%s%s = %g%s%s", ln ? ", " : "",
                               s->vars[v].key, st_row_value(&rows[r0], s->vars[v].key),
                               strcmp(key_unit(s->vars[v].key), "-") && key_unit(s->vars[v].key)[0] ? " " : "",
                               strcmp(key_unit(s->vars[v].key), "-") ? key_unit(s->vars[v].key) : "");
    if (m == 0) continue;
    lv_line_style style = {.color = LV_PALETTE(groups), .marker = LV_MARKER_CIRCLE,
                           .line = grid ? LV_LINE_SOLID : LV_LINE_NONE,
                           .marker_size = grid ? 1.0 : 0.6,
                           .label = groups < 10 && label[0] ? label : NULL};
    lv_panel_line(p, x, y, m, &style);
    groups++;
  }
  if (groups == 0) st = LV_ERR_INPUT;
done:
  free(x), free(y), free(used);
  return st;
}

static bool even(const double *v, size_t n) {
  for (size_t i = 2; i < n; i++)
    if (fabs((v[i] - v[i - 1]) - (v[1] - v[0])) > 1e-9 * fabs(v[n - 1] - v[0])) return false;
  return n >= 2;
}

static lv_status map_figure(const lv_study *s, const lv_study_figure *g, const lv_study_flat *rows,
                            size_t n, lv_panel *p, char *xl, char *yl, size_t cap) {
  double *xs = malloc((n + 1) * sizeof *xs), *ys = malloc((n + 1) * sizeof *ys);
  double *z = NULL, *xi = NULL, *yi = NULL;
  lv_status st = LV_OK;
  if (!xs || !ys) {
    st = LV_ERR_NOMEM;
    goto done;
  }
  size_t nx = distinct(rows, n, g->x, xs), ny = distinct(rows, n, g->y, ys);
  if (nx < 2 || ny < 2) {
    st = LV_ERR_INPUT;
    goto done;
  }
  z = malloc(nx * ny * sizeof *z);
  xi = malloc(nx * sizeof *xi);
  yi = malloc(ny * sizeof *yi);
  if (!z || !xi || !yi) {
    st = LV_ERR_NOMEM;
    goto done;
  }
  bool smallest = s->worst_smallest && strcmp(g->z, s->worst_metric) == 0;
  for (size_t i = 0; i < nx * ny; i++) z[i] = NAN;
  for (size_t r = 0; r < n; r++) {
    size_t ix = index_of(xs, nx, st_row_value(&rows[r], g->x));
    size_t iy = index_of(ys, ny, st_row_value(&rows[r], g->y));
    double v = st_row_value(&rows[r], g->z);
    if (ix == nx || iy == ny || !isfinite(v)) continue;
    double *cell = &z[ix * ny + iy]; /* the worst value where other variables vary too */
    if (isnan(*cell) || (smallest ? v < *cell : v > *cell)) *cell = v;
  }
  /* cells are evenly spaced in the plot; uneven values are drawn by index */
  bool ex = even(xs, nx), ey = even(ys, ny);
  for (size_t i = 0; i < nx; i++) xi[i] = ex ? xs[i] : (double)i;
  for (size_t i = 0; i < ny; i++) yi[i] = ey ? ys[i] : (double)i;
  if (!ex) snprintf(xl, cap, "%s (cell index: %g .. %g, uneven)", g->x, xs[0], xs[nx - 1]);
  if (!ey) snprintf(yl, cap, "%s (cell index: %g .. %g, uneven)", g->y, ys[0], ys[ny - 1]);
  char zl[256];
  key_label(g->z, zl, sizeof zl);
  lv_panel_heatmap(p, xi, nx, yi, ny, z, NAN, NAN, zl);
  for (size_t ix = 0; ix < nx && nx * ny <= 400; ix++) /* values written in small maps */
    for (size_t iy = 0; iy < ny; iy++) {
      char t[32];
      if (isnan(z[ix * ny + iy])) continue;
      snprintf(t, sizeof t, "%.3g", z[ix * ny + iy]);
      lv_panel_text(p, xi[ix], yi[iy], 0.5, t);
    }
done:
  free(xs), free(ys), free(z), free(xi), free(yi);
  return st;
}

static lv_status histogram(const lv_study_figure *g, const lv_study_flat *rows, size_t n,
                           lv_panel *p, char *note, size_t cap) {
  double *v = malloc((n + 1) * sizeof *v);
  if (!v) return LV_ERR_NOMEM;
  size_t m = 0;
  for (size_t r = 0; r < n; r++) {
    double x = st_row_value(&rows[r], g->z);
    if (isfinite(x)) v[m++] = x;
  }
  if (m < 2) {
    free(v);
    return LV_ERR_INPUT;
  }
  qsort(v, m, sizeof *v, cmp_double);
  size_t bins = (size_t)ceil(sqrt((double)m));
  bins = bins < 5 ? 5 : bins > 50 ? 50 : bins;
  double lo = v[0], hi = v[m - 1], w = hi > lo ? (hi - lo) / (double)bins : 1.0;
  double *cnt = calloc(bins, sizeof *cnt), *sx = malloc((2 * bins + 2) * sizeof *sx),
         *sy = malloc((2 * bins + 2) * sizeof *sy);
  if (!cnt || !sx || !sy) {
    free(v), free(cnt), free(sx), free(sy);
    return LV_ERR_NOMEM;
  }
  double mean = 0.0;
  for (size_t i = 0; i < m; i++) {
    size_t b = (size_t)((v[i] - lo) / w);
    cnt[b < bins ? b : bins - 1] += 1.0;
    mean += v[i] / (double)m;
  }
  size_t k = 0; /* the outline of the bars */
  sx[k] = lo, sy[k++] = 0.0;
  for (size_t b = 0; b < bins; b++) {
    sx[k] = lo + w * (double)b, sy[k++] = cnt[b];
    sx[k] = lo + w * (double)(b + 1), sy[k++] = cnt[b];
  }
  sx[k] = lo + w * (double)bins, sy[k++] = 0.0;
  lv_line_style bars = {.color = LV_COLOR_BLUE, .label = "cases"};
  lv_panel_line(p, sx, sy, k, &bars);
  double p5 = v[(size_t)floor(0.05 * (double)(m - 1))], p95 = v[(size_t)ceil(0.95 * (double)(m - 1))];
  lv_line_style ms = {.color = LV_COLOR_RED, .line = LV_LINE_DASHED, .label = "mean"};
  lv_line_style ps = {.color = LV_COLOR_GREY, .line = LV_LINE_DOTTED, .label = "5 % and 95 %"};
  lv_panel_vline(p, mean, &ms);
  lv_panel_vline(p, p5, &ps);
  ps.label = NULL;
  lv_panel_vline(p, p95, &ps);
  lv_panel_set_ylim(p, 0.0, NAN);
  snprintf(note, cap, "%zu cases: mean %.4g, 5 %% %.4g, 95 %% %.4g", m, mean, p5, p95);
  free(v), free(cnt), free(sx), free(sy);
  return LV_OK;
}

lv_status st_figures(const lv_study *s, const char *out_dir, const lv_study_flat *rows,
                     lv_error *err) {
  size_t n = s->n_cases;
  const char *title = s->name[0] ? s->name : s->file;
  for (size_t f = 0; f < s->n_figures; f++) {
    const lv_study_figure *g = &s->figures[f];
    if ((g->kind != LV_STUDY_FIG_HISTOGRAM && !is_var(s, g->x)) ||
        (g->kind == LV_STUDY_FIG_MAP && !is_var(s, g->y)))
      return lv_error_set(err, LV_ERR_INPUT, "%s: figure %zu: x%s must be varied keys", s->file,
                          f + 1, g->kind == LV_STUDY_FIG_MAP ? " and y" : "");
    lv_figure *fig = lv_figure_create(1, 1, 0, 0, err);
    if (!fig) return err ? err->status : LV_ERR_NOMEM;
    lv_figure_set_title(fig, title);
    lv_panel *p = lv_figure_panel(fig, 0);
    char xl[256], yl[256], note[256] = "", sub[400];
    key_label(g->kind == LV_STUDY_FIG_HISTOGRAM ? g->z : g->x, xl, sizeof xl);
    if (g->kind == LV_STUDY_FIG_HISTOGRAM) snprintf(yl, sizeof yl, "cases");
    else key_label(g->y, yl, sizeof yl);
    lv_status st;
    if (g->kind == LV_STUDY_FIG_LINE) {
      st = line_figure(s, g, rows, n, p);
      snprintf(sub, sizeof sub, "%s against %s", g->y, g->x);
    } else if (g->kind == LV_STUDY_FIG_MAP) {
      st = map_figure(s, g, rows, n, p, xl, yl, sizeof xl);
      snprintf(sub, sizeof sub, "%s over %s and %s", g->z, g->x, g->y);
    } else {
      st = histogram(g, rows, n, p, note, sizeof note);
      snprintf(sub, sizeof sub, "distribution of %s", g->z);
    }
    if (st != LV_OK) {
      lv_figure_free(fig);
      if (st == LV_ERR_NOMEM) return lv_error_set(err, st, "out of memory");
      return lv_error_set(err, LV_ERR_INPUT,
                          "%s: figure %zu (%s): too few finite values of its columns in the "
                          "results (columns are results.csv names)",
                          s->file, f + 1, g->file);
    }
    if (note[0]) lv_panel_note(p, 0.3, 0.95, 0.0, note); /* beside the tallest bars, left of the legend */
    lv_panel_set_labels(p, xl, yl, sub);
    char path[4400];
    snprintf(path, sizeof path, "%s/%s", out_dir, g->file);
    st = lv_figure_save_png(fig, path, err);
    lv_figure_free(fig);
    if (st != LV_OK) return st;
  }
  return LV_OK;
}
