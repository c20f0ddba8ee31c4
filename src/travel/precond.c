/* Preconditioner of the BDF Newton systems (I - gamma J) z = r for the
 * matrix-free GMRES method (LV_TRAVEL_INTEGRATOR_BDF_GMRES). J is dense (the
 * inverse of the bordered mass matrix couples every node), but its dominant
 * part has the structure of the mechanics: with a_q ~ -M^-1 K (strain
 * stiffness) and a_v ~ -M^-1 C (dampers),
 *   z_q - gamma z_v = r_q,  gamma K z_q + (M + gamma C) z_v = M r_v,
 * so (M + gamma C + gamma^2 K) z_v = M r_v - gamma K r_q, z_q = r_q + gamma z_v:
 * one bordered tridiagonal solve (rho couples to every node, each side's
 * node block is tridiagonal) by the Schur complement on rho, O(N). The
 * drive states get the exact 2-5 x 2-5 diagonal block (I - gamma J_dd, J_dd
 * by differences of the right-hand side at set-up), and the drive couples to
 * the mechanics exactly where it does: the motor force on rho (g = dF_rho/dx_d)
 * and the drive's dependence on the shaft angle and speed (J_dq, J_dv, the
 * columns of rho and rho_dot), also by differences. With
 * A = I - gamma J_dd the drive correction is z_d = z_d0 + w z_v,rho,
 * z_d0 = A^-1 (r_d + gamma J_dq r_q,rho), w = gamma A^-1 (gamma J_dq + J_dv),
 * and the rho equation of the mechanics gains gamma g.z_d: the Schur
 * complement on rho takes -gamma g.w and its right-hand side gamma g.z_d0.
 * Without this coupling the modified Newton iteration converged only
 * linearly at large steps (the speed loop) and a lift at rest drifted by
 * the Newton residual. The neglected couplings (gyroscopic and transport
 * terms, gravity stiffness) are left to GMRES or to the modified Newton
 * iteration. docs/model-travel.md, section 9. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "travel_internal.h"

#define MAXD 8 /* drive states */

struct trv_prec {
  trv_mech *mech;
  trv_system sys; /* the runner's right-hand side */
  size_t n, nd, ndrive, ny;
  /* at set-up: mass matrix bands (side-major, 2 n each), stiffness EA/(l h) per side */
  double mrr, *b, *td, *to, kst[2], damper[2], kappa[2], c_sheave;
  /* drive block J_dd (row-major) and its LU of I - gamma J_dd */
  double jdd[MAXD * MAXD], lu[MAXD * MAXD], lu_gamma;
  /* drive-mechanics coupling: g (force on rho per drive state), J_dq, J_dv */
  double g[MAXD], jdq[MAXD], jdv[MAXD];
  int piv[MAXD];
  /* scratch */
  double *sd, *so, *sb, *cp, *x, *yv, *rw, *y1, *f1;
  double *mem;
};

trv_prec *trv_prec_create(trv_mech *mech, const trv_system *sys) {
  trv_prec *p = calloc(1, sizeof *p);
  if (!p) return NULL;
  p->mech = mech;
  p->sys = *sys;
  p->n = mech->n;
  p->nd = sys->nd;
  p->ndrive = sys->ndrive;
  p->ny = sys->ny;
  if (p->ndrive > MAXD) {
    free(p);
    return NULL;
  }
  const size_t m = 2 * p->n;
  p->mem = calloc(10 * m + 2 * p->ny, sizeof *p->mem);
  if (!p->mem) {
    free(p);
    return NULL;
  }
  double **arr[10] = {&p->b, &p->td, &p->to, &p->sd, &p->so, &p->sb, &p->cp, &p->x, &p->yv, &p->rw};
  for (size_t k = 0; k < 10; k++) *arr[k] = p->mem + k * m;
  p->y1 = p->mem + 10 * m;
  p->f1 = p->y1 + p->ny;
  p->lu_gamma = -1.0;
  return p;
}

void trv_prec_free(trv_prec *p) {
  if (!p) return;
  free(p->mem);
  free(p);
}

/* LU with partial pivoting of A = I - gamma J_dd (d x d). */
static void drive_factor(trv_prec *p, double gamma) {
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
    if (pk == 0.0) continue; /* singular: leaves that row's correction to GMRES */
    for (size_t i = k + 1; i < d; i++) {
      const double l = a[i * d + k] / pk;
      a[i * d + k] = l;
      for (size_t j = k + 1; j < d; j++) a[i * d + j] -= l * a[k * d + j];
    }
  }
  p->lu_gamma = gamma;
}

static void drive_solve(const trv_prec *p, double *z) {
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

int trv_prec_setup(double t, N_Vector yv, N_Vector fy, sunbooleantype jok, sunbooleantype *jcur,
                   double gamma, void *prec) {
  (void)jok;
  (void)gamma; /* the solve factors with its own gamma (O(N)) */
  trv_prec *p = prec;
  trv_mech *mech = p->mech;
  const double *y = N_VGetArrayPointer(yv);
  const size_t n = p->n;
  trv_mech_mass_bands(mech, y, &p->mrr, p->b, p->td, p->to);
  p->c_sheave = mech->c_sheave;
  for (int k = 0; k < 2; k++) {
    const trv_side *s = &mech->side[k];
    const double l = s->l0 - s->kappa * y[0];
    p->kst[k] = mech->ea / (l * s->h);
    p->damper[k] = s->damper;
    p->kappa[k] = s->kappa;
  }
  /* drive block and its coupling by forward differences of the right-hand side */
  const size_t d = p->ndrive, i0 = 2 * p->nd;
  const double *f0 = N_VGetArrayPointer(fy);
  N_Vector y1v = N_VMake_Serial((sunindextype)p->ny, p->y1, yv->sunctx);
  N_Vector f1v = N_VMake_Serial((sunindextype)p->ny, p->f1, yv->sunctx);
  if (!y1v || !f1v) {
    if (y1v) N_VDestroy(y1v);
    if (f1v) N_VDestroy(f1v);
    return -1;
  }
  int ret = 0;
  memcpy(p->y1, y, p->ny * sizeof *y);
  const size_t nd = p->nd, m = 2 * n;
  for (size_t j = 0; j < d && ret == 0; j++) {
    const double yj = y[i0 + j];
    const double inc = sqrt(2.2e-16) * fmax(fabs(yj), 1e-3);
    p->y1[i0 + j] = yj + inc;
    ret = p->sys.rhs(t, y1v, f1v, p->sys.user);
    p->y1[i0 + j] = yj;
    for (size_t i = 0; i < d; i++) p->jdd[i * d + j] = (p->f1[i0 + i] - f0[i0 + i]) / inc;
    /* the force: the rho row of M times the change of the accelerations */
    double gj = p->mrr * (p->f1[nd] - f0[nd]);
    for (size_t i = 0; i < m; i++) gj += p->b[i] * (p->f1[nd + 1 + i] - f0[nd + 1 + i]);
    p->g[j] = gj / inc;
  }
  /* the drive rows' dependence on rho (angle) and rho_dot (speed) */
  const size_t cols[2] = {0, nd};
  double *jcol[2] = {p->jdq, p->jdv};
  for (int c = 0; c < 2 && ret == 0; c++) {
    const size_t j = cols[c];
    const double yj = y[j];
    const double inc = sqrt(2.2e-16) * fmax(fabs(yj), c ? 1e-3 : 1e-2);
    p->y1[j] = yj + inc;
    ret = p->sys.rhs(t, y1v, f1v, p->sys.user);
    p->y1[j] = yj;
    for (size_t i = 0; i < d; i++) jcol[c][i] = (p->f1[i0 + i] - f0[i0 + i]) / inc;
  }
  N_VDestroy(y1v);
  N_VDestroy(f1v);
  if (ret != 0) return 1; /* recoverable: CVODE retries with a smaller step */
  p->lu_gamma = -1.0;
  *jcur = SUNTRUE;
  return 0;
}

int trv_prec_solve(double t, N_Vector yv, N_Vector fy, N_Vector rv, N_Vector zv, double gamma,
                   double delta, int lr, void *prec) {
  (void)t;
  (void)yv;
  (void)fy;
  (void)delta;
  (void)lr;
  trv_prec *p = prec;
  const size_t n = p->n, nd = p->nd, m = 2 * n;
  const double *r = N_VGetArrayPointer(rv);
  double *z = N_VGetArrayPointer(zv);
  const double *rq = r, *rvel = r + nd;
  const double g2 = gamma * gamma;
  /* S = M + gamma C + gamma^2 K and its right-hand side M r_v - gamma K r_q */
  double srr = p->mrr + gamma * (p->c_sheave + p->damper[0] + p->damper[1]);
  double rr = p->mrr * rvel[0];
  for (size_t i = 0; i < m; i++) rr += p->b[i] * rvel[1 + i];
  for (int k = 0; k < 2; k++) {
    const double ks = p->kst[k];
    const size_t o = (size_t)k * n;
    const double *wq = rq + 1 + o, *wv = rvel + 1 + o;
    for (size_t j = 0; j < n; j++) {
      const size_t i = o + j;
      const double kd = ks * ((j + 1 == n) ? 1.0 : 2.0);
      p->sd[i] = p->td[i] + g2 * kd;
      p->so[i] = p->to[i] - g2 * ks;
      p->sb[i] = p->b[i];
      double mv = p->b[i] * rvel[0] + p->td[i] * wv[j];
      double kq = kd * wq[j];
      if (j) {
        mv += p->to[i - 1] * wv[j - 1];
        kq -= ks * wq[j - 1];
      }
      if (j + 1 < n) {
        mv += p->to[i] * wv[j + 1];
        kq -= ks * wq[j + 1];
      }
      p->rw[i] = mv - gamma * kq;
    }
    /* end damper between rho and the end node */
    const size_t e = o + n - 1;
    p->sd[e] += gamma * p->damper[k];
    p->sb[e] -= gamma * p->kappa[k] * p->damper[k];
  }
  /* Thomas on each side for rw -> x and sb -> yv, then the Schur complement on rho */
  double schur = srr, rhs = rr;
  for (int k = 0; k < 2; k++) {
    const size_t o = (size_t)k * n;
    double *sd = p->sd + o, *so = p->so + o, *cp = p->cp + o, *x = p->x + o, *yy = p->yv + o;
    const double *sb = p->sb + o, *rw = p->rw + o;
    double piv = sd[0];
    cp[0] = (n > 1) ? so[0] / piv : 0.0;
    x[0] = rw[0] / piv;
    yy[0] = sb[0] / piv;
    for (size_t j = 1; j < n; j++) {
      piv = sd[j] - so[j - 1] * cp[j - 1];
      cp[j] = (j + 1 < n) ? so[j] / piv : 0.0;
      x[j] = (rw[j] - so[j - 1] * x[j - 1]) / piv;
      yy[j] = (sb[j] - so[j - 1] * yy[j - 1]) / piv;
    }
    for (size_t j = n - 1; j-- > 0;) {
      x[j] -= cp[j] * x[j + 1];
      yy[j] -= cp[j] * yy[j + 1];
    }
    for (size_t j = 0; j < n; j++) {
      schur -= sb[j] * yy[j];
      rhs -= sb[j] * x[j];
    }
  }
  /* the drive: z_d = z_d0 + w z_v,rho, and its force on the rho equation */
  const size_t i0 = 2 * nd, d = p->ndrive;
  if (gamma != p->lu_gamma) drive_factor(p, gamma);
  double w[MAXD];
  memcpy(z + i0, r + i0, (p->ny - i0) * sizeof *z); /* work and dissipation: identity */
  for (size_t i = 0; i < d; i++) {
    z[i0 + i] += gamma * p->jdq[i] * rq[0];
    w[i] = gamma * (gamma * p->jdq[i] + p->jdv[i]);
  }
  drive_solve(p, z + i0);
  drive_solve(p, w);
  for (size_t i = 0; i < d; i++) {
    schur -= gamma * p->g[i] * w[i];
    rhs += gamma * p->g[i] * z[i0 + i];
  }
  const double zr = rhs / schur;
  z[nd] = zr;
  for (size_t i = 0; i < m; i++) z[nd + 1 + i] = p->x[i] - p->yv[i] * zr;
  for (size_t i = 0; i < nd; i++) z[i] = rq[i] + gamma * z[nd + i];
  for (size_t i = 0; i < d; i++) z[i0 + i] += w[i] * zr;
  return 0;
}
