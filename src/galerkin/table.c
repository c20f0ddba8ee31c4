/* Table of the modal quantities of the DPM Galerkin travel model over the
 * travel: at each grid position the stationary 1:1 modes (exact DPM,
 * include/liftvib/modal.h), tracked by their mass-weighted overlap with the
 * previous position (weakly coupled near-crossings of car-side and
 * counterweight-side rope modes passed diabatically, section 5 of the
 * doc), their rho-derivatives by central differences of the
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
#define EXTRA_CAND 4   /* least number of candidate modes beyond the tracked ones */
#define MAX_CAND 96    /* most candidates: a tracked mode climbs in frequency rank
                          along the travel (a car-side rope mode rises while the
                          counterweight-side ones fall and cross it), so the pool
                          grows until it reaches 1.3 x the highest tracked frequency */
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
  size_t m, ncand;          /* candidates of the last solve (grows only) */
  shape *pool;              /* MAX_CAND candidate shapes */
  const double *xq, *wq;
  double hfd;
  size_t solves;
  size_t swaps;
  double min_overlap;
  lv_modes modes;
} builder;

/* Stationary candidate modes at rho (elastic modes 1..ncand), enough of them
 * that the highest is at least 1.3 x wmax (rad/s, the highest tracked
 * frequency; 0 at the first node). */
static lv_status candidates_n(builder *b, double rho, shape *out, lv_error *err);
static lv_status candidates(builder *b, double rho, double wmax, shape *out, lv_error *err) {
  for (;;) {
    lv_status st = candidates_n(b, rho, out, err);
    if (st != LV_OK) return st;
    if (out[b->ncand - 1].omega >= 1.3 * wmax) return LV_OK;
    if (b->ncand >= MAX_CAND)
      return lv_error_set(err, LV_ERR_NUMERIC,
                          "galerkin: tracked mode at %.1f Hz above the %d candidates at rho = %g m",
                          wmax / (2.0 * M_PI), MAX_CAND, rho);
    b->ncand = b->ncand * 2 > MAX_CAND ? MAX_CAND : b->ncand * 2;
  }
}

static double max_omega(const shape *s, size_t m) {
  double w = 0.0;
  for (size_t j = 0; j < m; j++) w = fmax(w, s[j].omega);
  return w;
}

static lv_status candidates_n(builder *b, double rho, shape *out, lv_error *err) {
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

/* Smooth step, 0 for x <= 0, 1 for x >= 1, C4 (degree-9 smoothstep): the
 * cubic table needs bounded fourth derivatives (a C1 ramp leaves kinks in
 * the shape derivatives chi; an exp(-1/x) step has huge ones near its ends). */
static double smooth_step(double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double x5 = x * x * x * x * x;
  return x5 * (126.0 + x * (-420.0 + x * (540.0 + x * (-315.0 + x * 70.0))));
}

/* Relative frequency window of a near-crossing: the nearest candidate in
 * frequency within GAP_FULL of the followed one is fully mixed in, none
 * beyond GAP_NONE (smooth in between). Wide veerings (the lab rig's modes
 * 1-2, 5.4 Hz at 14 Hz = 38 %) stay outside: there the eigenvector itself is
 * followed (it changes smoothly with rho and the grid resolves it). */
#define GAP_NONE 0.05
#define GAP_FULL 0.015
/* Relative coupling (closest-approach gap) below which a near-crossing is
 * passed diabatically (lab rig: 2.6e-4 to 1.2e-3), above which not. */
#define CPL_FULL 2e-3
#define CPL_NONE 4e-3

/* Kinetic share of the car-side rope of two shapes (the side-localisation
 * operator of a near-crossing pair). */
static double car_side(const builder *b, const shape *x, const shape *y, double lc) {
  double acc = 0.0;
  for (int q = 0; q < GQ; q++) acc += b->wq[q] * (x->delta - x->psi[0][q]) * (y->delta - y->psi[0][q]);
  return b->inst->rope.linear_density * lc * acc;
}

/* Tracks the reference modes ref[0..m-1] among the candidates at rho. Each
 * reference follows its candidate k1 of largest |overlap| (sign: positive
 * overlap). Near-crossings of a car-side and a counterweight-side rope mode
 * (lab rig: pairs 0.2-0.4 Hz apart at 250-1500 Hz) are passed diabatically,
 * as the travel passes them: with k2 the candidate nearest in frequency, the
 * pair is rotated within its span to the states that diagonalise the
 * car-side kinetic share (one car-side, one counterweight-side state: smooth
 * in rho, whereas the eigenvectors turn by 90 degrees within millimetres),
 * and the reference follows the rotated state nearest to it. The rotation is
 * blended in smoothly by the frequency gap, so the tracked shape is a smooth
 * function of rho that does not depend on the grid (the reference only
 * chooses between two orthogonal states and the sign). Its frequency is the
 * Rayleigh quotient. */
static lv_status track(builder *b, const shape *ref, shape *cand, double rho, shape *out,
                       bool count_swaps, lv_error *err) {
  const double lc = b->car_rope0 - rho, lw = b->lt - lc;
  double o[MAX_CAND];
  for (size_t j = 0; j < b->m; j++) {
    size_t k1 = 0;
    for (size_t k = 0; k < b->ncand; k++) {
      o[k] = overlap(b, &ref[j], &cand[k], lc, lw);
      if (fabs(o[k]) > fabs(o[k1])) k1 = k;
    }
    /* nearest candidate in frequency */
    size_t k2 = k1;
    double gap = INFINITY;
    for (size_t k = 0; k < b->ncand; k++) {
      const double g = fabs(cand[k].omega - cand[k1].omega) / cand[k1].omega;
      if (k != k1 && g < gap) {
        gap = g;
        k2 = k;
      }
    }
    double w = k2 == k1 ? 0.0 : smooth_step((GAP_NONE - gap) / (GAP_NONE - GAP_FULL));
    const double sg1 = o[k1] < 0.0 ? -1.0 : 1.0;
    double al = 1.0, be = 0.0; /* s = al (sg1 phi_k1) + be phi_k2 */
    double ph0 = 0.0;
    if (w > 0.0) {
      const shape *c1 = &cand[k1], *c2 = &cand[k2];
      const double s11 = car_side(b, c1, c1, lc), s22 = car_side(b, c2, c2, lc);
      const double s12 = car_side(b, c1, c2, lc);
      ph0 = 0.5 * atan2(2.0 * s12, s11 - s22);
      /* coupling of the two side states, V = (w1^2 - w2^2) sin(2 phi) / 2,
       * relative to w1 w2: the relative gap at the closest approach, nearly
       * constant through it. Only weak couplings are passed diabatically
       * (as the travel passes them); a strong one (a wide veering) is
       * followed by the eigenvector. */
      const double cpl = fabs(0.5 * (c1->omega * c1->omega - c2->omega * c2->omega) * sin(2.0 * ph0)) /
                         (c1->omega * c2->omega);
      w *= smooth_step((CPL_NONE - cpl) / (CPL_NONE - CPL_FULL));
    }
    if (w > 0.0) {
      /* reference direction in the plane of (sg1 phi_k1, phi_k2) */
      const double pr = atan2(o[k2], fabs(o[k1]));
      double best = -2.0, ph = 0.0;
      for (int r = -2; r <= 2; r++) {
        const double cand_ph = ph0 + 0.5 * M_PI * r;
        /* state (cos, sin) in the (phi_k1, phi_k2) frame; in the sign-fixed frame
         * (sg1 phi_k1, phi_k2) its direction is (sg1 cos, sin) */
        const double c = cos(cand_ph - (sg1 > 0 ? pr : M_PI - pr));
        if (c > best) {
          best = c;
          ph = cand_ph;
        }
      }
      /* the chosen rotated state in the sign-fixed frame */
      double dc = sg1 * cos(ph), ds = sin(ph);
      if (dc < 0.0) {
        dc = -dc;
        ds = -ds;
      }
      al = (1.0 - w) + w * dc;
      be = w * ds;
      const double n = sqrt(al * al + be * be);
      al /= n;
      be /= n;
    }
    const double nrm = fabs(al * o[k1] * sg1 + be * o[k2]);
    if (!(fabs(o[k1]) >= 0.5 || nrm >= 0.5))
      return lv_error_set(err, LV_ERR_NUMERIC,
                          "galerkin: mode %zu lost at rho = %g m (overlap %.3f)", j + 1, rho,
                          fabs(o[k1]));
    if (fabs(o[k1]) < b->min_overlap) b->min_overlap = fabs(o[k1]);
    if (count_swaps && k1 != j) b->swaps++;
    shape *s = &out[j];
    *s = cand[k1];
    scale_shape(s, sg1 * al);
    if (be != 0.0) {
      const shape *p = &cand[k2];
      for (int side = 0; side < 2; side++) {
        for (int q = 0; q < GQ; q++) {
          s->psi[side][q] += be * p->psi[side][q];
          s->dpsi[side][q] += be * p->dpsi[side][q];
        }
        s->psi1[side] += be * p->psi1[side];
      }
      s->delta += be * p->delta;
      s->omega = sqrt(al * al * cand[k1].omega * cand[k1].omega + be * be * p->omega * p->omega);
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
  shape *cand = b->pool, lo[LV_GALERKIN_MAX_MODES], hi[LV_GALERKIN_MAX_MODES];
  lv_status st = candidates(b, rho, ref ? max_omega(ref, b->m) : 0.0, cand, err);
  if (st == LV_OK) {
    if (ref) st = track(b, ref, cand, rho, tracked, true, err);
    else memcpy(tracked, cand, b->m * sizeof *tracked);
  }
  if (st == LV_OK) st = candidates(b, rho - b->hfd, max_omega(tracked, b->m), cand, err);
  if (st == LV_OK) st = track(b, tracked, cand, rho - b->hfd, lo, false, err);
  if (st == LV_OK) st = candidates(b, rho + b->hfd, max_omega(tracked, b->m), cand, err);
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
  b.pool = malloc(MAX_CAND * sizeof *b.pool);
  shape *tr = NULL;
  lv_status st = LV_OK;
  double errv = INFINITY;
  if (!scratch || !b.pool) st = lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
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
  free(b.pool);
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
