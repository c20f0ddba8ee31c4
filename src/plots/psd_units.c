/* Axis labels of power spectral densities in the unit of the signal. liftvib's
 * time series are SI with the column names of docs/interfaces.md (simulate
 * CSV, imported recordings), so the unit follows from the name; a PSD axis
 * then reads "dB re 1 (m/s²)²/Hz" instead of a bare "unit²". */
#include <stdio.h>
#include <string.h>

#include "liftvib/plots.h"

static int starts(const char *s, const char *p) { return strncmp(s, p, strlen(p)) == 0; }

const char *lv_plot_column_unit(const char *column) {
  if (!column) return NULL;
  /* a "file:column" label (several files overlaid): the column part */
  const char *c = strrchr(column, ':');
  c = c ? c + 1 : column;
  if (starts(c, "a_") || strcmp(c, "acceleration") == 0) return "m/s²";
  if (starts(c, "v_") || strcmp(c, "speed") == 0) return "m/s";
  if (starts(c, "torque")) return "N m";
  if (starts(c, "i_")) return "A";
  if (starts(c, "omega")) return "rad/s";
  if (strstr(c, "rope")) return "m";
  return NULL;
}

void lv_plot_psd_db_label(const char *column, char *buf, size_t size) {
  const char *u = lv_plot_column_unit(column);
  if (u)
    snprintf(buf, size, "dB re 1 (%s)²/Hz", u);
  else
    snprintf(buf, size, "dB re 1 unit²/Hz");
}
