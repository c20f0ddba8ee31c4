/* The network mechanics at rest: the inextensible (rigid) motion and the
 * static equilibrium (netmech.h; docs/model-travel-network.md, section 6).
 *
 * With every rotation held, V is quadratic in the translations and the
 * interior nodes (the span lengths are fixed), so their equilibrium is one
 * linear solve with the stiffness in the same bordered form as the mass
 * matrix. A free pulley's rotation moves rope between its two spans and
 * enters V non-linearly (through the lengths): it is found by Newton's method
 * on the few free rotations around that solve. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "netmech.h"

lv_status nm_rigid_mode(const nm_mech *m, double *rate, lv_error *err) {
  const size_t nc = m->nc, ns = m->ns;
  if (ns + 1 != nc)
    return lv_error_set(err, LV_ERR_INPUT,
                        "travel: %zu spans and %zu coordinates: the inextensible motion is not "
                        "one-parametric",
                        ns, nc);
  /* per span: d/dt (u1 - u0) = 0, the sheave's rate moved to the right */
  double a[NM_MAXC * NM_MAXC] = {0}, b[NM_MAXC] = {0};
  lapack_int piv[NM_MAXC];
  for (size_t k = 0; k < ns; k++) {
    const nm_span *s = &m->span[k];
    for (int e = 0; e < s->n_sr; e++) { /* the terms of W_n = X1 - X0 - F0 + F1 */
      const int c = s->sr[e].coord;
      const double v = s->sr[e].ws;
      if (c == m->sheave) b[k] -= v;
      else a[k * ns + (size_t)(c < m->sheave ? c : c - 1)] += v;
    }
  }
  lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)ns, 1, a, (lapack_int)ns, piv, b, 1);
  if (info != 0)
    return lv_error_set(err, LV_ERR_INPUT, "travel: the network's inextensible motion is not "
                                           "determined by the sheave (singular kinematics)");
  for (size_t c = 0, i = 0; c < nc; c++) rate[c] = (int)c == m->sheave ? 1.0 : b[i++];
  return LV_OK;
}

/* One exact Newton step of the translations and interior nodes with the
 * rotations held: K dq = f. Returns -1 when K is singular. */
static int solve_held(nm_mech *m, double *q, double *f) {
  const size_t nc = m->nc;
  double S[NM_MAXC * NM_MAXC] = {0}, r[NM_MAXC];
  nm_force_at_rest(m, q, NULL, f);
  for (size_t c = 0; c < nc; c++) {
    r[c] = m->translation[c] ? f[c] : 0.0;
    if (!m->translation[c]) S[c * nc + c] = 1.0;
  }
  for (size_t k = 0; k < m->ns; k++) {
    nm_span *s = &m->span[k];
    const size_t ne = s->ne;
    const double kk = s->ea / (nm_span_length(m, k, q) * s->h);
    /* interior: (EA / l h) tridiag(-1, 2, -1); W_n couples to node ne-1 by -k */
    for (size_t j = 1; j < ne; j++) {
      s->td[j] = 2.0 * kk;
      s->to[j] = -kk;
      s->x[j] = f[s->off + j - 1];
      s->y[0][j] = j + 1 == ne ? -kk : 0.0;
    }
    nm_span_solve(s, s->x);
    nm_span_solve(s, s->y[0]);
    double d[NM_MAXC] = {0}; /* dW_n / dq_c = X1 - X0 (translations) */
    for (int t = 0; t < s->map[NM_X1].n; t++) d[s->map[NM_X1].coord[t]] += s->map[NM_X1].coef[t];
    for (int t = 0; t < s->map[NM_X0].n; t++) d[s->map[NM_X0].coord[t]] -= s->map[NM_X0].coef[t];
    const double last_x = ne > 1 ? s->x[ne - 1] : 0.0, last_y = ne > 1 ? s->y[0][ne - 1] : 0.0;
    const double sbb = kk - (ne > 1 ? -kk * last_y : 0.0), rb = -(ne > 1 ? -kk * last_x : 0.0);
    for (size_t c = 0; c < nc; c++) {
      if (d[c] == 0.0) continue;
      r[c] += d[c] * rb;
      for (size_t e = 0; e < nc; e++) S[c * nc + e] += d[c] * d[e] * sbb;
    }
  }
  if (trv_chol_solve(S, nc, r) != 0) return -1;
  for (size_t c = 0; c < nc; c++)
    if (m->translation[c]) q[c] += r[c];
  for (size_t k = 0; k < m->ns; k++) {
    nm_span *s = &m->span[k];
    double dwn = 0.0;
    for (int t = 0; t < s->map[NM_X1].n; t++) dwn += s->map[NM_X1].coef[t] * r[s->map[NM_X1].coord[t]];
    for (int t = 0; t < s->map[NM_X0].n; t++) dwn -= s->map[NM_X0].coef[t] * r[s->map[NM_X0].coord[t]];
    for (size_t j = 1; j < s->ne; j++) q[s->off + j - 1] += s->x[j] - s->y[0][j] * dwn;
  }
  return 0;
}

/* Residual of the free rotations (the generalised forces on them) after the
 * held solve at rotations phi. */
static int free_residual(nm_mech *m, double *q, double *f, const int *fr, size_t nf,
                         const double *phi, double *res) {
  for (size_t i = 0; i < nf; i++) q[fr[i]] = phi[i];
  /* two steps: the second removes the rounding of the first */
  if (solve_held(m, q, f) != 0 || solve_held(m, q, f) != 0) return -1;
  nm_force_at_rest(m, q, NULL, f);
  for (size_t i = 0; i < nf; i++) res[i] = f[fr[i]];
  return 0;
}

lv_status nm_static(nm_mech *m, double *q, double *holding_force, lv_error *err) {
  const size_t nd = m->ndof;
  double *f = calloc(nd, sizeof *f);
  if (!f) return lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory");
  memset(q, 0, nd * sizeof *q);
  int fr[NM_MAXC];
  size_t nf = 0;
  for (size_t c = 0; c < m->nc; c++)
    if (!m->translation[c] && (int)c != m->sheave) fr[nf++] = (int)c;
  double scale = 0.0; /* the weights: the force scale of the balance */
  for (size_t c = 0; c < m->nc; c++) scale += m->translation[c] ? m->mass[c] * m->g : 0.0;
  for (size_t k = 0; k < m->ns; k++) scale += m->span[k].mu * m->g * m->span[k].l0;
  double phi[NM_MAXC] = {0}, res[NM_MAXC], res2[NM_MAXC], jac[NM_MAXC * NM_MAXC];
  lv_status st = LV_OK;
  int it = 0;
  for (;; it++) {
    if (free_residual(m, q, f, fr, nf, phi, res) != 0) {
      st = lv_error_set(err, LV_ERR_NUMERIC, "travel: static equilibrium: singular stiffness");
      break;
    }
    double rmax = 0.0;
    for (size_t i = 0; i < nf; i++) rmax = fmax(rmax, fabs(res[i]));
    if (rmax <= 1e-12 * scale) break;
    if (it >= 30) {
      st = lv_error_set(err, LV_ERR_NUMERIC,
                        "travel: static equilibrium of the free pulleys did not converge "
                        "(residual %g N)",
                        rmax);
      break;
    }
    /* forward-difference Jacobian; the residual is nearly linear in phi */
    for (size_t j = 0; j < nf; j++) {
      const double d = 1e-7 * (1.0 + fabs(phi[j]));
      phi[j] += d;
      if (free_residual(m, q, f, fr, nf, phi, res2) != 0) {
        st = lv_error_set(err, LV_ERR_NUMERIC, "travel: static equilibrium: singular stiffness");
        break;
      }
      phi[j] -= d;
      for (size_t i = 0; i < nf; i++) jac[i * nf + j] = (res2[i] - res[i]) / d;
    }
    if (st != LV_OK) break;
    lapack_int piv[NM_MAXC];
    if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)nf, 1, jac, (lapack_int)nf, piv, res, 1) != 0) {
      st = lv_error_set(err, LV_ERR_NUMERIC, "travel: static equilibrium: singular pulleys");
      break;
    }
    for (size_t i = 0; i < nf; i++) phi[i] -= res[i];
  }
  if (st == LV_OK) {
    nm_force_at_rest(m, q, NULL, f);
    *holding_force = -f[m->sheave];
  }
  free(f);
  return st;
}
