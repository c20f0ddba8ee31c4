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
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/travel.h"
#include "subspace.h"
#include "travel_internal.h"

#define EXTRA_VECTORS 6   /* subspace beyond the damped modes: convergence ratio of mode
                             k is (omega_k / omega_{q+1})^2 per iteration */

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
  size_t n, n2, nm;
  double mrr, *b, *td, *to, lh_ea[2]; /* l h / EA per side */
  trv_subspace sp;              /* the lowest modes at the current position */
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

/* The operators as the subspace iteration calls them. */
static void sub_apply_S(void *c, const double *x, double *y) { apply_S(c, x, y); }
static void sub_solve_K(void *c, const double *x, double *y) { solve_K(c, x, y); }
static void sub_apply_K(void *c, const double *x, double *y) { apply_K(c, x, y); }

static double dotn(const double *x, const double *y, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; i++) s += x[i] * y[i];
  return s;
}

/* Operators at rho from the mechanics' own mass bands at w = 0, rest. */
static void set_position(eig_ctx *c, double rho) {
  trv_mech *m = c->m;
  double *q0 = c->sp.SY; /* ndof = n2 + 1 <= q n2 scratch */
  memset(q0, 0, (c->n2 + 1) * sizeof *q0);
  q0[0] = rho;
  trv_mech_mass_bands(m, q0, &c->mrr, c->b, c->td, c->to);
  for (int s = 0; s < 2; s++) {
    const double l = m->side[s].l0 - m->side[s].kappa * rho;
    c->lh_ea[s] = l * m->side[s].h / m->ea;
  }
}


/* One position as the table sees it (modal_table.h): the damped operators
 * y_k = sqrt(c_k) z_k (nm x n2), the frequencies omega (rad/s), and the modes
 * with |S x| for the error control. */
static lv_status modal_point(void *cv, double rho, double *y, double *omega, double *xk,
                             double *znorm, lv_error *err) {
  eig_ctx *c = cv;
  set_position(c, rho);
  lv_status st = trv_subspace_solve(&c->sp, rho, err);
  if (st != LV_OK) return st;
  const size_t n = c->n, n2 = c->n2;
  for (size_t k = 0; k < c->nm + (c->nm < c->sp.q ? 1 : 0); k++) {
    omega[k] = sqrt(fmax(c->sp.theta[k], 0.0));
    memcpy(xk + k * n2, c->sp.X + k * n2, n2 * sizeof *xk);
    apply_S(c, c->sp.X + k * n2, c->sp.Z);
    znorm[k] = sqrt(dotn(c->sp.Z, c->sp.Z, n2));
  }
  for (size_t k = 0; k < c->nm; k++) {
    const double *x = c->sp.X + k * n2;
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
  const size_t q = nm + EXTRA_VECTORS < n2 ? nm + EXTRA_VECTORS : n2;
  double *mem = calloc(3 * n2, sizeof *mem);
  if (!mem || trv_subspace_alloc(&c.sp, n2, q, nm + (nm < q ? 1 : 0)) != 0) {
    free(mem);
    return lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory (modal damping)");
  }
  c.sp.ctx = &c;
  c.sp.apply_S = sub_apply_S;
  c.sp.solve_K = sub_solve_K;
  c.sp.apply_K = sub_apply_K;
  c.b = mem;
  c.td = mem + n2;
  c.to = mem + 2 * n2;
  const trv_modal_source src = {.ctx = &c,
                                .nz = n2,
                                .nm = nm,
                                .kw = nm + 1,
                                .kmax = nm + (nm < q ? 1 : 0),
                                .zeta = inst->damping.modal_ratio,
                                .point = modal_point};
  lv_status st = trv_modal_table_build(&src, rho_min, rho_max, tol, out, err);
  if (st == LV_OK) (*out)->iterations = c.sp.iters;
  trv_subspace_free(&c.sp);
  free(mem);
  return st;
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
  if (st == LV_OK) trv_modal_table_info(m.modal, info);
  trv_mech_free(&m);
  return st;
}
