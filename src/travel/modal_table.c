/* The adaptive modal-damping table over the sheave position (modal_table.h). */
#include "modal_table.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#define MAX_NODES 65536
#define START_INTERVALS 16
#define MAX_DEPTH 16 /* finest interval: the travel range / 2^20 (with the start grid) */

static double dotn(const double *x, const double *y, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; i++) s += x[i] * y[i];
  return s;
}

/* The growing grid: nodes in increasing rho. */
typedef struct {
  const trv_modal_source *src;
  trv_modal_table *t;
  size_t cap, per, kw;
  double *w;      /* frequencies per node (kw) */
  double *stack;  /* one midpoint (per + kw) per bisection level */
  double *x, *zn; /* the midpoint's modes (kmax x nz) and |S x| (kmax) */
  double *f;      /* nz scratch */
  double h_min;
  lv_error *err;
} grid;

/* Force error of the interpolated operator at a midpoint per unit modal
 * velocity of the midpoint's own modes 1..kmax, relative to the mode's total
 * modal damping 2 zeta omega_k |z_k|. ya, yb: the nodes; ym: the midpoint. */
static double midpoint_error(const grid *g, const double *ya, const double *yb, const double *ym,
                             const double *om) {
  const trv_modal_source *s = g->src;
  const size_t nz = s->nz, nm = s->nm;
  double e = 0.0, *f = g->f;
  for (size_t k = 0; k < s->kmax; k++) {
    const double *x = g->x + k * nz;
    memset(f, 0, nz * sizeof *f);
    for (size_t j = 0; j < nm; j++) {
      const double pa = 0.5 * dotn(ya + j * nz, x, nz), pb = 0.5 * dotn(yb + j * nz, x, nz);
      const double pm = dotn(ym + j * nz, x, nz);
      for (size_t i = 0; i < nz; i++)
        f[i] += pa * ya[j * nz + i] + pb * yb[j * nz + i] - pm * ym[j * nz + i];
    }
    const double ref = 2.0 * s->zeta * om[k] * g->zn[k];
    if (ref > 0.0) e = fmax(e, sqrt(dotn(f, f, nz)) / ref);
  }
  return e;
}

/* An interval in which two of the modes 1..kmax come closer (relative gap at
 * the midpoint) than twice their frequency change across the interval does
 * not resolve that near-crossing (docs/model-damping.md). */
static bool near_crossing(size_t kmax, const double *oa, const double *ob, const double *om) {
  double sweep = 0.0, gap = INFINITY;
  for (size_t k = 0; k < kmax; k++) sweep = fmax(sweep, fabs(ob[k] - oa[k]) / om[k]);
  for (size_t k = 0; k + 1 < kmax; k++) gap = fmin(gap, (om[k + 1] - om[k]) / om[k]);
  return gap < 2.0 * sweep;
}

void trv_modal_table_free(trv_modal_table *t) {
  if (!t) return;
  free(t->rho);
  free(t->y);
  free(t->c);
  free(t);
}

static lv_status grid_push(grid *g, double rho, const double *y, const double *w) {
  trv_modal_table *t = g->t;
  if (t->nodes == g->cap) {
    const size_t cap = g->cap ? 2 * g->cap : 64;
    if (cap > MAX_NODES * 2)
      return lv_error_set(g->err, LV_ERR_NUMERIC,
                          "travel: modal damping table needs more than %d nodes", MAX_NODES);
    double *r = realloc(t->rho, cap * sizeof *r);
    if (r) t->rho = r;
    double *yy = r ? realloc(t->y, cap * g->per * sizeof *yy) : NULL;
    if (yy) t->y = yy;
    double *ww = yy ? realloc(g->w, cap * g->kw * sizeof *ww) : NULL;
    if (ww) g->w = ww;
    if (!ww) return lv_error_set(g->err, LV_ERR_NOMEM, "travel: out of memory (modal damping)");
    g->cap = cap;
  }
  t->rho[t->nodes] = rho;
  memcpy(t->y + t->nodes * g->per, y, g->per * sizeof *y);
  memcpy(g->w + t->nodes * g->kw, w, g->kw * sizeof *w);
  t->nodes++;
  return LV_OK;
}

/* The interval from the last node to (rb, yb, wb): bisected until the
 * midpoint error is below the tolerance; at the finest width an interval
 * across a near-crossing is accepted (counted), any other is an error. */
static lv_status refine(grid *g, double rb, const double *yb, const double *wb, int depth) {
  trv_modal_table *t = g->t;
  const trv_modal_source *s = g->src;
  const size_t per = g->per, kw = g->kw, ia = t->nodes - 1;
  const double ra = t->rho[ia], rm = 0.5 * (ra + rb);
  double *ym = g->stack + (size_t)depth * (per + kw), *wm = ym + per;
  lv_status st = s->point(s->ctx, rm, ym, wm, g->x, g->zn, g->err);
  if (st != LV_OK) return st;
  const double e = midpoint_error(g, t->y + ia * per, yb, ym, wm);
  if (e <= t->tol) {
    t->max_error = fmax(t->max_error, e);
    return grid_push(g, rb, yb, wb);
  }
  if (rb - ra <= g->h_min || depth >= MAX_DEPTH) {
    if (s->kmax > 1 && near_crossing(s->kmax, g->w + ia * kw, wb, wm)) {
      t->n_cross++;
      t->cross_error = fmax(t->cross_error, e);
      return grid_push(g, rb, yb, wb);
    }
    return lv_error_set(g->err, LV_ERR_NUMERIC,
                        "travel: modal damping table: error %.2e above %.1e at rho = %g m "
                        "(interval %.2e m)",
                        e, t->tol, rm, rb - ra);
  }
  if ((st = refine(g, rm, ym, wm, depth + 1)) != LV_OK) return st;
  return refine(g, rb, yb, wb, depth + 1);
}

/* Each node's damping operator C = sum_k y_k y_k' (symmetric, nz x nz). */
static double *operators(const trv_modal_table *t) {
  const size_t nz = t->nz, nm = t->nm;
  double *c = calloc(t->nodes * nz * nz, sizeof *c);
  if (!c) return NULL;
  for (size_t i = 0; i < t->nodes; i++) {
    const double *y = t->y + i * nm * nz;
    double *ci = c + i * nz * nz;
    for (size_t k = 0; k < nm; k++)
      for (size_t r = 0; r < nz; r++)
        for (size_t j = 0; j < nz; j++) ci[r * nz + j] += y[k * nz + r] * y[k * nz + j];
  }
  return c;
}

lv_status trv_modal_table_build(const trv_modal_source *src, double rho_min, double rho_max,
                                double tol, trv_modal_table **out, lv_error *err) {
  *out = NULL;
  const size_t nz = src->nz, kw = src->kw, per = src->nm * nz;
  grid g;
  memset(&g, 0, sizeof g);
  g.src = src;
  g.per = per;
  g.kw = kw;
  g.err = err;
  double *mem = calloc((MAX_DEPTH + 2) * (per + kw) + src->kmax * (nz + 1) + nz, sizeof *mem);
  trv_modal_table *t = calloc(1, sizeof *t);
  if (!mem || !t) {
    free(mem);
    free(t);
    return lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory (modal damping)");
  }
  g.stack = mem; /* MAX_DEPTH + 1 levels, then the start grid's node */
  double *yb = mem + (MAX_DEPTH + 1) * (per + kw), *wb = yb + per;
  g.x = wb + kw;
  g.zn = g.x + src->kmax * nz;
  g.f = g.zn + src->kmax;
  t->nz = nz;
  t->nm = src->nm;
  t->tol = tol;
  g.t = t;
  const bool single = !(rho_max > rho_min);
  const double h0 = single ? 0.0 : (rho_max - rho_min) / START_INTERVALS;
  g.h_min = h0 / (double)(1u << MAX_DEPTH) * 1.5;
  lv_status st = src->point(src->ctx, rho_min, yb, wb, g.x, g.zn, err);
  if (st == LV_OK) st = grid_push(&g, rho_min, yb, wb);
  for (int i = 1; st == LV_OK && !single && i <= START_INTERVALS; i++) {
    const double rb = i == START_INTERVALS ? rho_max : rho_min + h0 * i;
    st = src->point(src->ctx, rb, yb, wb, g.x, g.zn, err);
    if (st == LV_OK) st = refine(&g, rb, yb, wb, 0);
  }
  free(g.w);
  free(mem);
  if (st == LV_OK && nz < 2 * src->nm && !(t->c = operators(t)))
    st = lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory (modal damping)");
  if (st != LV_OK) {
    trv_modal_table_free(t);
    return st;
  }
  *out = t;
  return LV_OK;
}

/* Node index of the interval holding rho and the weight of its right node
 * (clamped to the table). */
static size_t locate(const trv_modal_table *t, double rho, size_t *hint, double *w) {
  const size_t nn = t->nodes;
  if (nn < 2 || rho <= t->rho[0]) {
    *w = 0.0;
    return 0;
  }
  if (rho >= t->rho[nn - 1]) {
    *w = 1.0;
    return nn - 2;
  }
  size_t lo = 0, hi = nn - 1; /* rho[lo] <= rho < rho[hi] */
  if (hint && *hint + 1 < nn && t->rho[*hint] <= rho && rho < t->rho[*hint + 1]) {
    lo = *hint; /* successive evaluations stay in one interval for many steps */
    hi = lo + 1;
  }
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    if (t->rho[mid] <= rho) lo = mid;
    else hi = mid;
  }
  if (hint) *hint = lo;
  *w = (rho - t->rho[lo]) / (t->rho[hi] - t->rho[lo]);
  return lo;
}

/* The force by the nodes' operators: C v at both nodes, blended (2 nz^2
 * products, against 4 nm nz by the modes: the 1:1 lab rig's N = 1 has
 * nz = nm = 4, half the work). The power v' C v from the same products. */
static double force_by_operators(const trv_modal_table *t, size_t i, double w, const double *v,
                                 double *f) {
  const size_t nz = t->nz;
  double power = 0.0;
  for (int side = 0; side < 2; side++) {
    const double wgt = side ? w : 1.0 - w;
    if (wgt == 0.0) continue;
    const double *c = t->c + (i + (size_t)side) * nz * nz;
    for (size_t r = 0; r < nz; r++) {
      const double cv = wgt * dotn(c + r * nz, v, nz);
      power += cv * v[r];
      if (f) f[r] -= cv;
    }
  }
  return power;
}

double trv_modal_table_force(const trv_modal_table *t, double rho, const double *v, double *f,
                             size_t *hint) {
  const size_t nz = t->nz, nm = t->nm, per = nm * nz;
  double w, power = 0.0;
  const size_t i = locate(t, rho, hint, &w);
  if (t->c) return force_by_operators(t, i, w, v, f);
  for (int side = 0; side < 2; side++) {
    const double wgt = side ? w : 1.0 - w;
    if (wgt == 0.0) continue;
    const double *y = t->y + (i + (size_t)side) * per;
    for (size_t k = 0; k < nm; k++) {
      const double *yk = y + k * nz, a = dotn(yk, v, nz);
      power += wgt * a * a;
      if (f) {
        const double s = wgt * a;
        for (size_t j = 0; j < nz; j++) f[j] -= s * yk[j];
      }
    }
  }
  return power;
}

void trv_modal_table_info(const trv_modal_table *t, lv_travel_modal_info *info) {
  memset(info, 0, sizeof *info);
  if (!t) return;
  info->nodes = t->nodes;
  info->modes = t->nm;
  info->rho_min = t->rho[0];
  info->rho_max = t->rho[t->nodes - 1];
  info->max_interp_error = t->max_error;
  info->crossing_intervals = t->n_cross;
  info->crossing_error = t->cross_error;
  info->iterations = t->iterations;
  info->min_interval = t->nodes < 2 ? 0.0 : (double)INFINITY;
  for (size_t i = 0; i + 1 < t->nodes; i++)
    info->min_interval = fmin(info->min_interval, t->rho[i + 1] - t->rho[i]);
}
