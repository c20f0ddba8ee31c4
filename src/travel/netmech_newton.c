/* The structured Newton matrix of the network mechanics for BDF (netmech.h;
 * its design and measurements: docs/model-travel.md section 9).
 *
 * With a_q ~ -M^-1 K (strain stiffness) and a_v ~ -M^-1 C (the point
 * dampers), the mechanical block of (I - gamma J) z = r reduces to
 *     (M + gamma C + gamma^2 K) z_v = M r_v - gamma K r_q,   z_q = r_q + gamma z_v,
 * one solve with the bordered matrix (coordinates dense, each span's interior
 * tridiagonal), O(nodes). The caller adds the drive's coupling on the sheave
 * coordinate (a diagonal term and a right-hand side) and forms z_q. The mass
 * blocks are copied at set-up: the right-hand sides in between overwrite the
 * spans' scratch. CVODE solves many right-hand sides with one gamma between
 * set-ups, so the factorisation (the spans' Thomas pivots, their condensed
 * border blocks, the coordinates' LU) is kept and redone only when gamma or
 * the drive's diagonal term changes: a solve is then two sweeps per span. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "netmech.h"

typedef struct {
  double *td, *to, *mb[NM_NB];   /* mass blocks at set-up */
  double *sd, *so, *sb[NM_NB];   /* the blocks of S for the current gamma */
  double *rw, *cp, *ip, *x, *y[NM_NB]; /* cp, ip: S_ii's Thomas factors */
  double mbb[NM_NB][NM_NB], k;   /* k = EA / (l h) */
} nw_span;

struct nm_newton {
  const nm_mech *m;
  nw_span sp[LV_NETWORK_MAX_SPANS];
  double *sheave_int;            /* ndof: M e_sheave, the sheave's row of M */
  double *mem;
  /* the factorisation, valid while `factored` and gamma, sheave_diag agree */
  bool factored;
  double gamma, sheave_diag;
  double lu[NM_MAXC * NM_MAXC];
  lapack_int piv[NM_MAXC];
};

#define NW_ARRAYS (8 + 3 * NM_NB)

nm_newton *nm_newton_create(const nm_mech *m) {
  nm_newton *nw = calloc(1, sizeof *nw);
  if (!nw) return NULL;
  nw->m = m;
  const size_t nn = m->ns ? m->span[0].ne + 1 : 1;
  nw->mem = calloc(m->ns * NW_ARRAYS * nn + m->ndof, sizeof *nw->mem);
  if (!nw->mem) {
    free(nw);
    return NULL;
  }
  double *p = nw->mem;
  for (size_t k = 0; k < m->ns; k++) {
    nw_span *s = &nw->sp[k];
    double **arr[8] = {&s->td, &s->to, &s->sd, &s->so, &s->rw, &s->cp, &s->ip, &s->x};
    for (int a = 0; a < 8; a++, p += nn) *arr[a] = p;
    for (int b = 0; b < NM_NB; b++) {
      s->mb[b] = p; p += nn;
      s->sb[b] = p; p += nn;
      s->y[b] = p; p += nn;
    }
  }
  nw->sheave_int = nw->mem + m->ns * NW_ARRAYS * nn;
  return nw;
}

void nm_newton_free(nm_newton *nw) {
  if (!nw) return;
  free(nw->mem);
  free(nw);
}

void nm_newton_setup(nm_newton *nw, nm_mech *m, const double *q) {
  nm_mass_at(m, q);
  nw->factored = false;
  const size_t nn = m->span[0].ne + 1;
  for (size_t k = 0; k < m->ns; k++) {
    const nm_span *s = &m->span[k];
    nw_span *w = &nw->sp[k];
    memcpy(w->td, s->td, nn * sizeof *w->td);
    memcpy(w->to, s->to, nn * sizeof *w->to);
    for (int i = 0; i < s->nb; i++) {
      const int B = s->act[i];
      memcpy(w->mb[B], s->mb[B], nn * sizeof *w->mb[B]);
      for (int j = 0; j < s->nb; j++) w->mbb[B][s->act[j]] = s->mbb[B][s->act[j]];
    }
    w->k = s->ea / (nm_span_length(m, k, q) * s->h);
  }
  double *e = calloc(m->ndof, sizeof *e);
  if (e) {
    e[m->sheave] = 1.0;
    nm_mass_apply(m, e, nw->sheave_int);
    free(e);
  }
}

const double *nm_newton_sheave_row(const nm_newton *nw) { return nw->sheave_int; }

/* Span k's part of S for gamma: its interior blocks factored (Thomas), the
 * border columns y_B = S_ii^-1 sb_B, and the condensed border block added to
 * the coordinates' matrix A. */
static void span_factor(nm_newton *nw, size_t k, double gamma, double *A) {
  const nm_mech *m = nw->m;
  const nm_span *s = &m->span[k];
  nw_span *w = &nw->sp[k];
  const size_t ne = s->ne, nc = m->nc;
  const double g2 = gamma * gamma, kk = w->k;
  for (size_t j = 1; j < ne; j++) {
    w->sd[j] = w->td[j] + 2.0 * g2 * kk;
    w->so[j] = w->to[j] - g2 * kk; /* (j, j+1); the last is unused */
  }
  nm_thomas_factor(w->sd + 1, w->so + 1, w->cp + 1, w->ip + 1, ne - 1);
  for (int i = 0; i < s->nb; i++) {
    const int B = s->act[i];
    for (size_t j = 1; j < ne; j++)
      w->sb[B][j] = w->mb[B][j] + (j + 1 == ne ? -g2 * kk * nm_wn_sign[B] : 0.0);
    memcpy(w->y[B], w->sb[B], (ne + 1) * sizeof *w->y[B]);
    nm_thomas_solve(w->so + 1, w->cp + 1, w->ip + 1, ne - 1, w->y[B] + 1);
  }
  for (int i = 0; i < s->nb; i++) {
    const int B = s->act[i];
    const nm_map *mB = &s->map[B];
    for (int jj = 0; jj < s->nb; jj++) {
      const int C = s->act[jj];
      const nm_map *mC = &s->map[C];
      double sbc = w->mbb[B][C] + g2 * kk * nm_wn_sign[B] * nm_wn_sign[C];
      for (size_t j = 1; j < ne; j++) sbc -= w->sb[B][j] * w->y[C][j];
      for (int t = 0; t < mB->n; t++)
        for (int u = 0; u < mC->n; u++)
          A[(size_t)mB->coord[t] * nc + (size_t)mC->coord[u]] += mB->coef[t] * mC->coef[u] * sbc;
    }
  }
}

/* Span k's part of the right-hand side M r_v - gamma K r_q, condensed onto
 * the coordinates (b) with the factors of span_factor. */
static void span_rhs(nm_newton *nw, size_t k, double gamma, const double *rq, const double *rv,
                     double *b) {
  const nm_mech *m = nw->m;
  const nm_span *s = &m->span[k];
  nw_span *w = &nw->sp[k];
  const size_t ne = s->ne, o = s->off - 1;
  const double kk = w->k;
  double pq[NM_NB] = {0}, pv[NM_NB] = {0};
  for (int i = 0; i < s->nb; i++) {
    pq[s->act[i]] = nm_map_value(&s->map[s->act[i]], rq);
    pv[s->act[i]] = nm_map_value(&s->map[s->act[i]], rv);
  }
  double wn_q = 0.0;
  for (int B = 0; B < NM_NB; B++) wn_q += nm_wn_sign[B] * pq[B];
  /* interior rows */
  const double *v = rv + o, *u = rq + o, gk = gamma * kk;
  double *x = w->x;
  for (size_t j = 1; j < ne; j++) {
    double mv = w->td[j] * v[j];
    if (j > 1) mv += w->to[j - 1] * v[j - 1];
    if (j + 1 < ne) mv += w->to[j] * v[j + 1];
    const double wl = j > 1 ? u[j - 1] : 0.0, wr = j + 1 < ne ? u[j + 1] : wn_q;
    x[j] = mv - gk * (2.0 * u[j] - wl - wr);
  }
  for (int i = 0; i < s->nb; i++) {
    const double *mb = w->mb[s->act[i]], p = pv[s->act[i]];
    for (size_t j = 1; j < ne; j++) x[j] += mb[j] * p;
  }
  nm_thomas_solve(w->so + 1, w->cp + 1, w->ip + 1, ne - 1, w->x + 1);
  /* border: M part, and K through W_n (the last element: k (W_n - W_{ne-1})) */
  const double wlast = ne > 1 ? rq[o + ne - 1] : 0.0;
  for (int i = 0; i < s->nb; i++) {
    const int B = s->act[i];
    const nm_map *mB = &s->map[B];
    double mv = 0.0;
    for (int j = 0; j < s->nb; j++) mv += w->mbb[B][s->act[j]] * pv[s->act[j]];
    for (size_t j = 1; j < ne; j++) mv += w->mb[B][j] * rv[o + j] - w->sb[B][j] * w->x[j];
    const double rb = mv - gamma * kk * nm_wn_sign[B] * (wn_q - wlast);
    for (int t = 0; t < mB->n; t++) b[mB->coord[t]] += mB->coef[t] * rb;
  }
}

/* The coordinates' matrix for gamma and its LU. */
static int factor(nm_newton *nw, double gamma, double sheave_diag) {
  const nm_mech *m = nw->m;
  const size_t nc = m->nc;
  memset(nw->lu, 0, sizeof nw->lu);
  for (size_t c = 0; c < nc; c++) nw->lu[c * nc + c] = m->mass[c] + gamma * m->damper[c];
  nw->lu[(size_t)m->sheave * nc + (size_t)m->sheave] += sheave_diag;
  for (size_t k = 0; k < m->ns; k++) span_factor(nw, k, gamma, nw->lu);
  nw->factored = false;
  /* column-major on the row-major array: the LU of A' (LAPACKE's row-major
   * interface would copy and transpose at every call), solved with 'T' */
  if (LAPACKE_dgetrf(LAPACK_COL_MAJOR, (lapack_int)nc, (lapack_int)nc, nw->lu, (lapack_int)nc,
                     nw->piv) != 0)
    return -1;
  nw->factored = true;
  nw->gamma = gamma;
  nw->sheave_diag = sheave_diag;
  return 0;
}

int nm_newton_solve(nm_newton *nw, double gamma, const double *rq, const double *rv,
                    double sheave_diag, double sheave_rhs, double *zv) {
  const nm_mech *m = nw->m;
  const size_t nc = m->nc;
  if (!nw->factored || gamma != nw->gamma || sheave_diag != nw->sheave_diag)
    if (factor(nw, gamma, sheave_diag) != 0) return -1;
  double b[NM_MAXC];
  for (size_t c = 0; c < nc; c++) b[c] = m->mass[c] * rv[c];
  b[m->sheave] += sheave_rhs;
  for (size_t k = 0; k < m->ns; k++) span_rhs(nw, k, gamma, rq, rv, b);
  if (LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'T', (lapack_int)nc, 1, nw->lu, (lapack_int)nc, nw->piv, b,
                     (lapack_int)nc) != 0)
    return -1;
  memcpy(zv, b, nc * sizeof *zv);
  for (size_t k = 0; k < m->ns; k++) {
    const nm_span *s = &m->span[k];
    const nw_span *w = &nw->sp[k];
    double pz[NM_NB] = {0};
    for (int i = 0; i < s->nb; i++) pz[s->act[i]] = nm_map_value(&s->map[s->act[i]], b);
    double *z = zv + s->off - 1; /* interior node j at z[j] */
    for (size_t j = 1; j < s->ne; j++) z[j] = w->x[j];
    for (int i = 0; i < s->nb; i++) {
      const double *y = w->y[s->act[i]], p = pz[s->act[i]];
      for (size_t j = 1; j < s->ne; j++) z[j] -= y[j] * p;
    }
  }
  return 0;
}
