/* Building figures: the public lv_figure_* / lv_panel_* calls record copies of the data in
 * the figure (plot_internal.h); nothing touches PLplot until lv_figure_save_png. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/plot_internal.h"
#include "liftvib/io.h"

lv_status lv_plot_record_error(lv_figure *fig, lv_status st, const char *fmt, ...) {
  if (!fig || fig->status != LV_OK) return st;
  fig->status = st;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(fig->message, sizeof fig->message, fmt, ap);
  va_end(ap);
  return st;
}

static char *dup_str(const char *s) {
  if (!s) return NULL;
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

/* Replaces *dst by a copy of src (NULL src: keep). */
static lv_status set_str(lv_figure *fig, char **dst, const char *src) {
  if (!src) return LV_OK;
  char *d = dup_str(src);
  if (!d) return lv_plot_record_error(fig, LV_ERR_NOMEM, "plot: out of memory");
  free(*dst);
  *dst = d;
  return LV_OK;
}

lv_figure *lv_figure_create(int rows, int cols, int width_px, int height_px, lv_error *err) {
  if (rows < 1 || cols < 1 || rows * cols > LV_FIGURE_MAX_PANELS) {
    lv_error_set(err, LV_ERR_INPUT, "plot: %d x %d panels (1 to %d panels allowed)", rows, cols,
                 LV_FIGURE_MAX_PANELS);
    return NULL;
  }
  if (width_px <= 0) width_px = LV_FIGURE_DEFAULT_WIDTH;
  if (height_px <= 0) height_px = LV_FIGURE_DEFAULT_HEIGHT;
  if (width_px < 200 || height_px < 150 || width_px > 10000 || height_px > 10000) {
    lv_error_set(err, LV_ERR_INPUT, "plot: size %d x %d px (200..10000 x 150..10000 allowed)",
                 width_px, height_px);
    return NULL;
  }
  lv_figure *fig = calloc(1, sizeof *fig);
  if (!fig) {
    lv_error_set(err, LV_ERR_NOMEM, "plot: out of memory");
    return NULL;
  }
  fig->rows = rows;
  fig->cols = cols;
  fig->width = width_px;
  fig->height = height_px;
  fig->font_scale = 1.0;
  for (int i = 0; i < rows * cols; i++) {
    lv_panel *p = &fig->panels[i];
    p->fig = fig;
    p->xmin = p->xmax = p->ymin = p->ymax = (double)NAN;
    p->zmin = p->zmax = (double)NAN;
    p->grid = 1;
  }
  return fig;
}

static void free_panel(lv_panel *p) {
  free(p->xlabel);
  free(p->ylabel);
  free(p->title);
  for (size_t i = 0; i < p->n_items; i++) {
    free(p->items[i].label);
    free(p->items[i].text);
    free(p->items[i].x);
    free(p->items[i].y);
  }
  free(p->items);
  free(p->hx);
  free(p->hy);
  free(p->hz);
  free(p->cblabel);
}

void lv_figure_free(lv_figure *fig) {
  if (!fig) return;
  for (int i = 0; i < fig->rows * fig->cols; i++) free_panel(&fig->panels[i]);
  free(fig->title);
  free(fig);
}

lv_status lv_figure_set_title(lv_figure *fig, const char *title) {
  if (!fig) return LV_ERR_INPUT;
  return set_str(fig, &fig->title, title);
}

lv_status lv_figure_set_font_scale(lv_figure *fig, double scale) {
  if (!fig) return LV_ERR_INPUT;
  if (!(scale >= 0.3 && scale <= 5.0))
    return lv_plot_record_error(fig, LV_ERR_INPUT, "plot: font scale %g outside 0.3..5", scale);
  fig->font_scale = scale;
  return LV_OK;
}

lv_panel *lv_figure_panel(lv_figure *fig, int index) {
  if (!fig) return NULL;
  if (index < 0 || index >= fig->rows * fig->cols) {
    lv_plot_record_error(fig, LV_ERR_INPUT, "plot: panel %d does not exist (figure has %d)",
                         index, fig->rows * fig->cols);
    return NULL;
  }
  return &fig->panels[index];
}

lv_status lv_panel_set_labels(lv_panel *p, const char *xlabel, const char *ylabel,
                              const char *title) {
  if (!p) return LV_ERR_INPUT;
  lv_status st = set_str(p->fig, &p->xlabel, xlabel);
  if (st == LV_OK) st = set_str(p->fig, &p->ylabel, ylabel);
  if (st == LV_OK) st = set_str(p->fig, &p->title, title);
  return st;
}

static lv_status check_lim(lv_panel *p, double lo, double hi, const char *axis) {
  if (isinf(lo) || isinf(hi) || (!isnan(lo) && !isnan(hi) && !(lo < hi)))
    return lv_plot_record_error(p->fig, LV_ERR_INPUT, "plot: %s limits %g..%g are not a range",
                                axis, lo, hi);
  return LV_OK;
}

lv_status lv_panel_set_xlim(lv_panel *p, double xmin, double xmax) {
  if (!p) return LV_ERR_INPUT;
  lv_status st = check_lim(p, xmin, xmax, "x");
  if (st != LV_OK) return st;
  p->xmin = xmin;
  p->xmax = xmax;
  return LV_OK;
}

lv_status lv_panel_set_ylim(lv_panel *p, double ymin, double ymax) {
  if (!p) return LV_ERR_INPUT;
  lv_status st = check_lim(p, ymin, ymax, "y");
  if (st != LV_OK) return st;
  p->ymin = ymin;
  p->ymax = ymax;
  return LV_OK;
}

lv_status lv_panel_set_logy(lv_panel *p, int on) {
  if (!p) return LV_ERR_INPUT;
  p->logy = on != 0;
  return LV_OK;
}

lv_status lv_panel_set_grid(lv_panel *p, int on) {
  if (!p) return LV_ERR_INPUT;
  p->grid = on != 0;
  return LV_OK;
}

lv_status lv_panel_set_legend(lv_panel *p, lv_legend_pos pos) {
  if (!p) return LV_ERR_INPUT;
  if ((int)pos < LV_LEGEND_AUTO || pos > LV_LEGEND_ABOVE)
    return lv_plot_record_error(p->fig, LV_ERR_INPUT, "plot: unknown legend position %d",
                                (int)pos);
  p->legend = pos;
  return LV_OK;
}

lv_status lv_panel_set_colormap(lv_panel *p, lv_colormap cmap) {
  if (!p) return LV_ERR_INPUT;
  if ((int)cmap < LV_CMAP_VIRIDIS || cmap > LV_CMAP_GREY)
    return lv_plot_record_error(p->fig, LV_ERR_INPUT, "plot: unknown colour map %d", (int)cmap);
  p->cmap = cmap;
  return LV_OK;
}

/* A new item with the style resolved (label copied, AUTO colour assigned when auto_color). */
static plot_item *add_item(lv_panel *p, plot_item_kind kind, const lv_line_style *style,
                           const lv_line_style *defaults, int auto_color) {
  if (p->n_items == p->cap_items) {
    size_t cap = p->cap_items ? 2 * p->cap_items : 8;
    plot_item *ni = realloc(p->items, cap * sizeof *ni);
    if (!ni) {
      lv_plot_record_error(p->fig, LV_ERR_NOMEM, "plot: out of memory");
      return NULL;
    }
    p->items = ni;
    p->cap_items = cap;
  }
  plot_item *it = &p->items[p->n_items];
  memset(it, 0, sizeof *it);
  it->kind = kind;
  it->style = style ? *style : *defaults;
  if ((int)it->style.color < 0 || it->style.color >= LV_COLOR_COUNT_) {
    lv_plot_record_error(p->fig, LV_ERR_INPUT, "plot: unknown colour %d", (int)it->style.color);
    return NULL;
  }
  if (it->style.color == LV_COLOR_AUTO && auto_color)
    it->style.color = LV_PALETTE(p->next_color++);
  else if (it->style.color == LV_COLOR_AUTO)
    it->style.color = defaults->color;
  if (!(it->style.width > 0)) it->style.width = defaults->width > 0 ? defaults->width : 2.0;
  if (!(it->style.marker_size > 0)) it->style.marker_size = 1.0;
  it->style.label = NULL;
  if (style && style->label && style->label[0]) {
    it->label = dup_str(style->label);
    if (!it->label) {
      lv_plot_record_error(p->fig, LV_ERR_NOMEM, "plot: out of memory");
      return NULL;
    }
    it->style.label = it->label;
  }
  p->n_items++;
  return it;
}

/* Drops the last item after a failure while filling it. */
static void drop_last(lv_panel *p) {
  plot_item *it = &p->items[--p->n_items];
  free(it->label);
  free(it->text);
  free(it->x);
  free(it->y);
}

static const lv_line_style k_default_line = {LV_COLOR_AUTO, LV_LINE_SOLID, 2.0, LV_MARKER_NONE,
                                             1.0, NULL};

lv_status lv_panel_line(lv_panel *p, const double *x, const double *y, size_t n,
                        const lv_line_style *style) {
  if (!p) return LV_ERR_INPUT;
  if (n == 0 || !x || !y)
    return lv_plot_record_error(p->fig, LV_ERR_INPUT, "plot: line '%s' has no points",
                                style && style->label ? style->label : "");
  plot_item *it = add_item(p, PLOT_LINE, style, &k_default_line, 1);
  if (!it) return p->fig->status;
  it->x = malloc(n * sizeof(double));
  it->y = malloc(n * sizeof(double));
  if (!it->x || !it->y) {
    drop_last(p);
    return lv_plot_record_error(p->fig, LV_ERR_NOMEM, "plot: out of memory (%zu points)", n);
  }
  memcpy(it->x, x, n * sizeof(double));
  memcpy(it->y, y, n * sizeof(double));
  it->n = n;
  return LV_OK;
}

lv_status lv_panel_plot(lv_panel *p, const double *x, const double *y, size_t n,
                        const char *label) {
  lv_line_style st = k_default_line;
  st.label = label;
  return lv_panel_line(p, x, y, n, &st);
}

lv_status lv_panel_band(lv_panel *p, double x0, double x1, lv_color color, const char *label) {
  if (!p) return LV_ERR_INPUT;
  if (!isfinite(x0) || !isfinite(x1))
    return lv_plot_record_error(p->fig, LV_ERR_INPUT, "plot: band %g..%g is not finite", x0, x1);
  if ((int)color < 0 || color >= LV_COLOR_COUNT_)
    return lv_plot_record_error(p->fig, LV_ERR_INPUT, "plot: unknown colour %d", (int)color);
  lv_line_style st = k_default_line;
  st.color = LV_COLOR_GREY;
  plot_item *it = add_item(p, PLOT_BAND, &st, &k_default_line, 0);
  if (!it) return p->fig->status;
  it->a = x0 < x1 ? x0 : x1;
  it->b = x0 < x1 ? x1 : x0;
  it->color = color;
  if (label && label[0] && !(it->text = dup_str(label))) {
    drop_last(p);
    return lv_plot_record_error(p->fig, LV_ERR_NOMEM, "plot: out of memory");
  }
  return LV_OK;
}

static const lv_line_style k_default_ref = {LV_COLOR_BLACK, LV_LINE_DASHED, 1.0, LV_MARKER_NONE,
                                            1.0, NULL};

static lv_status ref_line(lv_panel *p, plot_item_kind kind, double v, const lv_line_style *st) {
  if (!p) return LV_ERR_INPUT;
  if (!isfinite(v))
    return lv_plot_record_error(p->fig, LV_ERR_INPUT, "plot: reference line at %g", v);
  plot_item *it = add_item(p, kind, st, &k_default_ref, 0);
  if (!it) return p->fig->status;
  it->a = v;
  return LV_OK;
}

lv_status lv_panel_vline(lv_panel *p, double x, const lv_line_style *style) {
  return ref_line(p, PLOT_VLINE, x, style);
}

lv_status lv_panel_hline(lv_panel *p, double y, const lv_line_style *style) {
  return ref_line(p, PLOT_HLINE, y, style);
}

static const lv_line_style k_default_point = {LV_COLOR_RED, LV_LINE_NONE, 2.0, LV_MARKER_CIRCLE,
                                              1.0, NULL};

lv_status lv_panel_point(lv_panel *p, double x, double y, const lv_line_style *style) {
  if (!p) return LV_ERR_INPUT;
  if (!isfinite(x) || !isfinite(y))
    return lv_plot_record_error(p->fig, LV_ERR_INPUT, "plot: point (%g, %g)", x, y);
  plot_item *it = add_item(p, PLOT_POINT, style, &k_default_point, 0);
  if (!it) return p->fig->status;
  if (it->style.marker == LV_MARKER_NONE) it->style.marker = LV_MARKER_CIRCLE;
  it->a = x;
  it->b = y;
  return LV_OK;
}

static lv_status add_text(lv_panel *p, plot_item_kind kind, double x, double y, double just,
                          const char *text) {
  if (!p) return LV_ERR_INPUT;
  if (!text || !isfinite(x) || !isfinite(y))
    return lv_plot_record_error(p->fig, LV_ERR_INPUT, "plot: text at (%g, %g)", x, y);
  lv_line_style st = k_default_line;
  st.color = LV_COLOR_BLACK;
  plot_item *it = add_item(p, kind, &st, &k_default_line, 0);
  if (!it) return p->fig->status;
  it->a = x;
  it->b = y;
  it->just = just < 0 ? 0 : (just > 1 ? 1 : just);
  if (!(it->text = dup_str(text))) {
    drop_last(p);
    return lv_plot_record_error(p->fig, LV_ERR_NOMEM, "plot: out of memory");
  }
  return LV_OK;
}

lv_status lv_panel_text(lv_panel *p, double x, double y, double just, const char *text) {
  return add_text(p, PLOT_TEXT, x, y, just, text);
}

lv_status lv_panel_note(lv_panel *p, double fx, double fy, double just, const char *text) {
  return add_text(p, PLOT_NOTE, fx, fy, just, text);
}

lv_status lv_panel_heatmap(lv_panel *p, const double *x, size_t nx, const double *y, size_t ny,
                           const double *z, double zmin, double zmax,
                           const char *colorbar_label) {
  if (!p) return LV_ERR_INPUT;
  lv_figure *fig = p->fig;
  if (p->has_heatmap)
    return lv_plot_record_error(fig, LV_ERR_INPUT, "plot: a panel holds one heat map");
  if (!x || !y || !z || nx < 2 || ny < 2)
    return lv_plot_record_error(fig, LV_ERR_INPUT, "plot: heat map needs at least 2 x 2 cells");
  if (!(x[nx - 1] > x[0]) || !(y[ny - 1] > y[0]) || !isfinite(x[0]) || !isfinite(y[0]) ||
      !isfinite(x[nx - 1]) || !isfinite(y[ny - 1]))
    return lv_plot_record_error(fig, LV_ERR_INPUT,
                                "plot: heat map axes must be finite and increasing");
  if (isinf(zmin) || isinf(zmax) || (!isnan(zmin) && !isnan(zmax) && !(zmin < zmax)))
    return lv_plot_record_error(fig, LV_ERR_INPUT, "plot: heat map limits %g..%g", zmin, zmax);
  p->hx = malloc(nx * sizeof(double));
  p->hy = malloc(ny * sizeof(double));
  p->hz = malloc(nx * ny * sizeof(double));
  if (colorbar_label && !(p->cblabel = dup_str(colorbar_label))) {
    free(p->hz);
    p->hz = NULL;
  }
  if (!p->hx || !p->hy || !p->hz) {
    free(p->hx);
    free(p->hy);
    free(p->hz);
    free(p->cblabel);
    p->hx = p->hy = p->hz = NULL;
    p->cblabel = NULL;
    return lv_plot_record_error(fig, LV_ERR_NOMEM, "plot: out of memory (heat map %zu x %zu)",
                                nx, ny);
  }
  memcpy(p->hx, x, nx * sizeof(double));
  memcpy(p->hy, y, ny * sizeof(double));
  memcpy(p->hz, z, nx * ny * sizeof(double));
  p->hnx = nx;
  p->hny = ny;
  p->zmin = zmin;
  p->zmax = zmax;
  p->has_heatmap = 1;
  return LV_OK;
}

/* The first bytes each format starts with, to check that PLplot wrote the file. */
static int has_magic(const char *file, lv_plot_format f) {
  FILE *fp = fopen(file, "rb");
  unsigned char sig[8] = {0};
  size_t got = fp ? fread(sig, 1, sizeof sig, fp) : 0;
  if (fp) fclose(fp);
  static const unsigned char png_sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  switch (f) {
  case LV_PLOT_PNG: return got == 8 && memcmp(sig, png_sig, 8) == 0;
  case LV_PLOT_PDF: return got >= 5 && memcmp(sig, "%PDF-", 5) == 0;
  case LV_PLOT_SVG: return got >= 4 && (memcmp(sig, "<?xm", 4) == 0 || memcmp(sig, "<svg", 4) == 0);
  default: return 0;
  }
}

lv_status lv_figure_save_png(lv_figure *fig, const char *path, lv_error *err) {
  if (!fig || !path) return lv_error_set(err, LV_ERR_INPUT, "plot: no figure or no path");
  if (fig->status != LV_OK) return lv_error_set(err, fig->status, "%s", fig->message);
  lv_plot_format format = lv_plot_format_of(path);
  if (format == LV_PLOT_FORMAT_UNKNOWN) return lv_plot_check_path("plot", path, err);
  char tmp[4096];
  lv_status st = lv_tmp_path_for(path, tmp, sizeof tmp, err);
  if (st != LV_OK) return st;
  /* PLplot exits the process when it cannot open its file: make sure it can. */
  FILE *probe = fopen(tmp, "wb");
  if (!probe) {
    int e = errno;
    lv_file_abort_tmp(tmp);
    return lv_error_set(err, LV_ERR_IO, "cannot write %s: %s", path, strerror(e));
  }
  fclose(probe);
  st = lv_plot_render(fig, tmp, format, err);
  if (st != LV_OK) {
    lv_file_abort_tmp(tmp);
    return st;
  }
  /* Check that PLplot really wrote the format before putting it in place. */
  if (!has_magic(tmp, format)) {
    lv_file_abort_tmp(tmp);
    return lv_error_set(err, LV_ERR_IO, "cannot write %s: the plotting library wrote no %s",
                        path, lv_plot_format_ext(format) + 1);
  }
  return lv_file_commit_tmp(tmp, path, err);
}

lv_status lv_figure_save(lv_figure *fig, const char *path, lv_error *err) {
  return lv_figure_save_png(fig, path, err);
}
