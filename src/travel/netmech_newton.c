/* The structured Newton matrix of the network mechanics for BDF (netmech.h;
 * the 1:1 form and its measurements: docs/model-travel.md section 9).
 *
 * With a_q ~ -M^-1 K (strain stiffness) and a_v ~ -M^-1 C (the point
 * dampers), the mechanical block of (I - gamma J) z = r reduces to
 *     (M + gamma C + gamma^2 K) z_v = M r_v - gamma K r_q,   z_q = r_q + gamma z_v,
 * one solve with the bordered matrix (coordinates dense, each span's interior
 * tridiagonal), O(nodes). The caller adds the drive's coupling on the sheave
 * coordinate (a diagonal term and a right-hand side) and forms z_q. The mass
 * blocks are copied at set-up: the right-hand sides in between overwrite the
 * spans' scratch. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "netmech.h"

typedef struct {
  double *td, *to, *mb[NM_NB];   /* mass blocks at set-up */
  double *sd, *so, *sb[NM_NB];   /* the blocks of S for the current gamma */
  double *rw, *cp, *x, *y[NM_NB];
  double mbb[NM_NB][NM_NB], k;   /* k = EA / (l h) */
} nw_span;

struct nm_newton {
  const nm_mech *m;
  nw_span sp[LV_NETWORK_MAX_SPANS];
  double *sheave_int;            /* ndof: M e_sheave, the sheave's row of M */
  double *mem;
};

#define NW_ARRAYS (7 + 3 * NM_NB)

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
    double **arr[7] = {&s->td, &s->to, &s->sd, &s->so, &s->rw, &s->cp, &s->x};
    for (int a = 0; a < 7; a++, p += nn) *arr[a] = p;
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

static double mapv(const nm_map *mp, const double *q) {
  double s = 0.0;
  for (int t = 0; t < mp->n; t++) s += mp->coef[t] * q[mp->coord[t]];
  return s;
}

/* Span k's part of S and of the right-hand side M r_v - gamma K r_q, condensed
 * onto the coordinates (A, b). */
static void span_system(nm_newton *nw, size_t k, double gamma, const double *rq,
                        const double *rv, double *A, double *b) {
  const nm_mech *m = nw->m;
  const nm_span *s = &m->span[k];
  nw_span *w = &nw->sp[k];
  const size_t ne = s->ne, nc = m->nc, o = s->off - 1;
  const double g2 = gamma * gamma, kk = w->k;
  const double sign[NM_NB] = {-1.0, 1.0, -1.0, 1.0}; /* dW_n / dp_B */
  double pq[NM_NB] = {0}, pv[NM_NB] = {0}, fb[NM_NB] = {0};
  for (int i = 0; i < s->nb; i++) {
    pq[s->act[i]] = mapv(&s->map[s->act[i]], rq);
    pv[s->act[i]] = mapv(&s->map[s->act[i]], rv);
  }
  double wn_q = 0.0;
  for (int B = 0; B < NM_NB; B++) wn_q += sign[B] * pq[B];
  /* interior rows: S blocks and the right-hand side */
  for (size_t j = 1; j < ne; j++) {
    w->sd[j] = w->td[j] + 2.0 * g2 * kk;
    w->so[j] = w->to[j] - g2 * kk; /* (j, j+1); the last is unused */
    double mv = w->td[j] * rv[o + j];
    if (j > 1) mv += w->to[j - 1] * rv[o + j - 1];
    if (j + 1 < ne) mv += w->to[j] * rv[o + j + 1];
    for (int i = 0; i < s->nb; i++) mv += w->mb[s->act[i]][j] * pv[s->act[i]];
    const double wl = j > 1 ? rq[o + j - 1] : 0.0, wr = j + 1 < ne ? rq[o + j + 1] : wn_q;
    w->rw[j] = mv - gamma * kk * (2.0 * rq[o + j] - wl - wr);
  }
  /* border: M part, and K through W_n (the last element: k (W_n - W_{ne-1})) */
  const double wlast = ne > 1 ? rq[o + ne - 1] : 0.0;
  for (int i = 0; i < s->nb; i++) {
    const int B = s->act[i];
    double mv = 0.0;
    for (int j = 0; j < s->nb; j++) mv += w->mbb[B][s->act[j]] * pv[s->act[j]];
    for (size_t j = 1; j < ne; j++) {
      mv += w->mb[B][j] * rv[o + j];
      w->sb[B][j] = w->mb[B][j] + (j + 1 == ne ? -g2 * kk * sign[B] : 0.0);
    }
    fb[B] = mv - gamma * kk * sign[B] * (wn_q - wlast);
  }
  /* condense: x = S_ii^-1 rw, y_B = S_ii^-1 sb_B */
  memcpy(w->x, w->rw, (ne + 1) * sizeof *w->x);
  nm_thomas(w->sd + 1, w->so + 1, w->cp + 1, ne - 1, w->x + 1);
  for (int i = 0; i < s->nb; i++) {
    const int B = s->act[i];
    memcpy(w->y[B], w->sb[B], (ne + 1) * sizeof *w->y[B]);
    nm_thomas(w->sd + 1, w->so + 1, w->cp + 1, ne - 1, w->y[B] + 1);
  }
  for (int i = 0; i < s->nb; i++) {
    const int B = s->act[i];
    const nm_map *mB = &s->map[B];
    double rb = fb[B];
    for (size_t j = 1; j < ne; j++) rb -= w->sb[B][j] * w->x[j];
    for (int t = 0; t < mB->n; t++) b[mB->coord[t]] += mB->coef[t] * rb;
    for (int jj = 0; jj < s->nb; jj++) {
      const int C = s->act[jj];
      const nm_map *mC = &s->map[C];
      double sbc = w->mbb[B][C] + g2 * kk * sign[B] * sign[C];
      for (size_t j = 1; j < ne; j++) sbc -= w->sb[B][j] * w->y[C][j];
      for (int t = 0; t < mB->n; t++)
        for (int u = 0; u < mC->n; u++)
          A[(size_t)mB->coord[t] * nc + (size_t)mC->coord[u]] += mB->coef[t] * mC->coef[u] * sbc;
    }
  }
}

int nm_newton_solve(nm_newton *nw, double gamma, const double *rq, const double *rv,
                    double sheave_diag, double sheave_rhs, double *zv) {
  const nm_mech *m = nw->m;
  const size_t nc = m->nc;
  double A[NM_MAXC * NM_MAXC] = {0}, b[NM_MAXC];
  lapack_int piv[NM_MAXC];
  for (size_t c = 0; c < nc; c++) {
    A[c * nc + c] = m->mass[c] + gamma * m->damper[c];
    b[c] = m->mass[c] * rv[c];
  }
  A[(size_t)m->sheave * nc + (size_t)m->sheave] += sheave_diag;
  b[m->sheave] += sheave_rhs;
  for (size_t k = 0; k < m->ns; k++) span_system(nw, k, gamma, rq, rv, A, b);
  if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)nc, 1, A, (lapack_int)nc, piv, b, 1) != 0)
    return -1;
  memcpy(zv, b, nc * sizeof *zv);
  for (size_t k = 0; k < m->ns; k++) {
    const nm_span *s = &m->span[k];
    const nw_span *w = &nw->sp[k];
    double pz[NM_NB] = {0};
    for (int i = 0; i < s->nb; i++) pz[s->act[i]] = mapv(&s->map[s->act[i]], b);
    for (size_t j = 1; j < s->ne; j++) {
      double v = w->x[j];
      for (int i = 0; i < s->nb; i++) v -= w->y[s->act[i]][j] * pz[s->act[i]];
      zv[s->off + j - 1] = v;
    }
  }
  return 0;
}
