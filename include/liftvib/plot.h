/* Figures written as PNG, SVG or PDF files (by the extension): panels of line plots and heat maps, drawn with PLplot.
 *
 *   lv_error err;
 *   lv_figure *fig = lv_figure_create(2, 1, 0, 0, &err);      // 2 rows, 1 column, 1200x800 px
 *   lv_figure_set_title(fig, "Travel 6.6 m -> 2.0 m");
 *   lv_panel *p = lv_figure_panel(fig, 0);
 *   lv_panel_set_labels(p, "time (s)", "acceleration (m/s²)", "Car");
 *   lv_panel_band(p, 2.0, 9.0, LV_COLOR_AUTO, "constant speed");
 *   lv_panel_plot(p, t, a, n, "a_car");                          // next palette colour, solid
 *   lv_line_style dashed = {.color = LV_COLOR_RED, .line = LV_LINE_DASHED, .label = "limit"};
 *   lv_panel_hline(p, 0.15, &dashed);
 *   lv_panel_heatmap(lv_figure_panel(fig, 1), t, nt, f, nf, psd_db, NAN, NAN, "PSD (dB)");
 *   lv_status st = lv_figure_save_png(fig, "out.png", &err);
 *   lv_figure_free(fig);
 *
 * Data are copied into the figure when added, so the caller's arrays may be freed at once;
 * PLplot is driven only inside lv_figure_save_png (one private plot stream per save, ended with
 * plend1, so any number of figures can be made in one process; PLplot itself is not thread-safe,
 * so save figures from one thread at a time). The PNG is written to a temporary file and renamed
 * into place: a failed save leaves no file.
 *
 * Errors while building (out of memory, bad arguments such as n == 0 or a NULL panel) are
 * remembered in the figure: the building functions return an lv_status too, but callers may
 * ignore it because lv_figure_save_png reports the first one.
 *
 * Text is UTF-8 (units such as "m/s²" or "µm" work) with PLplot escapes: "#u" .. "#d" for
 * superscript, "#d" .. "#u" for subscript, "##" for a literal '#'.
 *
 * Layout: panels are stacked in a grid (row-major index: index = row * cols + col). Each panel
 * has its title above, x label below and y label on the left; a heat-map panel keeps room for
 * its colour bar on the right. Panels of one column share their left/right plot edges and panels
 * of one row their top/bottom edges, so stacked time axes line up. Axis limits are taken from
 * the data with a small margin (2 % in x, 5 % in y) unless set; a heat map fills its panel.
 * Line plots get grid lines. The legend (entries for every item given a label) goes into the
 * corner chosen with lv_panel_set_legend, by default the corner (or else the top or bottom
 * centre) that hides the fewest data points, line segments, markers and text; when every corner would hide some and the top of
 * the y range is automatic, the range is raised until the data lie below the legend (at most
 * 60 % of the height). A legend too wide for its panel gets smaller text (down to 0.65).
 * The first and last x tick labels are kept inside the panel's own cell. Draw order: heat map, bands, grid, lines/reference lines/points (in the order added),
 * text, frame and labels, colour bar, legend. See docs/file-formats.md. */
#ifndef LIFTVIB_PLOT_H
#define LIFTVIB_PLOT_H

#include <stddef.h>

#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct lv_figure lv_figure;
typedef struct lv_panel lv_panel;

#define LV_FIGURE_DEFAULT_WIDTH 1200
#define LV_FIGURE_DEFAULT_HEIGHT 800
#define LV_FIGURE_MAX_PANELS 12

/* Colours: LV_COLOR_AUTO picks the next palette colour of the panel (for lines) or a light grey
 * (for bands). The ten palette colours are well distinguishable (Tableau 10); LV_PALETTE(i)
 * cycles through them for any integer i >= 0. */
typedef enum {
  LV_COLOR_AUTO = 0,
  LV_COLOR_BLUE,
  LV_COLOR_ORANGE,
  LV_COLOR_GREEN,
  LV_COLOR_RED,
  LV_COLOR_PURPLE,
  LV_COLOR_BROWN,
  LV_COLOR_PINK,
  LV_COLOR_GREY,
  LV_COLOR_OLIVE,
  LV_COLOR_CYAN,
  LV_COLOR_BLACK,
  LV_COLOR_WHITE,
  LV_COLOR_COUNT_
} lv_color;
#define LV_PALETTE(i) ((lv_color)(1 + ((i) % 10)))

typedef enum { LV_LINE_SOLID = 0, LV_LINE_DASHED, LV_LINE_DOTTED, LV_LINE_NONE } lv_linestyle;

typedef enum {
  LV_MARKER_NONE = 0,
  LV_MARKER_CIRCLE,
  LV_MARKER_SQUARE,
  LV_MARKER_TRIANGLE,
  LV_MARKER_CROSS, /* x */
  LV_MARKER_PLUS,
  LV_MARKER_DOT    /* small filled dot, for dense scatter */
} lv_marker;

/* How a series is drawn. A zero-initialised style is a solid 2-px line in the next palette
 * colour without legend entry. */
typedef struct {
  lv_color color;
  lv_linestyle line;   /* LV_LINE_NONE with a marker: markers only */
  double width;        /* line width in pixels; 0: 2 */
  lv_marker marker;    /* a marker at each point */
  double marker_size;  /* relative size; 0: 1 */
  const char *label;   /* legend text (copied); NULL or "": no entry */
} lv_line_style;

typedef enum {
  LV_LEGEND_AUTO = 0, /* the inside corner (or top / bottom centre) hiding the least */
  LV_LEGEND_TOP_RIGHT,
  LV_LEGEND_TOP_LEFT,
  LV_LEGEND_BOTTOM_RIGHT,
  LV_LEGEND_BOTTOM_LEFT,
  LV_LEGEND_NONE,
  LV_LEGEND_ABOVE /* top right in a blank band above the data (heat maps too), as tall as the
                     legend needs: the y range's top (automatic or set) is raised for it;
                     entries in two columns when there are 3 or more and they fit */
} lv_legend_pos;

typedef enum { LV_CMAP_VIRIDIS = 0, LV_CMAP_JET, LV_CMAP_GREY } lv_colormap;

/* File formats, chosen by the output's extension (case-insensitive). */
typedef enum { LV_PLOT_FORMAT_UNKNOWN = -1, LV_PLOT_PNG = 0, LV_PLOT_SVG, LV_PLOT_PDF } lv_plot_format;
/* The format of `path` by its extension: .png, .svg, .pdf; anything else (or none): UNKNOWN. */
lv_plot_format lv_plot_format_of(const char *path);
const char *lv_plot_format_ext(lv_plot_format f); /* ".png", ".svg", ".pdf" */
/* LV_OK when path has a figure extension, else LV_ERR_INPUT naming the option (e.g. "--plot"),
 * the path and the valid extensions: what a command checks before computing anything. */
lv_status lv_plot_check_path(const char *option, const char *path, lv_error *err);
/* "PREFIX-WHAT.EXT" for commands writing several figures from one --plot PREFIX: a prefix
 * ending in .png/.svg/.pdf gives that format (out/s.svg -> out/s-speed.svg), any other
 * prefix PNG (out/s -> out/s-speed.png). */
lv_status lv_plot_prefix_path(const char *prefix, const char *what, char *buf, size_t size,
                              lv_error *err);

/* A figure of rows x cols panels (1 <= rows*cols <= LV_FIGURE_MAX_PANELS); width/height in
 * pixels, <= 0 for LV_FIGURE_DEFAULT_*. NULL on failure (err filled). */
lv_figure *lv_figure_create(int rows, int cols, int width_px, int height_px, lv_error *err);
void lv_figure_free(lv_figure *fig); /* NULL is allowed */
lv_status lv_figure_set_title(lv_figure *fig, const char *title);
/* Panel `index` (0-based, row-major), or NULL when out of range (recorded as an error). */
lv_panel *lv_figure_panel(lv_figure *fig, int index);
/* Scales every font (default 1). */
lv_status lv_figure_set_font_scale(lv_figure *fig, double scale);
/* Draws the figure into `path` in the format of its extension: PNG of exactly width x height
 * pixels, SVG or PDF of the same layout (vector, width x height points at 90 per inch).
 * LV_ERR_INPUT for any other extension, LV_ERR_IO when the file cannot be written (nothing is
 * left behind; missing folders are created), or the first error recorded while building.
 * (The name is historical: every format goes through it; lv_figure_save is the same.) */
lv_status lv_figure_save_png(lv_figure *fig, const char *path, lv_error *err);
lv_status lv_figure_save(lv_figure *fig, const char *path, lv_error *err);

/* Labels (copied; NULL keeps the current one). Include the unit: "time (s)". */
lv_status lv_panel_set_labels(lv_panel *p, const char *xlabel, const char *ylabel,
                              const char *title);
/* Axis limits; NaN for either end leaves that end automatic. */
lv_status lv_panel_set_xlim(lv_panel *p, double xmin, double xmax);
lv_status lv_panel_set_ylim(lv_panel *p, double ymin, double ymax);
/* Logarithmic y axis (values <= 0 are left out of the lines, like NaN). */
lv_status lv_panel_set_logy(lv_panel *p, int on);
lv_status lv_panel_set_grid(lv_panel *p, int on); /* default on */
lv_status lv_panel_set_legend(lv_panel *p, lv_legend_pos pos);

/* A series of n points; NaN values in x or y break the line there. style NULL: defaults. */
lv_status lv_panel_line(lv_panel *p, const double *x, const double *y, size_t n,
                        const lv_line_style *style);
/* Shortcut: solid line in the next palette colour with a legend label (NULL: none). */
lv_status lv_panel_plot(lv_panel *p, const double *x, const double *y, size_t n,
                        const char *label);
/* A shaded vertical band x0..x1 under the data, in a light version of `color`, with `label`
 * (NULL: none) written at its top. */
lv_status lv_panel_band(lv_panel *p, double x0, double x1, lv_color color, const char *label);
/* Full-height / full-width reference lines; style NULL: thin dashed black. */
lv_status lv_panel_vline(lv_panel *p, double x, const lv_line_style *style);
lv_status lv_panel_hline(lv_panel *p, double y, const lv_line_style *style);
/* A single marker at (x, y) (style NULL: red circle); its label goes into the legend. */
lv_status lv_panel_point(lv_panel *p, double x, double y, const lv_line_style *style);
/* Text at data coordinates (x, y); just = 0 left-aligned, 0.5 centred, 1 right-aligned at x;
 * the text is vertically centred on y. */
lv_status lv_panel_text(lv_panel *p, double x, double y, double just, const char *text);
/* Text at a position relative to the plot area: (0,0) bottom left, (1,1) top right. */
lv_status lv_panel_note(lv_panel *p, double fx, double fy, double just, const char *text);

/* A heat map of z on a regular grid: z[ix * ny + iy] is the value at (x[ix], y[iy]) (cell
 * centres, x and y increasing and evenly spaced, nx, ny >= 2): e.g. x = time, y = frequency,
 * z in dB. zmin/zmax: colour limits (NaN: from the finite data); values outside are clipped,
 * NaN cells are left white. colorbar_label: e.g. "PSD (dB re 1 (m/s²)²/Hz)", NULL for no
 * colour bar. One heat map per panel; lines added to the panel are drawn on top. */
lv_status lv_panel_heatmap(lv_panel *p, const double *x, size_t nx, const double *y, size_t ny,
                           const double *z, double zmin, double zmax, const char *colorbar_label);
lv_status lv_panel_set_colormap(lv_panel *p, lv_colormap cmap); /* default viridis */

#ifdef __cplusplus
}
#endif
#endif
