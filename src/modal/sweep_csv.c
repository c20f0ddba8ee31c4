/* CSV and MAT of frequency sweeps: the format of `liftvib sweep --csv` / `--mat`
 * (docs/cli.md, docs/file-formats.md). */
#include <stdio.h>
#include <stdlib.h>

#include "liftvib/csv.h"
#include "liftvib/mat.h"
#include "liftvib/modal.h"

static lv_status write_columns(const char *path, int mat, const lv_sweep *sw,
                               const lv_modal_model *models, size_t n, lv_error *err) {
  if (n == 0) return lv_error_set(err, LV_ERR_INPUT, "no sweep to write");
  size_t ncols = 2, np = sw[0].n_points;
  for (size_t i = 0; i < n; i++) {
    if (sw[i].n_points != np)
      return lv_error_set(err, LV_ERR_INPUT, "sweeps have different numbers of positions");
    ncols += sw[i].n_modes;
  }
  const char **names = calloc(ncols, sizeof *names);
  const double **cols = calloc(ncols, sizeof *cols);
  char (*buf)[32] = calloc(ncols, sizeof *buf);
  double *data = malloc((ncols - 2) * np * sizeof *data + 1);
  lv_status st = LV_OK;
  if (!names || !cols || !buf || !data) {
    st = lv_error_set(err, LV_ERR_NOMEM, "out of memory");
    goto done;
  }
  names[0] = "car_rope";
  cols[0] = sw[0].car_rope;
  names[1] = "counterweight_rope";
  cols[1] = sw[0].counterweight_rope;
  size_t c = 2;
  for (size_t i = 0; i < n; i++)
    for (size_t m = 0; m < sw[i].n_modes; m++, c++) {
      snprintf(buf[c], sizeof buf[c], "%s_f%zu", lv_modal_model_name(models[i]), m + 1);
      names[c] = buf[c];
      double *col = data + (c - 2) * np;
      for (size_t p = 0; p < np; p++) col[p] = sw[i].frequency_hz[p * sw[i].n_modes + m];
      cols[c] = col;
    }
  if (mat) {
    const char **units = calloc(ncols, sizeof *units);
    if (!units) {
      st = lv_error_set(err, LV_ERR_NOMEM, "out of memory");
      goto done;
    }
    for (size_t j = 0; j < ncols; j++) units[j] = j < 2 ? "m" : "Hz";
    lv_mat_struct s = {"sweep", names, cols, units, ncols, np, NULL, LV_MAT_AUTO};
    st = lv_mat_write(path, &s, err);
    free(units);
  } else {
    st = lv_csv_write_digits(path, names, cols, ncols, np, 12, err);
  }
done:
  free(names), free(cols), free(buf), free(data);
  return st;
}

lv_status lv_sweep_write_csv(const char *path, const lv_sweep *sw, const lv_modal_model *models,
                             size_t n, lv_error *err) {
  return write_columns(path, 0, sw, models, n, err);
}

lv_status lv_sweep_write_mat(const char *path, const lv_sweep *sw, const lv_modal_model *models,
                             size_t n, lv_error *err) {
  return write_columns(path, 1, sw, models, n, err);
}
