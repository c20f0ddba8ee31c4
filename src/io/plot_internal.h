/* Private representation of a figure (include/liftvib/plot.h): everything the caller adds is
 * recorded here, and plot_render.c turns it into PLplot calls at save time. */
#ifndef LIFTVIB_PLOT_INTERNAL_H
#define LIFTVIB_PLOT_INTERNAL_H

#include <stddef.h>

#include "liftvib/plot.h"

typedef enum {
  PLOT_LINE,
  PLOT_VLINE,
  PLOT_HLINE,
  PLOT_POINT,
  PLOT_TEXT,
  PLOT_NOTE,
  PLOT_BAND
} plot_item_kind;

typedef struct {
  plot_item_kind kind;
  lv_line_style style; /* resolved: colour never AUTO for lines; style.label == label */
  char *label;         /* owned copy, NULL when none */
  char *text;          /* PLOT_TEXT, PLOT_NOTE, PLOT_BAND label */
  double *x, *y;       /* PLOT_LINE, owned copies */
  size_t n;
  double a, b;         /* vline x; hline y; point/text/note position; band x0..x1 */
  double just;         /* text justification */
  lv_color color;      /* band colour */
} plot_item;

struct lv_panel {
  lv_figure *fig;
  char *xlabel, *ylabel, *title;
  double xmin, xmax, ymin, ymax; /* NaN: automatic */
  int logy, grid;
  lv_legend_pos legend;
  lv_colormap cmap;
  plot_item *items;
  size_t n_items, cap_items;
  int next_color; /* palette position for LV_COLOR_AUTO lines */
  /* heat map */
  int has_heatmap;
  double *hx, *hy, *hz;
  size_t hnx, hny;
  double zmin, zmax;
  char *cblabel;
};

struct lv_figure {
  int rows, cols, width, height;
  char *title;
  double font_scale;
  lv_panel panels[LV_FIGURE_MAX_PANELS];
  lv_status status;              /* first error while building */
  char message[LV_ERROR_MSG_MAX];
};

/* Records the first building error in the figure; returns st. */
lv_status lv_plot_record_error(lv_figure *fig, lv_status st, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Draws the figure with PLplot into the file `file` (already known to be writable). */
lv_status lv_plot_render(const lv_figure *fig, const char *file, lv_plot_format format,
                         lv_error *err);

#endif
