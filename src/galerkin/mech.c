/* Mechanics of the DPM Galerkin travel model: mass matrix M(q), its
 * derivatives, Lagrange's equations, gravity, strain and dampers
 * (docs/model-travel-dpm.md, sections 2-4 and 6; the modal damping rule shared
 * with the LPM: docs/model-damping.md). q = [rho, a_1..a_m].
 * Every coefficient is a spline of rho (table.c) and its exact derivative,
 * so the discrete model is a Lagrangian system and the energy identity
 * d(T + V)/dt = tau omega - dissipation holds exactly. */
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
  mc->val_rho = NAN;
  const size_t need = 2 * mc->L.len + 2 * nd * nd + m * nd + 3 * nd + nd * nd;
  mc->mem = calloc(need, sizeof(double));
  if (!mc->mem) return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  double *p = mc->mem;
  mc->val = p; p += mc->L.len;
  mc->der = p; p += mc->L.len;
  mc->M = p; p += nd * nd;
  mc->Mr = p; p += nd * nd;
  mc->Ma = p; p += m * nd;
  mc->h = p; p += nd;
  mc->f = p; p += nd;
  mc->work = p; p += nd + nd * nd;
  return LV_OK;
}

/* The table at rho into mc->val, mc->der, kept for the next call at the
 * same rho: the difference-quotient Jacobian perturbs every state but
 * rho in turn (12 of 13 columns of lab n = 5 with quasi-static modes). */
int gk_mech_table_at(gk_mech *mc, double rho) {
  if (rho == mc->val_rho && !mc->der_ends) return 0;
  mc->val_rho = NAN;
  if (gk_table_eval(mc->tab, rho, mc->val, mc->der) != 0) return -1;
  mc->val_rho = rho;
  mc->der_ends = false;
  return 0;
}

int gk_mech_table_at_ends(gk_mech *mc, double rho) {
  if (rho == mc->val_rho) return 0;
  mc->val_rho = NAN;
  if (gk_table_eval_ends(mc->tab, rho, mc->val, mc->der) != 0) return -1;
  mc->val_rho = rho;
  mc->der_ends = true;
  return 0;
}

void gk_mech_free(gk_mech *mc) {
  if (!mc) return;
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

/* x' A y for an m x m matrix A (row-major). */
static double quad(const double *A, const double *x, const double *y, size_t m) {
  double s = 0.0;
  for (size_t j = 0; j < m; j++) {
    double r = 0.0;
    for (size_t k = 0; k < m; k++) r += A[j * m + k] * y[k];
    s += x[j] * r;
  }
  return s;
}

typedef struct {
  const double *A, *AX, *E, *EX, *P, *C, *D, *DX, *PX, *XX, *K;
} gk_side_view;

static gk_side_view view(const gk_layout *L, const double *v, int s) {
  gk_side_view w;
  w.A = v + gk_vec(L, s, GK_A);
  w.AX = v + gk_vec(L, s, GK_AX);
  w.E = v + gk_vec(L, s, GK_E);
  w.EX = v + gk_vec(L, s, GK_EX);
  w.P = v + gk_mat(L, s, GK_P);
  w.C = v + gk_mat(L, s, GK_C);
  w.D = v + gk_mat(L, s, GK_D);
  w.DX = v + gk_mat(L, s, GK_DX);
  w.PX = v + gk_mat(L, s, GK_PX);
  w.XX = v + gk_mat(L, s, GK_XX);
  w.K = v + gk_mat(L, s, GK_K);
  return w;
}

/* One side's products with the modal amplitudes a, each matrix read once:
 * the rows K a, C a, XX a, DX a, the columns a' D, a' PX, a' DX, and from
 * them the quadratic forms (C and XX are symmetric, K too). */
typedef struct {
  double Ka[LV_GALERKIN_MAX_MODES], Ca[LV_GALERKIN_MAX_MODES], XXa[LV_GALERKIN_MAX_MODES];
  double DXa[LV_GALERKIN_MAX_MODES], aDX[LV_GALERKIN_MAX_MODES];
  double aD[LV_GALERKIN_MAX_MODES], aPX[LV_GALERKIN_MAX_MODES];
  double Aa, AXa, Ea, EXa, aKa, aCa, aXXa, aDXa;
} side_products;

static void products(const gk_side_view *v, const double *a, size_t m, side_products *p) {
  for (size_t k = 0; k < m; k++) p->aD[k] = p->aPX[k] = p->aDX[k] = 0.0;
  for (size_t j = 0; j < m; j++) {
    const double *K = v->K + j * m, *C = v->C + j * m, *XX = v->XX + j * m, *DX = v->DX + j * m;
    const double *D = v->D + j * m, *PX = v->PX + j * m, aj = a[j];
    double ka = 0.0, ca = 0.0, xa = 0.0, da = 0.0;
    for (size_t k = 0; k < m; k++) {
      ka += K[k] * a[k];
      ca += C[k] * a[k];
      xa += XX[k] * a[k];
      da += DX[k] * a[k];
      p->aD[k] += aj * D[k];
      p->aPX[k] += aj * PX[k];
      p->aDX[k] += aj * DX[k];
    }
    p->Ka[j] = ka, p->Ca[j] = ca, p->XXa[j] = xa, p->DXa[j] = da;
  }
  p->Aa = dot(v->A, a, m), p->AXa = dot(v->AX, a, m);
  p->Ea = dot(v->E, a, m), p->EXa = dot(v->EX, a, m);
  p->aKa = dot(p->Ka, a, m), p->aCa = dot(p->Ca, a, m);
  p->aXXa = dot(p->XXa, a, m), p->aDXa = dot(p->DXa, a, m);
}

/* a' X a for the four rho-derivative matrices C, DX, XX, K in one pass. */
static void deriv_quads(const gk_side_view *d, const double *a, size_t m, double out[4]) {
  double s[4] = {0.0, 0.0, 0.0, 0.0};
  for (size_t j = 0; j < m; j++) {
    double r[4] = {0.0, 0.0, 0.0, 0.0};
    for (size_t k = 0; k < m; k++) {
      r[0] += d->C[j * m + k] * a[k];
      r[1] += d->DX[j * m + k] * a[k];
      r[2] += d->XX[j * m + k] * a[k];
      r[3] += d->K[j * m + k] * a[k];
    }
    for (int i = 0; i < 4; i++) s[i] += a[j] * r[i];
  }
  for (int i = 0; i < 4; i++) out[i] = s[i];
}

/* One side's share of the mass matrix (docs/model-travel-dpm.md section 3). */
static void side_mass(const gk_mech *mc, int s, const gk_side_view *v, const side_products *p,
                      double rho, double *M) {
  const size_t m = mc->L.m, nd = mc->nd;
  const double kap = mc->kappa[s], l = mc->l0[s] - kap * rho, Ms = mc->mass[s], mu = mc->mu;
  const double G1 = kap - p->EXa;
  M[0] += mu * (l + 2.0 * p->Aa - 2.0 * kap * l * p->AXa + p->aCa / l - 2.0 * kap * p->aDXa +
                l * p->aXXa) +
          Ms * G1 * G1;
  for (size_t k = 0; k < m; k++) {
    const double mrk = -mu * (kap * l * v->A[k] + kap * p->aD[k] - l * p->aPX[k]) - Ms * G1 * v->E[k];
    M[1 + k] += mrk;
    M[(1 + k) * nd] += mrk;
    for (size_t j = 0; j < m; j++)
      M[(1 + j) * nd + 1 + k] += mu * l * v->P[j * m + k] + Ms * v->E[j] * v->E[k];
  }
}

/* One side's potential forces and guide damper and friction into f; the
 * end body's velocity vend (up) and the damper force fguide along it. */
static void side_forces(const gk_mech *mc, int s, const gk_side_view *v, const gk_side_view *d,
                        const side_products *p, double aKda, const double *a, double rho,
                        double fguide, double *f) {
  const size_t m = mc->L.m;
  const double kap = mc->kappa[s], l = mc->l0[s] - kap * rho, Ms = mc->mass[s];
  const double mu = mc->mu, g = mc->g, ea = mc->ea;
  const double G1 = kap - p->EXa;
  const double dAa = dot(d->A, a, m), dEa = dot(d->E, a, m);
  const double dvdrho = -mu * g * (-kap * l - kap * p->Aa + l * dAa) - Ms * g * (-kap + dEa) +
                        0.5 * ea * (kap * p->aKa / (l * l) + aKda / l);
  f[0] += -dvdrho - fguide * G1;
  for (size_t k = 0; k < m; k++) {
    const double dvda = -mu * g * l * v->A[k] - Ms * g * v->E[k] + ea / l * p->Ka[k];
    f[1 + k] += -dvda + fguide * v->E[k];
  }
}

/* One side's share of dM/drho (Mr, full) and of dM/da_j, whose only
 * non-zero row and column are 0: row 0 of each, Ma[j * nd + c]. */
static void side_mass_derivs(const gk_mech *mc, int s, const gk_side_view *v,
                             const gk_side_view *d, const side_products *p, const double dq[4],
                             const double *a, double rho, double *Mr, double *Ma) {
  const size_t m = mc->L.m, nd = mc->nd;
  const double kap = mc->kappa[s], l = mc->l0[s] - kap * rho, Ms = mc->mass[s], mu = mc->mu;
  const double G1 = kap - p->EXa;
  const double dAa = dot(d->A, a, m), dAXa = dot(d->AX, a, m), dEXa = dot(d->EX, a, m);
  const double aCda = dq[0], aDXda = dq[1], aXXda = dq[2];
  Mr[0] += mu * (-kap + 2.0 * dAa + 2.0 * p->AXa - 2.0 * kap * l * dAXa + aCda / l +
                 kap * p->aCa / (l * l) - 2.0 * kap * aDXda - kap * p->aXXa + l * aXXda) -
           2.0 * Ms * G1 * dEXa;
  for (size_t k = 0; k < m; k++) {
    double sdd = 0.0, spd = 0.0;
    for (size_t j = 0; j < m; j++) {
      sdd += a[j] * d->D[j * m + k];
      spd += a[j] * d->PX[j * m + k];
    }
    const double r = -mu * (-v->A[k] + kap * l * d->A[k] + kap * sdd + kap * p->aPX[k] - l * spd) -
                     Ms * (-dEXa * v->E[k] + G1 * d->E[k]);
    Mr[1 + k] += r;
    Mr[(1 + k) * nd] += r;
    for (size_t j = 0; j < m; j++)
      Mr[(1 + j) * nd + 1 + k] += mu * (-kap * v->P[j * m + k] + l * d->P[j * m + k]) +
                                  Ms * (d->E[j] * v->E[k] + v->E[j] * d->E[k]);
  }
  for (size_t j = 0; j < m; j++) {
    double *Mj = Ma + j * nd;
    Mj[0] += mu * (2.0 * v->A[j] - 2.0 * kap * l * v->AX[j] + 2.0 * p->Ca[j] / l -
                   2.0 * kap * (p->DXa[j] + p->aDX[j]) + 2.0 * l * p->XXa[j]) -
             2.0 * Ms * G1 * v->EX[j];
    for (size_t k = 0; k < m; k++)
      Mj[1 + k] += -mu * (kap * v->D[j * m + k] - l * v->PX[j * m + k]) + Ms * v->EX[j] * v->E[k];
  }
}

/* The extra modal damping of the lowest cm_modes modes: the excess over the
 * point dampers' modal share (docs/model-damping.md), from the interpolated
 * frequency W and the mode's body values E; its sheave value is
 * delta = -M_rk / M_rr of the undeformed state (the mode is mass-orthogonal
 * to the rigid-body mode). */
static void modal_damping(const gk_mech *mc, double rho, const double *ad, double *f,
                          gk_energy *en) {
  const gk_layout *L = &mc->L;
  const double *W = mc->val + gk_w(L), mu = mc->mu;
  double mrr0 = mc->m_sheave;
  for (int s = 0; s < 2; s++) mrr0 += mu * (mc->l0[s] - mc->kappa[s] * rho) + mc->mass[s];
  for (size_t k = 0; k < mc->cm_modes; k++) {
    double mrk0 = 0.0;
    for (int s = 0; s < 2; s++) {
      const double l = mc->l0[s] - mc->kappa[s] * rho;
      mrk0 -= mc->kappa[s] * (mu * l * mc->val[gk_vec(L, s, GK_A) + k] +
                              mc->mass[s] * mc->val[gk_vec(L, s, GK_E) + k]);
    }
    const double delta = -mrk0 / mrr0;
    const double ck = lv_travel_modal_excess(mc->inst, W[k], delta,
                                             delta - mc->val[gk_vec(L, 0, GK_E) + k],
                                             -delta - mc->val[gk_vec(L, 1, GK_E) + k]);
    if (f) f[1 + k] -= ck * ad[k];
    if (en) en->dissipation += ck * ad[k] * ad[k];
  }
}

/* The table at rho for an assembly of this kind: a sample reads only the
 * rho-derivatives of E and EX (the end bodies' accelerations). */
static int table_for(gk_mech *mc, double rho, gk_assembly kind) {
  return kind == GK_ASSEMBLE_SAMPLE ? gk_mech_table_at_ends(mc, rho) : gk_mech_table_at(mc, rho);
}

int gk_mech_assemble_at(gk_mech *mc, const double *q, const double *qd, double tau,
                        gk_assembly kind, gk_energy *en) {
  const gk_layout *L = &mc->L;
  const size_t m = L->m, nd = mc->nd;
  const double rho = q[0], rd = qd[0];
  const double *a = q + 1, *ad = qd + 1;
  for (int s = 0; s < 2; s++)
    if (!(mc->l0[s] - mc->kappa[s] * rho > 0.0)) return -1;
  if (table_for(mc, rho, kind) != 0) return -1;
  const bool forces = kind != GK_ASSEMBLE_SAMPLE, derivs = kind == GK_ASSEMBLE_FULL;
  double *M = mc->M, *f = forces ? mc->f : NULL;
  memset(M, 0, nd * nd * sizeof *M);
  if (derivs) {
    memset(mc->Mr, 0, nd * nd * sizeof *mc->Mr);
    memset(mc->Ma, 0, m * nd * sizeof *mc->Ma);
  }
  M[0] = mc->m_sheave;
  if (f) {
    memset(f, 0, nd * sizeof *f);
    f[0] = tau / mc->radius - mc->c_sheave * rd;
  }
  if (en) memset(en, 0, sizeof *en);
  for (int s = 0; s < 2; s++) {
    const gk_side_view v = view(L, mc->val, s), d = view(L, mc->der, s);
    side_products p;
    products(&v, a, m, &p);
    side_mass(mc, s, &v, &p, rho, M);
    const double vend = rd * (mc->kappa[s] - p.EXa) - dot(v.E, ad, m);
    const double fguide = mc->damper[s] * vend + lv_guide_friction_force(mc->friction[s], vend);
    double dq[4];
    if (forces) deriv_quads(&d, a, m, dq);
    if (f) side_forces(mc, s, &v, &d, &p, dq[3], a, rho, fguide, f);
    if (derivs) side_mass_derivs(mc, s, &v, &d, &p, dq, a, rho, mc->Mr, mc->Ma);
    if (en) {
      const double l = mc->l0[s] - mc->kappa[s] * rho;
      en->gravity += -mc->mu * mc->g * (0.5 * l * l + l * p.Aa) - mc->mass[s] * mc->g * (l + p.Ea);
      en->strain += 0.5 * mc->ea * p.aKa / l;
      en->dissipation += fguide * vend;
      if (s == 0) en->v_car = vend;
      else en->v_cw = vend;
    }
  }
  if (mc->cm_on != 0.0) modal_damping(mc, rho, ad, f, en);
  if (en) {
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
  const gk_layout *L = &mc->L;
  const size_t m = L->m;
  for (int s = 0; s < 2; s++) {
    const gk_side_view v = view(L, mc->val, s), d = view(L, mc->der, s);
    const double kap = mc->kappa[s];
    const double G1 = kap - dot(v.EX, q + 1, m);
    const double acc = qdd[0] * G1 - qd[0] * (dot(d.EX, q + 1, m) * qd[0] + dot(v.EX, qd + 1, m)) -
                       dot(v.E, qdd + 1, m) - qd[0] * dot(d.E, qd + 1, m);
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

void gk_mech_stiffness_load(const gk_mech *mc, double rho, double *Kt, double *b) {
  const gk_layout *L = &mc->L;
  const size_t m = L->m;
  memset(Kt, 0, m * m * sizeof *Kt);
  memset(b, 0, m * sizeof *b);
  for (int s = 0; s < 2; s++) {
    const gk_side_view v = view(L, mc->val, s);
    const double l = mc->l0[s] - mc->kappa[s] * rho;
    for (size_t j = 0; j < m; j++) {
      b[j] += mc->mu * mc->g * l * v.A[j] + mc->mass[s] * mc->g * v.E[j];
      for (size_t k = 0; k < m; k++) Kt[j * m + k] += mc->ea / l * v.K[j * m + k];
    }
  }
}

int gk_mech_static(gk_mech *mc, double rho, double *q, double *torque) {
  const size_t m = mc->L.m;
  if (gk_mech_table_at(mc, rho) != 0) return -1;
  double *Kt = mc->Mr, *b = mc->h; /* scratch */
  gk_mech_stiffness_load(mc, rho, Kt, b);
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
