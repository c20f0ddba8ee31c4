/* CSV and MAT of frequency sweeps: the format of `liftvib sweep --csv` / `--mat`
 * (docs/cli.md, docs/file-formats.md). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/csv.h"
#include "liftvib/mat.h"
#include "liftvib/modal.h"

lv_status lv_modal_sweep_table(const lv_sweep *sw, const lv_modal_model *models, size_t n,
                         lv_table **out, lv_error *err) {
  *out = NULL;
  if (n == 0) return lv_error_set(err, LV_ERR_INPUT, "no sweep to write");
  size_t ncols = 2, np = sw[0].n_points;
  for (size_t i = 0; i < n; i++) {
    if (sw[i].n_points != np)
      return lv_error_set(err, LV_ERR_INPUT, "sweeps have different numbers of positions");
    ncols += sw[i].n_modes;
  }
  lv_table *t = calloc(1, sizeof *t);
  if (t) {
    t->n_rows = np;
    t->names = calloc(ncols, sizeof *t->names);
    t->cols = calloc(ncols, sizeof *t->cols);
  }
  if (!t || !t->names || !t->cols) {
    lv_table_free(t);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  for (size_t c = 0; c < ncols; c++, t->n_cols++) {
    char name[32];
    const double *src = c == 0 ? sw[0].car_rope : c == 1 ? sw[0].counterweight_rope : NULL;
    size_t i = 0, m = c - 2; /* column c >= 2: mode m of sweep i */
    while (c >= 2 && m >= sw[i].n_modes) m -= sw[i++].n_modes;
    if (c < 2) snprintf(name, sizeof name, "%s", c == 0 ? "car_rope" : "counterweight_rope");
    else snprintf(name, sizeof name, "%s_f%zu", lv_modal_model_name(models[i]), m + 1);
    t->names[c] = strdup(name);
    t->cols[c] = malloc((np ? np : 1) * sizeof *t->cols[c]);
    if (!t->names[c] || !t->cols[c]) {
      t->n_cols++;
      lv_table_free(t);
      return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
    }
    for (size_t p = 0; p < np; p++)
      t->cols[c][p] = src ? src[p] : sw[i].frequency_hz[p * sw[i].n_modes + m];
  }
  *out = t;
  return LV_OK;
}

static lv_status write_columns(const char *path, int mat, const lv_sweep *sw,
                               const lv_modal_model *models, size_t n, lv_error *err) {
  lv_table *t;
  lv_status st = lv_modal_sweep_table(sw, models, n, &t, err);
  if (st != LV_OK) return st;
  const char *const *names = (const char *const *)t->names;
  const double *const *cols = (const double *const *)t->cols;
  if (mat) {
    const char **units = calloc(t->n_cols, sizeof *units);
    if (!units) {
      lv_table_free(t);
      return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
    }
    for (size_t j = 0; j < t->n_cols; j++) units[j] = j < 2 ? "m" : "Hz";
    lv_mat_struct s = {"sweep", names, cols, units, t->n_cols, t->n_rows, NULL, LV_MAT_AUTO};
    st = lv_mat_write(path, &s, err);
    free(units);
  } else {
    st = lv_csv_write_digits(path, names, cols, t->n_cols, t->n_rows, 12, err);
  }
  lv_table_free(t);
  return st;
}

lv_status lv_modal_sweep_write_csv(const char *path, const lv_sweep *sw, const lv_modal_model *models,
                             size_t n, lv_error *err) {
  return write_columns(path, 0, sw, models, n, err);
}

lv_status lv_modal_sweep_write_mat(const char *path, const lv_sweep *sw, const lv_modal_model *models,
                             size_t n, lv_error *err) {
  return write_columns(path, 1, sw, models, n, err);
}
