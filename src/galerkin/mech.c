/* Mechanics of the DPM Galerkin travel model: mass matrix M(q), its
 * derivatives, Lagrange's equations, gravity, strain and dampers
 * (docs/model-travel-dpm.md, sections 2-4 and 6; the modal damping rule shared
 * with the LPM: docs/model-damping.md). q = [rho, a_1..a_m].
 * Every coefficient is a spline of rho (coef.c, from the table of table.c)
 * and its exact derivative, so the discrete model is a Lagrangian system
 * and the energy identity d(T + V)/dt = tau omega - dissipation holds
 * exactly. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "galerkin_internal.h"
#include "travel/runner.h"

lv_status gk_mech_init(gk_mech *mc, const lv_installation *inst, const lv_galerkin_table *tab,
                       double car_rope0, bool modal_damping, lv_error *err) {
  memset(mc, 0, sizeof *mc);
  mc->tab = tab;
  mc->L = *gk_table_layout(tab);
  const size_t m = mc->L.m, nd = m + 1;
  mc->nd = nd;
  mc->l0[0] = car_rope0;
  mc->kappa[0] = 1.0;
  mc->l0[1] = inst->rope.length - car_rope0;
  mc->kappa[1] = -1.0;
  mc->mass[0] = inst->car.mass;
  mc->mass[1] = inst->counterweight.mass;
  mc->damper[0] = inst->damping.car_guides;
  mc->damper[1] = inst->damping.counterweight_guides;
  mc->friction[0] = inst->damping.car_guide_friction;
  mc->friction[1] = inst->damping.counterweight_guide_friction;
  mc->mu = inst->rope.linear_density;
  mc->ea = inst->rope.axial_stiffness;
  mc->g = inst->gravity;
  mc->radius = inst->sheave.radius;
  mc->m_sheave = inst->sheave.inertia / (mc->radius * mc->radius);
  mc->c_sheave = inst->damping.sheave;
  mc->cm_on = modal_damping ? 1.0 : 0.0;
  mc->inst = inst;
  mc->cm_modes = lv_travel_modal_count(inst, m);
  mc->cv_rho = NAN;
  lv_status st = gk_coef_build(&mc->coef, mc, err);
  if (st != LV_OK) return st;
  const size_t cl = mc->coef.len;
  const size_t need = 2 * cl + 2 * nd * nd + m * nd + 3 * nd + nd * nd;
  mc->mem = calloc(need, sizeof(double));
  if (!mc->mem) return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  double *p = mc->mem;
  mc->cv = p; p += cl;
  mc->cd = p; p += cl;
  mc->M = p; p += nd * nd;
  mc->Mr = p; p += nd * nd;
  mc->Ma = p; p += m * nd;
  mc->h = p; p += nd;
  mc->f = p; p += nd;
  mc->work = p; p += nd + nd * nd;
  return LV_OK;
}

/* The coefficients at rho into mc->cv, mc->cd, kept for the next call at
 * the same rho: the difference-quotient Jacobian perturbs every state but
 * rho in turn (12 of 13 columns of lab n = 5 with quasi-static modes). */
int gk_mech_coef_at(gk_mech *mc, double rho) {
  if (rho == mc->cv_rho && !mc->cd_ends) return 0;
  mc->cv_rho = NAN;
  if (gk_coef_eval(&mc->coef, rho, &mc->chint, mc->cv, mc->cd, false) != 0) return -1;
  mc->cv_rho = rho;
  mc->cd_ends = false;
  return 0;
}

int gk_mech_coef_at_ends(gk_mech *mc, double rho) {
  if (rho == mc->cv_rho) return 0;
  mc->cv_rho = NAN;
  if (gk_coef_eval(&mc->coef, rho, &mc->chint, mc->cv, mc->cd, true) != 0) return -1;
  mc->cv_rho = rho;
  mc->cd_ends = true;
  return 0;
}

void gk_mech_free(gk_mech *mc) {
  if (!mc) return;
  gk_coef_free(&mc->coef);
  free(mc->mem);
  free(mc->qs_mem);
  free(mc->zt);
  mc->mem = NULL;
  mc->qs_mem = NULL;
  mc->zt = NULL;
}

static double dot(const double *x, const double *y, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; i++) s += x[i] * y[i];
  return s;
}

/* x' A y for an n x n matrix A (row-major). */
static double quad(const double *A, const double *x, const double *y, size_t n) {
  double s = 0.0;
  for (size_t j = 0; j < n; j++) s += x[j] * dot(A + j * n, y, n);
  return s;
}

/* The coefficients of one evaluation (values or rho-derivatives). */
typedef struct {
  const double *E[2], *EX[2], *beta, *gamma, *load, *W, *G, *Dl, *Mb, *Kt;
} coef_view;

static coef_view cview(size_t m, const double *c) {
  return (coef_view){.E = {c + gc_vec(m, GC_E_CAR), c + gc_vec(m, GC_E_CW)},
                     .EX = {c + gc_vec(m, GC_EX_CAR), c + gc_vec(m, GC_EX_CW)},
                     .beta = c + gc_vec(m, GC_BETA),
                     .gamma = c + gc_vec(m, GC_GAMMA),
                     .load = c + gc_vec(m, GC_LOAD),
                     .W = c + gc_vec(m, GC_W),
                     .G = c + gc_mat(m, GC_G),
                     .Dl = c + gc_mat(m, GC_DL),
                     .Mb = c + gc_mat(m, GC_MB),
                     .Kt = c + gc_mat(m, GC_KT)};
}

/* y = X a (rows) and z = X' a (columns) of an m x m matrix; z may be NULL. */
static void mat_vec(const double *X, const double *a, size_t m, double *y, double *z) {
  if (z)
    for (size_t k = 0; k < m; k++) z[k] = 0.0;
  for (size_t j = 0; j < m; j++) {
    if (y) y[j] = dot(X + j * m, a, m);
    if (z)
      for (size_t k = 0; k < m; k++) z[k] += a[j] * X[j * m + k];
  }
}

/* The extra modal damping of the lowest cm_modes modes: the excess over the
 * point dampers' modal share (docs/model-damping.md), from the interpolated
 * frequency W and the mode's body values E; its sheave value is
 * delta = -M_rk / M_rr of the undeformed state (the mode is mass-orthogonal
 * to the rigid-body mode): -gamma_k / alpha. */
static void modal_damping(const gk_mech *mc, const coef_view *v, double alpha, const double *ad,
                          double *f, gk_energy *en) {
  for (size_t k = 0; k < mc->cm_modes; k++) {
    const double delta = -v->gamma[k] / alpha;
    const double ck = lv_travel_modal_excess(mc->inst, v->W[k], delta, delta - v->E[0][k],
                                             -delta - v->E[1][k]);
    if (f) f[1 + k] -= ck * ad[k];
    if (en) en->dissipation += ck * ad[k] * ad[k];
  }
}

/* The coefficients at rho for an assembly of this kind: a sample reads only
 * the rho-derivatives of E and EX (the end bodies' accelerations). */
static int coef_for(gk_mech *mc, double rho, gk_assembly kind) {
  return kind == GK_ASSEMBLE_SAMPLE ? gk_mech_coef_at_ends(mc, rho) : gk_mech_coef_at(mc, rho);
}

/* dM/drho (Mr, full) and row 0 of each dM/da_j (Ma[j nd + c]), its only
 * non-zero row and column: d(a' G a)/da_j = 2 (G a)_j (G symmetric). */
static void mass_derivs(gk_mech *mc, const coef_view *v, const coef_view *d, const double *a,
                        const double *Ga, double dalpha) {
  const size_t m = mc->L.m, nd = mc->nd;
  double *Mr = mc->Mr, *Ma = mc->Ma, Dd[LV_GALERKIN_MAX_MODES];
  mat_vec(d->Dl, a, m, NULL, Dd);
  Mr[0] = dalpha + dot(d->beta, a, m) + quad(d->G, a, a, m);
  for (size_t k = 0; k < m; k++) {
    Mr[1 + k] = Mr[(1 + k) * nd] = d->gamma[k] + Dd[k];
    for (size_t j = 0; j < m; j++) Mr[(1 + j) * nd + 1 + k] = d->Mb[j * m + k];
  }
  for (size_t j = 0; j < m; j++) {
    Ma[j * nd] = v->beta[j] + 2.0 * Ga[j];
    memcpy(Ma + j * nd + 1, v->Dl + j * m, m * sizeof *Ma);
  }
}

int gk_mech_assemble_at(gk_mech *mc, const double *q, const double *qd, double tau,
                        gk_assembly kind, gk_energy *en) {
  const size_t m = mc->L.m, nd = mc->nd;
  const double rho = q[0], rd = qd[0];
  const double *a = q + 1, *ad = qd + 1;
  for (int s = 0; s < 2; s++)
    if (!(mc->l0[s] - mc->kappa[s] * rho > 0.0)) return -1;
  if (coef_for(mc, rho, kind) != 0) return -1;
  const coef_view v = cview(m, mc->cv), d = cview(m, mc->cd);
  double alpha, dalpha, v0, dv0;
  gk_coef_closed(mc, rho, &alpha, &dalpha, &v0, &dv0);
  double Ga[LV_GALERKIN_MAX_MODES], Da[LV_GALERKIN_MAX_MODES], Ka[LV_GALERKIN_MAX_MODES];
  mat_vec(v.G, a, m, Ga, NULL);
  mat_vec(v.Dl, a, m, NULL, Da);
  mat_vec(v.Kt, a, m, Ka, NULL);
  double *M = mc->M;
  M[0] = alpha + dot(v.beta, a, m) + dot(Ga, a, m);
  for (size_t k = 0; k < m; k++) {
    M[1 + k] = M[(1 + k) * nd] = v.gamma[k] + Da[k];
    memcpy(M + (1 + k) * nd + 1, v.Mb + k * m, m * sizeof *M);
  }
  const bool forces = kind != GK_ASSEMBLE_SAMPLE;
  double *f = forces ? mc->f : NULL;
  if (f) {
    /* f = Q - dV/dq: dV/drho = V0' - b'.a + a' Kt' a / 2, dV/da = -b + Kt a */
    f[0] = tau / mc->radius - mc->c_sheave * rd - dv0 + dot(d.load, a, m) -
           0.5 * quad(d.Kt, a, a, m);
    for (size_t k = 0; k < m; k++) f[1 + k] = v.load[k] - Ka[k];
  }
  if (en) memset(en, 0, sizeof *en);
  for (int s = 0; s < 2; s++) {
    /* the end body: velocity (up), guide damper and friction along it */
    const double G1 = mc->kappa[s] - dot(v.EX[s], a, m);
    const double vend = rd * G1 - dot(v.E[s], ad, m);
    const double fguide = mc->damper[s] * vend + lv_guide_friction_force(mc->friction[s], vend);
    if (f) {
      f[0] -= fguide * G1;
      for (size_t k = 0; k < m; k++) f[1 + k] += fguide * v.E[s][k];
    }
    if (en) {
      en->dissipation += fguide * vend;
      if (s == 0) en->v_car = vend;
      else en->v_cw = vend;
    }
  }
  if (kind == GK_ASSEMBLE_FULL) mass_derivs(mc, &v, &d, a, Ga, dalpha);
  if (mc->cm_on != 0.0) modal_damping(mc, &v, alpha, ad, f, en);
  if (en) {
    en->gravity = v0 - dot(v.load, a, m);
    en->strain = 0.5 * dot(Ka, a, m);
    en->dissipation += mc->c_sheave * rd * rd;
    en->kinetic = 0.5 * quad(M, qd, qd, nd);
  }
  return 0;
}

/* rhs = f - h after a full assembly, h = Mdot qd - (1/2) [qd' dM/dq_i qd]_i,
 * with Mdot = Mr rd + sum_j Ma_j ad_j and each Ma_j non-zero only in row
 * and column 0 (A00 its corner): qd' Ma_j qd = 2 rd w_j - A00 rd^2 with
 * w_j = (row 0 of Ma_j) qd, and (Mdot qd)_i = rd (u_i + g_i) for i >= 1
 * with u = Mr qd, g_i = sum_j ad_j (Ma_j)_0i. */
void gk_mech_forces_minus_h(gk_mech *mc, const double *qd, double *rhs) {
  const size_t m = mc->L.m, nd = mc->nd;
  const double *Mr = mc->Mr, *Ma = mc->Ma, rd = qd[0];
  double u[LV_GALERKIN_MAX_MODES + 1] = {0.0}, g[LV_GALERKIN_MAX_MODES + 1] = {0.0};
  double w[LV_GALERKIN_MAX_MODES] = {0.0};
  for (size_t i = 0; i < nd; i++) u[i] = dot(Mr + i * nd, qd, nd);
  for (size_t j = 0; j < m; j++) {
    w[j] = dot(Ma + j * nd, qd, nd);
    for (size_t k = 0; k < nd; k++) g[k] += qd[1 + j] * Ma[j * nd + k];
  }
  double h0 = rd * u[0] - 0.5 * dot(qd, u, nd);
  for (size_t j = 0; j < m; j++) h0 += qd[1 + j] * w[j];
  rhs[0] = mc->f[0] - h0;
  for (size_t j = 0; j < m; j++) {
    const double h = rd * (u[1 + j] + g[1 + j]) - rd * w[j] + 0.5 * Ma[j * nd] * rd * rd;
    rhs[1 + j] = mc->f[1 + j] - h;
  }
}

/* The end bodies' accelerations (up) from the full q, qd, qdd. */
void gk_mech_body_accel(gk_mech *mc, const double *q, const double *qd, const double *qdd,
                        gk_energy *en) {
  const size_t m = mc->L.m;
  const coef_view v = cview(m, mc->cv), d = cview(m, mc->cd);
  for (int s = 0; s < 2; s++) {
    const double G1 = mc->kappa[s] - dot(v.EX[s], q + 1, m);
    const double acc = qdd[0] * G1 -
                       qd[0] * (dot(d.EX[s], q + 1, m) * qd[0] + dot(v.EX[s], qd + 1, m)) -
                       dot(v.E[s], qdd + 1, m) - qd[0] * dot(d.E[s], qd + 1, m);
    if (s == 0) en->a_car = acc;
    else en->a_cw = acc;
  }
}

int gk_mech_accel(gk_mech *mc, const double *q, const double *qd, double tau, double *qdd,
                  gk_energy *en) {
  const size_t nd = mc->nd;
  if (gk_mech_assemble_at(mc, q, qd, tau, GK_ASSEMBLE_FULL, en) != 0) return -1;
  gk_mech_forces_minus_h(mc, qd, qdd);
  /* M is destroyed by the factorisation: copy it to the scratch */
  double *Md = mc->work + nd;
  memcpy(Md, mc->M, nd * nd * sizeof *Md);
  if (trv_chol_solve(Md, nd, qdd) != 0) return -1;
  if (en) gk_mech_body_accel(mc, q, qd, qdd, en);
  return 0;
}

int gk_mech_static(gk_mech *mc, double rho, double *q, double *torque) {
  const size_t m = mc->L.m;
  if (gk_mech_coef_at(mc, rho) != 0) return -1;
  /* V = V0 - b.a + a' Kt a / 2 is least at Kt a = b */
  double *Kt = mc->Mr, *b = mc->h; /* scratch */
  memcpy(Kt, mc->cv + gc_mat(m, GC_KT), m * m * sizeof *Kt);
  memcpy(b, mc->cv + gc_vec(m, GC_LOAD), m * sizeof *b);
  if (trv_chol_solve(Kt, m, b) != 0) return -1;
  q[0] = rho;
  memcpy(q + 1, b, m * sizeof *q);
  /* holding torque: tau / r = dV/drho at rest */
  double *zero = mc->work + mc->nd;
  memset(zero, 0, mc->nd * sizeof *zero);
  if (gk_mech_assemble_at(mc, q, zero, 0.0, GK_ASSEMBLE_FORCES, NULL) != 0) return -1;
  *torque = -mc->f[0] * mc->radius;
  return 0;
}
