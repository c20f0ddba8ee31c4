/* Internal interface of the DPM Galerkin travel model: the closed-form 1:1
 * modes (chain.c), the table of modal quantities (table.c), its quintic
 * Hermite (spline5.c), the Lagrangian's coefficients (coef.c), the mechanics
 * (mech.c), the quasi-static rope modes (quasi_static.c) and the model of the
 * travel runner (dpm_model.c). Notation: docs/model-travel-dpm.md. */
#ifndef LIFTVIB_GALERKIN_INTERNAL_H
#define LIFTVIB_GALERKIN_INTERNAL_H

#include <stddef.h>

#include "liftvib/galerkin.h"

/* The plain 1:1 system's stationary modes in closed form (chain.c): masses
 * m[0] counterweight, m[1] sheave rim (I / r^2), m[2] car; spans l[0]
 * counterweight side, l[1] car side. */
typedef struct {
  double m[3], l[2];
  double c, z, mu;           /* wave speed sqrt(EA / mu), impedance sqrt(EA mu), mu */
} gk_chain;

void gk_chain_init(gk_chain *ch, const lv_installation *inst, double lc, double lw);
/* Pruefer end angle theta(omega) (0 at rest, increasing; elastic mode k at
 * theta = k pi) and its derivative (dtheta may be NULL). */
double gk_chain_theta(const gk_chain *ch, double omega, double *dtheta);
/* Elastic natural frequencies below omega (rad/s). */
size_t gk_chain_count_below(const gk_chain *ch, double omega);
/* Elastic mode k >= 1 (rad/s), by safeguarded Newton from guess (any value:
 * outside the a-priori bracket the bracket's middle is taken). */
double gk_chain_root(const gk_chain *ch, size_t k, double guess);
/* Unit-modal-mass shape at the natural frequency omega: span coefficients
 * (A_w, B_w, A_c, B_c) of u = A cos(g x) + B sin(g x) as lv_modes.dpm_coef
 * (counterweight span from the counterweight, car span from the sheave), and
 * the rim displacement delta = r theta; sign as lv_modal_sign_factor. */
void gk_chain_shape(const gk_chain *ch, double omega, double coef[4], double *delta);
/* Closest approach of elastic modes k1 < k2 over the sheave coordinate rho
 * in [lo, hi] (car side l_c = car_rope0 - rho, the rope's length fixed):
 * the least relative separation (w2^2 - w1^2) / (2 w1 w2) (the coupling of
 * a near-crossing pair at its crossing point, about its relative gap there),
 * found by GSL's Brent minimiser from x0; *rho_star its position. Returns
 * a negative value when the least separation on [lo, hi] lies at an end
 * (no closest approach inside). The eigenvalue curves of the chain never
 * cross (simple spectrum), so modes k1, k2 are the same two curves
 * everywhere and the result does not depend on x0 (beyond the minimiser's
 * tolerance) as long as [lo, hi] holds one approach. */
double gk_chain_closest_approach(const lv_installation *inst, double car_rope0, size_t k1,
                                 size_t k2, double lo, double x0, double hi, double *rho_star);
/* Natural frequency (rad/s) of side mode p >= 1 with the sheave rim held:
 * side 0 the car side (rope l_c, car mass), 1 the counterweight side. */
double gk_chain_side_root(const gk_chain *ch, int side, size_t p);

/* Offsets into the flat vector of tabulated quantities. Per side s (0 car,
 * 1 counterweight), m elastic modes: vectors A = int psi, AX = int chi,
 * E = psi(1), EX = chi(1) (m each), matrices [j * m + k]
 *   P = int psi_j psi_k,  C = int (1-xi)^2 psi_j' psi_k',
 *   D = int (1-xi) psi_j' psi_k,  DX = int (1-xi) psi_j' chi_k,
 *   PX = int chi_j psi_k,  XX = int chi_j chi_k,  K = int psi_j' psi_k'
 * (chi = d psi / d rho at fixed xi, ' = d/dxi); then, once, the extra modal
 * damping CM (kg/s per unit modal mass, m values) and the frequencies W
 * (rad/s, m values). */
enum { GK_A, GK_AX, GK_E, GK_EX, GK_NVEC };
enum { GK_P, GK_C, GK_D, GK_DX, GK_PX, GK_XX, GK_K, GK_NMAT };

typedef struct {
  size_t m;                  /* elastic modes */
  size_t side_len;           /* GK_NVEC m + GK_NMAT m^2 */
  size_t len;                /* 2 side_len + 2 m */
} gk_layout;

static inline size_t gk_vec(const gk_layout *L, int side, int which) {
  return (size_t)side * L->side_len + (size_t)which * L->m;
}
static inline size_t gk_mat(const gk_layout *L, int side, int which) {
  return (size_t)side * L->side_len + GK_NVEC * L->m + (size_t)which * L->m * L->m;
}
static inline size_t gk_cm(const gk_layout *L) { return 2 * L->side_len; }
static inline size_t gk_w(const gk_layout *L) { return 2 * L->side_len + L->m; }

/* Values and rho-derivatives of all tabulated quantities at rho (clamped to
 * the table range; returns -1 outside it). */
int gk_table_eval(const lv_galerkin_table *t, double rho, double *val, double *der);
/* The range of rho a travel simulation tabulates (dpm_model.c): the travel
 * plus a margin for overshoot and vibration, both sides at least 0.5 % of
 * the rope long. */
void gk_dpm_table_range(const lv_installation *inst, double *lo, double *hi);
const gk_layout *gk_table_layout(const lv_galerkin_table *t);
/* All tabulated quantities computed directly at rho (the body modes: the
 * stationary modes there, tracked from the nodes around rho as an inserted
 * node would be; the held-rim side modes at rho): the reference the
 * interpolation is checked against. */
lv_status gk_table_direct(const lv_galerkin_table *t, double rho, double *val, lv_error *err);
/* The adaptive grid: finest and coarsest interval (m) and the least overlap
 * of the two trackings of an inserted node from its neighbours (1: the
 * same identity, sign and diabatic state from both sides). */
void gk_table_grid(const lv_galerkin_table *t, double *h_min, double *h_max, double *agree);
/* Number of nodes; *x receives their positions (ascending). */
size_t gk_table_nodes(const lv_galerkin_table *t, const double **x);

/* Quintic Hermite interpolation of node data (spline5.c): n nodes x, len
 * quantities per node, node i's values at val + i stride (first and second
 * derivatives likewise in der, dd). */
typedef struct {
  size_t n, len, stride;
  const double *x, *val, *der, *dd;
} gk_spline5;
/* A point: its interval and the weights of the six node data for the value
 * and the first and second derivative. */
typedef struct {
  size_t i;
  double w[3][6];
} gk_spline5_point;
/* The point at x (*hint: the last interval, may be NULL); -1 outside the nodes. */
int gk_spline5_locate(const gk_spline5 *s, double x, size_t *hint, gk_spline5_point *p);
/* Derivative d (0..2) of the quantities [lo, hi) at p into out[lo..hi). */
void gk_spline5_apply(const gk_spline5 *s, const gk_spline5_point *p, int d, size_t lo, size_t hi,
                      double *restrict out);
/* The table's node data (node-major, gk_layout.len per node). */
void gk_table_node_data(const lv_galerkin_table *t, const double **val, const double **der,
                        const double **dd);

/* The Lagrangian's coefficients, functions of rho (coef.c; docs/model-travel-dpm.md
 * section 2, "Coefficient form"):
 *   M_rr = alpha + beta.a + a' G a,   M_rk = gamma_k + (Dl' a)_k,   M_jk = Mb_jk,
 *   V = V0 - b.a + a' Kt a / 2,
 * alpha, V0 in closed form (gk_coef_closed), the rest tabulated at the
 * table's nodes: vectors (m each) E and EX of the car side and of the
 * counterweight side (leading: an output sample needs only their
 * derivatives), beta, gamma, b (GC_LOAD), the frequencies W (rad/s); the
 * symmetric G, Mb, Kt and the unsymmetric Dl (m x m each, row-major;
 * (Dl' a)_k = sum_j a_j Dl[j m + k]). */
enum { GC_E_CAR, GC_EX_CAR, GC_E_CW, GC_EX_CW, GC_BETA, GC_GAMMA, GC_LOAD, GC_W, GC_NVEC };
enum { GC_G, GC_DL, GC_MB, GC_KT, GC_NMAT };
static inline size_t gc_vec(size_t m, int which) { return (size_t)which * m; }
static inline size_t gc_mat(size_t m, int which) {
  return GC_NVEC * m + (size_t)which * m * m;
}

typedef struct {
  size_t m, len;             /* modes; GC_NVEC m + GC_NMAT m^2 */
  double *mem, *val, *der, *dd; /* node data */
  gk_spline5 sp;
} gk_coef;

/* The mechanics at one state. */
typedef struct {
  const lv_galerkin_table *tab;
  gk_layout L;
  size_t nd;                 /* 1 + m */
  double l0[2], kappa[2];    /* car side: l = l0 - rho (kappa +1); cw: l0 + rho */
  double mass[2], damper[2];
  double friction[2]; /* N, guide friction of car and counterweight (lv_guide_friction_force) */
  double mu, ea, g, radius, m_sheave, c_sheave;
  double cm_on;              /* 1: apply the extra modal damping, 0: not */
  const lv_installation *inst; /* damping values; modes 0..cm_modes-1 get modal damping */
  size_t cm_modes;
  double *mem;               /* scratch */
  gk_coef coef;
  double *cv, *cd;           /* coefficients and their rho-derivatives at cv_rho */
  double *M, *Mr, *Ma, *h, *f, *work;
  double cv_rho;             /* rho of cv, cd (NAN: none): gk_mech_coef_at */
  bool cd_ends;              /* cd holds the end bodies' E and EX only (gk_mech_coef_at_ends) */
  size_t chint;              /* the coefficients' last interval */
  /* quasi-static fast modes (docs/model-travel-dpm.md section 8): nf > 0
   * makes gk_mech_accel_reduced integrate rho and the ns slow modes only */
  size_t ns, nf;
  size_t slow[LV_GALERKIN_MAX_MODES], fast[LV_GALERKIN_MAX_MODES];
  double *qs_mem;            /* scratch of the reduction */
  /* the constraint a_F = c0(rho) + D(rho) a_S as a quintic Hermite on the
   * table's nodes (zn nodes zx; per node nf (1 + ns) values, then their
   * first and second rho-derivatives) */
  size_t zn, zhint;
  const double *zx;
  double *zt;
} gk_mech;

typedef struct {
  double kinetic, gravity, strain, dissipation;
  double v_car, v_cw;        /* m/s, up */
  double a_car, a_cw;        /* m/s^2, up (filled by gk_mech_accel) */
} gk_energy;

lv_status gk_mech_init(gk_mech *mc, const lv_installation *inst, const lv_galerkin_table *tab,
                       double car_rope0, bool modal_damping, lv_error *err);
void gk_mech_free(gk_mech *mc);
/* qdd from Lagrange's equations; en may be NULL. Returns 0, -1 outside the table. */
int gk_mech_accel(gk_mech *mc, const double *q, const double *qd, double tau, double *qdd,
                  gk_energy *en);
/* The coefficients at rho into mc->cv, mc->cd (cached by rho); -1 outside
 * the table. Every write of mc->cv goes through it. */
int gk_mech_coef_at(gk_mech *mc, double rho);
/* The same with only the end bodies' derivatives (the rest of mc->cd is not
 * valid until the next gk_mech_coef_at): what an output sample reads. */
int gk_mech_coef_at_ends(gk_mech *mc, double rho);
/* The coefficient form (coef.c): built from the table's node data with
 * mc's parameters; the coefficients at rho (der: all, or with ends_only
 * only the leading E and EX of both sides), *hint as gk_spline5_locate;
 * node i's data (len values each); alpha, V0 and their rho-derivatives. */
lv_status gk_coef_build(gk_coef *c, const gk_mech *mc, lv_error *err);
void gk_coef_free(gk_coef *c);
int gk_coef_eval(const gk_coef *c, double rho, size_t *hint, double *val, double *der,
                 bool ends_only);
void gk_coef_node(const gk_coef *c, size_t i, const double **val, const double **der,
                  const double **dd);
void gk_coef_closed(const gk_mech *mc, double rho, double *alpha, double *dalpha, double *v0,
                    double *dv0);
/* What an assembly computes: the mass matrix, the energies and the end
 * bodies' velocities (an output sample), plus the generalised forces
 * (statics), plus the mass matrix's derivatives Mr = dM/drho and the row 0
 * of each dM/da_j, its only non-zero row and column (a right-hand side). */
typedef enum { GK_ASSEMBLE_SAMPLE, GK_ASSEMBLE_FORCES, GK_ASSEMBLE_FULL } gk_assembly;
/* Pieces of gk_mech_accel (mech.c) for the reduction (quasi_static.c):
 * the assembly at (q, qd, tau), rhs = f - h after a full one, and the end
 * bodies' accelerations from the full q, qd, qdd into en. */
int gk_mech_assemble_at(gk_mech *mc, const double *q, const double *qd, double tau,
                        gk_assembly kind, gk_energy *en);
void gk_mech_forces_minus_h(gk_mech *mc, const double *qd, double *rhs);
void gk_mech_body_accel(gk_mech *mc, const double *q, const double *qd, const double *qdd,
                        gk_energy *en);
/* Quasi-static fast modes: fast[k] true for the tracked modes k (0-based)
 * that follow the static condition of their own rows, dV/da_F = 0 at the
 * current rho and slow modes (a holonomic constraint a_F = Z(rho, a_S)),
 * the others stay dynamic. None fast: the exact model. */
lv_status gk_mech_set_fast(gk_mech *mc, const bool *fast, lv_error *err);
/* One output sample of the constrained system from the dense output's
 * accelerations sdd: energies and end-body values into en (one assembly
 * without the mass matrix's derivatives, no solve). */
int gk_mech_sample_reduced(gk_mech *mc, const double *s, const double *sd, const double *sdd,
                           double tau, gk_energy *en);
/* Static equilibrium of the constrained system at rho: s = [rho, a_S],
 * the holding torque. */
int gk_mech_static_reduced(gk_mech *mc, double rho, double *s, double *torque);
/* Lagrange's equations of the constrained system (the full ones projected
 * on the constraint's tangent space, so it is a Lagrangian system and the
 * energy identity holds): sdd from (s, sd); the full q, qd, qdd (nd each)
 * are filled too (any may be NULL); en as gk_mech_accel. */
int gk_mech_accel_reduced(gk_mech *mc, const double *s, const double *sd, double tau, double *sdd,
                          double *q, double *qd, double *qdd, gk_energy *en);
/* Static equilibrium at rho: q[0] = rho, q[1..m]; holding torque. */
int gk_mech_static(gk_mech *mc, double rho, double *q, double *torque);

#endif
