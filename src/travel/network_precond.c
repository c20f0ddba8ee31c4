/* The structured Newton matrix of the network model for bdf-gmres and
 * bdf-structured (runner.h's optional operations): the mechanics' bordered
 * solve (netmech_newton.c) and, exactly as in the 1:1 form
 * (docs/model-travel.md section 9), the drive's own block and its coupling
 * to the sheave coordinate, both by differences of the runner's right-hand
 * side at set-up: the drive states get I - gamma J_dd (LU), the motor's
 * force on the sheave per drive state g = (M's sheave row) . d(qdd)/dx_d, and
 * the drive's dependence on the shaft angle and speed J_dq, J_dv. With
 * A = I - gamma J_dd: z_d = z_d0 + w z_v,sheave, z_d0 = A^-1 (r_d + gamma J_dq
 * r_q,sheave), w = gamma A^-1 (gamma J_dq + J_dv), and the sheave's equation
 * gains -gamma g.w on its diagonal and gamma g.z_d0 on its right-hand side. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "network_model.h"
#include "runner.h"

#define MAXD 8 /* drive states */

typedef struct {
  trv_network *model;
  trv_system sys;
  nm_newton *nw;
  size_t nd, ndrive, ny, sheave;
  double jdd[MAXD * MAXD], lu[MAXD * MAXD], lu_gamma;
  double g[MAXD], jdq[MAXD], jdv[MAXD];
  int piv[MAXD];
  double *y1, *f1, *zv;
  bool setup_done;
} net_prec;

void *trv_network_prec_create(void *model, const trv_system *sys);
void trv_network_prec_free(void *prec);
int trv_network_prec_setup(double t, N_Vector y, N_Vector fy, sunbooleantype jok,
                           sunbooleantype *jcur, double gamma, void *prec);
int trv_network_prec_solve(double t, N_Vector y, N_Vector fy, N_Vector r, N_Vector z,
                           double gamma, double delta, int lr, void *prec);

void trv_network_prec_free(void *pv) {
  net_prec *p = pv;
  if (!p) return;
  nm_newton_free(p->nw);
  free(p->y1);
  free(p);
}

void *trv_network_prec_create(void *model, const trv_system *sys) {
  trv_network *m = model;
  if (sys->ndrive > MAXD) return NULL;
  net_prec *p = calloc(1, sizeof *p);
  if (!p) return NULL;
  p->model = m;
  p->sys = *sys;
  p->nd = sys->nd;
  p->ndrive = sys->ndrive;
  p->ny = sys->ny;
  p->sheave = (size_t)m->mech.sheave;
  p->nw = nm_newton_create(&m->mech);
  p->y1 = malloc((2 * p->ny + p->nd) * sizeof *p->y1);
  if (!p->nw || !p->y1) {
    trv_network_prec_free(p);
    return NULL;
  }
  p->f1 = p->y1 + p->ny;
  p->zv = p->f1 + p->ny;
  p->lu_gamma = -1.0;
  return p;
}

/* LU with partial pivoting of A = I - gamma J_dd (d x d). */
static void drive_factor(net_prec *p, double gamma) {
  const size_t d = p->ndrive;
  double *a = p->lu;
  for (size_t i = 0; i < d; i++)
    for (size_t j = 0; j < d; j++) a[i * d + j] = (i == j ? 1.0 : 0.0) - gamma * p->jdd[i * d + j];
  for (size_t k = 0; k < d; k++) {
    size_t r = k;
    for (size_t i = k + 1; i < d; i++)
      if (fabs(a[i * d + k]) > fabs(a[r * d + k])) r = i;
    p->piv[k] = (int)r;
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
  p->lu_gamma = gamma;
}

static void drive_solve(const net_prec *p, double *z) {
  const size_t d = p->ndrive;
  const double *a = p->lu;
  for (size_t k = 0; k < d; k++) {
    const size_t r = (size_t)p->piv[k];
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

int trv_network_prec_setup(double t, N_Vector yv, N_Vector fy, sunbooleantype jok,
                           sunbooleantype *jcur, double gamma, void *prec) {
  (void)gamma; /* the solve factors with its own gamma (O(nodes)) */
  net_prec *p = prec;
  /* The integrator allows reuse (jok): the set-up holds no gamma, so the
   * matrix of the last set-up serves as it is, the Newton iteration
   * converging more slowly where the state moved (then it asks again with
   * jok false). */
  if (jok && p->setup_done) {
    *jcur = SUNFALSE;
    return 0;
  }
  const double *y = N_VGetArrayPointer(yv), *f0 = N_VGetArrayPointer(fy);
  nm_newton_setup(p->nw, &p->model->mech, y);
  const double *mrow = nm_newton_sheave_row(p->nw);
  const size_t d = p->ndrive, nd = p->nd, i0 = 2 * nd;
  N_Vector y1v = N_VMake_Serial((sunindextype)p->ny, p->y1, yv->sunctx);
  N_Vector f1v = N_VMake_Serial((sunindextype)p->ny, p->f1, yv->sunctx);
  if (!y1v || !f1v) {
    if (y1v) N_VDestroy(y1v);
    if (f1v) N_VDestroy(f1v);
    return -1;
  }
  int ret = 0;
  memcpy(p->y1, y, p->ny * sizeof *y);
  for (size_t j = 0; j < d && ret == 0; j++) {
    const double yj = y[i0 + j], inc = sqrt(2.2e-16) * fmax(fabs(yj), 1e-3);
    p->y1[i0 + j] = yj + inc;
    ret = p->sys.rhs(t, y1v, f1v, p->sys.user);
    p->y1[i0 + j] = yj;
    for (size_t i = 0; i < d; i++) p->jdd[i * d + j] = (p->f1[i0 + i] - f0[i0 + i]) / inc;
    double gj = 0.0; /* the sheave's row of M times the change of the accelerations */
    for (size_t i = 0; i < nd; i++) gj += mrow[i] * (p->f1[nd + i] - f0[nd + i]);
    p->g[j] = gj / inc;
  }
  const size_t cols[2] = {p->sheave, nd + p->sheave};
  double *jcol[2] = {p->jdq, p->jdv};
  for (int c = 0; c < 2 && ret == 0; c++) {
    const size_t j = cols[c];
    const double yj = y[j], inc = sqrt(2.2e-16) * fmax(fabs(yj), c ? 1e-3 : 1e-2);
    p->y1[j] = yj + inc;
    ret = p->sys.rhs(t, y1v, f1v, p->sys.user);
    p->y1[j] = yj;
    for (size_t i = 0; i < d; i++) jcol[c][i] = (p->f1[i0 + i] - f0[i0 + i]) / inc;
  }
  N_VDestroy(y1v);
  N_VDestroy(f1v);
  if (ret != 0) return 1; /* recoverable: CVODE retries with a smaller step */
  p->lu_gamma = -1.0;
  p->setup_done = true;
  *jcur = SUNTRUE;
  return 0;
}

int trv_network_prec_solve(double t, N_Vector yv, N_Vector fy, N_Vector rv, N_Vector zv,
                           double gamma, double delta, int lr, void *prec) {
  (void)t;
  (void)yv;
  (void)fy;
  (void)delta;
  (void)lr;
  net_prec *p = prec;
  const size_t nd = p->nd, i0 = 2 * nd, d = p->ndrive;
  const double *r = N_VGetArrayPointer(rv);
  double *z = N_VGetArrayPointer(zv);
  if (gamma != p->lu_gamma) drive_factor(p, gamma);
  double w[MAXD], diag = 0.0, rhs = 0.0;
  memcpy(z + i0, r + i0, (p->ny - i0) * sizeof *z); /* work and dissipation: identity */
  for (size_t i = 0; i < d; i++) {
    z[i0 + i] += gamma * p->jdq[i] * r[p->sheave];
    w[i] = gamma * (gamma * p->jdq[i] + p->jdv[i]);
  }
  drive_solve(p, z + i0);
  drive_solve(p, w);
  for (size_t i = 0; i < d; i++) {
    diag -= gamma * p->g[i] * w[i];
    rhs += gamma * p->g[i] * z[i0 + i];
  }
  if (nm_newton_solve(p->nw, gamma, r, r + nd, diag, rhs, p->zv) != 0) return 1;
  memcpy(z + nd, p->zv, nd * sizeof *z);
  for (size_t i = 0; i < nd; i++) z[i] = r[i] + gamma * p->zv[i];
  for (size_t i = 0; i < d; i++) z[i0 + i] += w[i] * p->zv[p->sheave];
  return 0;
}
