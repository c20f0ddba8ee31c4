/* A table of columns written as UFF datasets 58, one per column (include/liftvib/uff.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/uff.h"

/* Specific data type and unit exponents (length, force) of a liftvib unit label. */
static void classify(const char *unit, lv_uff_axis *a) {
  a->data_type = LV_UFF_DATA_GENERAL;
  if (strcmp(unit, "m/s^2") == 0) a->data_type = LV_UFF_DATA_ACCELERATION;
  else if (strcmp(unit, "m/s") == 0) a->data_type = LV_UFF_DATA_VELOCITY;
  else if (strcmp(unit, "m") == 0) a->data_type = LV_UFF_DATA_DISPLACEMENT;
  else if (strcmp(unit, "s") == 0) a->data_type = LV_UFF_DATA_TIME;
  else if (strcmp(unit, "Hz") == 0) a->data_type = LV_UFF_DATA_FREQUENCY;
  if (unit[0] == 'm' && (unit[1] == '\0' || unit[1] == '/')) a->len_exp = 1;
  if (strcmp(unit, "N m") == 0) a->len_exp = a->force_exp = 1;
}

lv_status lv_uff58_write_table(const char *path, const char *const names[],
                               const double *const cols[], const char *const units[],
                               size_t n_cols, size_t n_rows, int func_type, const char *id2,
                               int binary, lv_error *err) {
  if (n_cols < 2 || n_rows < 1)
    return lv_error_set(err, LV_ERR_INPUT, "UFF 58: need an abscissa and at least one column");
  const double *x = cols[0];
  double dx = n_rows > 1 ? (x[n_rows - 1] - x[0]) / (double)(n_rows - 1) : 1.0;
  int even = dx > 0.0;
  for (size_t i = 1; even && i < n_rows; i++) even = fabs(x[i] - x[i - 1] - dx) <= 1e-9 * dx;
  lv_uff58 *ds = calloc(n_cols - 1, sizeof *ds);
  if (!ds) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  for (size_t j = 1; j < n_cols; j++) {
    lv_uff58 *d = &ds[j - 1];
    lv_uff58_init(d);
    snprintf(d->id[0], sizeof d->id[0], "%s", names[j]);
    snprintf(d->id[1], sizeof d->id[1], "%s", id2 ? id2 : "liftvib");
    d->func_type = func_type;
    d->func_id = (int)j;
    d->rsp_node = (int)j;
    const char *ux = units && units[0] ? units[0] : "", *uy = units && units[j] ? units[j] : "";
    snprintf(d->axis[0].label, sizeof d->axis[0].label, "%s", names[0]);
    snprintf(d->axis[0].unit, sizeof d->axis[0].unit, "%s", ux[0] ? ux : "NONE");
    classify(ux, &d->axis[0]);
    snprintf(d->axis[1].label, sizeof d->axis[1].label, "%s", names[j]);
    snprintf(d->axis[1].unit, sizeof d->axis[1].unit, "%s", uy[0] ? uy : "NONE");
    classify(uy, &d->axis[1]);
    d->n = n_rows;
    d->even = even;
    d->x0 = x[0];
    d->dx = dx;
    d->x = (double *)x; /* borrowed: not freed below */
    d->re = (double *)cols[j];
  }
  lv_status st = lv_uff58_write(path, ds, n_cols - 1, binary, 0, err);
  free(ds);
  return st;
}

lv_status lv_uff58_write_waterfall(const char *path, const double *f, size_t nf,
                                   const double *z, size_t nz, const double *values,
                                   const char *name, const char *unit, const char *z_label,
                                   const char *z_unit, int func_type, const char *id2,
                                   int binary, lv_error *err) {
  if (nf < 1 || nz < 1) return lv_error_set(err, LV_ERR_INPUT, "UFF 58: an empty waterfall");
  double df = nf > 1 ? (f[nf - 1] - f[0]) / (double)(nf - 1) : 1.0;
  int even = df > 0.0;
  for (size_t j = 1; even && j < nf; j++) even = fabs(f[j] - f[j - 1] - df) <= 1e-9 * df;
  lv_uff58 *ds = calloc(nz, sizeof *ds);
  if (!ds) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  for (size_t i = 0; i < nz; i++) {
    lv_uff58 *d = &ds[i];
    lv_uff58_init(d);
    snprintf(d->id[0], sizeof d->id[0], "%s", name);
    snprintf(d->id[1], sizeof d->id[1], "%s", id2 ? id2 : "liftvib");
    d->func_type = func_type;
    d->func_id = (int)(i + 1);
    d->version = (int)(i + 1);
    snprintf(d->axis[0].label, sizeof d->axis[0].label, "f");
    snprintf(d->axis[0].unit, sizeof d->axis[0].unit, "Hz");
    classify("Hz", &d->axis[0]);
    snprintf(d->axis[1].label, sizeof d->axis[1].label, "%s", name);
    snprintf(d->axis[1].unit, sizeof d->axis[1].unit, "%s", unit && unit[0] ? unit : "NONE");
    classify(unit ? unit : "", &d->axis[1]);
    snprintf(d->axis[3].label, sizeof d->axis[3].label, "%s", z_label);
    snprintf(d->axis[3].unit, sizeof d->axis[3].unit, "%s", z_unit);
    classify(z_unit, &d->axis[3]);
    d->z = z[i];
    d->n = nf;
    d->even = even;
    d->x0 = f[0];
    d->dx = df;
    d->x = (double *)f;
    d->re = (double *)(values + i * nf);
  }
  lv_status st = lv_uff58_write(path, ds, nz, binary, 0, err);
  free(ds);
  return st;
}
