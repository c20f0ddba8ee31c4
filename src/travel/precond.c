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

#include "drive_coupling.h"
#include "travel_internal.h"

struct trv_prec {
  trv_mech *mech;
  size_t n, nd;
  /* at set-up: mass matrix bands (side-major, 2 n each), stiffness EA/(l h) per side */
  double mrr, *b, *td, *to, kst[2], damper[2], kappa[2], c_sheave;
  trv_drive_coupling dc; /* the drive's block and its coupling to rho */
  /* scratch; row: M's rho row (mrr, b) for the coupling */
  double *sd, *so, *sb, *cp, *x, *yv, *rw, *row;
  double *mem;
};

trv_prec *trv_prec_create(trv_mech *mech, const trv_system *sys) {
  trv_prec *p = calloc(1, sizeof *p);
  if (!p) return NULL;
  p->mech = mech;
  p->n = mech->n;
  p->nd = sys->nd;
  const size_t m = 2 * p->n;
  p->mem = calloc(11 * m + 1, sizeof *p->mem);
  if (!p->mem || trv_drive_coupling_init(&p->dc, sys, 0) != 0) {
    free(p->mem);
    free(p);
    return NULL;
  }
  double **arr[9] = {&p->b, &p->td, &p->to, &p->sd, &p->so, &p->sb, &p->cp, &p->x, &p->yv};
  for (size_t k = 0; k < 9; k++) *arr[k] = p->mem + k * m;
  p->rw = p->mem + 9 * m;
  p->row = p->mem + 10 * m; /* 1 + m values: row[0] = mrr, then b */
  return p;
}

void trv_prec_free(trv_prec *p) {
  if (!p) return;
  trv_drive_coupling_free(&p->dc);
  free(p->mem);
  free(p);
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
  /* the drive's block and its coupling, with M's rho row (mrr, b) */
  p->row[0] = p->mrr;
  memcpy(p->row + 1, p->b, 2 * n * sizeof *p->row);
  const int ret = trv_drive_coupling_setup(&p->dc, t, yv, fy, p->row);
  if (ret != 0) return ret; /* 1: recoverable, CVODE retries with a smaller step */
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
  double ddiag, drhs;
  trv_drive_coupling_begin(&p->dc, gamma, r, z, &ddiag, &drhs);
  schur += ddiag;
  rhs += drhs;
  const double zr = rhs / schur;
  z[nd] = zr;
  for (size_t i = 0; i < m; i++) z[nd + 1 + i] = p->x[i] - p->yv[i] * zr;
  for (size_t i = 0; i < nd; i++) z[i] = rq[i] + gamma * z[nd + i];
  trv_drive_coupling_end(&p->dc, zr, z);
  return 0;
}
