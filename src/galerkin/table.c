/* Table of the modal quantities of the DPM Galerkin travel model over the
 * travel: at each grid position the stationary 1:1 modes (exact DPM,
 * include/liftvib/modal.h), tracked by their mass-weighted overlap with the
 * previous position, their rho-derivatives by central differences of the
 * tracked shapes, and the shape integrals by Gauss-Legendre quadrature.
 * Between grid points every quantity is a cubic Hermite polynomial with
 * fourth-order node derivatives; the error is measured at every
 * interval midpoint against a direct computation and the grid is doubled
 * until it is below the tolerance (docs/model-travel-dpm.md, section 5). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "liftvib/modal.h"
#include "liftvib/network.h"
#include "galerkin_internal.h"

#define GQ 64          /* Gauss points per side */
#define EXTRA_CAND 4   /* candidate modes beyond the tracked ones: a tracked mode
                          can climb in frequency rank along the travel */
#define MAX_NODES 8193

/* One mode sampled in the elongation representation of docs/model-travel-dpm.md. */
typedef struct {
  double psi[2][GQ], dpsi[2][GQ], psi1[2];
  double delta; /* sheave rim displacement r theta */
  double omega; /* rad/s */
} shape;

struct lv_galerkin_table {
  gk_layout L;
  size_t nodes;
  double rho0, drho;       /* uniform grid */
  double *val, *der;       /* [node * len] */
  lv_galerkin_table_info info;
  /* what the direct computation needs */
  lv_installation inst;
  double car_rope0;
  double xq[GQ], wq[GQ];
};

typedef struct {
  const lv_installation *inst;
  double car_rope0, lt;
  size_t m, ncand;
  const double *xq, *wq;
  double hfd;
  size_t solves;
  size_t swaps;
  double min_overlap;
  lv_modes modes;
} builder;

/* Stationary candidate modes at rho (elastic modes 1..ncand). */
static lv_status candidates(builder *b, double rho, shape *out, lv_error *err) {
  lv_position pos;
  lv_network net;
  lv_status st = lv_position_from_car_rope(b->inst, b->car_rope0 - rho, &pos, err);
  if (st == LV_OK) st = lv_network_build(b->inst, &pos, &net, err);
  if (st != LV_OK) return st;
  lv_modal_options o = lv_modal_options_default();
  o.count = b->ncand + 1;
  o.shapes = true;
  o.shape_points = 2;
  lv_modes *md = &b->modes;
  st = lv_modal_solve(&net, &o, md, err);
  b->solves++;
  if (st != LV_OK) return st;
  if (md->n_modes < b->ncand + 1 || md->n_rigid != 1) {
    lv_modes_free(md);
    return lv_error_set(err, LV_ERR_NUMERIC, "galerkin: %zu modes (%zu rigid) at rho = %g m",
                        md->n_modes, md->n_rigid, rho);
  }
  const double mu = b->inst->rope.linear_density, ea = b->inst->rope.axial_stiffness;
  const double r = b->inst->sheave.radius;
  const double lc = pos.car_rope, lw = pos.counterweight_rope;
  const int sh = lv_network_find_coord(&net, "sheave");
  for (size_t k = 0; k < b->ncand; k++) {
    const size_t mode = k + 1;
    shape *s = &out[k];
    const double om = 2.0 * M_PI * md->frequency_hz[mode];
    const double g = om * sqrt(mu / ea);
    const double *cf = md->dpm_coef + mode * 2 * md->n_spans;
    /* span 0: counterweight side, x from the counterweight (0) to the sheave (l_w);
     * span 1: car side, x from the sheave (0) to the car (l_c); u along the path */
    const double aw = cf[0], bw = cf[1], ac = cf[2], bc = cf[3];
    s->omega = om;
    s->delta = r * md->coord_shape[mode * md->n_coords + (size_t)sh];
    const double uw_top = aw * cos(g * lw) + bw * sin(g * lw);
    for (int q = 0; q < GQ; q++) {
      const double xi = b->xq[q];
      const double xc = xi * lc, xw = lw * (1.0 - xi);
      s->psi[0][q] = ac * cos(g * xc) + bc * sin(g * xc) - ac;
      s->dpsi[0][q] = lc * g * (-ac * sin(g * xc) + bc * cos(g * xc));
      s->psi[1][q] = uw_top - (aw * cos(g * xw) + bw * sin(g * xw));
      s->dpsi[1][q] = lw * g * (-aw * sin(g * xw) + bw * cos(g * xw));
    }
    s->psi1[0] = ac * cos(g * lc) + bc * sin(g * lc) - ac;
    s->psi1[1] = uw_top - aw;
  }
  lv_modes_free(md);
  return LV_OK;
}

/* Mass-weighted overlap of two shapes (lengths lc, lw). */
static double overlap(const builder *b, const shape *x, const shape *y, double lc, double lw) {
  const lv_installation *in = b->inst;
  const double msh = in->sheave.inertia / (in->sheave.radius * in->sheave.radius);
  double o = msh * x->delta * y->delta;
  o += in->car.mass * (x->delta - x->psi1[0]) * (y->delta - y->psi1[0]);
  o += in->counterweight.mass * (-x->delta - x->psi1[1]) * (-y->delta - y->psi1[1]);
  const double kap[2] = {1.0, -1.0}, l[2] = {lc, lw};
  for (int s = 0; s < 2; s++) {
    double acc = 0.0;
    for (int q = 0; q < GQ; q++)
      acc += b->wq[q] * (kap[s] * x->delta - x->psi[s][q]) * (kap[s] * y->delta - y->psi[s][q]);
    o += in->rope.linear_density * l[s] * acc;
  }
  return o;
}

static void scale_shape(shape *s, double f) {
  for (int k = 0; k < 2; k++) {
    for (int q = 0; q < GQ; q++) {
      s->psi[k][q] *= f;
      s->dpsi[k][q] *= f;
    }
    s->psi1[k] *= f;
  }
  s->delta *= f;
}

/* Smooth weight in [0, 1] of a partner mode whose overlap with the tracked
 * one is o: 0 below 0.01, 1 above 0.05 (C1 ramp). */
static double partner_weight(double o) {
  const double x = (fabs(o) - 0.01) / 0.04;
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return x * x * (3.0 - 2.0 * x);
}

/* Tracks the reference modes ref[0..m-1] among the candidates at rho. Each
 * reference follows its candidate of largest |overlap| (sign: positive
 * overlap). Where a second candidate overlaps it too (a close approach of
 * two frequencies, where the computed eigenvectors mix), the tracked shape is
 * the reference projected onto the span of both (weighted smoothly), i.e. the
 * shape that follows identity through the close approach (diabatic); its
 * frequency is the Rayleigh quotient. Away from close approaches it is the
 * stationary mode itself. */
static lv_status track(builder *b, const shape *ref, shape *cand, double rho, shape *out,
                       bool count_swaps, lv_error *err) {
  const double lc = b->car_rope0 - rho, lw = b->lt - lc;
  for (size_t j = 0; j < b->m; j++) {
    double o1 = 0.0, o2 = 0.0;
    size_t k1 = 0, k2 = 0;
    for (size_t k = 0; k < b->ncand; k++) {
      const double o = overlap(b, &ref[j], &cand[k], lc, lw);
      if (fabs(o) > fabs(o1)) {
        o2 = o1;
        k2 = k1;
        o1 = o;
        k1 = k;
      } else if (fabs(o) > fabs(o2)) {
        o2 = o;
        k2 = k;
      }
    }
    /* only a close approach (frequencies within 1 %) is followed by
     * identity; a wide veering is resolved by the grid and followed by the
     * eigenvector itself (its shape changes smoothly there) */
    const double gap = fabs(cand[k1].omega - cand[k2].omega) / cand[k1].omega;
    const double xg = (0.01 - gap) / 0.005;
    const double wg = xg <= 0.0 ? 0.0 : xg >= 1.0 ? 1.0 : xg * xg * (3.0 - 2.0 * xg);
    const double w2 = partner_weight(o2) * wg;
    const double nrm = sqrt(o1 * o1 + w2 * o2 * o2);
    if (nrm < 0.5)
      return lv_error_set(err, LV_ERR_NUMERIC,
                          "galerkin: mode %zu lost at rho = %g m (overlap %.3f)", j + 1, rho,
                          nrm);
    if (fabs(o1) < b->min_overlap) b->min_overlap = fabs(o1);
    if (count_swaps && k1 != j) b->swaps++;
    shape *s = &out[j];
    *s = cand[k1];
    scale_shape(s, o1 / nrm);
    if (w2 > 0.0) {
      const shape *p = &cand[k2];
      const double f = w2 * o2 / nrm;
      for (int side = 0; side < 2; side++) {
        for (int q = 0; q < GQ; q++) {
          s->psi[side][q] += f * p->psi[side][q];
          s->dpsi[side][q] += f * p->dpsi[side][q];
        }
        s->psi1[side] += f * p->psi1[side];
      }
      s->delta += f * p->delta;
      const double c1 = o1 * o1 / (nrm * nrm), c2 = w2 * o2 * o2 / (nrm * nrm);
      s->omega = sqrt(c1 * cand[k1].omega * cand[k1].omega + c2 * p->omega * p->omega);
    }
  }
  return LV_OK;
}

/* All tabulated quantities at rho, given the tracked shapes there (cen) and
 * at rho -+ hfd (lo, hi). */
static void integrals(const builder *b, const gk_layout *L, double rho, const shape *cen,
                      const shape *lo, const shape *hi, double *v) {
  const size_t m = L->m;
  const lv_installation *in = b->inst;
  (void)rho;
  memset(v, 0, L->len * sizeof *v);
  static const double kap[2] = {1.0, -1.0};
  double chi[LV_GALERKIN_MAX_MODES][GQ], chi1[LV_GALERKIN_MAX_MODES];
  for (int s = 0; s < 2; s++) {
    for (size_t j = 0; j < m; j++) {
      for (int q = 0; q < GQ; q++) chi[j][q] = (hi[j].psi[s][q] - lo[j].psi[s][q]) / (2.0 * b->hfd);
      chi1[j] = (hi[j].psi1[s] - lo[j].psi1[s]) / (2.0 * b->hfd);
    }
    double *A = v + gk_vec(L, s, GK_A), *AX = v + gk_vec(L, s, GK_AX);
    double *E = v + gk_vec(L, s, GK_E), *EX = v + gk_vec(L, s, GK_EX);
    double *P = v + gk_mat(L, s, GK_P), *C = v + gk_mat(L, s, GK_C), *D = v + gk_mat(L, s, GK_D);
    double *DX = v + gk_mat(L, s, GK_DX), *PX = v + gk_mat(L, s, GK_PX);
    double *XX = v + gk_mat(L, s, GK_XX), *K = v + gk_mat(L, s, GK_K);
    for (size_t j = 0; j < m; j++) {
      E[j] = cen[j].psi1[s];
      EX[j] = chi1[j];
      for (int q = 0; q < GQ; q++) {
        const double w = b->wq[q], y = 1.0 - b->xq[q];
        const double pj = cen[j].psi[s][q], dj = cen[j].dpsi[s][q], xj = chi[j][q];
        A[j] += w * pj;
        AX[j] += w * xj;
        for (size_t k = 0; k < m; k++) {
          const double pk = cen[k].psi[s][q], dk = cen[k].dpsi[s][q], xk = chi[k][q];
          P[j * m + k] += w * pj * pk;
          C[j * m + k] += w * y * y * dj * dk;
          D[j * m + k] += w * y * dj * pk;
          DX[j * m + k] += w * y * dj * xk;
          PX[j * m + k] += w * xj * pk;
          XX[j * m + k] += w * xj * xk;
          K[j * m + k] += w * dj * dk;
        }
      }
    }
    (void)kap;
  }
  /* modal damping: the excess of 2 zeta omega over the point dampers' modal share */
  const double zeta = in->damping.modal_ratio;
  double *CM = v + gk_cm(L), *W = v + gk_w(L);
  for (size_t j = 0; j < m; j++) {
    const shape *s = &cen[j];
    const double vc = s->delta - s->psi1[0], vw = -s->delta - s->psi1[1];
    const double cpt = in->damping.car_guides * vc * vc +
                       in->damping.counterweight_guides * vw * vw +
                       in->damping.sheave * s->delta * s->delta;
    CM[j] = fmax(0.0, 2.0 * zeta * s->omega - cpt);
    W[j] = s->omega;
  }
}

/* Tracked shapes at rho (given the reference) and the integrals there. */
static lv_status node_eval(builder *b, const gk_layout *L, double rho, const shape *ref,
                           shape *tracked, double *v, lv_error *err) {
  shape cand[LV_GALERKIN_MAX_MODES + EXTRA_CAND], lo[LV_GALERKIN_MAX_MODES],
      hi[LV_GALERKIN_MAX_MODES];
  lv_status st = candidates(b, rho, cand, err);
  if (st == LV_OK) {
    if (ref) st = track(b, ref, cand, rho, tracked, true, err);
    else memcpy(tracked, cand, b->m * sizeof *tracked);
  }
  if (st == LV_OK) st = candidates(b, rho - b->hfd, cand, err);
  if (st == LV_OK) st = track(b, tracked, cand, rho - b->hfd, lo, false, err);
  if (st == LV_OK) st = candidates(b, rho + b->hfd, cand, err);
  if (st == LV_OK) st = track(b, tracked, cand, rho + b->hfd, hi, false, err);
  if (st == LV_OK) integrals(b, L, rho, tracked, lo, hi, v);
  return st;
}

/* Node derivatives of every quantity by fourth-order finite differences on
 * the uniform grid (one-sided at the ends), so that the cubic Hermite
 * interpolant between the nodes is fourth-order accurate everywhere (a
 * natural spline is only second-order near the ends). Needs n >= 5. */
static lv_status node_derivs(size_t n, double dx, const double *val, size_t len, double *der,
                             lv_error *err) {
  if (n < 5) return lv_error_set(err, LV_ERR_INPUT, "galerkin: table needs 5 nodes");
  const double s = 1.0 / (12.0 * dx);
#define F(i) val[(i) * len + c]
  for (size_t c = 0; c < len; c++) {
    der[c] = s * (-25 * F(0) + 48 * F(1) - 36 * F(2) + 16 * F(3) - 3 * F(4));
    der[len + c] = s * (-3 * F(0) - 10 * F(1) + 18 * F(2) - 6 * F(3) + F(4));
    for (size_t i = 2; i + 2 < n; i++)
      der[i * len + c] = s * (F(i - 2) - 8 * F(i - 1) + 8 * F(i + 1) - F(i + 2));
    const size_t e = n - 1;
    der[(e - 1) * len + c] = -s * (-3 * F(e) - 10 * F(e - 1) + 18 * F(e - 2) - 6 * F(e - 3) + F(e - 4));
    der[e * len + c] = -s * (-25 * F(e) + 48 * F(e - 1) - 36 * F(e - 2) + 16 * F(e - 3) - 3 * F(e - 4));
  }
#undef F
  return LV_OK;
}

static void hermite(const lv_galerkin_table *t, size_t i, double u, double *val, double *der) {
  const size_t len = t->L.len;
  const double h = t->drho;
  const double *f0 = t->val + i * len, *f1 = f0 + len, *d0 = t->der + i * len, *d1 = d0 + len;
  const double u2 = u * u, u3 = u2 * u;
  const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2,
               h11 = u3 - u2;
  const double g00 = (6 * u2 - 6 * u) / h, g10 = 3 * u2 - 4 * u + 1, g01 = (-6 * u2 + 6 * u) / h,
               g11 = 3 * u2 - 2 * u;
  for (size_t c = 0; c < len; c++) {
    val[c] = h00 * f0[c] + h10 * h * d0[c] + h01 * f1[c] + h11 * h * d1[c];
    if (der) der[c] = g00 * f0[c] + g10 * d0[c] + g01 * f1[c] + g11 * d1[c];
  }
}

int gk_table_eval(const lv_galerkin_table *t, double rho, double *val, double *der) {
  const double x = (rho - t->rho0) / t->drho;
  if (!(x >= -1e-9) || !(x <= (double)(t->nodes - 1) + 1e-9)) return -1;
  size_t i = x <= 0.0 ? 0 : (size_t)x;
  if (i > t->nodes - 2) i = t->nodes - 2;
  hermite(t, i, x - (double)i, val, der);
  return 0;
}

const gk_layout *gk_table_layout(const lv_galerkin_table *t) { return &t->L; }

/* Relative error of the interpolant at the midpoints (exact values mid), per
 * group of quantities (one vector or matrix of one side), relative to the
 * group's largest magnitude over the table. */
static double midpoint_error(const lv_galerkin_table *t, const double *mid, double *scratch) {
  const gk_layout *L = &t->L;
  const size_t len = L->len, m = L->m;
  double worst = 0.0;
  for (int grp = 0; grp < 2 * (GK_NVEC + GK_NMAT) + 2; grp++) {
    size_t off, cnt;
    if (grp < 2 * (GK_NVEC + GK_NMAT)) {
      const int s = grp / (GK_NVEC + GK_NMAT), w = grp % (GK_NVEC + GK_NMAT);
      off = w < GK_NVEC ? gk_vec(L, s, w) : gk_mat(L, s, w - GK_NVEC);
      cnt = w < GK_NVEC ? m : m * m;
    } else {
      off = grp == 2 * (GK_NVEC + GK_NMAT) ? gk_cm(L) : gk_w(L);
      cnt = m;
    }
    double scale = 0.0;
    for (size_t i = 0; i < t->nodes; i++)
      for (size_t c = 0; c < cnt; c++) scale = fmax(scale, fabs(t->val[i * len + off + c]));
    if (scale == 0.0) continue;
    for (size_t i = 0; i + 1 < t->nodes; i++) {
      hermite(t, i, 0.5, scratch, NULL);
      for (size_t c = 0; c < cnt; c++) {
        const double e = fabs(scratch[off + c] - mid[i * len + off + c]) / scale;
        if (e > worst) worst = e;
      }
    }
  }
  return worst;
}

lv_status lv_galerkin_table_build(const lv_installation *inst, int modes, double car_rope0,
                                  double rho_min, double rho_max, double tol,
                                  lv_galerkin_table **table, lv_error *err) {
  *table = NULL;
  if (inst->roping != LV_ROPING_1TO1)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "roping",
                       "the DPM travel simulation supports 1:1 roping only");
  if (modes < 2 || modes > LV_GALERKIN_MAX_MODES)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "modes",
                       "%d must be in 2..%d (rigid-body mode included)", modes,
                       LV_GALERKIN_MAX_MODES);
  const double lt = inst->rope.length;
  if (!(rho_max > rho_min) || !(car_rope0 - rho_max > 0.0) || !(car_rope0 - rho_min < lt))
    return lv_error_set(err, LV_ERR_INPUT, "galerkin: table range [%g, %g] m outside the rope",
                        rho_min, rho_max);
  if (!(tol > 0.0)) tol = 1e-6;
  gsl_set_error_handler_off();
  lv_galerkin_table *t = calloc(1, sizeof *t);
  if (!t) return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  t->inst = *inst;
  t->car_rope0 = car_rope0;
  gk_layout *L = &t->L;
  L->m = (size_t)modes - 1;
  L->side_len = GK_NVEC * L->m + GK_NMAT * L->m * L->m;
  L->len = 2 * L->side_len + 2 * L->m;
  gsl_integration_glfixed_table *gl = gsl_integration_glfixed_table_alloc(GQ);
  if (!gl) {
    free(t);
    return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  }
  for (size_t q = 0; q < GQ; q++) gsl_integration_glfixed_point(0.0, 1.0, q, &t->xq[q], &t->wq[q], gl);
  gsl_integration_glfixed_table_free(gl);
  builder b;
  memset(&b, 0, sizeof b);
  b.inst = inst;
  b.car_rope0 = car_rope0;
  b.lt = lt;
  b.m = L->m;
  b.ncand = L->m + EXTRA_CAND;
  b.xq = t->xq;
  b.wq = t->wq;
  b.hfd = 1e-5 * lt;
  b.min_overlap = 1.0;
  /* initial grid: about 1 % of the rope per interval, at least 8 intervals */
  size_t nint = (size_t)ceil((rho_max - rho_min) / (0.01 * lt));
  if (nint < 8) nint = 8;
  const size_t len = L->len;
  double *val = NULL, *mid = NULL, *der = NULL, *scratch = malloc(len * sizeof *scratch);
  shape *tr = NULL;
  lv_status st = LV_OK;
  double errv = INFINITY;
  if (!scratch) st = lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  bool have_nodes = false;
  while (st == LV_OK) {
    const size_t n = nint + 1;
    const double dx = (rho_max - rho_min) / (double)nint;
    double *nval = malloc(n * len * sizeof *nval), *nmid = malloc(nint * len * sizeof *nmid);
    double *nder = malloc(n * len * sizeof *nder);
    shape *ntr = malloc((2 * nint + 1) * b.m * sizeof *ntr);
    if (!nval || !nmid || !nder || !ntr) {
      free(nval);
      free(nmid);
      free(nder);
      free(ntr);
      st = lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
      break;
    }
    /* tracked shapes in order along the grid: node i at 2i, midpoint i at 2i+1 */
    b.min_overlap = 1.0;
    b.swaps = 0;
    for (size_t i = 0; st == LV_OK && i < n; i++) {
      if (have_nodes) { /* old nodes and midpoints become the new nodes */
        const size_t oi = i / 2;
        memcpy(nval + i * len, (i % 2 ? mid + oi * len : val + oi * len), len * sizeof *nval);
        memcpy(ntr + 2 * i * b.m, tr + i * b.m, b.m * sizeof *ntr);
      } else {
        st = node_eval(&b, L, rho_min + dx * (double)i, i ? ntr + 2 * (i - 1) * b.m : NULL,
                       ntr + 2 * i * b.m, nval + i * len, err);
      }
    }
    for (size_t i = 0; st == LV_OK && i < nint; i++)
      st = node_eval(&b, L, rho_min + dx * ((double)i + 0.5), ntr + 2 * i * b.m,
                     ntr + (2 * i + 1) * b.m, nmid + i * len, err);
    free(val);
    free(mid);
    free(der);
    free(tr);
    val = nval;
    mid = nmid;
    der = nder;
    tr = ntr;
    have_nodes = true;
    if (st != LV_OK) break;
    st = node_derivs(n, dx, val, len, der, err);
    if (st != LV_OK) break;
    t->nodes = n;
    t->rho0 = rho_min;
    t->drho = dx;
    t->val = val;
    t->der = der;
    errv = midpoint_error(t, mid, scratch);
    if (errv <= tol) break;
    if (2 * nint + 1 > MAX_NODES) {
      st = lv_error_set(err, LV_ERR_NUMERIC,
                        "galerkin: modal table error %.2g above %.2g with %zu nodes", errv, tol,
                        n);
      break;
    }
    nint *= 2;
  }
  free(mid);
  free(tr);
  free(scratch);
  if (st != LV_OK) {
    free(val);
    free(der);
    free(t);
    return st;
  }
  t->info.nodes = t->nodes;
  t->info.rho_min = rho_min;
  t->info.rho_max = rho_max;
  t->info.max_interp_error = errv;
  t->info.min_overlap = b.min_overlap;
  t->info.solves = b.solves;
  t->info.swaps = b.swaps;
  *table = t;
  return LV_OK;
}

void lv_galerkin_table_free(lv_galerkin_table *t) {
  if (!t) return;
  free(t->val);
  free(t->der);
  free(t);
}

void lv_galerkin_table_get_info(const lv_galerkin_table *t, lv_galerkin_table_info *info) {
  *info = t->info;
}

lv_status lv_galerkin_table_frequencies(const lv_galerkin_table *t, double rho,
                                        double *interp_hz, double *direct_hz, lv_error *err) {
  const gk_layout *L = &t->L;
  double *v = malloc(L->len * sizeof *v);
  if (!v) return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  lv_status st = LV_OK;
  if (gk_table_eval(t, rho, v, NULL) != 0)
    st = lv_error_set(err, LV_ERR_INPUT, "galerkin: rho %g m outside the table", rho);
  if (st == LV_OK && interp_hz)
    for (size_t j = 0; j < L->m; j++) interp_hz[j] = v[gk_w(L) + j] / (2.0 * M_PI);
  (void)direct_hz;
  free(v);
  return st;
}
