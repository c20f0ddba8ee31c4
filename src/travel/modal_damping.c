/* Modal damping of the LPM/FE travel model (docs/model-damping.md): the
 * lowest modal_modes elastic modes of the model's own stationary problem at
 * the current rope lengths get the extra modal damping
 * c_k = max(0, 2 zeta omega_k - c_kk^point), the same rule as the DPM's.
 *
 * Stationary problem at rho: the strain stiffness K (EA / l per element,
 * elongations only) and the mass matrix M0 of the undeformed rope at rest
 * (what the DPM's modal solver computes, discretised). With the rigid-body
 * coordinate eliminated (the elastic modes are M0-orthogonal to it), the
 * elongation part w of mode k solves K w = omega^2 S w, S = T - b b^T / m_rr
 * (Schur complement of the bordered mass matrix), and z_k = (M0 phi_k)_w =
 * S w_k; (M0 phi_k)_rho = 0, so the damping force
 * -sum_k c_k z_k (z_k . w_dot) acts on the elastic deformation only.
 *
 * The lowest modes come from subspace iteration with K^-1 (a prefix-sum
 * formula, O(N)) and S (tridiagonal plus rank one), warm-started from the
 * previous position: O(N) per position instead of a dense eigen-solve. The
 * table holds y_k = sqrt(c_k) z_k at the nodes of an adaptive grid over the
 * travel; between nodes the MATRIX C = sum y_k y_k^T is interpolated
 * linearly (a convex combination of the two nodes' operators: positive
 * semi-definite, and independent of the order of the modes within the
 * damped set, so modes need no tracking). An interval is bisected while the
 * error at its midpoint is above the tolerance (near-crossings excepted, see
 * below and the doc). */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/travel.h"
#include "travel_internal.h"

#define EXTRA_VECTORS 6   /* subspace beyond the damped modes: convergence ratio of mode
                             k is (omega_k / omega_{q+1})^2 per iteration */
#define MAX_ITER 2000
#define RES_TOL 1e-8      /* relative residual |K x - w^2 S x| / (w^2 |S x|) */
#define MAX_NODES 65536

double lv_travel_modal_excess(const lv_installation *inst, double omega, double delta,
                              double v_car, double v_cw) {
  const double cpt = inst->damping.car_guides * v_car * v_car +
                     inst->damping.counterweight_guides * v_cw * v_cw +
                     inst->damping.sheave * delta * delta;
  return fmax(0.0, 2.0 * inst->damping.modal_ratio * omega - cpt);
}

size_t lv_travel_modal_count(const lv_installation *inst, size_t available) {
  const size_t k = inst->damping.modal_modes > 0 ? (size_t)inst->damping.modal_modes
                                                 : (size_t)LV_DAMPING_MODAL_MODES_DEFAULT;
  return k < available ? k : available;
}

/* Operators of the stationary problem at one position. */
typedef struct {
  trv_mech *m;
  const lv_installation *inst;
  size_t n, n2, nm, q;
  double mrr, *b, *td, *to, lh_ea[2]; /* l h / EA per side */
  /* subspace: X, Y, SX (q x n2 each), Ritz problem */
  double *X, *Y, *Z, *SY, *kr, *sr, *theta, *theta_old;
  bool warm;
  size_t iters;
} eig_ctx;

static void apply_S(const eig_ctx *c, const double *x, double *y) {
  const size_t n = c->n;
  double bx = 0.0;
  for (size_t i = 0; i < c->n2; i++) bx += c->b[i] * x[i];
  for (int s = 0; s < 2; s++) {
    const size_t o = (size_t)s * n;
    for (size_t j = 0; j < n; j++) {
      double v = c->td[o + j] * x[o + j];
      if (j) v += c->to[o + j - 1] * x[o + j - 1];
      if (j + 1 < n) v += c->to[o + j] * x[o + j + 1];
      y[o + j] = v;
    }
  }
  const double f = bx / c->mrr;
  for (size_t i = 0; i < c->n2; i++) y[i] -= c->b[i] * f;
}

/* y = K^-1 x: per side K = (EA / (l h)) K0, K0 = tridiag(-1, 2, -1) with last
 * diagonal 1 (fixed at the sheave, free at the body), (K0^-1)_ij = min(i, j). */
static void solve_K(const eig_ctx *c, const double *x, double *y) {
  const size_t n = c->n;
  for (int s = 0; s < 2; s++) {
    const double *xs = x + (size_t)s * n;
    double *ys = y + (size_t)s * n;
    double suf = 0.0;
    for (size_t j = 0; j < n; j++) suf += xs[j];
    double pre = 0.0;
    for (size_t j = 0; j < n; j++) { /* 1-based index i = j + 1 */
      pre += (double)(j + 1) * xs[j];
      suf -= xs[j];
      ys[j] = c->lh_ea[s] * (pre + (double)(j + 1) * suf);
    }
  }
}

static void apply_K(const eig_ctx *c, const double *x, double *y) {
  const size_t n = c->n;
  for (int s = 0; s < 2; s++) {
    const double *xs = x + (size_t)s * n;
    double *ys = y + (size_t)s * n;
    const double k = 1.0 / c->lh_ea[s];
    for (size_t j = 0; j < n; j++) {
      double v = ((j + 1 == n) ? 1.0 : 2.0) * xs[j];
      if (j) v -= xs[j - 1];
      if (j + 1 < n) v -= xs[j + 1];
      ys[j] = k * v;
    }
  }
}

static double dotn(const double *x, const double *y, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; i++) s += x[i] * y[i];
  return s;
}

/* Operators at rho from the mechanics' own mass bands at w = 0, rest. */
static void set_position(eig_ctx *c, double rho) {
  trv_mech *m = c->m;
  double *q0 = c->SY; /* ndof = n2 + 1 <= q n2 scratch */
  memset(q0, 0, (c->n2 + 1) * sizeof *q0);
  q0[0] = rho;
  trv_mech_mass_bands(m, q0, &c->mrr, c->b, c->td, c->to);
  for (int s = 0; s < 2; s++) {
    const double l = m->side[s].l0 - m->side[s].kappa * rho;
    c->lh_ea[s] = l * m->side[s].h / m->ea;
  }
}

/* The lowest q modes at the current position into X (S-orthonormal) and
 * theta (omega^2, ascending). */
static lv_status eig_solve(eig_ctx *c, double rho, lv_error *err) {
  const size_t n2 = c->n2, q = c->q, kmax = c->nm + (c->nm < q ? 1 : 0);
  if (!c->warm) { /* deterministic pseudo-random start (any start without a gap converges) */
    unsigned long long r = 0x9E3779B97F4A7C15ull;
    for (size_t i = 0; i < q * n2; i++) {
      r = r * 6364136223846793005ull + 1442695040888963407ull;
      c->X[i] = (double)(r >> 11) / 9007199254740992.0 - 0.5;
    }
  }
  for (size_t it = 0; it < MAX_ITER; it++) {
    c->iters++;
    for (size_t k = 0; k < q; k++) {
      apply_S(c, c->X + k * n2, c->Z + k * n2);
      solve_K(c, c->Z + k * n2, c->Y + k * n2);
    }
    for (size_t k = 0; k < q; k++) apply_S(c, c->Y + k * n2, c->SY + k * n2);
    /* Rayleigh-Ritz: K Y = S X = Z, so Y^T K Y = Y^T Z */
    for (size_t a = 0; a < q; a++)
      for (size_t bb = a; bb < q; bb++) {
        const double kab = 0.5 * (dotn(c->Y + a * n2, c->Z + bb * n2, n2) +
                                  dotn(c->Y + bb * n2, c->Z + a * n2, n2));
        const double sab = 0.5 * (dotn(c->Y + a * n2, c->SY + bb * n2, n2) +
                                  dotn(c->Y + bb * n2, c->SY + a * n2, n2));
        c->kr[a * q + bb] = c->kr[bb * q + a] = kab;
        c->sr[a * q + bb] = c->sr[bb * q + a] = sab;
      }
    lapack_int info = LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'V', 'U', (lapack_int)q, c->kr,
                                    (lapack_int)q, c->sr, (lapack_int)q, c->theta);
    if (info != 0)
      return lv_error_set(err, LV_ERR_NUMERIC,
                          "travel: modal damping: Ritz problem failed at rho = %g m (LAPACK %d)",
                          rho, (int)info);
    /* X = Y V (V in the columns of kr) */
    for (size_t k = 0; k < q; k++) {
      double *x = c->X + k * n2;
      memset(x, 0, n2 * sizeof *x);
      for (size_t a = 0; a < q; a++) {
        const double v = c->kr[a * q + k];
        const double *y = c->Y + a * n2;
        for (size_t i = 0; i < n2; i++) x[i] += v * y[i];
      }
    }
    /* converged when the residuals of the damped modes and the first
     * undamped one are small (the Ritz values converge twice as fast as the
     * vectors, so they are no criterion) */
    double res = 0.0;
    for (size_t k = 0; k < kmax; k++) {
      double *kx = c->Z, *sx = c->SY; /* scratch: rows 0 (recomputed next iteration) */
      apply_K(c, c->X + k * n2, kx);
      apply_S(c, c->X + k * n2, sx);
      double r = 0.0, sn = 0.0;
      for (size_t i = 0; i < n2; i++) {
        const double d = kx[i] - c->theta[k] * sx[i];
        r += d * d;
        sn += sx[i] * sx[i];
      }
      res = fmax(res, sqrt(r) / (c->theta[k] * sqrt(sn)));
    }
    if (res <= RES_TOL) break;
    if (it + 1 == MAX_ITER)
      return lv_error_set(err, LV_ERR_NUMERIC,
                          "travel: modal damping: modes not converged at rho = %g m "
                          "(residual %.2e after %d iterations)",
                          rho, res, MAX_ITER);
  }
  c->warm = true;
  return LV_OK;
}

/* One position: the damped operators y_k = sqrt(c_k) z_k (nm x n2) and the
 * frequencies omega (rad/s, nm + 1 values when available). */
static lv_status modal_point(eig_ctx *c, double rho, double *y, double *omega, lv_error *err) {
  set_position(c, rho);
  lv_status st = eig_solve(c, rho, err);
  if (st != LV_OK) return st;
  const size_t n = c->n, n2 = c->n2;
  for (size_t k = 0; k < c->nm + (c->nm < c->q ? 1 : 0); k++) omega[k] = sqrt(fmax(c->theta[k], 0.0));
  for (size_t k = 0; k < c->nm; k++) {
    const double *x = c->X + k * n2;
    double *z = y + k * n2;
    apply_S(c, x, z);
    const double delta = -dotn(c->b, x, n2) / c->mrr; /* rho part of the full mode */
    const double ck = lv_travel_modal_excess(c->inst, omega[k], delta, delta - x[n - 1],
                                             -delta - x[n2 - 1]);
    const double sc = sqrt(ck);
    for (size_t i = 0; i < n2; i++) z[i] *= sc;
  }
  return LV_OK;
}

/* Force error of the interpolated operator at a midpoint per unit modal
 * velocity of the midpoint's own modes 1..nm+1, relative to the mode's total
 * modal damping 2 zeta omega_k |z_k|. ya, yb: the nodes; ym: the midpoint. */
static double midpoint_error(const eig_ctx *c, const double *ya, const double *yb,
                             const double *ym, const double *om, double *f) {
  const size_t n2 = c->n2, nm = c->nm;
  const size_t kmax = nm + (nm < c->q ? 1 : 0);
  double e = 0.0;
  for (size_t k = 0; k < kmax; k++) {
    const double *x = c->X + k * n2;
    memset(f, 0, n2 * sizeof *f);
    for (size_t j = 0; j < nm; j++) {
      const double pa = 0.5 * dotn(ya + j * n2, x, n2), pb = 0.5 * dotn(yb + j * n2, x, n2);
      const double pm = dotn(ym + j * n2, x, n2);
      for (size_t i = 0; i < n2; i++)
        f[i] += pa * ya[j * n2 + i] + pb * yb[j * n2 + i] - pm * ym[j * n2 + i];
    }
    double *z = c->Z; /* S x */
    apply_S(c, x, z);
    const double ref = 2.0 * c->inst->damping.modal_ratio * om[k] * sqrt(dotn(z, z, n2));
    if (ref > 0.0) e = fmax(e, sqrt(dotn(f, f, n2)) / ref);
  }
  return e;
}

/* An interval in which two of the modes 1..nm+1 come closer (relative gap at
 * the midpoint) than twice their frequency change across the interval does
 * not resolve that near-crossing (docs/model-damping.md). */
static bool near_crossing(size_t kmax, const double *oa, const double *ob, const double *om) {
  double sweep = 0.0, gap = INFINITY;
  for (size_t k = 0; k < kmax; k++) sweep = fmax(sweep, fabs(ob[k] - oa[k]) / om[k]);
  for (size_t k = 0; k + 1 < kmax; k++) gap = fmin(gap, (om[k + 1] - om[k]) / om[k]);
  return gap < 2.0 * sweep;
}

void trv_modal_free(trv_modal *md) {
  if (!md) return;
  free(md->rho);
  free(md->y);
  free(md);
}

/* The growing grid: nodes in increasing rho. */
typedef struct {
  eig_ctx *c;
  trv_modal *md;
  size_t cap, per, kw, kmax;
  double *w;      /* frequencies per node (kw) */
  double *stack;  /* one midpoint (per + kw) per bisection level */
  double *f;      /* n2 scratch */
  double h_min;
  lv_error *err;
} grid;

static lv_status grid_push(grid *g, double rho, const double *y, const double *w) {
  trv_modal *md = g->md;
  if (md->nodes == g->cap) {
    const size_t cap = g->cap ? 2 * g->cap : 64;
    if (cap > MAX_NODES * 2)
      return lv_error_set(g->err, LV_ERR_NUMERIC,
                          "travel: modal damping table needs more than %d nodes", MAX_NODES);
    double *r = realloc(md->rho, cap * sizeof *r);
    if (r) md->rho = r;
    double *yy = r ? realloc(md->y, cap * g->per * sizeof *yy) : NULL;
    if (yy) md->y = yy;
    double *ww = yy ? realloc(g->w, cap * g->kw * sizeof *ww) : NULL;
    if (ww) g->w = ww;
    if (!ww) return lv_error_set(g->err, LV_ERR_NOMEM, "travel: out of memory (modal damping)");
    g->cap = cap;
  }
  md->rho[md->nodes] = rho;
  memcpy(md->y + md->nodes * g->per, y, g->per * sizeof *y);
  memcpy(g->w + md->nodes * g->kw, w, g->kw * sizeof *w);
  md->nodes++;
  return LV_OK;
}

/* The interval from the last node to (rb, yb, wb): bisected until the
 * midpoint error is below the tolerance; at the finest width an interval
 * across a near-crossing is accepted (counted), any other is an error. */
static lv_status refine(grid *g, double rb, const double *yb, const double *wb, int depth) {
  trv_modal *md = g->md;
  const size_t per = g->per, kw = g->kw;
  const size_t ia = md->nodes - 1;
  const double ra = md->rho[ia], rm = 0.5 * (ra + rb);
  double *ym = g->stack + (size_t)depth * (per + kw), *wm = ym + per;
  lv_status st = modal_point(g->c, rm, ym, wm, g->err);
  if (st != LV_OK) return st;
  const double e = midpoint_error(g->c, md->y + ia * per, yb, ym, wm, g->f);
  if (e <= md->tol) {
    md->max_error = fmax(md->max_error, e);
    return grid_push(g, rb, yb, wb);
  }
  if (rb - ra <= g->h_min) {
    if (g->kmax > 1 && near_crossing(g->kmax, g->w + ia * kw, wb, wm)) {
      md->n_cross++;
      md->cross_error = fmax(md->cross_error, e);
      return grid_push(g, rb, yb, wb);
    }
    return lv_error_set(g->err, LV_ERR_NUMERIC,
                        "travel: modal damping table: error %.2e above %.1e at rho = %g m "
                        "(interval %.2e m)",
                        e, md->tol, rm, rb - ra);
  }
  if ((st = refine(g, rm, ym, wm, depth + 1)) != LV_OK) return st;
  return refine(g, rb, yb, wb, depth + 1);
}

#define START_INTERVALS 16
#define MAX_DEPTH 16 /* finest interval: the travel range / 2^20 (with the start grid) */

lv_status trv_modal_build(trv_mech *m, const lv_installation *inst, double rho_min,
                          double rho_max, double tol, trv_modal **out, lv_error *err) {
  *out = NULL;
  const size_t n = m->n, n2 = 2 * n;
  const size_t nm = lv_travel_modal_count(inst, n2);
  if (nm == 0 || !(inst->damping.modal_ratio > 0.0)) return LV_OK; /* nothing to add */
  eig_ctx c;
  memset(&c, 0, sizeof c);
  c.m = m;
  c.inst = inst;
  c.n = n;
  c.n2 = n2;
  c.nm = nm;
  c.q = nm + EXTRA_VECTORS < n2 ? nm + EXTRA_VECTORS : n2;
  const size_t q = c.q, kw = nm + 1, per = nm * n2;
  grid g;
  memset(&g, 0, sizeof g);
  g.c = &c;
  g.per = per;
  g.kw = kw;
  g.kmax = nm + (nm < q ? 1 : 0);
  g.err = err;
  double *mem = calloc(3 * n2 + 4 * q * n2 + 2 * q * q + q + n2 + (MAX_DEPTH + 2) * (per + kw),
                       sizeof *mem);
  trv_modal *md = calloc(1, sizeof *md);
  lv_status st = LV_OK;
  if (!mem || !md) {
    free(mem);
    free(md);
    return lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory (modal damping)");
  }
  double *p = mem;
  c.b = p; p += n2;
  c.td = p; p += n2;
  c.to = p; p += n2;
  c.X = p; p += q * n2;
  c.Y = p; p += q * n2;
  c.Z = p; p += q * n2;
  c.SY = p; p += q * n2;
  c.kr = p; p += q * q;
  c.sr = p; p += q * q;
  c.theta = p; p += q;
  g.f = p; p += n2;
  g.stack = p; /* MAX_DEPTH + 1 levels, then the start grid's node */
  double *yb = p + (MAX_DEPTH + 1) * (per + kw), *wb = yb + per;
  md->n2 = n2;
  md->nm = nm;
  md->tol = tol;
  g.md = md;
  const bool single = !(rho_max > rho_min);
  const double h0 = single ? 0.0 : (rho_max - rho_min) / START_INTERVALS;
  g.h_min = h0 / (double)(1u << MAX_DEPTH) * 1.5;
  if ((st = modal_point(&c, rho_min, yb, wb, err)) != LV_OK ||
      (st = grid_push(&g, rho_min, yb, wb)) != LV_OK)
    goto done;
  for (int i = 1; !single && i <= START_INTERVALS; i++) {
    const double rb = i == START_INTERVALS ? rho_max : rho_min + h0 * i;
    if ((st = modal_point(&c, rb, yb, wb, err)) != LV_OK || (st = refine(&g, rb, yb, wb, 0)) != LV_OK)
      goto done;
  }
  md->iterations = c.iters;
done:
  free(g.w);
  free(mem);
  if (st != LV_OK) {
    trv_modal_free(md);
    return st;
  }
  *out = md;
  return LV_OK;
}

/* Node index of the interval holding rho and the weight of its right node
 * (clamped to the table). */
static size_t locate(const trv_modal *md, double rho, double *t) {
  const size_t nn = md->nodes;
  if (nn < 2 || rho <= md->rho[0]) {
    *t = 0.0;
    return 0;
  }
  if (rho >= md->rho[nn - 1]) {
    *t = 1.0;
    return nn - 2;
  }
  size_t lo = 0, hi = nn - 1; /* rho[lo] <= rho < rho[hi] */
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    if (md->rho[mid] <= rho) lo = mid;
    else hi = mid;
  }
  *t = (rho - md->rho[lo]) / (md->rho[hi] - md->rho[lo]);
  return lo;
}

double trv_modal_force(const trv_modal *md, double rho, const double *v, double *f) {
  const size_t n2 = md->n2, nm = md->nm, per = nm * n2;
  double t;
  const size_t i = locate(md, rho, &t);
  double power = 0.0;
  for (int side = 0; side < 2; side++) {
    const double wgt = side ? t : 1.0 - t;
    if (wgt == 0.0) continue;
    const double *y = md->y + (i + (size_t)side) * per;
    for (size_t k = 0; k < nm; k++) {
      const double *yk = y + k * n2;
      const double a = dotn(yk, v, n2);
      power += wgt * a * a;
      if (f) {
        const double s = wgt * a;
        for (size_t j = 0; j < n2; j++) f[j] -= s * yk[j];
      }
    }
  }
  return power;
}

void trv_modal_get_info(const trv_modal *md, lv_travel_modal_info *info) {
  memset(info, 0, sizeof *info);
  if (!md) return;
  info->nodes = md->nodes;
  info->modes = md->nm;
  info->rho_min = md->rho[0];
  info->rho_max = md->rho[md->nodes - 1];
  info->max_interp_error = md->max_error;
  info->crossing_intervals = md->n_cross;
  info->crossing_error = md->cross_error;
  info->iterations = md->iterations;
  info->min_interval = INFINITY;
  for (size_t i = 0; i + 1 < md->nodes; i++)
    info->min_interval = fmin(info->min_interval, md->rho[i + 1] - md->rho[i]);
  if (md->nodes < 2) info->min_interval = 0.0;
}

void trv_modal_travel_range(const lv_installation *inst, double *rho_min, double *rho_max) {
  const double lt = inst->rope.length, from = inst->travel.from_car_rope;
  const double a = fmin(from, inst->travel.to_car_rope), b = fmax(from, inst->travel.to_car_rope);
  /* the travel plus 5 % (at least 1 % of the rope) for overshoot, inside the rope */
  const double mg = fmax(0.05 * (b - a), 0.01 * lt);
  const double lo = fmax(a - mg, 0.5 * a), hi = fmin(b + mg, lt - 0.5 * (lt - b));
  *rho_min = from - hi; /* l_c = from - rho */
  *rho_max = from - lo;
}

lv_status lv_travel_modal_damping_info(const lv_installation *inst, int masses,
                                       lv_travel_modal_info *info, lv_error *err) {
  memset(info, 0, sizeof *info);
  if (!inst->has_travel)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "travel", "the table needs a travel block");
  trv_mech m;
  lv_status st = trv_mech_init(&m, inst, masses, inst->travel.from_car_rope, err);
  if (st != LV_OK) return st;
  double r0, r1;
  trv_modal_travel_range(inst, &r0, &r1);
  st = trv_mech_modal_init(&m, inst, r0, r1, err);
  if (st == LV_OK) trv_modal_get_info(m.modal, info);
  trv_mech_free(&m);
  return st;
}
