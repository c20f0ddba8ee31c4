/* Figure file formats: chosen by the output's extension (.png, .svg, .pdf), each drawn by
 * PLplot's cairo device of that format (plot_render.c). */
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "liftvib/plot.h"

lv_plot_format lv_plot_format_of(const char *path) {
  const char *dot = path ? strrchr(path, '.') : NULL;
  const char *slash = path ? strrchr(path, '/') : NULL;
  if (!dot || (slash && dot < slash) || dot == path || (slash && dot == slash + 1))
    return LV_PLOT_FORMAT_UNKNOWN; /* no extension ("out", "dir/.png" is a hidden name) */
  if (strcasecmp(dot, ".png") == 0) return LV_PLOT_PNG;
  if (strcasecmp(dot, ".svg") == 0) return LV_PLOT_SVG;
  if (strcasecmp(dot, ".pdf") == 0) return LV_PLOT_PDF;
  return LV_PLOT_FORMAT_UNKNOWN;
}

const char *lv_plot_format_ext(lv_plot_format f) {
  switch (f) {
  case LV_PLOT_SVG: return ".svg";
  case LV_PLOT_PDF: return ".pdf";
  case LV_PLOT_PNG: return ".png";
  default: return "";
  }
}

lv_status lv_plot_check_path(const char *option, const char *path, lv_error *err) {
  if (lv_plot_format_of(path) != LV_PLOT_FORMAT_UNKNOWN) return LV_OK;
  return lv_error_set(err, LV_ERR_INPUT,
                      "%s %s: unknown figure format; the file name must end in .png, .svg or "
                      ".pdf",
                      option ? option : "plot", path ? path : "(none)");
}

lv_status lv_plot_prefix_path(const char *prefix, const char *what, char *buf, size_t size,
                              lv_error *err) {
  lv_plot_format f = lv_plot_format_of(prefix);
  size_t stem = strlen(prefix) - (f == LV_PLOT_FORMAT_UNKNOWN ? 0 : 4);
  if (f == LV_PLOT_FORMAT_UNKNOWN) f = LV_PLOT_PNG;
  int n = snprintf(buf, size, "%.*s-%s%s", (int)stem, prefix, what, lv_plot_format_ext(f));
  if (n < 0 || (size_t)n >= size)
    return lv_error_set(err, LV_ERR_INPUT, "plot prefix too long: %s", prefix);
  return LV_OK;
}
