/* The DPM Lagrangian's coefficients as functions of rho (galerkin_internal.h,
 * gk_coef; docs/model-travel-dpm.md section 2, "Coefficient form").
 *
 * The kinetic and potential energies are polynomials in the modal
 * amplitudes a (quadratic, for T in (rho_dot, a_dot) too) whose coefficients
 * depend on rho only: sums over both sides of the table's shape integrals
 * times mu, l_s = l0_s - kappa_s rho, 1 / l_s and the end masses. They are
 * summed here once per table node, with their first and second
 * rho-derivatives by the product rule from the table's node data (values,
 * first and second derivatives), and interpolated by the same quintic
 * Hermite as the table. A right-hand side then costs one interpolation of
 * 8 m + 4 m^2 numbers and matrix-vector products with four m x m matrices,
 * instead of interpolating 11 integrals per side (8 m + 14 m^2 numbers) and
 * combining them at every call. The mass matrix and its derivatives come
 * from one interpolant and its exact derivative, so the model stays a
 * Lagrangian system (the energy identity holds); the interpolants of the
 * sums and the sums of the interpolants differ at the table's
 * interpolation error (tests/test_galerkin_coef.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "galerkin_internal.h"

/* A function of rho with its first and second derivatives. */
typedef struct {
  double v, d, s;
} jet;

static jet jmul(jet a, jet b) {
  return (jet){a.v * b.v, a.d * b.v + a.v * b.d, a.s * b.v + 2.0 * a.d * b.d + a.v * b.s};
}
static jet jscale(double c, jet a) { return (jet){c * a.v, c * a.d, c * a.s}; }
static jet jadd(jet a, jet b) { return (jet){a.v + b.v, a.d + b.d, a.s + b.s}; }
static jet jsym(jet a, jet b) { return jscale(0.5, jadd(a, b)); }

/* Node data of the table at node i, quantity offset o. */
typedef struct {
  const double *val, *der, *dd;
  size_t len, i;
} node_view;

static jet at(const node_view *n, size_t o) {
  const size_t k = n->i * n->len + o;
  return (jet){n->val[k], n->der[k], n->dd[k]};
}

/* Accumulates jet x into the node data of quantity o of the coefficients. */
static void put(gk_coef *c, size_t i, size_t o, jet x) {
  const size_t k = i * c->len + o;
  c->val[k] += x.v;
  c->der[k] += x.d;
  c->dd[k] += x.s;
}

/* One side's share of the coefficients at node i (rho = x_i). */
static void side_at(gk_coef *c, const gk_mech *mc, const node_view *n, int s, double rho) {
  const gk_layout *L = &mc->L;
  const size_t m = L->m;
  const double kap = mc->kappa[s], l0 = mc->l0[s] - kap * rho, Ms = mc->mass[s];
  const double mu = mc->mu, g = mc->g, ea = mc->ea;
  const jet l = {l0, -kap, 0.0}, il = {1.0 / l0, kap / (l0 * l0), 2.0 * kap * kap / (l0 * l0 * l0)};
  const int eo = s == 0 ? GC_E_CAR : GC_E_CW, xo = s == 0 ? GC_EX_CAR : GC_EX_CW;
  for (size_t j = 0; j < m; j++) {
    const jet A = at(n, gk_vec(L, s, GK_A) + j), AX = at(n, gk_vec(L, s, GK_AX) + j);
    const jet E = at(n, gk_vec(L, s, GK_E) + j), EX = at(n, gk_vec(L, s, GK_EX) + j);
    put(c, n->i, gc_vec(m, eo) + j, E);
    put(c, n->i, gc_vec(m, xo) + j, EX);
    /* beta_j = 2 mu (A_j - kappa l AX_j) - 2 M_s kappa EX_j */
    put(c, n->i, gc_vec(m, GC_BETA) + j,
        jadd(jscale(2.0 * mu, jadd(A, jscale(-kap, jmul(l, AX)))), jscale(-2.0 * Ms * kap, EX)));
    /* gamma_j = -mu kappa l A_j - M_s kappa E_j */
    put(c, n->i, gc_vec(m, GC_GAMMA) + j,
        jadd(jscale(-mu * kap, jmul(l, A)), jscale(-Ms * kap, E)));
    /* b_j = mu g l A_j + M_s g E_j */
    put(c, n->i, gc_vec(m, GC_LOAD) + j, jadd(jscale(mu * g, jmul(l, A)), jscale(Ms * g, E)));
    for (size_t k = 0; k < m; k++) {
      const size_t jk = j * m + k, kj = k * m + j;
      const jet Ek = at(n, gk_vec(L, s, GK_E) + k), EXk = at(n, gk_vec(L, s, GK_EX) + k);
      const size_t oC = gk_mat(L, s, GK_C), oX = gk_mat(L, s, GK_DX), oXX = gk_mat(L, s, GK_XX);
      const size_t oP = gk_mat(L, s, GK_P), oD = gk_mat(L, s, GK_D), oPX = gk_mat(L, s, GK_PX);
      const size_t oK = gk_mat(L, s, GK_K);
      /* G = mu (C / l - kappa (DX + DX') + l XX) + M_s EX EX' (symmetric parts) */
      const jet C = jsym(at(n, oC + jk), at(n, oC + kj)), XX = jsym(at(n, oXX + jk), at(n, oXX + kj));
      const jet DX2 = jadd(at(n, oX + jk), at(n, oX + kj));
      put(c, n->i, gc_mat(m, GC_G) + jk,
          jadd(jscale(mu, jadd(jadd(jmul(C, il), jscale(-kap, DX2)), jmul(l, XX))),
               jscale(Ms, jmul(EX, EXk))));
      /* Dl = -mu (kappa D - l PX) + M_s EX E' */
      put(c, n->i, gc_mat(m, GC_DL) + jk,
          jadd(jscale(-mu, jadd(jscale(kap, at(n, oD + jk)), jscale(-1.0, jmul(l, at(n, oPX + jk))))),
               jscale(Ms, jmul(EX, Ek))));
      /* Mb = mu l P + M_s E E' */
      const jet P = jsym(at(n, oP + jk), at(n, oP + kj));
      put(c, n->i, gc_mat(m, GC_MB) + jk, jadd(jscale(mu, jmul(l, P)), jscale(Ms, jmul(E, Ek))));
      /* Kt = EA K / l */
      put(c, n->i, gc_mat(m, GC_KT) + jk, jscale(ea, jmul(jsym(at(n, oK + jk), at(n, oK + kj)), il)));
    }
  }
}

lv_status gk_coef_build(gk_coef *c, const gk_mech *mc, lv_error *err) {
  const lv_galerkin_table *t = mc->tab;
  const gk_layout *L = &mc->L;
  const size_t m = L->m;
  memset(c, 0, sizeof *c);
  c->m = m;
  c->len = GC_NVEC * m + GC_NMAT * m * m;
  const double *x;
  const size_t n = gk_table_nodes(t, &x);
  c->mem = calloc(3 * n * c->len, sizeof *c->mem);
  if (!c->mem) return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  c->val = c->mem;
  c->der = c->val + n * c->len;
  c->dd = c->der + n * c->len;
  node_view nv = {.len = L->len};
  gk_table_node_data(t, &nv.val, &nv.der, &nv.dd);
  for (size_t i = 0; i < n; i++) {
    nv.i = i;
    for (int s = 0; s < 2; s++) side_at(c, mc, &nv, s, x[i]);
    for (size_t j = 0; j < m; j++) put(c, i, gc_vec(m, GC_W) + j, at(&nv, gk_w(L) + j));
  }
  c->sp = (gk_spline5){.n = n, .len = c->len, .stride = c->len, .x = x,
                       .val = c->val, .der = c->der, .dd = c->dd};
  return LV_OK;
}

void gk_coef_free(gk_coef *c) {
  if (!c) return;
  free(c->mem);
  c->mem = c->val = c->der = c->dd = NULL;
}

int gk_coef_eval(const gk_coef *c, double rho, size_t *hint, double *val, double *der,
                 bool ends_only) {
  gk_spline5_point p;
  if (gk_spline5_locate(&c->sp, rho, hint, &p) != 0) return -1;
  gk_spline5_apply(&c->sp, &p, 0, 0, c->len, val);
  /* the end bodies' E and EX of both sides lead the layout */
  gk_spline5_apply(&c->sp, &p, 1, 0, ends_only ? gc_vec(c->m, GC_BETA) : c->len, der);
  return 0;
}

void gk_coef_node(const gk_coef *c, size_t i, const double **val, const double **der,
                  const double **dd) {
  *val = c->val + i * c->len;
  *der = c->der + i * c->len;
  *dd = c->dd + i * c->len;
}

void gk_coef_closed(const gk_mech *mc, double rho, double *alpha, double *dalpha, double *v0,
                    double *dv0) {
  *alpha = mc->m_sheave, *dalpha = 0.0, *v0 = 0.0, *dv0 = 0.0;
  for (int s = 0; s < 2; s++) {
    const double kap = mc->kappa[s], l = mc->l0[s] - kap * rho, Ms = mc->mass[s];
    *alpha += mc->mu * l + Ms * kap * kap;
    *dalpha -= mc->mu * kap;
    *v0 -= mc->mu * mc->g * 0.5 * l * l + Ms * mc->g * l;
    *dv0 += mc->mu * mc->g * kap * l + Ms * mc->g * kap;
  }
}
