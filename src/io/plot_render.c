/* Drawing a recorded figure with PLplot (devices "pngcairo", "svgcairo", "pdfcairo"): the only file that calls PLplot.
 *
 * Layout is computed in pixels (fonts have a fixed pixel height, so a figure stays legible at
 * any size) and converted to PLplot's normalised coordinates. Each save makes a private plot
 * stream (plmkstrm) and ends it with plend1, restoring the caller's current stream, so several
 * figures can be made one after another in one process. */
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/plot_internal.h"

/* Pixels per inch told to PLplot; only used to convert our pixel sizes to its millimetres. */
#define DPI 90.0
#define MM_PER_PX (25.4 / DPI)
#define BASE_FONT_PX 17.0
/* PLplot's plmtex displacement unit, measured on pngcairo output: 0.8 of the font size. */
#define DISP_EM 0.8

/* cmap0 layout. */
enum {
  C_BG = 0,
  C_BLACK = 1,
  C_PAL0 = 2,   /* 2..11: the ten palette colours */
  C_WHITE = 12,
  C_GRID = 13,
  C_LEGEND_BOX = 14,
  C_LEGEND_DARK = 15, /* legend background over heat maps: white and black lines both show */
  C_BAND0 = 16, /* 16..25: palette colours, translucent; 26: light grey */
  C_BAND_GREY = 26,
  C_COUNT = 32
};

static const int k_palette[10][3] = {
    {31, 119, 180}, {255, 127, 14}, {44, 160, 44},  {214, 39, 40},  {148, 103, 189},
    {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};

static int color_index(lv_color c) {
  if (c >= LV_COLOR_BLUE && c <= LV_COLOR_CYAN) return C_PAL0 + (int)c - 1;
  if (c == LV_COLOR_WHITE) return C_WHITE;
  return C_BLACK;
}

static int band_index(lv_color c) {
  if (c >= LV_COLOR_BLUE && c <= LV_COLOR_CYAN) return C_BAND0 + (int)c - 1;
  return C_BAND_GREY;
}

static void setup_colors(void) {
  plscmap0n(C_COUNT);
  plscol0(C_BG, 255, 255, 255);
  plscol0(C_BLACK, 0, 0, 0);
  for (int i = 0; i < 10; i++) {
    plscol0(C_PAL0 + i, k_palette[i][0], k_palette[i][1], k_palette[i][2]);
    plscol0a(C_BAND0 + i, k_palette[i][0], k_palette[i][1], k_palette[i][2], 0.16);
  }
  plscol0(C_WHITE, 255, 255, 255);
  plscol0(C_GRID, 215, 215, 215);
  plscol0(C_LEGEND_BOX, 150, 150, 150);
  plscol0(C_LEGEND_DARK, 170, 170, 170);
  plscol0a(C_BAND_GREY, 128, 128, 128, 0.16);
}

static void setup_colormap(lv_colormap cmap) {
  /* Viridis sampled at 9 points (the matplotlib colour map, CC0), linear in between. */
  static const double vpos[9] = {0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1};
  static const double vr[9] = {68, 72, 62, 49, 38, 31, 53, 110, 253};
  static const double vg[9] = {1, 40, 73, 104, 130, 158, 183, 206, 231};
  static const double vb[9] = {84, 120, 137, 142, 142, 137, 121, 88, 37};
  static const double jpos[6] = {0, 0.125, 0.375, 0.625, 0.875, 1};
  static const double jr[6] = {0, 0, 0, 1, 1, 0.5};
  static const double jg[6] = {0, 0, 1, 1, 0, 0};
  static const double jb[6] = {0.5, 1, 1, 0, 0, 0};
  static const double gpos[2] = {0, 1};
  static const double gv[2] = {1, 0};
  plscmap1n(256);
  if (cmap == LV_CMAP_JET) {
    plscmap1l(1, 6, jpos, jr, jg, jb, NULL);
  } else if (cmap == LV_CMAP_GREY) {
    plscmap1l(1, 2, gpos, gv, gv, gv, NULL);
  } else {
    double r[9], g[9], b[9];
    for (int i = 0; i < 9; i++) {
      r[i] = vr[i] / 255;
      g[i] = vg[i] / 255;
      b[i] = vb[i] / 255;
    }
    plscmap1l(1, 9, vpos, r, g, b, NULL);
  }
}

/* World limits of a panel, after automatic ranging; y in log10 units when logy. */
typedef struct {
  double x0, x1, y0, y1;
} limits;

static int y_ok(const lv_panel *p, double y) { return isfinite(y) && (!p->logy || y > 0); }
static double ty(const lv_panel *p, double y) { return p->logy ? log10(y) : y; }

/* Characters (not bytes) of UTF-8 text. */
static size_t utf8_len(const char *s, size_t bytes) {
  size_t n = 0;
  for (size_t i = 0; i < bytes && s[i]; i++) n += ((unsigned char)s[i] & 0xC0) != 0x80;
  return n;
}

/* Width of UTF-8 text in font sizes, from DejaVu Sans' advance widths grouped (digits 0.64,
 * narrow punctuation and i/l/t/r 0.3-0.4, m/w and = + × − about 0.9, capitals 0.7, the rest
 * 0.6); PLplot escapes ("#u", "#d") take no room. */
static double text_em(const char *s) {
  double w = 0;
  for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
    if (*c == '#' && (c[1] == 'u' || c[1] == 'd')) {
      c++;
      continue;
    }
    if ((*c & 0xC0) == 0x80) continue; /* continuation byte */
    if (*c >= 0x80) w += (c[0] == 0xC3 && c[1] == 0x97) || (c[0] == 0xE2 && c[1] == 0x88) ? 0.84 : 0.6;
    else if (*c >= '0' && *c <= '9') w += 0.64;
    else if (strchr(" .,:;il'!|j", *c)) w += 0.3;
    else if (strchr("tfr()[]-/", *c)) w += 0.4;
    else if (strchr("mwMW", *c)) w += 0.95;
    else if (strchr("=+<>~%", *c)) w += 0.84;
    else if (*c >= 'A' && *c <= 'Z') w += 0.7;
    else w += 0.6;
  }
  return w;
}

static void grow(double *lo, double *hi, double v) {
  if (!isfinite(v)) return;
  if (v < *lo) *lo = v;
  if (v > *hi) *hi = v;
}

static void auto_range(double *lo, double *hi, double dlo, double dhi, double margin,
                       double set_lo, double set_hi) {
  if (!(dlo <= dhi)) { /* no data */
    dlo = 0;
    dhi = 1;
  }
  if (dhi == dlo) {
    double d = dlo != 0 ? 0.1 * fabs(dlo) : 1.0;
    dlo -= d;
    dhi += d;
  }
  double span = dhi - dlo;
  *lo = isnan(set_lo) ? dlo - margin * span : set_lo;
  *hi = isnan(set_hi) ? dhi + margin * span : set_hi;
  if (!(*hi > *lo)) { /* one end set beyond the data */
    if (isnan(set_hi))
      *hi = *lo + span;
    else
      *lo = *hi - span;
  }
}

static limits panel_limits(const lv_panel *p) {
  double xlo = HUGE_VAL, xhi = -HUGE_VAL, ylo = HUGE_VAL, yhi = -HUGE_VAL;
  double bxlo = HUGE_VAL, bxhi = -HUGE_VAL; /* extents that take no margin */
  int have_data = 0;
  for (size_t k = 0; k < p->n_items; k++) {
    const plot_item *it = &p->items[k];
    switch (it->kind) {
    case PLOT_LINE:
      for (size_t i = 0; i < it->n; i++)
        if (isfinite(it->x[i]) && y_ok(p, it->y[i])) {
          grow(&xlo, &xhi, it->x[i]);
          grow(&ylo, &yhi, ty(p, it->y[i]));
          have_data = 1;
        }
      break;
    case PLOT_POINT:
      if (y_ok(p, it->b)) {
        grow(&xlo, &xhi, it->a);
        grow(&ylo, &yhi, ty(p, it->b));
        have_data = 1;
      }
      break;
    case PLOT_VLINE: grow(&xlo, &xhi, it->a); break;
    case PLOT_HLINE:
      if (y_ok(p, it->a)) grow(&ylo, &yhi, ty(p, it->a));
      break;
    case PLOT_BAND:
      grow(&bxlo, &bxhi, it->a);
      grow(&bxlo, &bxhi, it->b);
      break;
    default: break;
    }
  }
  double ymargin = 0.05, xmargin = 0.02;
  if (p->has_heatmap) {
    double dx = (p->hx[p->hnx - 1] - p->hx[0]) / (double)(p->hnx - 1);
    double dy = (p->hy[p->hny - 1] - p->hy[0]) / (double)(p->hny - 1);
    grow(&bxlo, &bxhi, p->hx[0] - dx / 2);
    grow(&bxlo, &bxhi, p->hx[p->hnx - 1] + dx / 2);
    /* The image fills the frame: lines on top do not widen the axes. */
    xlo = bxlo;
    xhi = bxhi;
    ylo = ty(p, p->hy[0] - dy / 2 > 0 || !p->logy ? p->hy[0] - dy / 2 : p->hy[0]);
    yhi = ty(p, p->hy[p->hny - 1] + dy / 2);
    xmargin = ymargin = 0;
  } else if (!have_data && bxlo <= bxhi) {
    xmargin = 0;
  }
  if (!p->has_heatmap) {
    grow(&xlo, &xhi, bxlo);
    grow(&xlo, &xhi, bxhi);
  }
  limits L;
  auto_range(&L.x0, &L.x1, xlo, xhi, xmargin, p->xmin, p->xmax);
  double sy0 = p->ymin, sy1 = p->ymax;
  if (p->logy) {
    sy0 = sy0 > 0 ? log10(sy0) : (double)NAN;
    sy1 = sy1 > 0 ? log10(sy1) : (double)NAN;
  }
  auto_range(&L.y0, &L.y1, ylo, yhi, ymargin, sy0, sy1);
  return L;
}

/* Ticks: our own 1-2-5 steps and labels (PLplot's automatic labels move a "(x10^n)" factor to
 * the axis end, where it collides with the axis label). Labels are plain decimals when the
 * magnitudes allow it and "m×10^e" with a common exponent otherwise. */
typedef struct {
  double step;  /* tick interval */
  int decimals; /* digits after the point (of the mantissa when exp10 != 0) */
  int exp10;    /* common power of ten, 0 for plain decimals */
} tick_fmt;

typedef struct {
  tick_fmt x, y;
  double y_label_top; /* no y labels above it: the band raised for a legend holds no data */
} tick_ctx;

static double nice_step(double span, double target) {
  double raw = span / target;
  double mag = pow(10, floor(log10(raw)));
  double r = raw / mag;
  return (r < 1.5 ? 1 : r < 3.5 ? 2 : r < 7.5 ? 5 : 10) * mag;
}

static tick_fmt make_ticks(double lo, double hi, double target) {
  tick_fmt t;
  t.step = nice_step(hi - lo, target);
  if (!isfinite(t.step) || !(t.step > 0) || !((hi - lo) / t.step < 100)) {
    t.step = 0; /* extreme ranges: leave the ticks to PLplot, labels with %.0f */
    t.decimals = 0;
    t.exp10 = 0;
    return t;
  }
  double amax = fmax(fabs(lo), fabs(hi));
  int step_e = (int)floor(log10(t.step) + 1e-9);
  int max_e = amax > 0 ? (int)floor(log10(amax)) : 0;
  if (max_e >= 5 || max_e <= -4) {
    t.exp10 = max_e;
    t.decimals = max_e - step_e > 0 ? max_e - step_e : 0;
  } else {
    t.exp10 = 0;
    t.decimals = step_e < 0 ? -step_e : 0;
  }
  return t;
}

static int format_tick(const tick_fmt *t, double v, char *buf, size_t n) {
  if (fabs(v) < 1e-9 * t->step) v = 0;
  if (t->exp10 == 0) return snprintf(buf, n, "%.*f", t->decimals, v);
  if (v == 0) return snprintf(buf, n, "0");
  return snprintf(buf, n, "%.*f×10#u%d#d", t->decimals, v / pow(10, t->exp10), t->exp10);
}

static void label_cb(PLINT axis, PLFLT value, char *label, PLINT length, PLPointer data) {
  const tick_ctx *c = data;
  if (axis == PL_Y_AXIS && value > c->y_label_top + 1e-9 * c->y.step) {
    label[0] = 0;
    return;
  }
  format_tick(axis == PL_X_AXIS ? &c->x : &c->y, value, label, (size_t)length);
}

/* Width in characters of the widest tick label between lo and hi. */
static double tick_chars(const tick_fmt *t, double lo, double hi) {
  double w = 1;
  if (!(t->step > 0)) return 6; /* PLplot's own ticks: "%.0f" of a huge range */
  double first = ceil(lo / t->step - 1e-9) * t->step;
  for (int k = 0; k < 40; k++) {
    double v = first + k * t->step;
    if (v > hi + 1e-9 * t->step) break;
    char buf[64];
    format_tick(t, v, buf, sizeof buf);
    /* "×10#uN#d": the escapes are not drawn and the exponent is small. */
    double len = (double)strlen(buf) - (t->exp10 ? 4.0 + 0.4 * 2 : 0);
    if (len > w) w = len;
  }
  return w;
}

typedef struct {
  double x0, x1, y0, y1; /* viewport in pixels, y downwards from the top */
} px_box;

static const char *marker_glyph(lv_marker m) {
  switch (m) {
  case LV_MARKER_CIRCLE: return "●";
  case LV_MARKER_SQUARE: return "■";
  case LV_MARKER_TRIANGLE: return "▲";
  case LV_MARKER_CROSS: return "×";
  case LV_MARKER_PLUS: return "+";
  case LV_MARKER_DOT: return "•";
  default: return "";
  }
}

static int line_style_code(lv_linestyle s) {
  switch (s) {
  case LV_LINE_DASHED: return 3;
  case LV_LINE_DOTTED: return 2;
  default: return 1;
  }
}

/* PLplot pen widths are in "pixels" of a 90 dpi page for cairo: the same unit we use. */
static void set_pen(const lv_line_style *s) {
  plcol0(color_index(s->color));
  plwidth(s->width);
  pllsty(line_style_code(s->line));
}

static lv_status draw_line(const lv_panel *p, const plot_item *it, double ch_mm) {
  PLFLT *xs = malloc(it->n * sizeof *xs), *ys = malloc(it->n * sizeof *ys);
  if (!xs || !ys) {
    free(xs);
    free(ys);
    return LV_ERR_NOMEM;
  }
  set_pen(&it->style);
  if (it->style.line != LV_LINE_NONE) {
    size_t i = 0;
    while (i < it->n) {
      size_t m = 0;
      while (i < it->n && isfinite(it->x[i]) && y_ok(p, it->y[i])) {
        xs[m] = it->x[i];
        ys[m] = ty(p, it->y[i]);
        m++;
        i++;
      }
      if (m >= 2) plline((PLINT)m, xs, ys);
      i++; /* skip the gap point */
    }
  }
  if (it->style.marker != LV_MARKER_NONE) {
    size_t m = 0;
    for (size_t i = 0; i < it->n; i++)
      if (isfinite(it->x[i]) && y_ok(p, it->y[i])) {
        xs[m] = it->x[i];
        ys[m] = ty(p, it->y[i]);
        m++;
      }
    pllsty(1);
    plschr(ch_mm * 0.8 * it->style.marker_size, 1.0);
    if (m) plstring((PLINT)m, xs, ys, marker_glyph(it->style.marker));
    plschr(ch_mm, 1.0);
  }
  free(xs);
  free(ys);
  pllsty(1);
  return LV_OK;
}

/* Does the segment (ax, ay)-(bx, by) meet the rectangle [x0, x1] x [y0, y1]? (Liang-Barsky
 * clipping; all in fractions of the plot area.) */
static int segment_meets(double ax, double ay, double bx, double by, double x0, double x1,
                         double y0, double y1) {
  double t0 = 0, t1 = 1, dx = bx - ax, dy = by - ay;
  const double pq[4][2] = {{-dx, ax - x0}, {dx, x1 - ax}, {-dy, ay - y0}, {dy, y1 - ay}};
  for (int k = 0; k < 4; k++) {
    double pk = pq[k][0], qk = pq[k][1];
    if (pk == 0) {
      if (qk < 0) return 0;
    } else {
      double r = qk / pk;
      if (pk < 0 && r > t0) t0 = r;
      if (pk > 0 && r < t1) t1 = r;
      if (t0 > t1) return 0;
    }
  }
  return 1;
}

static int boxes_meet(double ax0, double ax1, double ay0, double ay1, double bx0, double bx1,
                      double by0, double by1) {
  return ax0 <= bx1 && bx0 <= ax1 && ay0 <= by1 && by0 <= ay1;
}

/* What a legend in the rectangle [fx0, fx1] x [fy0, fy1] (fractions of the plot area) would
 * hide: data points and line segments crossing it (a line drawn between sparse points, such as
 * a coarse model's markers, covers the space between them too), markers and text. Reference
 * lines and bands are not counted: they span the panel, and the legend's background only
 * interrupts them. vw, vh: plot area in pixels (for text extents). */
static size_t points_in(const lv_panel *p, const limits *L, double fx0, double fx1,
                        double fy0, double fy1, double vw, double vh, double ch_px) {
  size_t count = 0;
  const double sx = 1 / (L->x1 - L->x0), sy = 1 / (L->y1 - L->y0);
  for (size_t k = 0; k < p->n_items; k++) {
    const plot_item *it = &p->items[k];
    if (it->kind == PLOT_POINT) {
      double fx = (it->a - L->x0) * sx, fy = y_ok(p, it->b) ? (ty(p, it->b) - L->y0) * sy : -1;
      if (fx >= fx0 && fx <= fx1 && fy >= fy0 && fy <= fy1) count++;
      continue;
    }
    if (it->kind == PLOT_TEXT || it->kind == PLOT_NOTE) {
      if (it->kind == PLOT_TEXT && !y_ok(p, it->b)) continue;
      double fx = it->kind == PLOT_NOTE ? it->a : (it->a - L->x0) * sx;
      double fy = it->kind == PLOT_NOTE ? it->b : (ty(p, it->b) - L->y0) * sy;
      double w = 0.9 * ch_px * text_em(it->text) / vw;
      double h = 0.5 * 0.9 * ch_px / vh;
      if (boxes_meet(fx - it->just * w, fx + (1 - it->just) * w, fy - h, fy + h, fx0, fx1, fy0,
                     fy1))
        count += 10;
      continue;
    }
    if (it->kind != PLOT_LINE) continue;
    size_t stride = it->n > 4000 ? it->n / 4000 : 1;
    int joined = it->style.line != LV_LINE_NONE, have_prev = 0;
    double px = 0, py = 0;
    for (size_t i = 0; i < it->n; i += stride) {
      if (!isfinite(it->x[i]) || !y_ok(p, it->y[i])) {
        have_prev = 0;
        continue;
      }
      double fx = (it->x[i] - L->x0) * sx;
      double fy = (ty(p, it->y[i]) - L->y0) * sy;
      if (fx >= fx0 && fx <= fx1 && fy >= fy0 && fy <= fy1)
        count += stride;
      else if (joined && have_prev && segment_meets(px, py, fx, fy, fx0, fx1, fy0, fy1))
        count++;
      px = fx, py = fy, have_prev = 1;
    }
  }
  return count;
}

/* The legend's entries, its size estimate in pixels (entries 1.6 font sizes apart, measured 1.5; text
 * widths by text_em, 3 % spare), its text scale (0.95, less
 * when the longest entry would not fit the plot area's width vw, but not below 0.7) and the space kept above it for band labels; 0 entries when
 * there is no legend. */
typedef struct {
  int n;
  double w, h, top_px; /* size; offset from the top edge of the plot area for top corners */
  double scale;        /* text scale */
  int cols;            /* 1, or 2 for LV_LEGEND_ABOVE when they fit */
} legend_box;

static legend_box legend_size(const lv_panel *p, double ch_px, double vw) {
  legend_box b = {0, 0, 0, 8.0, 0.95, 1};
  double em = 0;
  int band_text = 0;
  for (size_t k = 0; k < p->n_items; k++) {
    if (p->items[k].kind == PLOT_BAND && p->items[k].text) band_text = 1;
    if (!p->items[k].label) continue;
    b.n++;
    em = fmax(em, text_em(p->items[k].label));
  }
  if (p->legend == LV_LEGEND_NONE) b.n = 0;
  const double fixed = 3.2 * ch_px + 2.0 * ch_px, text = 1.03 * ch_px * em;
  if (em > 0 && fixed + b.scale * text > vw - 16.0)
    b.scale = fmax(0.7, (vw - 16.0 - fixed) / text);
  b.w = fixed + b.scale * text;
  if (p->legend == LV_LEGEND_ABOVE && b.n >= 3 && 2 * b.w <= vw - 16.0) {
    b.cols = 2;
    b.w *= 2;
  }
  b.h = 1.6 * b.scale * ch_px * ((b.n + b.cols - 1) / b.cols) + ch_px;
  /* band labels are written 1.3 displacement units below the top edge: keep clear of them */
  if (band_text) b.top_px += 1.9 * ch_px;
  return b;
}

/* Where a legend goes: top or bottom, and left (-1), centred (0) or right (1). */
typedef struct {
  int top, h;
} legend_place;

static legend_place place_of(lv_legend_pos pos) {
  legend_place q = {pos != LV_LEGEND_BOTTOM_RIGHT && pos != LV_LEGEND_BOTTOM_LEFT,
                    pos == LV_LEGEND_TOP_LEFT || pos == LV_LEGEND_BOTTOM_LEFT ? -1 : 1};
  return q;
}

/* The place of LV_LEGEND_AUTO: the one hiding the least among the four corners (top right
 * first among equals) and then the top and bottom centres (a travel's quiet middle);
 * *hidden gets what it hides. */
static legend_place legend_corner(const lv_panel *p, const limits *L, const legend_box *b,
                                  double vw, double vh, double ch_px, size_t *hidden) {
  static const legend_place order[6] = {{1, 1}, {1, -1}, {0, 1}, {0, -1}, {1, 0}, {0, 0}};
  size_t best = (size_t)-1;
  legend_place pos = order[0];
  const double fw = (b->w + 8.0) / vw;
  for (int c = 0; c < 6; c++) {
    const legend_place q = order[c];
    double off = (q.top ? b->top_px : 8.0) / vh, fh = b->h / vh;
    double y0 = q.top ? 1 - off - fh : off, y1 = q.top ? 1 - off : off + fh;
    double x0 = q.h > 0 ? 1 - fw : q.h < 0 ? 0 : 0.5 - 0.5 * fw;
    size_t cnt = points_in(p, L, x0, x0 + fw, y0, y1, vw, vh, ch_px);
    if (cnt < best) {
      best = cnt;
      pos = q;
    }
  }
  *hidden = best;
  return pos;
}

static void draw_legend(const lv_panel *p, const limits *L, const px_box *vp, double ch_px) {
  const legend_box box = legend_size(p, ch_px, vp->x1 - vp->x0);
  const int n = box.n;
  if (n == 0) return;
  PLINT *opt = calloc((size_t)n, sizeof *opt), *tcol = calloc((size_t)n, sizeof *tcol);
  PLINT *lcol = calloc((size_t)n, sizeof *lcol), *lsty = calloc((size_t)n, sizeof *lsty);
  PLINT *scol = calloc((size_t)n, sizeof *scol), *snum = calloc((size_t)n, sizeof *snum);
  PLFLT *lw = calloc((size_t)n, sizeof *lw), *ssc = calloc((size_t)n, sizeof *ssc);
  const char **text = calloc((size_t)n, sizeof *text), **sym = calloc((size_t)n, sizeof *sym);
  if (opt && tcol && lcol && lsty && scol && snum && lw && ssc && text && sym) {
    int e = 0;
    for (size_t k = 0; k < p->n_items; k++) {
      const plot_item *it = &p->items[k];
      if (!it->label) continue;
      const lv_line_style *s = &it->style;
      opt[e] = 0;
      if (s->line != LV_LINE_NONE && it->kind != PLOT_POINT) opt[e] |= PL_LEGEND_LINE;
      if (s->marker != LV_MARKER_NONE || it->kind == PLOT_POINT) opt[e] |= PL_LEGEND_SYMBOL;
      if (!opt[e]) opt[e] = PL_LEGEND_LINE;
      tcol[e] = C_BLACK;
      text[e] = it->label;
      lcol[e] = color_index(s->color);
      lsty[e] = line_style_code(s->line);
      lw[e] = s->width;
      scol[e] = color_index(s->color);
      ssc[e] = 0.8 * s->marker_size;
      snum[e] = (opt[e] & PL_LEGEND_LINE) ? 2 : 1;
      sym[e] = marker_glyph(s->marker != LV_MARKER_NONE ? s->marker : LV_MARKER_CIRCLE);
      e++;
    }
    double vw = vp->x1 - vp->x0, vh = vp->y1 - vp->y0;
    double sample_px = 3.2 * ch_px;
    size_t hidden;
    /* LV_LEGEND_ABOVE: top right, in the band made for it */
    legend_place pos = p->legend == LV_LEGEND_AUTO
                           ? legend_corner(p, L, &box, vw, vh, ch_px, &hidden)
                           : place_of(p->legend == LV_LEGEND_ABOVE ? LV_LEGEND_TOP_RIGHT
                                                                   : p->legend);
    PLINT position = PL_POSITION_INSIDE | PL_POSITION_VIEWPORT;
    if (pos.h) position |= pos.h > 0 ? PL_POSITION_RIGHT : PL_POSITION_LEFT;
    position |= pos.top ? PL_POSITION_TOP : PL_POSITION_BOTTOM;
    const double yoff = pos.top ? box.top_px : 8.0;
    PLFLT w, h;
    pllsty(1);
    pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX |
             (box.cols > 1 ? PL_LEGEND_ROW_MAJOR : 0), position, pos.h ? 8.0 / vw : 0.0,
             yoff / vh, sample_px / vw, p->has_heatmap ? C_LEGEND_DARK : C_BG, C_LEGEND_BOX, 1,
             box.cols > 1 ? (n + 1) / 2 : 0, box.cols > 1 ? 2 : 0, n, opt, 0.8, box.scale, 2.0, 0.0,
             tcol, text, NULL, NULL, NULL, NULL, lcol, lsty, lw, scol, ssc, snum, sym);
    pllsty(1);
  }
  free(opt);
  free(tcol);
  free(lcol);
  free(lsty);
  free(scol);
  free(snum);
  free(lw);
  free(ssc);
  free(text);
  free(sym);
}

/* Heat map with cells max-pooled to at most one per pixel (narrow ridges survive). */
static lv_status draw_heatmap(const lv_panel *p, const px_box *vp, double *zlo, double *zhi) {
  size_t nx = p->hnx, ny = p->hny;
  size_t wx = (size_t)fmax(2, vp->x1 - vp->x0), wy = (size_t)fmax(2, vp->y1 - vp->y0);
  size_t fx = (nx + wx - 1) / wx, fy = (ny + wy - 1) / wy;
  size_t mx = (nx + fx - 1) / fx, my = (ny + fy - 1) / fy;
  double zmin = p->zmin, zmax = p->zmax;
  if (isnan(zmin) || isnan(zmax)) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (size_t i = 0; i < nx * ny; i++) grow(&lo, &hi, p->hz[i]);
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (isnan(zmin)) zmin = lo;
    if (isnan(zmax)) zmax = hi;
    if (!(zmax > zmin)) {
      if (isnan(p->zmax))
        zmax = zmin + 1;
      else
        zmin = zmax - 1;
    }
  }
  /* plimagefr colours the quadrilateral between grid nodes (i, j) and (i + 1, j + 1) with
   * the value at node (i, j) and maps node 0 to x0 and the last node to x1: mx x my cells
   * need (mx + 1) x (my + 1) nodes, the last row and column a copy that is never drawn
   * (passing mx x my nodes drew mx - 1 x my - 1 cells stretched over the whole map) */
  PLFLT **img = malloc((mx + 1) * sizeof *img);
  PLFLT *data = malloc((mx + 1) * (my + 1) * sizeof *data);
  if (!img || !data) {
    free(img);
    free(data);
    return LV_ERR_NOMEM;
  }
  double below = zmin - (zmax - zmin); /* NaN cells: outside the plotted range, left blank */
  for (size_t i = 0; i < mx; i++) {
    img[i] = data + i * (my + 1);
    for (size_t j = 0; j < my; j++) {
      double v = -HUGE_VAL;
      for (size_t a = i * fx; a < (i + 1) * fx && a < nx; a++)
        for (size_t b = j * fy; b < (j + 1) * fy && b < ny; b++) {
          double z = p->hz[a * ny + b];
          if (z > v) v = z; /* NaN never wins */
        }
      if (v == -HUGE_VAL) v = isnan(p->hz[i * fx * ny + j * fy]) ? below : zmin;
      else if (v < zmin) v = zmin;
      else if (v > zmax) v = zmax;
      img[i][j] = v;
    }
    img[i][my] = img[i][my - 1];
  }
  img[mx] = data + mx * (my + 1);
  memcpy(img[mx], img[mx - 1], (my + 1) * sizeof **img);
  double dx = (p->hx[nx - 1] - p->hx[0]) / (double)(nx - 1);
  double dy = (p->hy[ny - 1] - p->hy[0]) / (double)(ny - 1);
  double x0 = p->hx[0] - dx / 2, x1 = x0 + dx * (double)(mx * fx);
  double y0 = p->hy[0] - dy / 2, y1 = y0 + dy * (double)(my * fy);
  if (p->logy) {
    y0 = y0 > 0 ? log10(y0) : log10(p->hy[0]);
    y1 = log10(y1);
  }
  setup_colormap(p->cmap);
  plimagefr((PLFLT_MATRIX)img, (PLINT)mx + 1, (PLINT)my + 1, x0, x1, y0, y1, zmin, zmax, zmin,
            zmax, NULL, NULL);
  free(img);
  free(data);
  *zlo = zmin;
  *zhi = zmax;
  return LV_OK;
}

static void draw_colorbar(const lv_panel *p, const px_box *vp, double zlo, double zhi,
                          double ch_px) {
  double vw = vp->x1 - vp->x0;
  PLINT label_opts[1] = {PL_COLORBAR_LABEL_RIGHT};
  const char *labels[1] = {p->cblabel ? p->cblabel : ""};
  const char *axis_opts[1] = {"bcvtm"};
  PLFLT ticks[1] = {0.0};
  PLINT sub_ticks[1] = {0};
  PLINT n_values[1] = {2};
  PLFLT vals[2] = {zlo, zhi};
  const PLFLT *values[1] = {vals};
  PLFLT w, h;
  plcol0(C_BLACK);
  plwidth(1.0);
  plcolorbar(&w, &h, PL_COLORBAR_IMAGE | PL_COLORBAR_LABEL_RIGHT,
             PL_POSITION_RIGHT | PL_POSITION_OUTSIDE | PL_POSITION_VIEWPORT,
             0.8 * ch_px / vw, 0.0, 1.2 * ch_px / vw, 1.0, C_BG, C_BLACK, 1, 0.0, 0.0, 0, 0.0,
             p->cblabel ? 1 : 0, label_opts, labels, 1, axis_opts, ticks, sub_ticks, n_values,
             values);
}

/* Titles wrapped at spaces into lines that fit `width_px` (a long installation name must not
 * run off both edges of a centred title). Widths are estimated at 0.6 font size per character
 * (DejaVu Sans averages about 0.55); PLplot escapes count as characters, which errs on the safe
 * side. At most WRAP_MAX lines; a word longer than a line is kept whole. */
#define WRAP_MAX 4
#define WRAP_LEN 512
typedef struct {
  int n;
  char line[WRAP_MAX][WRAP_LEN];
} wrapped;

static void wrap_text(const char *text, double width_px, double font_px, wrapped *w) {
  w->n = 0;
  if (!text) return;
  size_t max_chars = (size_t)fmax(8.0, width_px / (0.6 * font_px));
  const char *p = text;
  while (*p && w->n < WRAP_MAX) {
    while (*p == ' ') p++;
    size_t len = strlen(p);
    size_t take = len;
    if (utf8_len(p, len) > max_chars && w->n < WRAP_MAX - 1) {
      /* the last space before the limit; else the first after it */
      size_t best = 0;
      for (size_t i = 1; i < len; i++)
        if (p[i] == ' ') {
          if (utf8_len(p, i) <= max_chars || best == 0) best = i;
          if (utf8_len(p, i) > max_chars) break;
        }
      if (best) take = best;
    }
    if (take >= WRAP_LEN) take = WRAP_LEN - 1;
    memcpy(w->line[w->n], p, take);
    w->line[w->n][take] = '\0';
    w->n++;
    p += take;
  }
}

/* Space around a panel's plot area, in pixels. */
typedef struct {
  double left, right, top, bottom, tick_w;
} margins;

/* Panel titles are drawn at 1.08 font size; one PLplot displacement unit is DISP_EM of it. */
#define PANEL_TITLE_SCALE 1.08
#define PANEL_TITLE_STEP 1.35 /* line spacing in displacement units */

static margins panel_margins(const lv_panel *p, const limits *L, const tick_ctx *tc,
                             double ch_px, int title_lines) {
  margins m;
  m.tick_w = (p->logy ? 4.0 : tick_chars(&tc->y, L->y0, L->y1)) * 0.64 * ch_px;
  m.left = 0.6 * ch_px + (p->ylabel ? 1.6 * ch_px : 0) + m.tick_w + 0.8 * ch_px;
  m.right = p->has_heatmap ? 6.5 * ch_px + (p->cblabel ? 2.0 * ch_px : 0) : 1.5 * ch_px;
  /* The first and last x tick labels are centred on the frame's corners: half of the widest
   * (e.g. "2.5×10⁻⁵") must fit beside the plot area, not leave the page or run into the next
   * panel. */
  const double x_half = 0.5 * tick_chars(&tc->x, L->x0, L->x1) * 0.64 * ch_px + 0.4 * ch_px;
  m.left = fmax(m.left, x_half);
  m.right = fmax(m.right, x_half);
  m.top = p->title ? 2.4 * ch_px + (title_lines > 1 ? title_lines - 1 : 0) * PANEL_TITLE_STEP *
                                       DISP_EM * PANEL_TITLE_SCALE * ch_px
                   : 1.0 * ch_px;
  m.bottom = 1.9 * ch_px + (p->xlabel ? 2.0 * ch_px : 0) + 0.5 * ch_px;
  return m;
}

static void draw_panel(const lv_figure *fig, const lv_panel *p, px_box vp, const limits *Lp,
                       tick_ctx *tc, double tick_w, double ch_px, const wrapped *title) {
  double ch_mm = ch_px * MM_PER_PX;
  double W = fig->width, H = fig->height;
  limits L = *Lp;
  if (vp.x1 - vp.x0 < 20) vp.x1 = vp.x0 + 20;
  if (vp.y1 - vp.y0 < 20) vp.y1 = vp.y0 + 20;
  plvpor(vp.x0 / W, vp.x1 / W, 1 - vp.y1 / H, 1 - vp.y0 / H);
  plwind(L.x0, L.x1, L.y0, L.y1);
  plschr(ch_mm, 1.0);

  double zlo = 0, zhi = 1;
  int heat_ok = p->has_heatmap && draw_heatmap(p, &vp, &zlo, &zhi) == LV_OK;

  /* Bands under everything else drawn on top of the image. */
  for (size_t k = 0; k < p->n_items; k++) {
    const plot_item *it = &p->items[k];
    if (it->kind != PLOT_BAND) continue;
    double a = fmax(it->a, fmin(L.x0, L.x1)), b = fmin(it->b, fmax(L.x0, L.x1));
    if (!(b > a)) continue;
    PLFLT bx[4] = {a, b, b, a}, by[4] = {L.y0, L.y0, L.y1, L.y1};
    plcol0(band_index(it->color));
    plfill(4, bx, by);
  }
  if (p->grid && !p->has_heatmap) {
    plcol0(C_GRID);
    plwidth(1.0);
    plbox("g", tc->x.step, 0, p->logy ? "gl" : "g", p->logy ? 0 : tc->y.step, 0);
  }
  plwidth(1.0);
  for (size_t k = 0; k < p->n_items; k++) {
    const plot_item *it = &p->items[k];
    switch (it->kind) {
    case PLOT_LINE: draw_line(p, it, ch_mm); break;
    case PLOT_VLINE: {
      PLFLT xs[2] = {it->a, it->a}, ys[2] = {L.y0, L.y1};
      set_pen(&it->style);
      plline(2, xs, ys);
      break;
    }
    case PLOT_HLINE: {
      if (!y_ok(p, it->a)) break;
      PLFLT xs[2] = {L.x0, L.x1}, ys[2] = {ty(p, it->a), ty(p, it->a)};
      set_pen(&it->style);
      plline(2, xs, ys);
      break;
    }
    case PLOT_POINT: {
      if (!y_ok(p, it->b)) break;
      PLFLT x = it->a, y = ty(p, it->b);
      plcol0(color_index(it->style.color));
      plschr(ch_mm * 1.1 * it->style.marker_size, 1.0);
      plstring(1, &x, &y, marker_glyph(it->style.marker));
      plschr(ch_mm, 1.0);
      break;
    }
    default: break;
    }
    pllsty(1);
  }
  plwidth(1.0);
  /* Text above the data. */
  plcol0(C_BLACK);
  plschr(ch_mm * 0.9, 1.0);
  for (size_t k = 0; k < p->n_items; k++) {
    const plot_item *it = &p->items[k];
    if (it->kind == PLOT_TEXT && y_ok(p, it->b)) {
      plptex(it->a, ty(p, it->b), 1, 0, it->just, it->text);
    } else if (it->kind == PLOT_NOTE) {
      plptex(L.x0 + it->a * (L.x1 - L.x0), L.y0 + it->b * (L.y1 - L.y0), 1, 0, it->just,
             it->text);
    } else if (it->kind == PLOT_BAND && it->text) {
      double a = fmax(it->a, L.x0), b = fmin(it->b, L.x1);
      if (b > a) plmtex("t", -1.3, ((a + b) / 2 - L.x0) / (L.x1 - L.x0), 0.5, it->text);
    }
  }
  plschr(ch_mm, 1.0);

  /* Frame, ticks and labels. */
  plcol0(C_BLACK);
  plwidth(1.2);
  plslabelfunc(label_cb, tc);
  plbox("bcnsto", tc->x.step, 0, p->logy ? "bcnstvl" : "bcnstvo", p->logy ? 0 : tc->y.step, 0);
  plslabelfunc(NULL, NULL);
  plwidth(1.0);
  if (p->xlabel) plmtex("b", 3.3, 0.5, 0.5, p->xlabel);
  /* Centre of the y label: past the tick labels (which PLplot sets ~0.5 em off the axis) by a
   * gap and half a text height. */
  if (p->ylabel) plmtex("l", (tick_w + 1.5 * ch_px) / (DISP_EM * ch_px), 0.5, 0.5, p->ylabel);
  if (title->n) {
    plschr(ch_mm * PANEL_TITLE_SCALE, 1.0);
    for (int k = 0; k < title->n; k++)
      plmtex("t", 0.9 + (title->n - 1 - k) * PANEL_TITLE_STEP, 0.5, 0.5, title->line[k]);
    plschr(ch_mm, 1.0);
  }
  if (heat_ok) draw_colorbar(p, &vp, zlo, zhi, ch_px);
  draw_legend(p, &L, &vp, ch_px);
}

/* An automatic legend that would hide data in every corner gets room above the data instead:
 * the top of an automatic y range is raised until the data lie below the legend's box (at
 * most 60 % of the height goes to it); LV_LEGEND_ABOVE always gets its band. vw, vh: the plot area in pixels. Returns 1 when the
 * range changed. */
static int legend_headroom(const lv_panel *p, limits *L, double vw, double vh, double ch_px) {
  if (p->legend == LV_LEGEND_ABOVE && vw >= 20 && vh >= 20) { /* always, over any range */
    const legend_box b = legend_size(p, ch_px, vw);
    if (b.n == 0) return 0;
    L->y1 = L->y0 + (L->y1 - L->y0) / (1 - fmin(0.6, (b.h + b.top_px + 6.0) / vh));
    return 1;
  }
  if (p->legend != LV_LEGEND_AUTO || p->has_heatmap || !isnan(p->ymax) || vw < 20 || vh < 20)
    return 0;
  const legend_box b = legend_size(p, ch_px, vw);
  if (b.n == 0) return 0;
  size_t hidden;
  legend_corner(p, L, &b, vw, vh, ch_px, &hidden);
  if (hidden == 0) return 0;
  const double need = fmin(0.6, (b.h + b.top_px + 6.0) / vh);
  L->y1 = L->y0 + (L->y1 - L->y0) / (1 - need);
  return 1;
}

#if defined(__SANITIZE_ADDRESS__)
/* LeakSanitizer hook, compiled only in sanitizer builds (-DLIFTVIB_SANITIZE=ON): fontconfig,
 * cairo and pango, loaded by PLplot's cairo driver, keep process-wide caches that are never
 * freed. They are not our leaks, but would fail every test and CLI run that draws a figure.
 * Any executable that saves figures links this object and so gets the suppressions. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) {
  return "leak:libfontconfig.so\nleak:libcairo.so\nleak:libpango\nleak:libglib\n"
         "leak:libharfbuzz\nleak:libfreetype\nleak:libgobject\nleak:libpixman\n";
}
#endif

lv_status lv_plot_render(const lv_figure *fig, const char *file, lv_plot_format format,
                         lv_error *err) {
  PLINT prev = 0, strm = -1;
  plgstrm(&prev);
  plmkstrm(&strm);
  if (strm < 0) return lv_error_set(err, LV_ERR_IO, "plot: PLplot cannot create a stream");
  plsdev(format == LV_PLOT_SVG ? "svgcairo" : format == LV_PLOT_PDF ? "pdfcairo" : "pngcairo");
  plsfnam(file);
  plspage(DPI, DPI, fig->width, fig->height, 0, 0);
  plspause(0);
  setup_colors();
  plinit();
  pladv(0);
  plvpor(0, 1, 0, 1);
  plwind(0, 1, 0, 1);
  PLFLT page[4] = {0, 1, 0, 1};
  plcol0(C_BG);
  {
    PLFLT bx[4] = {page[0], page[1], page[1], page[0]}, by[4] = {page[2], page[2], page[3],
                                                                  page[3]};
    plfill(4, bx, by);
  }
  /* Smaller text for small figures, but never below 75 % (legibility). */
  double shrink = sqrt(fmin(fig->width / 1200.0, fig->height / 800.0));
  double ch_px = BASE_FONT_PX * fig->font_scale * fmin(1.0, fmax(0.75, shrink));
  double top = 0;
  if (fig->title) {
    wrapped tw;
    wrap_text(fig->title, 0.94 * fig->width, 1.25 * ch_px, &tw);
    plcol0(C_BLACK);
    plschr(ch_px * 1.25 * MM_PER_PX, 1.0);
    /* one displacement unit is DISP_EM * 1.25 = 1 font size here: 1.6 per line */
    for (int k = 0; k < tw.n; k++) plmtex("t", -1.4 - 1.6 * k, 0.5, 0.5, tw.line[k]);
    top = 2.4 * ch_px + 1.6 * ch_px * (tw.n > 1 ? tw.n - 1 : 0);
  }
  double cw = (double)fig->width / fig->cols, chh = ((double)fig->height - top) / fig->rows;
  /* Common margins per column and per row, so that stacked panels share their axes' edges. */
  limits L[LV_FIGURE_MAX_PANELS];
  margins M[LV_FIGURE_MAX_PANELS];
  tick_ctx T[LV_FIGURE_MAX_PANELS];
  wrapped W[LV_FIGURE_MAX_PANELS]; /* 24 kB */
  int np = fig->rows * fig->cols;
  for (int i = 0; i < np; i++) {
    wrap_text(fig->panels[i].title, 0.85 * cw, PANEL_TITLE_SCALE * ch_px, &W[i]);
    L[i] = panel_limits(&fig->panels[i]);
    /* About one x tick per 7 characters of width, one y tick per 3.5 lines of height. */
    double xt = fmin(10, fmax(3, 0.8 * cw / (7 * ch_px)));
    double yt = fmin(8, fmax(2, 0.7 * chh / (3.5 * ch_px)));
    T[i].x = make_ticks(L[i].x0, L[i].x1, xt);
    T[i].y = make_ticks(L[i].y0, L[i].y1, yt);
    T[i].y_label_top = INFINITY;
    M[i] = panel_margins(&fig->panels[i], &L[i], &T[i], ch_px, W[i].n);
    const double data_top = L[i].y1;
    if (legend_headroom(&fig->panels[i], &L[i], cw - M[i].left - M[i].right,
                        chh - M[i].top - M[i].bottom, ch_px)) {
      T[i].y = make_ticks(L[i].y0, L[i].y1, yt);
      if (!fig->panels[i].logy) T[i].y_label_top = data_top;
      M[i] = panel_margins(&fig->panels[i], &L[i], &T[i], ch_px, W[i].n);
    }
  }
  for (int r = 0; r < fig->rows; r++)
    for (int c = 0; c < fig->cols; c++) {
      margins m = M[r * fig->cols + c];
      for (int k = 0; k < fig->rows; k++) {
        const margins *o = &M[k * fig->cols + c];
        m.left = fmax(m.left, o->left);
        m.right = fmax(m.right, o->right);
        m.tick_w = fmax(m.tick_w, o->tick_w);
      }
      for (int k = 0; k < fig->cols; k++) {
        const margins *o = &M[r * fig->cols + k];
        m.top = fmax(m.top, o->top);
        m.bottom = fmax(m.bottom, o->bottom);
      }
      px_box vp = {c * cw + m.left, (c + 1) * cw - m.right, top + r * chh + m.top,
                   top + (r + 1) * chh - m.bottom};
      draw_panel(fig, &fig->panels[r * fig->cols + c], vp, &L[r * fig->cols + c],
                 &T[r * fig->cols + c], m.tick_w, ch_px, &W[r * fig->cols + c]);
    }
  plend1();
  plsstrm(prev);
  return LV_OK;
}
