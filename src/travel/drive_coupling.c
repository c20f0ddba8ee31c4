/* The drive's block of the structured Newton matrices and its coupling to
 * the sheave coordinate (drive_coupling.h). */
#include "drive_coupling.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int trv_drive_coupling_init(trv_drive_coupling *dc, const trv_system *sys, size_t sheave) {
  memset(dc, 0, sizeof *dc);
  if (sys->ndrive > TRV_DRIVE_MAX) return -1;
  dc->sys = *sys;
  dc->sheave = sheave;
  dc->lu_gamma = -1.0;
  dc->y1 = malloc(2 * sys->ny * sizeof *dc->y1);
  if (!dc->y1) return -1;
  dc->f1 = dc->y1 + sys->ny;
  return 0;
}

void trv_drive_coupling_free(trv_drive_coupling *dc) {
  free(dc->y1);
  dc->y1 = dc->f1 = NULL;
}

int trv_drive_coupling_setup(trv_drive_coupling *dc, double t, N_Vector yv, N_Vector fy,
                             const double *sheave_row) {
  const size_t d = dc->sys.ndrive, nd = dc->sys.nd, ny = dc->sys.ny, i0 = 2 * nd;
  const double *y = N_VGetArrayPointer(yv), *f0 = N_VGetArrayPointer(fy);
  N_Vector y1v = N_VMake_Serial((sunindextype)ny, dc->y1, yv->sunctx);
  N_Vector f1v = N_VMake_Serial((sunindextype)ny, dc->f1, yv->sunctx);
  if (!y1v || !f1v) {
    if (y1v) N_VDestroy(y1v);
    if (f1v) N_VDestroy(f1v);
    return -1;
  }
  int ret = 0;
  memcpy(dc->y1, y, ny * sizeof *y);
  for (size_t j = 0; j < d && ret == 0; j++) {
    const double yj = y[i0 + j], inc = sqrt(2.2e-16) * fmax(fabs(yj), 1e-3);
    dc->y1[i0 + j] = yj + inc;
    ret = dc->sys.rhs(t, y1v, f1v, dc->sys.user);
    dc->y1[i0 + j] = yj;
    for (size_t i = 0; i < d; i++) dc->jdd[i * d + j] = (dc->f1[i0 + i] - f0[i0 + i]) / inc;
    double gj = 0.0; /* the sheave's row of M times the change of the accelerations */
    for (size_t i = 0; i < nd; i++) gj += sheave_row[i] * (dc->f1[nd + i] - f0[nd + i]);
    dc->g[j] = gj / inc;
  }
  const size_t cols[2] = {dc->sheave, nd + dc->sheave};
  double *jcol[2] = {dc->jdq, dc->jdv};
  for (int c = 0; c < 2 && ret == 0; c++) {
    const size_t j = cols[c];
    const double yj = y[j], inc = sqrt(2.2e-16) * fmax(fabs(yj), c ? 1e-3 : 1e-2);
    dc->y1[j] = yj + inc;
    ret = dc->sys.rhs(t, y1v, f1v, dc->sys.user);
    dc->y1[j] = yj;
    for (size_t i = 0; i < d; i++) jcol[c][i] = (dc->f1[i0 + i] - f0[i0 + i]) / inc;
  }
  N_VDestroy(y1v);
  N_VDestroy(f1v);
  dc->lu_gamma = -1.0;
  return ret != 0 ? 1 : 0;
}

/* LU with partial pivoting of A = I - gamma J_dd (d x d). */
static void factor(trv_drive_coupling *dc, double gamma) {
  const size_t d = dc->sys.ndrive;
  double *a = dc->lu;
  for (size_t i = 0; i < d; i++)
    for (size_t j = 0; j < d; j++) a[i * d + j] = (i == j ? 1.0 : 0.0) - gamma * dc->jdd[i * d + j];
  for (size_t k = 0; k < d; k++) {
    size_t r = k;
    for (size_t i = k + 1; i < d; i++)
      if (fabs(a[i * d + k]) > fabs(a[r * d + k])) r = i;
    dc->piv[k] = (int)r;
    if (r != k)
      for (size_t j = 0; j < d; j++) {
        const double t = a[k * d + j];
        a[k * d + j] = a[r * d + j];
        a[r * d + j] = t;
      }
    const double pk = a[k * d + k];
    if (pk == 0.0) continue; /* singular: leaves that row's correction to the iteration */
    for (size_t i = k + 1; i < d; i++) {
      const double l = a[i * d + k] / pk;
      a[i * d + k] = l;
      for (size_t j = k + 1; j < d; j++) a[i * d + j] -= l * a[k * d + j];
    }
  }
  dc->lu_gamma = gamma;
}

static void solve(const trv_drive_coupling *dc, double *z) {
  const size_t d = dc->sys.ndrive;
  const double *a = dc->lu;
  for (size_t k = 0; k < d; k++) {
    const size_t r = (size_t)dc->piv[k];
    if (r != k) {
      const double t = z[k];
      z[k] = z[r];
      z[r] = t;
    }
    for (size_t i = k + 1; i < d; i++) z[i] -= a[i * d + k] * z[k];
  }
  for (size_t k = d; k-- > 0;) {
    for (size_t j = k + 1; j < d; j++) z[k] -= a[k * d + j] * z[j];
    if (a[k * d + k] != 0.0) z[k] /= a[k * d + k];
  }
}

void trv_drive_coupling_begin(trv_drive_coupling *dc, double gamma, const double *r, double *z,
                              double *diag, double *rhs) {
  const size_t nd = dc->sys.nd, i0 = 2 * nd, d = dc->sys.ndrive;
  if (gamma != dc->lu_gamma) factor(dc, gamma);
  memcpy(z + i0, r + i0, (dc->sys.ny - i0) * sizeof *z); /* work and dissipation: identity */
  for (size_t i = 0; i < d; i++) {
    z[i0 + i] += gamma * dc->jdq[i] * r[dc->sheave];
    dc->w[i] = gamma * (gamma * dc->jdq[i] + dc->jdv[i]);
  }
  solve(dc, z + i0);
  solve(dc, dc->w);
  *diag = *rhs = 0.0;
  for (size_t i = 0; i < d; i++) {
    *diag -= gamma * dc->g[i] * dc->w[i];
    *rhs += gamma * dc->g[i] * z[i0 + i];
  }
}

void trv_drive_coupling_end(const trv_drive_coupling *dc, double zv_sheave, double *z) {
  const size_t i0 = 2 * dc->sys.nd;
  for (size_t i = 0; i < dc->sys.ndrive; i++) z[i0 + i] += dc->w[i] * zv_sheave;
}
