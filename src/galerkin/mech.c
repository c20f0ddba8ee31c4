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
  const size_t need = 2 * mc->L.len + nd * nd * (2 + m) + 3 * nd + nd * nd;
  mc->mem = calloc(need, sizeof(double));
  if (!mc->mem) return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  double *p = mc->mem;
  mc->val = p; p += mc->L.len;
  mc->der = p; p += mc->L.len;
  mc->M = p; p += nd * nd;
  mc->Mr = p; p += nd * nd;
  mc->Ma = p; p += m * nd * nd;
  mc->h = p; p += nd;
  mc->f = p; p += nd;
  mc->work = p; p += nd + nd * nd;
  return LV_OK;
}

/* The table at rho into mc->val, mc->der, kept for the next call at the
 * same rho: the difference-quotient Jacobian perturbs every state but
 * rho in turn (12 of 13 columns of lab n = 5 with quasi-static modes). */
int gk_mech_table_at(gk_mech *mc, double rho) {
  if (rho == mc->val_rho) return 0;
  mc->val_rho = NAN;
  if (gk_table_eval(mc->tab, rho, mc->val, mc->der) != 0) return -1;
  mc->val_rho = rho;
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

/* Fills M, Mr = dM/drho, Ma[j] = dM/da_j and the generalised forces
 * f = Q - dV/dq (without the velocity terms h) at (q, qd); en may be NULL.
 * want_deriv = false skips Mr and Ma (mass matrix only). */
int gk_mech_assemble_at(gk_mech *mc, const double *q, const double *qd, double tau,
                       bool want_deriv, gk_energy *en, bool evaluated) {
  const gk_layout *L = &mc->L;
  const size_t m = L->m, nd = mc->nd;
  const double rho = q[0], rd = qd[0];
  const double *a = q + 1, *ad = qd + 1;
  for (int s = 0; s < 2; s++)
    if (!(mc->l0[s] - mc->kappa[s] * rho > 0.0)) return -1;
  if (!evaluated && gk_mech_table_at(mc, rho) != 0) return -1;
  double *M = mc->M, *Mr = mc->Mr, *Ma = mc->Ma, *f = mc->f;
  memset(M, 0, nd * nd * sizeof *M);
  if (want_deriv) {
    memset(Mr, 0, nd * nd * sizeof *Mr);
    memset(Ma, 0, m * nd * nd * sizeof *Ma);
  }
  memset(f, 0, nd * sizeof *f);
  M[0] = mc->m_sheave;
  f[0] = tau / mc->radius - mc->c_sheave * rd;
  const double mu = mc->mu, g = mc->g, ea = mc->ea;
  double *ca = mc->work; /* m scratch */
  if (en) memset(en, 0, sizeof *en);
  for (int s = 0; s < 2; s++) {
    const gk_side_view v = view(L, mc->val, s), d = view(L, mc->der, s);
    const double kap = mc->kappa[s], l = mc->l0[s] - kap * rho, Ms = mc->mass[s];
    const double Aa = dot(v.A, a, m), AXa = dot(v.AX, a, m), Ea = dot(v.E, a, m);
    const double EXa = dot(v.EX, a, m);
    const double aCa = quad(v.C, a, a, m), aDXa = quad(v.DX, a, a, m);
    const double aXXa = quad(v.XX, a, a, m), aKa = quad(v.K, a, a, m);
    const double G1 = kap - EXa;
    /* mass matrix */
    M[0] += mu * (l + 2.0 * Aa - 2.0 * kap * l * AXa + aCa / l - 2.0 * kap * aDXa + l * aXXa) +
            Ms * G1 * G1;
    for (size_t k = 0; k < m; k++) {
      double sd = 0.0, sp = 0.0;
      for (size_t j = 0; j < m; j++) {
        sd += a[j] * v.D[j * m + k];
        sp += a[j] * v.PX[j * m + k];
      }
      const double mrk = -mu * (kap * l * v.A[k] + kap * sd - l * sp) - Ms * G1 * v.E[k];
      M[1 + k] += mrk;
      M[(1 + k) * nd] += mrk;
      for (size_t j = 0; j < m; j++)
        M[(1 + j) * nd + 1 + k] += mu * l * v.P[j * m + k] + Ms * v.E[j] * v.E[k];
    }
    /* potential forces and dampers */
    const double vend = rd * G1 - dot(v.E, ad, m);
    /* guide damper and friction on the end body, along vend */
    const double fguide = mc->damper[s] * vend + lv_guide_friction_force(mc->friction[s], vend);
    const double dAa = dot(d.A, a, m), dEa = dot(d.E, a, m), aKda = quad(d.K, a, a, m);
    const double dvdrho = -mu * g * (-kap * l - kap * Aa + l * dAa) - Ms * g * (-kap + dEa) +
                          0.5 * ea * (kap * aKa / (l * l) + aKda / l);
    f[0] += -dvdrho - fguide * G1;
    for (size_t k = 0; k < m; k++) {
      double ka = 0.0;
      for (size_t j = 0; j < m; j++) ka += v.K[k * m + j] * a[j];
      const double dvda = -mu * g * l * v.A[k] - Ms * g * v.E[k] + ea / l * ka;
      f[1 + k] += -dvda + fguide * v.E[k];
    }
    if (en) {
      en->gravity += -mu * g * (0.5 * l * l + l * Aa) - Ms * g * (l + Ea);
      en->strain += 0.5 * ea * aKa / l;
      en->dissipation += fguide * vend;
      if (s == 0) en->v_car = vend;
      else en->v_cw = vend;
    }
    if (!want_deriv) continue;
    /* dM/drho */
    const double dAXa = dot(d.AX, a, m), dEXa = dot(d.EX, a, m);
    const double aCda = quad(d.C, a, a, m), aDXda = quad(d.DX, a, a, m);
    const double aXXda = quad(d.XX, a, a, m);
    Mr[0] += mu * (-kap + 2.0 * dAa + 2.0 * AXa - 2.0 * kap * l * dAXa + aCda / l +
                   kap * aCa / (l * l) - 2.0 * kap * aDXda - kap * aXXa + l * aXXda) -
             2.0 * Ms * G1 * dEXa;
    for (size_t k = 0; k < m; k++) {
      double sdd = 0.0, sp = 0.0, spd = 0.0;
      for (size_t j = 0; j < m; j++) {
        sdd += a[j] * d.D[j * m + k];
        sp += a[j] * v.PX[j * m + k];
        spd += a[j] * d.PX[j * m + k];
      }
      const double r =
          -mu * (-v.A[k] + kap * l * d.A[k] + kap * sdd + kap * sp - l * spd) -
          Ms * (-dEXa * v.E[k] + G1 * d.E[k]);
      Mr[1 + k] += r;
      Mr[(1 + k) * nd] += r;
      for (size_t j = 0; j < m; j++)
        Mr[(1 + j) * nd + 1 + k] += mu * (-kap * v.P[j * m + k] + l * d.P[j * m + k]) +
                                    Ms * (d.E[j] * v.E[k] + v.E[j] * d.E[k]);
    }
    /* dM/da_j: only row and column 0 */
    for (size_t k = 0; k < m; k++) ca[k] = 0.0;
    for (size_t j = 0; j < m; j++) {
      double cj = 0.0, dxj = 0.0, xxj = 0.0;
      for (size_t k = 0; k < m; k++) {
        cj += v.C[j * m + k] * a[k];
        dxj += (v.DX[j * m + k] + v.DX[k * m + j]) * a[k];
        xxj += v.XX[j * m + k] * a[k];
      }
      double *Mj = Ma + j * nd * nd;
      Mj[0] += mu * (2.0 * v.A[j] - 2.0 * kap * l * v.AX[j] + 2.0 * cj / l - 2.0 * kap * dxj +
                     2.0 * l * xxj) -
               2.0 * Ms * G1 * v.EX[j];
      for (size_t k = 0; k < m; k++) {
        const double r = -mu * (kap * v.D[j * m + k] - l * v.PX[j * m + k]) + Ms * v.EX[j] * v.E[k];
        Mj[1 + k] += r;
        Mj[(1 + k) * nd] += r;
      }
    }
  }
  /* modal damping of the lowest cm_modes modes: the excess over the point
   * dampers' modal share (docs/model-damping.md), from the interpolated
   * frequency W and the mode's body values E; its sheave value is
   * delta = -M_rk / M_rr of the undeformed state (the mode is mass-orthogonal
   * to the rigid-body mode) */
  if (mc->cm_on != 0.0) {
    const double *W = mc->val + gk_w(L);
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
      f[1 + k] -= ck * ad[k];
      if (en) en->dissipation += ck * ad[k] * ad[k];
    }
  }
  if (en) {
    en->dissipation += mc->c_sheave * rd * rd;
    en->kinetic = 0.5 * quad(M, qd, qd, nd);
  }
  return 0;
}


static int assemble(gk_mech *mc, const double *q, const double *qd, double tau, bool want_deriv,
                    gk_energy *en) {
  return gk_mech_assemble_at(mc, q, qd, tau, want_deriv, en, false);
}

/* rhs = f - h after an assembly with derivatives,
 * h = Mdot qd - (1/2) [qd' dM/dq_i qd]_i. */
void gk_mech_forces_minus_h(gk_mech *mc, const double *qd, double *rhs) {
  const size_t m = mc->L.m, nd = mc->nd;
  double *Md = mc->work + nd; /* nd x nd scratch (work has nd + nd^2) */
  for (size_t i = 0; i < nd * nd; i++) {
    double s = mc->Mr[i] * qd[0];
    for (size_t j = 0; j < m; j++) s += mc->Ma[j * nd * nd + i] * qd[1 + j];
    Md[i] = s;
  }
  for (size_t i = 0; i < nd; i++) {
    double h = 0.0;
    for (size_t k = 0; k < nd; k++) h += Md[i * nd + k] * qd[k];
    const double *Di = i == 0 ? mc->Mr : mc->Ma + (i - 1) * nd * nd;
    h -= 0.5 * quad(Di, qd, qd, nd);
    rhs[i] = mc->f[i] - h;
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
  if (assemble(mc, q, qd, tau, true, en) != 0) return -1;
  gk_mech_forces_minus_h(mc, qd, qdd);
  /* M is destroyed by the factorisation: copy it to the scratch */
  double *Md = mc->work + nd;
  memcpy(Md, mc->M, nd * nd * sizeof *Md);
  if (trv_chol_solve(Md, nd, qdd) != 0) return -1;
  if (en) gk_mech_body_accel(mc, q, qd, qdd, en);
  return 0;
}

int gk_mech_energy(gk_mech *mc, const double *q, const double *qd, gk_energy *en) {
  return assemble(mc, q, qd, 0.0, false, en);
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
  if (assemble(mc, q, zero, 0.0, false, NULL) != 0) return -1;
  *torque = -mc->f[0] * mc->radius;
  return 0;
}

int gk_mech_mass(gk_mech *mc, const double *q, double *mass) {
  double *zero = mc->work + mc->nd;
  memset(zero, 0, mc->nd * sizeof *zero);
  if (assemble(mc, q, zero, 0.0, false, NULL) != 0) return -1;
  memcpy(mass, mc->M, mc->nd * mc->nd * sizeof *mass);
  return 0;
}

int gk_mech_force_at_rest(gk_mech *mc, const double *q, double tau, double *f) {
  double *zero = mc->work + mc->nd;
  memset(zero, 0, mc->nd * sizeof *zero);
  if (assemble(mc, q, zero, tau, false, NULL) != 0) return -1;
  memcpy(f, mc->f, mc->nd * sizeof *f);
  return 0;
}
