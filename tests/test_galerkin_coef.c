/* Checks of the coefficient form of the DPM Lagrangian (src/galerkin/coef.c,
 * mech.c; docs/model-travel-dpm.md section 2, "Coefficient form"):
 *
 * - the mass matrix, the energies and the forces at random states against
 *   the side sums of the shape integrals (sections 2 and 3, written out
 *   again here from the table's interpolated integrals): the two differ by
 *   interpolating sums instead of summing interpolants, at the table's
 *   error;
 * - dM/drho and dM/da_j against central differences of M, and the forces at
 *   rest against differences of the potential energy: the derivatives are
 *   those of the same functions, which is what makes the model a Lagrangian
 *   system (the energy identity of test_galerkin_travel);
 * - a deliberate error in one coefficient is seen by the first check.
 * On the lab rig (n = 5: side modes of the car side only), the passenger lift
 * (n = 5) and the office lift (n = 8). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "galerkin/galerkin_internal.h"
#include "liftvib/liftvib.h"
#include "test_support.h"

#define MAXN (LV_GALERKIN_MAX_MODES + 1)

typedef struct {
  lv_installation in;
  lv_galerkin_table *tab;
  gk_mech mc;
  double lo, hi; /* the table's range */
} rig;

static void rig_open(rig *r, const char *file, int modes) {
  lv_error e = {0};
  if (file) {
    if (lv_installation_load(test_source_path(file), &r->in, &e) != LV_OK)
      fail_msg("%s: %s", file, e.message);
  } else {
    lv_installation_default(&r->in);
  }
  gk_dpm_table_range(&r->in, &r->lo, &r->hi);
  const double l0 = r->in.travel.from_car_rope;
  if (lv_galerkin_table_build(&r->in, modes, l0, r->lo, r->hi, 1e-6, &r->tab, &e) != LV_OK)
    fail_msg("table: %s", e.message);
  if (gk_mech_init(&r->mc, &r->in, r->tab, l0, false, &e) != LV_OK) fail_msg("mech: %s", e.message);
  /* no guide dampers or friction: the forces are the potential's alone */
  r->mc.damper[0] = r->mc.damper[1] = r->mc.friction[0] = r->mc.friction[1] = 0.0;
  r->mc.c_sheave = 0.0;
}

static void rig_close(rig *r) {
  gk_mech_free(&r->mc);
  lv_galerkin_table_free(r->tab);
}

static double uniform(unsigned long long *s) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*s >> 11) / 9007199254740992.0;
}

/* A random state: rho inside the table (clear of its ends by the
 * difference step), amplitudes of the size of the static stretch. */
static void random_state(rig *r, unsigned long long *s, double *q, double *qd) {
  const size_t nd = r->mc.nd;
  q[0] = r->lo + 1e-3 + (r->hi - r->lo - 2e-3) * uniform(s);
  double qs[MAXN], tq;
  assert_int_equal(gk_mech_static(&r->mc, q[0], qs, &tq), 0);
  for (size_t i = 1; i < nd; i++) q[i] = qs[i] * (0.5 + uniform(s)) + 1e-4 * (uniform(s) - 0.5);
  for (size_t i = 0; i < nd; i++) qd[i] = uniform(s) - 0.5;
}

/* The reference from the integrals at rho (docs/model-travel-dpm.md
 * sections 2-3): M (nd x nd) and V = gravity + strain. */
static void reference(rig *r, const double *q, double *M, double *V) {
  const gk_mech *mc = &r->mc;
  const gk_layout *L = gk_table_layout(r->tab);
  const size_t m = L->m, nd = m + 1;
  double *v = malloc(L->len * sizeof *v);
  assert_non_null(v);
  assert_int_equal(gk_table_eval(r->tab, q[0], v, NULL), 0);
  const double *a = q + 1, mu = mc->mu, g = mc->g;
  memset(M, 0, nd * nd * sizeof *M);
  M[0] = mc->m_sheave;
  *V = 0.0;
  for (int s = 0; s < 2; s++) {
    const double kap = mc->kappa[s], l = mc->l0[s] - kap * q[0], Ms = mc->mass[s];
#define VEC(w, j) v[gk_vec(L, s, w) + (j)]
#define MAT(w, j, k) v[gk_mat(L, s, w) + (j) * m + (k)]
    double Aa = 0, AXa = 0, Ea = 0, EXa = 0, aCa = 0, aDXa = 0, aXXa = 0, aKa = 0;
    for (size_t j = 0; j < m; j++) {
      Aa += VEC(GK_A, j) * a[j], AXa += VEC(GK_AX, j) * a[j];
      Ea += VEC(GK_E, j) * a[j], EXa += VEC(GK_EX, j) * a[j];
      for (size_t k = 0; k < m; k++) {
        aCa += a[j] * MAT(GK_C, j, k) * a[k], aDXa += a[j] * MAT(GK_DX, j, k) * a[k];
        aXXa += a[j] * MAT(GK_XX, j, k) * a[k], aKa += a[j] * MAT(GK_K, j, k) * a[k];
      }
    }
    const double G1 = kap - EXa;
    M[0] += mu * (l + 2 * Aa - 2 * kap * l * AXa + aCa / l - 2 * kap * aDXa + l * aXXa) +
            Ms * G1 * G1;
    for (size_t k = 0; k < m; k++) {
      double Da = 0, PXa = 0;
      for (size_t j = 0; j < m; j++) Da += a[j] * MAT(GK_D, j, k), PXa += a[j] * MAT(GK_PX, j, k);
      const double mrk = -mu * (kap * l * VEC(GK_A, k) + kap * Da - l * PXa) - Ms * G1 * VEC(GK_E, k);
      M[1 + k] += mrk;
      M[(1 + k) * nd] += mrk;
      for (size_t j = 0; j < m; j++)
        M[(1 + j) * nd + 1 + k] += mu * l * MAT(GK_P, j, k) + Ms * VEC(GK_E, j) * VEC(GK_E, k);
    }
    *V += -mu * g * (0.5 * l * l + l * Aa) - Ms * g * (l + Ea) + 0.5 * mc->ea * aKa / l;
#undef VEC
#undef MAT
  }
  free(v);
}

/* Largest |x - y| over n values relative to the largest |y|. */
static double rel_diff(const double *x, const double *y, size_t n) {
  double d = 0.0, s = 0.0;
  for (size_t i = 0; i < n; i++) d = fmax(d, fabs(x[i] - y[i])), s = fmax(s, fabs(y[i]));
  return s > 0.0 ? d / s : d;
}

/* The coefficient form's M and V at q (qd only for the kinetic energy). */
static void coef_form(rig *r, const double *q, const double *qd, gk_assembly kind, double *M,
                      double *V) {
  gk_energy en;
  assert_int_equal(gk_mech_assemble_at(&r->mc, q, qd, 0.0, kind, &en), 0);
  memcpy(M, r->mc.M, r->mc.nd * r->mc.nd * sizeof *M);
  *V = en.gravity + en.strain;
}

/* Largest |x - y| relative to the largest |y| over the entries (r, c) of
 * the nd x nd matrices with r in [r0, r1), c in [c0, c1). */
static double block_diff(const double *x, const double *y, size_t nd, size_t r0, size_t r1,
                         size_t c0, size_t c1) {
  double d = 0.0, s = 0.0;
  for (size_t r = r0; r < r1; r++)
    for (size_t c = c0; c < c1; c++)
      d = fmax(d, fabs(x[r * nd + c] - y[r * nd + c])), s = fmax(s, fabs(y[r * nd + c]));
  return s > 0.0 ? d / s : d;
}

/* Worst relative difference of M and of V from the reference over np
 * states, each part on its own scale: M_rr, the row M_rk and the block
 * M_jk at a = 0 (the rho-only parts), and the parts that the amplitudes
 * add, M(q) - M(q at a = 0) (row and column 0) and V(q) - V(q at a = 0). */
static void against_integrals(rig *r, int np, double *dm, double *dv) {
  unsigned long long s = 20261217ULL;
  const size_t nd = r->mc.nd;
  *dm = *dv = 0.0;
  for (int k = 0; k < np; k++) {
    double q[MAXN], qd[MAXN], q0[MAXN] = {0.0};
    double M[MAXN * MAXN], Mref[MAXN * MAXN], M0[MAXN * MAXN], M0ref[MAXN * MAXN];
    double V, Vref, V0, V0ref;
    random_state(r, &s, q, qd);
    q0[0] = q[0];
    const gk_assembly kind = k % 2 ? GK_ASSEMBLE_SAMPLE : GK_ASSEMBLE_FULL;
    coef_form(r, q, qd, kind, M, &V);
    coef_form(r, q0, qd, kind, M0, &V0);
    reference(r, q, Mref, &Vref);
    reference(r, q0, M0ref, &V0ref);
    *dm = fmax(*dm, block_diff(M0, M0ref, nd, 0, 1, 0, 1));
    *dm = fmax(*dm, block_diff(M0, M0ref, nd, 0, 1, 1, nd));
    *dm = fmax(*dm, block_diff(M0, M0ref, nd, 1, nd, 1, nd));
    for (size_t i = 0; i < nd * nd; i++) M[i] -= M0[i], Mref[i] -= M0ref[i];
    *dm = fmax(*dm, block_diff(M, Mref, nd, 0, 1, 0, nd));
    *dv = fmax(*dv, fabs(V0 - V0ref) / fabs(V0ref));
    *dv = fmax(*dv, fabs((V - V0) - (Vref - V0ref)) / fabs(Vref - V0ref));
  }
}

/* Worst relative difference of dM/drho, dM/da_j (row 0) and of the forces at
 * rest from central differences (step h of rho and of the amplitudes). */
static double against_differences(rig *r, int np) {
  unsigned long long s = 7ULL;
  const size_t nd = r->mc.nd, m = nd - 1;
  double worst = 0.0;
  for (int k = 0; k < np; k++) {
    double q[MAXN], qd[MAXN], zero[MAXN] = {0.0};
    random_state(r, &s, q, qd);
    assert_int_equal(gk_mech_assemble_at(&r->mc, q, zero, 0.0, GK_ASSEMBLE_FULL, NULL), 0);
    double Mr[MAXN * MAXN], Ma[LV_GALERKIN_MAX_MODES * MAXN], f[MAXN];
    memcpy(Mr, r->mc.Mr, nd * nd * sizeof *Mr);
    memcpy(Ma, r->mc.Ma, m * nd * sizeof *Ma);
    memcpy(f, r->mc.f, nd * sizeof *f);
    for (size_t i = 0; i < nd; i++) {
      /* rho: 1e-6 m (the table's intervals are >= ~1 um on the lab rig's
       * near-crossings, 1e-4 m elsewhere); M and V are quadratic in the
       * amplitudes, so their central difference is exact at any step and a
       * large one keeps the rounding small */
      const double h = i == 0 ? 1e-6 : 1e-2;
      double qp[MAXN], qm[MAXN], Mp[MAXN * MAXN], Mm[MAXN * MAXN], Vp, Vm, dM[MAXN * MAXN];
      memcpy(qp, q, nd * sizeof *q);
      memcpy(qm, q, nd * sizeof *q);
      qp[i] += h, qm[i] -= h;
      coef_form(r, qp, zero, GK_ASSEMBLE_FULL, Mp, &Vp);
      coef_form(r, qm, zero, GK_ASSEMBLE_FULL, Mm, &Vm);
      for (size_t c = 0; c < nd * nd; c++) dM[c] = (Mp[c] - Mm[c]) / (2 * h);
      if (i == 0) {
        worst = fmax(worst, rel_diff(Mr, dM, nd * nd));
      } else {
        /* dM/da_j is non-zero in row and column 0 only */
        double full[MAXN * MAXN] = {0.0};
        for (size_t c = 0; c < nd; c++) full[c] = full[c * nd] = Ma[(i - 1) * nd + c];
        worst = fmax(worst, rel_diff(full, dM, nd * nd));
      }
      const double dV = -(Vp - Vm) / (2 * h); /* f = -dV/dq at rest, tau = 0 */
      worst = fmax(worst, fabs(f[i] - dV) / fmax(fabs(dV), 1e-3 * fabs(f[0])));
    }
  }
  return worst;
}

static void check_rig(const char *file, int modes) {
  rig r;
  rig_open(&r, file, modes);
  double dm, dv;
  against_integrals(&r, 40, &dm, &dv);
  const double dd = against_differences(&r, 6);
  print_message("%s n = %d: M %.2g, V %.2g from the integrals; derivatives %.2g from differences\n",
                file ? file : "lab", modes, dm, dv, dd);
  /* within the table's interpolation tolerance (1e-6 of each group's
   * scale); the differences' truncation and rounding below 1e-5 */
  assert_true(dm < 1e-6);
  assert_true(dv < 1e-6);
  assert_true(dd < 1e-5);
  rig_close(&r);
}

static void test_lab(void **state) {
  (void)state;
  check_rig(NULL, 5);
  check_rig(NULL, 2);
}

static void test_passenger(void **state) {
  (void)state;
  check_rig("examples/passenger-1to1.yaml", 5);
}

static void test_office(void **state) {
  (void)state;
  check_rig("examples/office-45m-1to1.yaml", 8);
}

/* A 1e-4 error in one coefficient (the first mode's beta at every node)
 * shows in M_rr above the bound the check uses. */
static void test_detects_error(void **state) {
  (void)state;
  rig r;
  rig_open(&r, NULL, 5);
  const size_t n = r.mc.coef.sp.n, len = r.mc.coef.len, o = gc_vec(5, GC_BETA);
  for (size_t i = 0; i < n; i++) r.mc.coef.val[i * len + o] *= 1.0 + 1e-4;
  double dm, dv;
  against_integrals(&r, 20, &dm, &dv);
  print_message("beta_1 1e-4 off: M %.2g from the integrals\n", dm);
  assert_true(dm > 1e-6);
  rig_close(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_lab),
      cmocka_unit_test(test_passenger),
      cmocka_unit_test(test_office),
      cmocka_unit_test(test_detects_error),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
