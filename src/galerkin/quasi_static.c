/* Quasi-static fast modes of the DPM Galerkin model (docs/model-travel-dpm.md
 * section 8): the tracked modes far above every excitation follow the
 * static condition of their own rows, dV/da_F = 0 at the current rho and
 * slow modes, i.e. the holonomic constraint
 *
 *     a_F = Z(rho, a_S),   Kt_FF Z = b_F - Kt_FS a_S,
 *     Kt = sum_s EA / l_s K_s,  b = sum_s (mu g l_s A_s + M_s g E_s),
 *
 * (static correction / the leading order of the singular perturbation in
 * omega_excitation / omega_k). The reduced system is Lagrange's on that
 * constraint: with q = Q(s), qd = J sd, qdd = J sdd + Jdot sd,
 *
 *     (J' M J) sdd = J' (f - h - M Jdot sd),
 *
 * the full equations projected on the tangent space (the constraint force
 * does no work), so the energy identity holds as for the full model and the
 * fast modes keep their quasi-static inertia (J' M J). What is neglected is
 * the fast modes' dynamic deviation from Z, w'' + omega_k^2 w = -Zdd, of
 * relative size (omega_e / omega_k)^2 at an excitation omega_e.
 * Z = c0(rho) + D(rho) a_S is linear in the slow modes; c0 = Kt_FF^-1 b_F
 * and D = -Kt_FF^-1 Kt_FS and their first two rho-derivatives are computed
 * at the table's nodes (from the node data of Kt and b, coef.c: values and
 * exact first and second derivatives) and interpolated by their own quintic
 * Hermite, so J and Jdot are the exact derivatives of the Z used (the
 * Lagrangian structure needs that, not Z's closeness to the minimiser) and
 * a right-hand side costs one evaluation of it. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "galerkin_internal.h"
#include "travel/runner.h"

typedef struct {
  double *q, *qd, *qdd, *r, *J, *MJ, *Mr, *jd;
  double *Kff, *Kt, *b;
  double *z, *c1, *z2, *D, *D1, *tmp, *zv;
} qs_view;

static qs_view qs_layout(const gk_mech *mc) {
  const size_t m = mc->L.m, nd = mc->nd, nr = 1 + mc->ns, nf = mc->nf, ns = mc->ns;
  qs_view v;
  double *p = mc->qs_mem;
  v.q = p; p += nd;
  v.qd = p; p += nd;
  v.qdd = p; p += nd;
  v.r = p; p += nd;
  v.J = p; p += nd * nr;
  v.MJ = p; p += nd * nr;
  v.Mr = p; p += nr * nr;
  v.jd = p; p += nf;
  v.Kff = p; p += nf * nf;
  v.Kt = p; p += m * m;
  v.b = p; p += m;
  v.z = p; p += nf;
  v.c1 = p; p += nf;
  v.z2 = p; p += nf;
  v.D = p; p += nf * ns;
  v.D1 = p; p += nf * ns;
  v.tmp = p; p += nf;
  v.zv = p; p += 3 * nf * (1 + ns);
  return v;
}

/* In-place Cholesky of the n x n SPD matrix a (lower triangle), and the
 * solve with it (the fast block is factorised once for 3 (1 + ns)
 * right-hand sides). */
static int chol(double *a, size_t n) {
  for (size_t j = 0; j < n; j++) {
    double d = a[j * n + j];
    for (size_t k = 0; k < j; k++) d -= a[j * n + k] * a[j * n + k];
    if (!(d > 0.0)) return -1;
    d = sqrt(d);
    a[j * n + j] = d;
    for (size_t i = j + 1; i < n; i++) {
      double s = a[i * n + j];
      for (size_t k = 0; k < j; k++) s -= a[i * n + k] * a[j * n + k];
      a[i * n + j] = s / d;
    }
  }
  return 0;
}
static void chol_solve(const double *a, size_t n, double *b) {
  for (size_t i = 0; i < n; i++) {
    double s = b[i];
    for (size_t k = 0; k < i; k++) s -= a[i * n + k] * b[k];
    b[i] = s / a[i * n + i];
  }
  for (size_t i = n; i-- > 0;) {
    double s = b[i];
    for (size_t k = i + 1; k < n; k++) s -= a[k * n + i] * b[k];
    b[i] = s / a[i * n + i];
  }
}

/* c0, D and their first and second rho-derivatives at node `node` into out
 * (P = nf (1 + ns) values each: c0 then D row-major, three blocks), from
 * the node data of Kt and b and their derivatives (Kt1, Kt2, b1, b2). */
static int constraint_at(gk_mech *mc, size_t node, qs_view *v, double *out) {
  const size_t m = mc->L.m, ns = mc->ns, nf = mc->nf, P = nf * (1 + ns);
  const size_t *S = mc->slow, *F = mc->fast;
  const double *cv, *c1, *c2;
  gk_coef_node(&mc->coef, node, &cv, &c1, &c2);
  const size_t ok = gc_mat(m, GC_KT), ob = gc_vec(m, GC_LOAD);
  const double *Kt = cv + ok, *Kt1 = c1 + ok, *Kt2 = c2 + ok;
  const double *b = cv + ob, *b1 = c1 + ob, *b2 = c2 + ob;
  for (size_t i = 0; i < nf; i++)
    for (size_t k = 0; k < nf; k++) v->Kff[i * nf + k] = Kt[F[i] * m + F[k]];
  if (chol(v->Kff, nf) != 0) return -1;
  /* column 0: c0 (load b); columns 1..ns: D (load -Kt_FS); each with its derivatives
   * from Kff x = g, Kff x' = g' - Kff' x, Kff x'' = g'' - Kff'' x - 2 Kff' x' */
  for (size_t c = 0; c <= ns; c++) {
    double *x0 = v->tmp, x1[LV_GALERKIN_MAX_MODES], x2[LV_GALERKIN_MAX_MODES];
    for (size_t i = 0; i < nf; i++)
      x0[i] = c == 0 ? b[F[i]] : -Kt[F[i] * m + S[c - 1]];
    chol_solve(v->Kff, nf, x0);
    for (size_t i = 0; i < nf; i++) {
      double r = c == 0 ? b1[F[i]] : -Kt1[F[i] * m + S[c - 1]];
      for (size_t k = 0; k < nf; k++) r -= Kt1[F[i] * m + F[k]] * x0[k];
      x1[i] = r;
    }
    chol_solve(v->Kff, nf, x1);
    for (size_t i = 0; i < nf; i++) {
      double r = c == 0 ? b2[F[i]] : -Kt2[F[i] * m + S[c - 1]];
      for (size_t k = 0; k < nf; k++)
        r -= Kt2[F[i] * m + F[k]] * x0[k] + 2.0 * Kt1[F[i] * m + F[k]] * x1[k];
      x2[i] = r;
    }
    chol_solve(v->Kff, nf, x2);
    for (size_t i = 0; i < nf; i++) {
      const size_t o = c == 0 ? i : nf + i * ns + (c - 1);
      out[o] = x0[i];
      out[P + o] = x1[i];
      out[2 * P + o] = x2[i];
    }
  }
  return 0;
}

lv_status gk_mech_set_fast(gk_mech *mc, const bool *fast, lv_error *err) {
  const size_t m = mc->L.m;
  mc->ns = mc->nf = 0;
  for (size_t k = 0; k < m; k++) {
    if (fast[k]) mc->fast[mc->nf++] = k;
    else mc->slow[mc->ns++] = k;
  }
  free(mc->qs_mem);
  free(mc->zt);
  mc->qs_mem = mc->zt = NULL;
  if (mc->nf == 0) return LV_OK;
  const size_t nd = mc->nd, nr = 1 + mc->ns, nf = mc->nf, ns = mc->ns, P = nf * (1 + ns);
  const size_t need = 4 * nd + 2 * nd * nr + nr * nr + nf + nf * nf + m * m + m + 4 * nf +
                      2 * nf * ns + 3 * P;
  mc->qs_mem = calloc(need, sizeof(double));
  mc->zn = gk_table_nodes(mc->tab, &mc->zx);
  mc->zt = malloc(mc->zn * 3 * P * sizeof *mc->zt);
  mc->zhint = 0;
  if (!mc->qs_mem || !mc->zt) return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  qs_view v = qs_layout(mc);
  for (size_t i = 0; i < mc->zn; i++)
    if (constraint_at(mc, i, &v, mc->zt + i * 3 * P) != 0)
      return lv_error_set(err, LV_ERR_NUMERIC,
                          "galerkin: quasi-static modes: fast stiffness not positive definite at "
                          "rho = %g m", mc->zx[i]);
  return LV_OK;
}

/* The constraint's quintic Hermite at rho: values, first and second
 * derivatives (3 P) into out; -1 outside the nodes. */
static int constraint_eval(gk_mech *mc, double rho, double *out) {
  const size_t P = mc->nf * (1 + mc->ns);
  const gk_spline5 sp = {.n = mc->zn, .len = P, .stride = 3 * P, .x = mc->zx,
                         .val = mc->zt, .der = mc->zt + P, .dd = mc->zt + 2 * P};
  gk_spline5_point pt;
  if (gk_spline5_locate(&sp, rho, &mc->zhint, &pt) != 0) return -1;
  for (int d = 0; d < 3; d++) gk_spline5_apply(&sp, &pt, d, 0, P, out + d * P);
  return 0;
}

/* The full state from s (and sd): q, qd into v, J = dq/ds, the fast rows of
 * Jdot sd into v->jd, dZ/drho into v->c1. */
static int expand(gk_mech *mc, const double *s, const double *sd, qs_view *v) {
  const size_t nd = mc->nd, ns = mc->ns, nf = mc->nf, nr = 1 + ns, P = nf * (1 + ns);
  const size_t *S = mc->slow, *F = mc->fast;
  if (constraint_eval(mc, s[0], v->zv) != 0) return -1;
  const double *c0 = v->zv, *D = c0 + nf, *c0d = c0 + P, *Dd = D + P, *c0dd = c0 + 2 * P;
  const double *Ddd = D + 2 * P, rd = sd[0];
  memset(v->J, 0, nd * nr * sizeof *v->J);
  v->q[0] = s[0];
  v->qd[0] = rd;
  v->J[0] = 1.0;
  for (size_t j = 0; j < ns; j++) {
    v->q[1 + S[j]] = s[1 + j];
    v->qd[1 + S[j]] = sd[1 + j];
    v->J[(1 + S[j]) * nr + 1 + j] = 1.0;
  }
  for (size_t i = 0; i < nf; i++) {
    double z = c0[i], c1 = c0d[i], z2 = c0dd[i], dd = 0.0, zd = 0.0;
    for (size_t j = 0; j < ns; j++) {
      z += D[i * ns + j] * s[1 + j];
      c1 += Dd[i * ns + j] * s[1 + j];
      z2 += Ddd[i * ns + j] * s[1 + j];
      zd += D[i * ns + j] * sd[1 + j];
      dd += Dd[i * ns + j] * sd[1 + j];
      v->J[(1 + F[i]) * nr + 1 + j] = D[i * ns + j];
    }
    v->J[(1 + F[i]) * nr] = c1;
    v->c1[i] = c1;
    v->q[1 + F[i]] = z;
    v->qd[1 + F[i]] = zd + c1 * rd;
    v->jd[i] = z2 * rd * rd + 2.0 * rd * dd;
  }
  return 0;
}

/* Mred = J' M J and rr = J' r into v->Mr and out. */
static void project(const gk_mech *mc, qs_view *v, const double *r, double *out) {
  const size_t nd = mc->nd, nr = 1 + mc->ns;
  const double *M = mc->M;
  for (size_t a = 0; a < nd; a++)
    for (size_t c = 0; c < nr; c++) {
      double t = 0.0;
      for (size_t b = 0; b < nd; b++) t += M[a * nd + b] * v->J[b * nr + c];
      v->MJ[a * nr + c] = t;
    }
  for (size_t c = 0; c < nr; c++) {
    double t = 0.0;
    for (size_t a = 0; a < nd; a++) t += v->J[a * nr + c] * r[a];
    out[c] = t;
    for (size_t e = 0; e < nr; e++) {
      double u = 0.0;
      for (size_t a = 0; a < nd; a++) u += v->J[a * nr + c] * v->MJ[a * nr + e];
      v->Mr[c * nr + e] = u;
    }
  }
}

int gk_mech_accel_reduced(gk_mech *mc, const double *s, const double *sd, double tau, double *sdd,
                          double *q_out, double *qd_out, double *qdd_out, gk_energy *en) {
  const size_t nd = mc->nd, nf = mc->nf, nr = 1 + mc->ns;
  const size_t *F = mc->fast;
  qs_view v = qs_layout(mc);
  if (expand(mc, s, sd, &v) != 0) return -1;
  if (gk_mech_assemble_at(mc, v.q, v.qd, tau, GK_ASSEMBLE_FULL, en) != 0) return -1;
  gk_mech_forces_minus_h(mc, v.qd, v.r);
  for (size_t a = 0; a < nd; a++)
    for (size_t i = 0; i < nf; i++) v.r[a] -= mc->M[a * nd + 1 + F[i]] * v.jd[i];
  project(mc, &v, v.r, sdd);
  if (trv_chol_solve(v.Mr, nr, sdd) != 0) return -1;
  /* full accelerations qdd = J sdd + Jdot sd */
  for (size_t a = 0; a < nd; a++) {
    double t = 0.0;
    for (size_t c = 0; c < nr; c++) t += v.J[a * nr + c] * sdd[c];
    v.qdd[a] = t;
  }
  for (size_t i = 0; i < nf; i++) v.qdd[1 + F[i]] += v.jd[i];
  if (en) gk_mech_body_accel(mc, v.q, v.qd, v.qdd, en);
  if (q_out) memcpy(q_out, v.q, nd * sizeof *q_out);
  if (qd_out) memcpy(qd_out, v.qd, nd * sizeof *qd_out);
  if (qdd_out) memcpy(qdd_out, v.qdd, nd * sizeof *qdd_out);
  return 0;
}

int gk_mech_sample_reduced(gk_mech *mc, const double *s, const double *sd, const double *sdd,
                           double tau, gk_energy *en) {
  const size_t nd = mc->nd, nf = mc->nf, nr = 1 + mc->ns;
  qs_view v = qs_layout(mc);
  if (expand(mc, s, sd, &v) != 0) return -1;
  if (gk_mech_assemble_at(mc, v.q, v.qd, tau, GK_ASSEMBLE_SAMPLE, en) != 0) return -1;
  for (size_t a = 0; a < nd; a++) {
    double t = 0.0;
    for (size_t c = 0; c < nr; c++) t += v.J[a * nr + c] * sdd[c];
    v.qdd[a] = t;
  }
  for (size_t i = 0; i < nf; i++) v.qdd[1 + mc->fast[i]] += v.jd[i];
  gk_mech_body_accel(mc, v.q, v.qd, v.qdd, en);
  return 0;
}

/* V is quadratic in a: V = a' Kt a / 2 - b' a + (terms in rho). On the
 * constraint a = P a_S + p0 (P: identity on S, D on F; p0: c0 on F) its
 * minimum over a_S is (P' Kt P) a_S = P' (b - Kt p0); the holding torque
 * makes the reduced rho force J_0' f vanish. */
int gk_mech_static_reduced(gk_mech *mc, double rho, double *s, double *torque) {
  const size_t m = mc->L.m, ns = mc->ns, nf = mc->nf;
  const size_t *S = mc->slow, *F = mc->fast;
  qs_view v = qs_layout(mc);
  if (gk_mech_coef_at(mc, rho) != 0) return -1;
  if (constraint_eval(mc, rho, v.zv) != 0) return -1;
  const double *c0 = v.zv, *D = c0 + nf;
  memcpy(v.Kt, mc->cv + gc_mat(m, GC_KT), m * m * sizeof *v.Kt);
  memcpy(v.b, mc->cv + gc_vec(m, GC_LOAD), m * sizeof *v.b);
  /* P (m x ns) and p0 (m) in v.J (as scratch) and v.r */
  double *Pm = v.J, *p0 = v.r, *A = v.Mr; /* scratch */
  double rhs_s[LV_GALERKIN_MAX_MODES];
  memset(Pm, 0, m * ns * sizeof *Pm);
  memset(p0, 0, m * sizeof *p0);
  for (size_t j = 0; j < ns; j++) Pm[S[j] * ns + j] = 1.0;
  for (size_t i = 0; i < nf; i++) {
    p0[F[i]] = c0[i];
    for (size_t j = 0; j < ns; j++) Pm[F[i] * ns + j] = D[i * ns + j];
  }
  double KP[LV_GALERKIN_MAX_MODES * LV_GALERKIN_MAX_MODES], g[LV_GALERKIN_MAX_MODES];
  for (size_t a = 0; a < m; a++) {
    double t = v.b[a];
    for (size_t b = 0; b < m; b++) t -= v.Kt[a * m + b] * p0[b];
    g[a] = t;
    for (size_t j = 0; j < ns; j++) {
      double u = 0.0;
      for (size_t b = 0; b < m; b++) u += v.Kt[a * m + b] * Pm[b * ns + j];
      KP[a * ns + j] = u;
    }
  }
  for (size_t j = 0; j < ns; j++) {
    double t = 0.0;
    for (size_t a = 0; a < m; a++) t += Pm[a * ns + j] * g[a];
    rhs_s[j] = t;
    for (size_t k = 0; k < ns; k++) {
      double u = 0.0;
      for (size_t a = 0; a < m; a++) u += Pm[a * ns + j] * KP[a * ns + k];
      A[j * ns + k] = u;
    }
  }
  if (ns > 0 && trv_chol_solve(A, ns, rhs_s) != 0) return -1;
  s[0] = rho;
  for (size_t j = 0; j < ns; j++) s[1 + j] = rhs_s[j];
  /* the holding torque at rest: the reduced rho force with tau = 0 */
  double sd0[LV_GALERKIN_MAX_MODES + 1] = {0.0};
  if (expand(mc, s, sd0, &v) != 0) return -1;
  if (gk_mech_assemble_at(mc, v.q, v.qd, 0.0, GK_ASSEMBLE_FORCES, NULL) != 0) return -1;
  double f0 = mc->f[0];
  for (size_t i = 0; i < nf; i++) f0 += v.c1[i] * mc->f[1 + F[i]];
  *torque = -f0 * mc->radius;
  return 0;
}
