/* Modal damping of the network mechanics (docs/model-damping.md, the network
 * form in docs/model-travel-network.md section 8): the lowest modal_modes
 * elastic modes of the model's own stationary problem at the current rope
 * lengths get c_k = max(0, 2 zeta omega_k - c_kk^point), the DPM's rule.
 *
 * Strain coordinates. Every velocity splits uniquely into the rigid motion
 * R rho_dot and a deformation: z = [per span W_1..W_n] (interior nodes and the
 * span's elongation W_n = u1 - u0), q = R rho + G z (G: the coordinates that
 * give the spans' elongations with the sheave held, and the interior nodes
 * themselves). The stiffness is per span the FE rod fixed at end 0 and free at
 * W_n, K = (EA / l h) tridiag(-1, 2, -1) with last diagonal 1, whose inverse
 * is a prefix sum; the rigid coordinate is eliminated from the mass by its
 * Schur complement, S = G'MG - (G'MR)(R'MG) / R'MR. The elastic modes solve
 * K w = omega^2 S w; z_k = S w_k is (M phi_k) seen from the deformation rates
 * (it is M-orthogonal to R), and the force -sum_k c_k z_k (z_k . z_dot) acts on
 * the deformation only: it does no work on the rigid motion.
 *
 * As in the 1:1-only model it replaced: subspace iteration with
 * K^-1 and S, warm-started from the previous position, O(nodes) per position;
 * an adaptive table over rho of y_k = sqrt(c_k) z_k whose operator C = sum
 * y y' is interpolated linearly between nodes, intervals bisected until the
 * force error at the midpoint is below the tolerance (near-crossings
 * excepted and counted). */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/travel.h"
#include "modal_table.h"
#include "subspace.h"
#include "netmech.h"

#define EXTRA_VECTORS 6

/* The stationary problem at one position. */
typedef struct {
  nm_mech *m;
  const lv_installation *inst;
  size_t nz, nm, nd;
  double R[NM_MAXC];            /* rigid mode (coordinates) */
  double ginv[NM_MAXC * LV_NETWORK_MAX_SPANS]; /* coordinates per unit span elongation */
  double lh_ea[LV_NETWORK_MAX_SPANS];
  double *qs, *tq, *tm;         /* nd: the rigid state at rho, scratch */
  double *mr;                   /* nz: G' M R */
  double mrr;                   /* R' M R */
  trv_subspace sp;              /* the lowest modes at the current position */
} eig_ctx;

static void apply_S(eig_ctx *c, const double *x, double *y);
static void solve_K(const eig_ctx *c, const double *x, double *y);
static void apply_K(const eig_ctx *c, const double *x, double *y);
/* The operators as the subspace iteration calls them. */
static void sub_apply_S(void *c, const double *x, double *y) { apply_S(c, x, y); }
static void sub_solve_K(void *c, const double *x, double *y) { solve_K(c, x, y); }
static void sub_apply_K(void *c, const double *x, double *y) { apply_K(c, x, y); }

static double dotn(const double *x, const double *y, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; i++) s += x[i] * y[i];
  return s;
}

/* q = G z (nd values). */
static void apply_G(const eig_ctx *c, const double *z, double *q) {
  const nm_mech *m = c->m;
  memset(q, 0, c->nd * sizeof *q);
  for (size_t k = 0; k < m->ns; k++) {
    const nm_span *s = &m->span[k];
    const double *zk = z + k * s->ne, wn = zk[s->ne - 1];
    for (size_t i = 0; i < m->nc; i++) q[i] += c->ginv[i * m->ns + k] * wn;
    for (size_t j = 1; j < s->ne; j++) q[s->off + j - 1] = zk[j - 1];
  }
}

/* z = G' f (the transpose: forces on q seen by the deformation). */
static void apply_Gt(const eig_ctx *c, const double *f, double *z) {
  const nm_mech *m = c->m;
  for (size_t k = 0; k < m->ns; k++) {
    const nm_span *s = &m->span[k];
    double *zk = z + k * s->ne, wn = 0.0;
    for (size_t i = 0; i < m->nc; i++) wn += c->ginv[i * m->ns + k] * f[i];
    for (size_t j = 1; j < s->ne; j++) zk[j - 1] = f[s->off + j - 1];
    zk[s->ne - 1] = wn;
  }
}

static void apply_S(eig_ctx *c, const double *x, double *y) {
  apply_G(c, x, c->tq);
  nm_mass_apply(c->m, c->tq, c->tm);
  apply_Gt(c, c->tm, y);
  const double f = dotn(c->mr, x, c->nz) / c->mrr;
  for (size_t i = 0; i < c->nz; i++) y[i] -= c->mr[i] * f;
}

/* y = K^-1 x per span: (K0^-1)_ij = min(i, j) times l h / EA. */
static void solve_K(const eig_ctx *c, const double *x, double *y) {
  for (size_t k = 0; k < c->m->ns; k++) {
    const size_t n = c->m->span[k].ne;
    const double *xs = x + k * n;
    double *ys = y + k * n, suf = 0.0, pre = 0.0;
    for (size_t j = 0; j < n; j++) suf += xs[j];
    for (size_t j = 0; j < n; j++) {
      pre += (double)(j + 1) * xs[j];
      suf -= xs[j];
      ys[j] = c->lh_ea[k] * (pre + (double)(j + 1) * suf);
    }
  }
}

static void apply_K(const eig_ctx *c, const double *x, double *y) {
  for (size_t k = 0; k < c->m->ns; k++) {
    const size_t n = c->m->span[k].ne;
    const double *xs = x + k * n, kk = 1.0 / c->lh_ea[k];
    double *ys = y + k * n;
    for (size_t j = 0; j < n; j++) {
      double v = (j + 1 == n ? 1.0 : 2.0) * xs[j];
      if (j) v -= xs[j - 1];
      if (j + 1 < n) v -= xs[j + 1];
      ys[j] = kk * v;
    }
  }
}

/* The operators at rho: the rigid state's mass blocks, R'MR, G'MR, the
 * spans' l h / EA. */
static void set_position(eig_ctx *c, double rho) {
  nm_mech *m = c->m;
  memset(c->qs, 0, c->nd * sizeof *c->qs);
  for (size_t i = 0; i < m->nc; i++) c->qs[i] = c->R[i] * rho;
  nm_mass_at(m, c->qs);
  memset(c->tq, 0, c->nd * sizeof *c->tq);
  memcpy(c->tq, c->R, m->nc * sizeof *c->tq);
  nm_mass_apply(m, c->tq, c->tm);
  c->mrr = dotn(c->tq, c->tm, c->nd);
  apply_Gt(c, c->tm, c->mr);
  for (size_t k = 0; k < m->ns; k++)
    c->lh_ea[k] = nm_span_length(m, k, c->qs) * m->span[k].h / m->span[k].ea;
}


/* The point dampers' share c_kk of mode w (S-normalised): sum_c damper_c
 * phi_c^2 with the full mode phi = G w + R delta, delta = -(G'MR).w / R'MR. */
static double point_share(eig_ctx *c, const double *w) {
  const nm_mech *m = c->m;
  const double delta = -dotn(c->mr, w, c->nz) / c->mrr;
  apply_G(c, w, c->tq);
  double s = 0.0;
  for (size_t i = 0; i < m->nc; i++) {
    const double phi = c->tq[i] + c->R[i] * delta;
    s += m->damper[i] * phi * phi;
  }
  return s;
}

/* The table's view of one position (modal_table.h): the damped operators,
 * the frequencies, and the modes with |S x| for the error control. */
static lv_status modal_point(void *ctxv, double rho, double *y, double *omega, double *xk,
                             double *znorm, lv_error *err) {
  eig_ctx *c = ctxv;
  set_position(c, rho);
  lv_status st = trv_subspace_solve(&c->sp, rho, err);
  if (st != LV_OK) return st;
  const size_t nz = c->nz, kw = c->nm + (c->nm < c->sp.q ? 1 : 0);
  for (size_t k = 0; k < kw; k++) {
    omega[k] = sqrt(fmax(c->sp.theta[k], 0.0));
    memcpy(xk + k * nz, c->sp.X + k * nz, nz * sizeof *xk);
    apply_S(c, c->sp.X + k * nz, c->sp.Z);
    znorm[k] = sqrt(dotn(c->sp.Z, c->sp.Z, nz));
  }
  for (size_t k = 0; k < c->nm; k++) {
    const double *x = c->sp.X + k * nz;
    const double ck =
        fmax(0.0, 2.0 * c->inst->damping.modal_ratio * omega[k] - point_share(c, x));
    double *z = y + k * nz;
    apply_S(c, x, z);
    const double sc = sqrt(ck);
    for (size_t i = 0; i < nz; i++) z[i] *= sc;
  }
  return LV_OK;
}

/* The coordinates per unit span elongation with the sheave held (G's
 * coordinate rows): the kinematic matrix of nm_rigid_mode inverted. */
static lv_status elongation_map(const nm_mech *m, double *ginv, lv_error *err) {
  const size_t ns = m->ns;
  double a[NM_MAXC * NM_MAXC] = {0}, b[LV_NETWORK_MAX_SPANS * LV_NETWORK_MAX_SPANS] = {0};
  lapack_int piv[NM_MAXC];
  for (size_t k = 0; k < ns; k++) {
    const nm_span *s = &m->span[k];
    for (int e = 0; e < s->n_sr; e++) { /* the terms of W_n = X1 - X0 - F0 + F1 */
      const int c = s->sr[e].coord;
      if (c != m->sheave) a[k * ns + (size_t)(c < m->sheave ? c : c - 1)] += s->sr[e].ws;
    }
    b[k * ns + k] = 1.0;
  }
  if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)ns, (lapack_int)ns, a, (lapack_int)ns, piv, b,
                    (lapack_int)ns) != 0)
    return lv_error_set(err, LV_ERR_INPUT, "travel: singular network kinematics");
  memset(ginv, 0, m->nc * ns * sizeof *ginv);
  for (size_t c = 0, i = 0; c < m->nc; c++) {
    if ((int)c == m->sheave) continue;
    memcpy(ginv + c * ns, b + i * ns, ns * sizeof *ginv);
    i++;
  }
  return LV_OK;
}

lv_status nm_modal_build(nm_mech *m, const lv_installation *inst, double rho_min,
                         double rho_max, double tol, trv_modal_table **out, lv_error *err) {
  *out = NULL;
  size_t nz = 0;
  for (size_t k = 0; k < m->ns; k++) nz += m->span[k].ne;
  const size_t nm = lv_travel_modal_count(inst, nz);
  if (nm == 0 || !(inst->damping.modal_ratio > 0.0)) return LV_OK;
  eig_ctx c;
  memset(&c, 0, sizeof c);
  c.m = m;
  c.inst = inst;
  c.nz = nz;
  c.nd = m->ndof;
  c.nm = nm;
  const size_t q = nm + EXTRA_VECTORS < nz ? nm + EXTRA_VECTORS : nz;
  lv_status st = nm_rigid_mode(m, c.R, err);
  if (st == LV_OK) st = elongation_map(m, c.ginv, err);
  if (st != LV_OK) return st;
  double *mem = calloc(3 * c.nd + nz, sizeof *mem);
  if (!mem || trv_subspace_alloc(&c.sp, nz, q, nm + (nm < q ? 1 : 0)) != 0) {
    free(mem);
    return lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory (modal damping)");
  }
  c.sp.ctx = &c;
  c.sp.apply_S = sub_apply_S;
  c.sp.solve_K = sub_solve_K;
  c.sp.apply_K = sub_apply_K;
  c.qs = mem;
  c.tq = mem + c.nd;
  c.tm = mem + 2 * c.nd;
  c.mr = mem + 3 * c.nd;
  const trv_modal_source src = {.ctx = &c,
                                .nz = nz,
                                .nm = nm,
                                .kw = nm + 1,
                                .kmax = nm + (nm < q ? 1 : 0),
                                .zeta = inst->damping.modal_ratio,
                                .point = modal_point};
  st = trv_modal_table_build(&src, rho_min, rho_max, tol, out, err);
  if (st == LV_OK) (*out)->iterations = c.sp.iters;
  trv_subspace_free(&c.sp);
  free(mem);
  return st;
}
