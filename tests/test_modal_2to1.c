/* 2:1 natural frequencies and mode shapes (docs/model-2to1.md): the network
 * builder, the exact DPM against independent references (the thesis's 6x6
 * boundary matrix eq 7.42 in its own vertical frame, a 13x13 boundary matrix
 * written out here from the force balances, closed-form limits, a dense
 * eigen solve of the massless-rope system, FE convergence, Wittrick-Williams
 * counts, symmetry), LPM/FE convergence, the unchanged 1:1 results and the
 * 2:1 input validation. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <lapack.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "liftvib/liftvib.h"
#include "test_support.h"

/* ---- fixtures ------------------------------------------------------------ */

static lv_installation lab21(void) {
  lv_installation in;
  lv_error e;
  lv_status st = lv_installation_load(test_source_path("examples/lab-2to1.yaml"), &in, &e);
  if (st != LV_OK) fail_msg("%s", e.message);
  return in;
}

static lv_network net_at(const lv_installation *in, double l1) {
  lv_position p;
  lv_error e;
  if (lv_position_from_car_rope(in, l1, &p, &e) != LV_OK) fail_msg("%s", e.message);
  lv_network net;
  if (lv_network_build(in, &p, &net, &e) != LV_OK) fail_msg("%s", e.message);
  return net;
}

static lv_network lab_net(double l1) {
  lv_installation in = lab21();
  return net_at(&in, l1);
}

/* Coordinate indices of the 2:1 builder (path order). */
enum { Y1 = 0, PHI1, THETA, Y2, PHI2 };

/* The physical parameters, read from the installation (not from the network,
 * so that the builder's kinematics are checked, not echoed). */
typedef struct {
  double mu, ea, m1, m2, I1, I2, I3, r1, r2, r, h, l1, l2;
} rig21;

static rig21 rig_of(const lv_installation *in, double l1) {
  rig21 g = {in->rope.linear_density, in->rope.axial_stiffness, in->car.mass,
             in->counterweight.mass,  in->car.pulley.inertia,   in->counterweight.pulley.inertia,
             in->sheave.inertia,      in->car.pulley.radius,    in->counterweight.pulley.radius,
             in->sheave.radius,       in->sheave.height_above_anchors, l1,
             lv_installation_hoist_sum(in) - l1};
  return g;
}

/* Network of a rig21 (for the modified rigs of the limit tests). */
static lv_network net_of(const rig21 *g) {
  lv_installation in = lab21();
  in.rope.linear_density = g->mu;
  in.rope.axial_stiffness = g->ea;
  in.car.mass = g->m1;
  in.counterweight.mass = g->m2;
  in.car.pulley.inertia = g->I1;
  in.counterweight.pulley.inertia = g->I2;
  in.sheave.inertia = g->I3;
  lv_position p = {g->l1, g->l2};
  lv_network net;
  lv_error e;
  if (lv_network_build(&in, &p, &net, &e) != LV_OK) fail_msg("%s", e.message);
  return net;
}

/* Determinant of a small dense matrix (column-major) by LAPACK LU. */
static double det_lu(double *a, int n) {
  lapack_int N = n, ipiv[16], info = 0;
  LAPACK_dgetrf(&N, &N, a, &N, ipiv, &info);
  assert_true(info >= 0);
  double d = 1.0;
  for (int i = 0; i < n; i++) {
    d *= a[i + i * n];
    if (ipiv[i] != i + 1) d = -d;
  }
  return d;
}

/* ---- the network ---------------------------------------------------------- */

/* Span lengths l1, l1 + h, l2 + h, l2 along the path, which adds up to the
 * rope length; the DOF-relevant attachments as derived in docs/model-2to1.md. */
static void test_network_geometry(void **state) {
  (void)state;
  lv_installation in = lab21();
  lv_network net = net_at(&in, 3.0);
  assert_int_equal(net.n_coords, 5);
  assert_int_equal(net.n_spans, 4);
  const double len[4] = {3.0, 3.5, 8.5, 8.0}, start[4] = {0.0, 3.0, 6.5, 15.0};
  for (int k = 0; k < 4; k++) {
    assert_close(net.spans[k].length, len[k], 1e-15, 0.0);
    assert_close(net.spans[k].path_start, start[k], 1e-15, 1e-300);
  }
  assert_close(lv_network_path_length(&net), in.rope.length, 1e-15, 0.0);
  assert_int_equal(lv_network_find_coord(&net, "car"), Y1);
  assert_int_equal(lv_network_find_coord(&net, "car pulley"), PHI1);
  assert_int_equal(lv_network_find_coord(&net, "sheave"), THETA);
  assert_int_equal(lv_network_find_coord(&net, "counterweight"), Y2);
  assert_int_equal(lv_network_find_coord(&net, "counterweight pulley"), PHI2);
  assert_true(net.coords[Y1].mass == 94.0 && net.coords[PHI1].mass == 0.0029);
  assert_int_equal(net.spans[0].end[0].n_terms, 0); /* anchors */
  assert_int_equal(net.spans[3].end[1].n_terms, 0);
}

/* The rigid-body mode is the transport motion: car up y, counterweight down y,
 * pulleys rolling (r phi = y), the sheave turning twice as fast (r theta = 2y,
 * 2:1). Its mass referred to the car is the closed form
 *   M = m1 + m2 + I1/r1^2 + I2/r2^2 + 4 I3/r^2 + 4 mu (l1 + l2 + 2h)
 * (the rope of spans 2-3 moves at 2y, the dead-end spans 1 and 4 stand still),
 * so the mass-normalised car value is 1/sqrt(M) and the modal mass at unit
 * maximum rope displacement (2y) is M/4. This is the rigid-rope limit. */
static void test_rigid_body_mode(void **state) {
  (void)state;
  lv_installation in = lab21();
  const double l1s[] = {0.4, 3.3, 5.5, 9.9};
  for (size_t k = 0; k < 4; k++) {
    rig21 g = rig_of(&in, l1s[k]);
    lv_network net = net_at(&in, l1s[k]);
    lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 3, true);
    assert_int_equal(m.n_rigid, 1);
    assert_true(m.frequency_hz[0] == 0.0 && m.frequency_hz[1] > 1.0);
    double M = g.m1 + g.m2 + g.I1 / (g.r1 * g.r1) + g.I2 / (g.r2 * g.r2) + 4 * g.I3 / (g.r * g.r) +
               4 * g.mu * (g.l1 + g.l2 + 2 * g.h);
    const double *q = m.coord_shape;
    double y = q[Y1];
    /* rounding only: the null space of a well-conditioned 13x13 matrix */
    assert_close(fabs(y), 1.0 / sqrt(M), 1e-10, 0.0);
    assert_close(g.r1 * q[PHI1], y, 1e-10, 0.0);
    assert_close(g.r * q[THETA], 2 * y, 1e-10, 0.0);
    assert_close(q[Y2], -y, 1e-10, 0.0);
    assert_close(g.r2 * q[PHI2], y, 1e-10, 0.0);
    assert_close(m.modal_mass[0], M / 4, 1e-10, 0.0);
    lv_modal_modes_free(&m);
  }
}

/* ---- the thesis's boundary matrix (eqs 7.23-7.42) ----------------------- */

/* Eq 7.42 in the thesis's frame: one vertical axis X from the ceiling
 * downwards, u_i the downward displacements, u1 = A1 sin gX, u2 = A2 sin gX +
 * B2 cos gX (l3 <= X <= l1), u3 likewise, u4 = A4 sin gX; the sheave at
 * X = l3 = -h. b = [A1 A2 B2 B3 A3 A4]. Optionally returns the expansion
 * F3 F1 - F2 F4 of eq 7.46 and the null vector of eqs 7.51-7.56. */
static double thesis_det(const rig21 *p, double g, double *expansion, double b[6]) {
  double l3 = -p->h;
  double k1 = p->m1 * g / (2 * p->mu), k2 = p->m2 * g / (2 * p->mu);
  double j1 = p->I1 * g / (2 * p->mu * p->r1 * p->r1), j2 = p->I2 * g / (2 * p->mu * p->r2 * p->r2);
  double j3 = p->I3 * g / (p->mu * p->r * p->r);
  double s1 = sin(g * p->l1), c1 = cos(g * p->l1), s2 = sin(g * p->l2), c2 = cos(g * p->l2);
  double s3 = sin(g * l3), c3 = cos(g * l3);
  double f1 = k1 * s1 - c1, f2 = k1 * c1 + s1, f3 = k2 * s2 - c2, f4 = k2 * c2 + s2;
  double f5 = c3, f6 = s3;
  double g1 = j1 * s1 - c1, g2 = j1 * c1 + s1, g3 = j2 * s2 - c2, g4 = j2 * c2 + s2;
  double g5 = j3 * s3 + c3, g6 = j3 * c3 - s3;
  double A[6][6] = {{f1, f1, f2, 0, 0, 0},   {g1, -g1, -g2, 0, 0, 0}, {0, 0, 0, f4, f3, f3},
                    {0, 0, 0, g4, g3, -g3}, {0, -f5, f6, g6, g5, 0}, {0, f6, f5, f5, f6, 0}};
  double F1 = g5 * f4 * g3 + g5 * f3 * g4 - 2 * f3 * g3 * g6;
  double F2 = f5 * f2 * g1 + f5 * f1 * g2 + 2 * f1 * g1 * f6;
  double F3 = -f2 * g1 * f6 - f1 * g2 * f6 + 2 * f1 * g1 * f5;
  double F4 = f4 * g3 * f6 + f3 * g4 * f6 - 2 * f3 * g3 * f5;
  if (expansion) *expansion = F3 * F1 - F2 * F4;
  if (b) {
    double F5 = f1 * g2 - f2 * g1, F6 = f2 * g1 + f1 * g2, F7 = f4 * g3 + f3 * g4;
    double F8 = f3 * g4 - f4 * g3;
    b[0] = 0.5 * F4 * F5, b[1] = -0.5 * F4 * F6, b[2] = f1 * g1 * F4;
    b[3] = f3 * g3 * F3, b[4] = -0.5 * F3 * F7, b[5] = 0.5 * F3 * F8;
  }
  double a[36];
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) a[i + 6 * j] = A[i][j];
  return det_lu(a, 6);
}

/* Our own boundary matrix, written out from docs/model-2to1.md: unknowns
 * (y1, phi1, theta, y2, phi2, A1, B1, ..., A4, B4) with u_k = A_k cos(g x) +
 * B_k sin(g x) along each span's path axis, tensions N_k = EA u_k'. Rows:
 * the eight end compatibilities and the five force/moment balances
 *   -w^2 m1 y1 = N1(l1) + N2(0),  -w^2 I1 phi1 = r1 (N2(0) - N1(l1)),
 *   -w^2 I3 theta = r (N3(0) - N2(L2)),
 *   -w^2 m2 y2 = N3(L3) + N4(0),  -w^2 I2 phi2 = r2 (N4(0) - N3(L3)). */
static double own_det(const rig21 *p, double omega) {
  double g = omega * sqrt(p->mu / p->ea), w2 = omega * omega, eg = p->ea * g;
  double L[4] = {p->l1, p->l1 + p->h, p->l2 + p->h, p->l2};
  double M[13][13];
  memset(M, 0, sizeof M);
#define CA(k) (5 + 2 * (k))
#define CB(k) (6 + 2 * (k))
  double c[4], s[4];
  for (int k = 0; k < 4; k++) c[k] = cos(g * L[k]), s[k] = sin(g * L[k]);
  /* compatibility: u(end) - (kinematics) = 0 */
  M[0][CA(0)] = 1;                                                        /* u1(0) = 0 */
  M[1][CA(0)] = c[0], M[1][CB(0)] = s[0], M[1][Y1] = 1, M[1][PHI1] = -p->r1; /* = -y1 + r1 phi1 */
  M[2][CA(1)] = 1, M[2][Y1] = -1, M[2][PHI1] = -p->r1;                     /* u2(0) = y1 + r1 phi1 */
  M[3][CA(1)] = c[1], M[3][CB(1)] = s[1], M[3][THETA] = -p->r;             /* u2(L2) = r theta */
  M[4][CA(2)] = 1, M[4][THETA] = -p->r;                                    /* u3(0) = r theta */
  M[5][CA(2)] = c[2], M[5][CB(2)] = s[2], M[5][Y2] = 1, M[5][PHI2] = -p->r2; /* = -y2 + r2 phi2 */
  M[6][CA(3)] = 1, M[6][Y2] = -1, M[6][PHI2] = -p->r2;                     /* u4(0) = y2 + r2 phi2 */
  M[7][CA(3)] = c[3], M[7][CB(3)] = s[3];                                  /* u4(L4) = 0 */
  /* N(0) = EA g B, N(L) = EA g (-A sin + B cos); rows divided by EA g */
  double kin = w2 / eg;
  /* -w^2 m1 y1 - N1(L1) - N2(0) = 0 */
  M[8][Y1] = -kin * p->m1, M[8][CA(0)] = s[0], M[8][CB(0)] = -c[0], M[8][CB(1)] = -1;
  /* -w^2 I1 phi1 - r1 N2(0) + r1 N1(L1) = 0 */
  M[9][PHI1] = -kin * p->I1, M[9][CB(1)] = -p->r1, M[9][CA(0)] = -p->r1 * s[0];
  M[9][CB(0)] = p->r1 * c[0];
  /* -w^2 I3 theta - r N3(0) + r N2(L2) = 0 */
  M[10][THETA] = -kin * p->I3, M[10][CB(2)] = -p->r, M[10][CA(1)] = -p->r * s[1];
  M[10][CB(1)] = p->r * c[1];
  /* -w^2 m2 y2 - N3(L3) - N4(0) = 0 */
  M[11][Y2] = -kin * p->m2, M[11][CA(2)] = s[2], M[11][CB(2)] = -c[2], M[11][CB(3)] = -1;
  /* -w^2 I2 phi2 - r2 N4(0) + r2 N3(L3) = 0 */
  M[12][PHI2] = -kin * p->I2, M[12][CB(3)] = -p->r2, M[12][CA(2)] = -p->r2 * s[2];
  M[12][CB(2)] = p->r2 * c[2];
#undef CA
#undef CB
  double a[169];
  for (int i = 0; i < 13; i++)
    for (int j = 0; j < 13; j++) a[i + 13 * j] = M[i][j];
  return det_lu(a, 13);
}

/* Every DPM frequency is a simple root of both independent determinants:
 * each changes sign across it (offsets 1e-9 relative, far below the closest
 * pair's 3.7e-4), and is tiny there compared to the offset values. The
 * thesis's expansion eq 7.46-7.50 equals its matrix determinant. */
static void test_dpm_roots_of_both_determinants(void **state) {
  (void)state;
  lv_installation in = lab21();
  const double l1s[] = {0.7, 2.3, 5.5, 8.5, 10.2};
  for (int variant = 0; variant < 2; variant++)
    for (size_t k = 0; k < 5; k++) {
      rig21 g = rig_of(&in, l1s[k]);
      if (variant) g.m2 = 130.0, g.I2 = 0.006; /* unequal sides too */
      lv_network net = net_of(&g);
      lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 14, false);
      for (size_t i = 1; i < m.n_modes; i++) {
        double w = 2 * M_PI * m.frequency_hz[i], gm = w * sqrt(g.mu / g.ea);
        double lo = thesis_det(&g, gm * (1 - 1e-9), NULL, NULL);
        double hi = thesis_det(&g, gm * (1 + 1e-9), NULL, NULL);
        if (!(lo * hi < 0.0)) fail_msg("l1 %g mode %zu (%g Hz): thesis det no sign change", l1s[k], i + 1, m.frequency_hz[i]);
        double at = thesis_det(&g, gm, NULL, NULL);
        /* a simple root located to ~1e-15: |det| ~ 1e-6 of the 1e-9 offsets */
        assert_true(fabs(at) < 1e-4 * fabs(lo));
        lo = own_det(&g, w * (1 - 1e-9));
        hi = own_det(&g, w * (1 + 1e-9));
        if (!(lo * hi < 0.0)) fail_msg("l1 %g mode %zu: own det no sign change", l1s[k], i + 1);
        assert_true(fabs(own_det(&g, w)) < 1e-4 * fabs(lo));
      }
      lv_modal_modes_free(&m);
      /* eq 7.46 is the determinant of eq 7.42 (algebra check, rounding only) */
      for (double gm = 0.05; gm < 4.0; gm += 0.173) {
        double ex, d = thesis_det(&g, gm, &ex, NULL);
        assert_close(ex, d, 1e-9, 0.0);
      }
    }
}

/* Completeness against the thesis's characteristic function: on a grid of
 * 0.002 Hz (60 times finer than the closest pair) from 1 Hz to just below the
 * 16th mode, det(7.42) changes sign exactly once per DPM frequency and in
 * the grid cell that holds it. */
static void test_dpm_complete_against_thesis_scan(void **state) {
  (void)state;
  lv_installation in = lab21();
  const double l1s[] = {5.5, 8.5};
  for (size_t k = 0; k < 2; k++) {
    rig21 g = rig_of(&in, l1s[k]);
    lv_network net = net_at(&in, l1s[k]);
    lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 16, false);
    double fmax = 0.5 * (m.frequency_hz[14] + m.frequency_hz[15]), df = 0.002;
    size_t found = 0, next = 1;
    double prev = thesis_det(&g, 2 * M_PI * 1.0 * sqrt(g.mu / g.ea), NULL, NULL);
    for (double f = 1.0 + df; f < fmax; f += df) {
      double v = thesis_det(&g, 2 * M_PI * f * sqrt(g.mu / g.ea), NULL, NULL);
      if (v * prev < 0.0) {
        found++;
        if (next >= 15 || !(m.frequency_hz[next] > f - df && m.frequency_hz[next] <= f))
          fail_msg("l1 %g: sign change near %g Hz is not DPM mode %zu (%g Hz)", l1s[k], f, next + 1,
                   next < 16 ? m.frequency_hz[next] : 0.0);
        next++;
      }
      prev = v;
    }
    assert_int_equal(found, 14);
    lv_modal_modes_free(&m);
  }
}

/* Mode shapes: the thesis's coefficients eqs 7.51-7.56 (with eq 7.64 read as
 * A4 sin gX, eq 7.54; the printed 7.64 has a stray factor f3 g3) are a null
 * vector of eq 7.42, and the DPM shapes map onto them (frame change:
 * span 1 x = X, u = u1; span 2 X = l1 - x, u = -u2; span 3 X = x - h, u = u3;
 * span 4 X = l2 - x, u = -u4) with one common scale factor. */
static void test_shapes_match_thesis(void **state) {
  (void)state;
  lv_installation in = lab21();
  const double l1s[] = {2.3, 8.5};
  for (int variant = 0; variant < 2; variant++)
    for (size_t k = 0; k < 2; k++) {
      rig21 g = rig_of(&in, l1s[k]);
      if (variant) g.m2 = 130.0;
      lv_network net = net_of(&g);
      lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 8, true);
      for (size_t i = 1; i < m.n_modes; i++) {
        double gm = 2 * M_PI * m.frequency_hz[i] * sqrt(g.mu / g.ea), b[6];
        thesis_det(&g, gm, NULL, b);
        double A1 = b[0], A2 = b[1], B2 = b[2], B3 = b[3], A3 = b[4], A4 = b[5];
        double num = 0.0, den = 0.0, th[4][9], ours[4][9];
        for (int sp = 0; sp < 4; sp++)
          for (int j = 0; j < 9; j++) {
            double x = net.spans[sp].length * j / 8.0, X, u;
            switch (sp) {
            case 0: X = x, u = A1 * sin(gm * X); break;
            case 1: X = g.l1 - x, u = -(A2 * sin(gm * X) + B2 * cos(gm * X)); break;
            case 2: X = x - g.h, u = A3 * sin(gm * X) + B3 * cos(gm * X); break;
            default: X = g.l2 - x, u = -A4 * sin(gm * X); break;
            }
            th[sp][j] = u;
            ours[sp][j] = lv_modal_dpm_displacement(&m, &net, i, (size_t)sp, x);
            num += th[sp][j] * ours[sp][j], den += th[sp][j] * th[sp][j];
          }
        assert_true(den > 0.0); /* not a degenerate position of eqs 7.51-7.56 */
        double scale = num / den, mx = 0.0, diff = 0.0;
        for (int sp = 0; sp < 4; sp++)
          for (int j = 0; j < 9; j++) {
            mx = fmax(mx, fabs(ours[sp][j]));
            diff = fmax(diff, fabs(ours[sp][j] - scale * th[sp][j]));
          }
        /* both exact: agreement to rounding of the SVD null vector */
        if (diff > 1e-8 * mx) fail_msg("l1 %g mode %zu: shape differs by %.2e of %.2e", l1s[k], i + 1, diff, mx);
      }
      lv_modal_modes_free(&m);
    }
}

/* ---- counts, convergence ------------------------------------------------- */

static void test_count_matches_roots(void **state) {
  (void)state;
  const double l1s[] = {0.5, 3.1, 5.5, 9.0};
  for (size_t k = 0; k < 4; k++) {
    lv_network net = lab_net(l1s[k]);
    test_counts_step_at_roots(&net, 20);
  }
}

/* FE (consistent mass, Rayleigh-Ritz) bounds the exact frequencies from above
 * and converges at O(h^2): observed order in [1.95, 2.05] for every mode once
 * the mesh resolves it. Near a veering (l1 = 2.3 m: modes 5 and 6 are 1.8 Hz
 * apart) the coarse meshes are pre-asymptotic (order 1.78 from N = 5 to 10,
 * 1.89 from 10 to 20), so the orders are taken from N = 20 to 320. */
static void test_fe_converges_at_second_order(void **state) {
  (void)state;
  const double l1s[] = {2.3, 7.1};
  for (size_t k = 0; k < 2; k++) {
    lv_network net = lab_net(l1s[k]);
    test_fe_second_order(&net, 9, 20, 320, 0.05);
  }
}

/* Richardson extrapolation of FE N = 200, 400 removes the h^2 term; the O(h^4)
 * rest is below 1e-9 here, so the DPM must agree to that level. */
static void test_fe_richardson_agrees_with_dpm(void **state) {
  (void)state;
  lv_network net = lab_net(3.7);
  test_richardson_agrees_with_dpm(&net, 8, 2e-9);
}

/* LPM: the half segments next to the bodies carry no rope mass, an O(h)
 * error: observed order in [0.85, 1.15] from N = 40 to 320 masses per span.
 * (The lumping error has competing terms; at coarse N or near a veering,
 * e.g. l1 = 2.3 m, it can change sign and the observed order is erratic until
 * the error is well below the gap, so these positions are away from one.) */
static void test_lpm_converges_at_first_order(void **state) {
  (void)state;
  const double l1s[] = {1.9, 5.5, 8.5};
  for (size_t k = 0; k < 3; k++) {
    lv_network net = lab_net(l1s[k]);
    lv_modes d = test_solve_modes(&net, LV_MODAL_DPM, 0, 9, false);
    double prev[9] = {0};
    for (int n = 40; n <= 320; n *= 2) {
      lv_modes l = test_solve_modes(&net, LV_MODAL_LPM, n, 9, false);
      for (size_t i = 1; i < 9; i++) {
        double e = fabs(l.frequency_hz[i] - d.frequency_hz[i]) / d.frequency_hz[i];
        if (n > 40) {
          double order = log2(prev[i] / e);
          if (order < 0.85 || order > 1.15)
            fail_msg("l1 %g mode %zu N=%d: order %.3f", l1s[k], i + 1, n, order);
        }
        prev[i] = e;
      }
      lv_modal_modes_free(&l);
    }
    lv_modal_modes_free(&d);
  }
}

/* ---- symmetry, close pairs ---------------------------------------------- */

/* Equal suspended masses and pulleys (the lab rig): the network at l1 is the
 * mirror image of the one at l1' = l2, so the spectra agree to rounding. With
 * unequal masses they do not (the check is not vacuous). */
static void test_mirror_symmetry(void **state) {
  (void)state;
  lv_installation in = lab21();
  for (double l1 = 0.3; l1 < 5.5; l1 += 0.85) {
    lv_network a = net_at(&in, l1), b = net_at(&in, 11.0 - l1);
    lv_modes ma = test_solve_modes(&a, LV_MODAL_DPM, 0, 12, false), mb = test_solve_modes(&b, LV_MODAL_DPM, 0, 12, false);
    for (size_t i = 1; i < 12; i++) assert_close(ma.frequency_hz[i], mb.frequency_hz[i], 1e-12, 0.0);
    lv_modal_modes_free(&ma), lv_modal_modes_free(&mb);
    a.coords[Y2].mass = b.coords[Y2].mass = 120.0;
    ma = test_solve_modes(&a, LV_MODAL_DPM, 0, 3, false), mb = test_solve_modes(&b, LV_MODAL_DPM, 0, 3, false);
    assert_true(fabs(ma.frequency_hz[1] - mb.frequency_hz[1]) > 1e-4 * ma.frequency_hz[1]);
    lv_modal_modes_free(&ma), lv_modal_modes_free(&mb);
  }
}

/* At the level position (l1 = l2 = 5.5 m, equal masses) the spectrum holds
 * pairs well under 1 Hz apart (101.7/102.3, 280.4/280.8, 336.92/337.04 Hz).
 * All are found: the count jumps by 2 across each, and fine FE (O(h^2) error
 * ~1e-6 at N = 400, 30 times below the closest relative gap) resolves both. */
static void test_close_pairs_at_level(void **state) {
  (void)state;
  lv_network net = lab_net(5.5);
  lv_modes d = test_solve_modes(&net, LV_MODAL_DPM, 0, 12, false);
  lv_modes f = test_solve_modes(&net, LV_MODAL_FE, 400, 12, false);
  size_t pairs = 0;
  lv_error e;
  for (size_t i = 2; i < d.n_modes; i++) {
    double gap = d.frequency_hz[i] - d.frequency_hz[i - 1];
    assert_true(gap > 0.0);
    if (gap > 1.0) continue;
    pairs++;
    size_t c_lo, c_hi, c_mid;
    double mid = 0.5 * (d.frequency_hz[i] + d.frequency_hz[i - 1]);
    lv_modal_dpm_count_below(&net, 2 * M_PI * (d.frequency_hz[i - 1] - 0.01 * gap), &c_lo, &e);
    lv_modal_dpm_count_below(&net, 2 * M_PI * mid, &c_mid, &e);
    lv_modal_dpm_count_below(&net, 2 * M_PI * (d.frequency_hz[i] + 0.01 * gap), &c_hi, &e);
    assert_int_equal(c_hi - c_lo, 2);
    assert_int_equal(c_mid - c_lo, 1);
    double fgap = f.frequency_hz[i] - f.frequency_hz[i - 1];
    /* the FE pair has the same gap to its own O(h^2) accuracy */
    assert_true(fabs(fgap - gap) < 0.05 * gap);
  }
  assert_true(pairs >= 3);
  /* linear elements, consistent mass: relative error (k h)^2 / 24 with the
   * wavenumber k = w sqrt(mu/EA); 1.1e-5 for the 12th mode (552 Hz, h = 15 mm) */
  for (size_t i = 1; i < d.n_modes; i++) assert_close(f.frequency_hz[i], d.frequency_hz[i], 2e-5, 0.0);
  lv_modal_modes_free(&d), lv_modal_modes_free(&f);
}

/* ---- limits ---------------------------------------------------------------- */

/* Stiffer rope: in terms of g = w sqrt(mu/EA) the boundary problem does not
 * contain EA (body terms w^2 m / (EA g) = g m / mu), so every frequency
 * scales exactly as sqrt(EA): x100 gives x10. */
static void test_stiffness_scaling(void **state) {
  (void)state;
  lv_installation in = lab21();
  rig21 g = rig_of(&in, 3.9);
  lv_network a = net_of(&g);
  g.ea *= 100.0;
  lv_network b = net_of(&g);
  lv_modes ma = test_solve_modes(&a, LV_MODAL_DPM, 0, 12, false), mb = test_solve_modes(&b, LV_MODAL_DPM, 0, 12, false);
  assert_int_equal(mb.n_rigid, 1);
  for (size_t i = 1; i < 12; i++) assert_close(mb.frequency_hz[i], 10.0 * ma.frequency_hz[i], 1e-12, 0.0);
  lv_modal_modes_free(&ma), lv_modal_modes_free(&mb);
}

/* Very light rope (mu = 1e-9 kg/m): the five bodies on massless springs
 * EA/L_k whose elongations are the end-displacement differences, solved here
 * as a dense generalised eigenproblem (LAPACK dsygv). The rope-to-body mass
 * ratio bounds the difference: ~1e-8 kg of rope per span against the
 * pulleys' 0.45 kg rim mass I/r^2, 3e-8; the tolerance is three times that. */
static void test_light_rope_limit(void **state) {
  (void)state;
  lv_installation in = lab21();
  const double l1s[] = {2.2, 5.5, 8.9};
  for (size_t k = 0; k < 3; k++) {
    rig21 g = rig_of(&in, l1s[k]);
    g.mu = 1e-9;
    lv_network net = net_of(&g);
    double L[4] = {g.l1, g.l1 + g.h, g.l2 + g.h, g.l2};
    double t[4][5] = {{-1, g.r1, 0, 0, 0}, /* elongation = u(end 1) - u(end 0) */
                      {-1, -g.r1, g.r, 0, 0},
                      {0, 0, -g.r, -1, g.r2},
                      {0, 0, 0, -1, -g.r2}};
    double K[25] = {0}, M[25] = {0}, W[5];
    for (int s = 0; s < 4; s++)
      for (int i = 0; i < 5; i++)
        for (int j = 0; j < 5; j++) K[i + 5 * j] += g.ea / L[s] * t[s][i] * t[s][j];
    double mass[5] = {g.m1, g.I1, g.I3, g.m2, g.I2};
    for (int i = 0; i < 5; i++) M[i + 5 * i] = mass[i];
    lapack_int itype = 1, n = 5, lwork = 64, info = 0;
    double work[64];
    char jobz = 'N', uplo = 'U';
    LAPACK_dsygv(&itype, &jobz, &uplo, &n, K, &n, M, &n, W, work, &lwork, &info);
    assert_int_equal(info, 0);
    lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 5, false);
    assert_int_equal(m.n_rigid, 1);
    assert_true(fabs(W[0]) < 1e-9 * W[4]); /* the rigid mode of the spring model */
    for (int i = 1; i < 5; i++) assert_close(m.frequency_hz[i], sqrt(W[i]) / (2 * M_PI), 1e-7, 0.0);
    lv_modal_modes_free(&m);
  }
}

/* Very heavy sheave (I/r^2 = 1e12 kg): the sheave stands still and the
 * network splits into the car half (anchor - l1 - car pulley - l1 + h - fixed
 * sheave) and the counterweight half. For a half with body (m, I, r) and two
 * spans clamped at their far ends, end stiffnesses k_i = EA g cot(g L_i) and
 * kinematics u = -y + r phi, u = y + r phi give
 *   det = 4 r^2 k1 k2 - w^2 (m r^2 + I)(k1 + k2) + w^4 m I = 0;
 * times sin(g L1) sin(g L2) it is entire. Its roots, found here by a scan and
 * Brent, are the elastic spectrum to O(m / m_sheave) = 1e-10. */
typedef struct {
  double ea, mu, m, inertia, r, L1, L2;
} half;

static double half_char(double w, void *p) {
  const half *h = p;
  double g = w * sqrt(h->mu / h->ea), eg = h->ea * g;
  double c1 = cos(g * h->L1), s1 = sin(g * h->L1), c2 = cos(g * h->L2), s2 = sin(g * h->L2);
  double w2 = w * w;
  return (4 * h->r * h->r * eg * eg * c1 * c2 - w2 * (h->m * h->r * h->r + h->inertia) * eg * (c1 * s2 + c2 * s1) +
          w2 * w2 * h->m * h->inertia * s1 * s2) /
         (eg * eg);
}

static size_t half_roots(half *h, double fmax, double *out, size_t cap) {
  size_t n = 0;
  double df = 0.005, prev = half_char(2 * M_PI * 0.5, h);
  for (double f = 0.5 + df; f < fmax && n < cap; f += df) {
    double v = half_char(2 * M_PI * f, h);
    if (v * prev < 0.0) out[n++] = test_brent(half_char, h, 2 * M_PI * (f - df), 2 * M_PI * f) / (2 * M_PI);
    prev = v;
  }
  return n;
}

static void test_heavy_sheave_limit(void **state) {
  (void)state;
  lv_installation in = lab21();
  const double l1s[] = {3.2, 7.7};
  for (size_t k = 0; k < 2; k++) {
    rig21 g = rig_of(&in, l1s[k]);
    g.I3 = 1e12 * g.r * g.r;
    lv_network net = net_of(&g);
    lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 11, false);
    double fmax = m.frequency_hz[10] * 1.001, ex[64];
    half car = {g.ea, g.mu, g.m1, g.I1, g.r1, g.l1, g.l1 + g.h};
    half cw = {g.ea, g.mu, g.m2, g.I2, g.r2, g.l2 + g.h, g.l2};
    size_t n = half_roots(&car, fmax, ex, 32);
    n += half_roots(&cw, fmax, ex + n, 32);
    for (size_t i = 0; i < n; i++) /* sort */
      for (size_t j = i + 1; j < n; j++)
        if (ex[j] < ex[i]) {
          double tmp = ex[i];
          ex[i] = ex[j];
          ex[j] = tmp;
        }
    assert_true(n >= 10);
    assert_int_equal(m.n_rigid, 1);
    for (size_t i = 0; i < 10; i++) assert_close(m.frequency_hz[1 + i], ex[i], 1e-8, 0.0);
    lv_modal_modes_free(&m);
  }
}

/* ---- shapes ---------------------------------------------------------------- */

/* Mass orthogonality by independent quadrature (composite Simpson, 4000
 * panels per span) of the sampled shapes plus the five body terms. */
static double quad_product(const lv_modes *m, const lv_network *net, size_t i, size_t j) {
  double sum = 0.0;
  for (size_t k = 0; k < net->n_coords; k++)
    sum += net->coords[k].mass * m->coord_shape[i * net->n_coords + k] *
           m->coord_shape[j * net->n_coords + k];
  for (size_t s = 0; s < net->n_spans; s++) {
    const size_t n = 4000;
    double l = net->spans[s].length, h = l / n, acc = 0.0;
    for (size_t p = 0; p <= n; p++) {
      double x = p * h, w = (p == 0 || p == n) ? 1 : (p % 2 ? 4 : 2);
      acc += w * lv_modal_dpm_displacement(m, net, i, s, x) * lv_modal_dpm_displacement(m, net, j, s, x);
    }
    sum += net->spans[s].linear_density * acc * h / 3.0;
  }
  return sum;
}

static void test_orthogonality(void **state) {
  (void)state;
  const double l1s[] = {2.3, 5.5, 8.5};
  for (size_t k = 0; k < 3; k++) {
    lv_network net = lab_net(l1s[k]);
    lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 10, true);
    for (size_t i = 0; i < m.n_modes; i++)
      for (size_t j = 0; j <= i; j++) {
        double p = quad_product(&m, &net, i, j);
        /* Simpson with 4000 panels on < 600 Hz shapes: error well below 1e-9 */
        if (fabs(p - (i == j ? 1.0 : 0.0)) > 1e-8) fail_msg("l1 %g: <%zu,%zu> = %.3e", l1s[k], i, j, p);
      }
    /* span tables agree with the kinematics at every pulley, anchor, sheave */
    for (size_t i = 0; i < m.n_modes; i++) {
      const double *q = m.coord_shape + i * 5;
      double r1 = 0.08, r2 = 0.08, r = 0.08;
      size_t n0 = m.spans[0].n_points;
      double ends[4][2] = {{0.0, -q[Y1] + r1 * q[PHI1]},
                           {q[Y1] + r1 * q[PHI1], r * q[THETA]},
                           {r * q[THETA], -q[Y2] + r2 * q[PHI2]},
                           {q[Y2] + r2 * q[PHI2], 0.0}};
      for (size_t s = 0; s < 4; s++) {
        const lv_span_shape *sh = &m.spans[s];
        assert_int_equal(sh->n_points, n0);
        /* absolute 1e-9 (amplitudes ~0.01-1): rounding of the null vector */
        assert_close(sh->u[i * n0], ends[s][0], 1e-9, 1.0);
        assert_close(sh->u[i * n0 + n0 - 1], ends[s][1], 1e-9, 1.0);
      }
    }
    lv_modal_modes_free(&m);
  }
}

/* FE shapes approach the DPM shapes span by span (same sign convention). */
static void test_discrete_shapes_match_dpm(void **state) {
  (void)state;
  lv_network net = lab_net(2.3);
  lv_modes d = test_solve_modes(&net, LV_MODAL_DPM, 0, 7, true);
  lv_modes f = test_solve_modes(&net, LV_MODAL_FE, 200, 7, true);
  for (size_t i = 0; i < 7; i++) {
    double scale = 0.0, diff = 0.0;
    for (size_t s = 0; s < 4; s++)
      for (size_t j = 0; j < f.spans[s].n_points; j++) {
        double ud = lv_modal_dpm_displacement(&d, &net, i, s, f.spans[s].x[j]);
        double uf = f.spans[s].u[i * f.spans[s].n_points + j];
        scale = fmax(scale, fabs(ud));
        diff = fmax(diff, fabs(ud - uf));
      }
    /* O(h^2) with h = L/200: well under 1e-3 of the amplitude */
    if (diff > 1e-3 * scale) fail_msg("mode %zu: shape difference %.3e of %.3e", i + 1, diff, scale);
  }
  lv_modal_modes_free(&d), lv_modal_modes_free(&f);
}

/* The realistic MRL example: every model runs over the whole travel; the
 * sweep agrees with single solves; symmetric positions are not equal (unequal
 * masses). */
static void test_mrl_example(void **state) {
  (void)state;
  lv_installation in;
  lv_error e;
  assert_int_equal(lv_installation_load(test_source_path("examples/mrl-2to1.yaml"), &in, &e), LV_OK);
  assert_int_equal(in.roping, LV_ROPING_2TO1);
  lv_modal_options o = lv_modal_options_default();
  o.count = 6;
  lv_sweep s;
  assert_int_equal(lv_modal_sweep(&in, LV_SWEEP_BY_CAR_ROPE, in.travel.from_car_rope,
                                  in.travel.to_car_rope, 21, &o, &s, &e),
                   LV_OK);
  lv_network net = net_at(&in, s.car_rope[7]);
  lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 6, false);
  for (size_t i = 0; i < 6; i++) assert_close(s.frequency_hz[7 * 6 + i], m.frequency_hz[i], 1e-14, 1e-300);
  /* a tall lift: the lowest elastic mode is a few Hz, the sixth above it */
  for (size_t p = 0; p < s.n_points; p++) {
    assert_true(s.frequency_hz[p * 6 + 1] > 0.5 && s.frequency_hz[p * 6 + 1] < 20.0);
    for (size_t i = 2; i < 6; i++) assert_true(s.frequency_hz[p * 6 + i] > s.frequency_hz[p * 6 + i - 1]);
  }
  lv_modes f = test_solve_modes(&net, LV_MODAL_FE, 200, 6, false);
  for (size_t i = 1; i < 6; i++) assert_close(f.frequency_hz[i], m.frequency_hz[i], 1e-4, 0.0);
  lv_modal_modes_free(&m), lv_modal_modes_free(&f);
  lv_modal_sweep_free(&s);
}

/* ---- 1:1 through the network: unchanged ------------------------------------ */

/* Frequencies of the 1:1 lab rig computed before the 2:1 builder was added
 * (same library, regression only; the independent 1:1 checks are in
 * test_modal_1to1.c). Rounding-level agreement expected. */
static void test_1to1_regression(void **state) {
  (void)state;
  static const double lws[3] = {2.0, 4.3, 7.0};
  static const double dpm[3][8] = {
      {0, 9.2499327909574891, 23.611449078314287, 246.20605489964876, 491.78812369228814,
       737.50868080666748, 811.77472644886382, 983.26425048010901},
      {0, 10.80263420158478, 17.072480039244404, 377.56909339004909, 378.03174810036859,
       754.67332080584561, 754.90514642637027, 1131.8807572231688},
      {0, 11.144338342185128, 21.248761766942856, 232.41161853735977, 463.82358373753777,
       695.45724134493912, 927.14641939906949, 1014.3001383124065}};
  static const double fe20[8] = {0, 9.2499328102712095, 23.611449275155159, 246.45925001618318,
                                 493.81291822123904, 744.35017758880178, 812.60957400123084,
                                 999.50762176092508};
  static const double lpm1[5] = {0, 9.2551501136330323, 23.62245636924942, 156.80238818632796,
                                 516.89149460690157};
  lv_installation in;
  lv_installation_default(&in);
  for (int k = 0; k < 3; k++) {
    lv_position p;
    lv_error e;
    assert_int_equal(lv_position_from_counterweight_rope(&in, lws[k], &p, &e), LV_OK);
    lv_network net;
    assert_int_equal(lv_network_build(&in, &p, &net, &e), LV_OK);
    assert_int_equal(net.n_coords, 3);
    assert_int_equal(net.n_spans, 2);
    lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 8, false);
    for (int i = 0; i < 8; i++) assert_close(m.frequency_hz[i], dpm[k][i], 1e-11, 1e-300);
    lv_modal_modes_free(&m);
    if (k) continue;
    m = test_solve_modes(&net, LV_MODAL_FE, 20, 8, false);
    for (int i = 0; i < 8; i++) assert_close(m.frequency_hz[i], fe20[i], 1e-11, 1e-300);
    lv_modal_modes_free(&m);
    m = test_solve_modes(&net, LV_MODAL_LPM, 1, 5, false);
    assert_int_equal(m.n_modes, 5);
    for (int i = 0; i < 5; i++) assert_close(m.frequency_hz[i], lpm1[i], 1e-11, 1e-300);
    lv_modal_modes_free(&m);
  }
}

/* ---- validation ------------------------------------------------------------ */

static void expect_msg(lv_status st, const lv_error *e, const char *a, const char *b) {
  if (st != LV_ERR_INPUT) fail_msg("expected LV_ERR_INPUT, got %d", (int)st);
  if (a && !strstr(e->message, a)) fail_msg("'%s' not in: %s", a, e->message);
  if (b && !strstr(e->message, b)) fail_msg("'%s' not in: %s", b, e->message);
}

/* Positions: l1 and l2 in (0, 11) m for the lab rig, the rule named; a
 * position whose l1 + l2 does not fit the rope is refused by the builder;
 * a 2:1 installation without pulleys is refused. */
static void test_position_validation(void **state) {
  (void)state;
  lv_installation in = lab21();
  lv_position p;
  lv_error e;
  const double bad[] = {0.0, -1.0, 11.0, 11.5, 23.0, NAN, INFINITY};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    expect_msg(lv_position_from_car_rope(&in, bad[i], &p, &e), &e, "(0, 11) m", "2:1: l1 + l2");
    assert_string_equal(e.key, "car_rope");
    expect_msg(lv_position_from_counterweight_rope(&in, bad[i], &p, &e), &e, "(0, 11) m", NULL);
    assert_string_equal(e.key, "counterweight_rope");
  }
  assert_int_equal(lv_position_from_counterweight_rope(&in, 2.5, &p, &e), LV_OK);
  assert_true(p.car_rope == 8.5);
  lv_network net;
  lv_position wrong = {5.5, 6.0};
  expect_msg(lv_network_build(&in, &wrong, &net, &e), &e, "add up to", "= 11 m");
  lv_position neg = {-1.0, 12.0};
  expect_msg(lv_network_build(&in, &neg, &net, &e), &e, "must be > 0", NULL);
  lv_position ok = {5.5, 5.5};
  in.counterweight.has_pulley = false;
  expect_msg(lv_network_build(&in, &ok, &net, &e), &e, "counterweight.pulley", NULL);
}

/* The 2:1 keys of an installation file, as a user gets them wrong. */
static const char FILE21[] = "roping: \"2:1\"\n"
                             "rope: {linear_density: 0.095, axial_stiffness: 1.0e6, length: 23}\n"
                             "car:\n"
                             "  mass: 94\n"
                             "  pulley: {radius: 0.08, inertia: 0.0029}\n"
                             "counterweight:\n"
                             "  mass: 94\n"
                             "  pulley: {radius: 0.08, inertia: 0.0029}\n"
                             "sheave:\n"
                             "  radius: 0.08\n"
                             "  inertia: 0.3385\n"
                             "  height_above_anchors: 0.5\n";

static lv_status load_edit(const char *from, const char *to, lv_installation *in, lv_error *e) {
  static char buf[4096];
  const char *p = strstr(FILE21, from);
  if (!p) fail_msg("'%s' not in the test file", from);
  snprintf(buf, sizeof buf, "%.*s%s%s", (int)(p - FILE21), FILE21, to, p + strlen(from));
  return lv_installation_load_string(buf, strlen(buf), "t.yaml", in, e);
}

static void test_file_validation(void **state) {
  (void)state;
  lv_installation in;
  lv_error e;
  assert_int_equal(load_edit("", "", &in, &e), LV_OK);
  /* the counterweight pulley: missing, bad values, not a map */
  expect_msg(load_edit("  mass: 94\n  pulley: {radius: 0.08, inertia: 0.0029}\nsheave",
                       "  mass: 94\nsheave", &in, &e),
             &e, "counterweight.pulley", "missing required key for 2:1 roping");
  expect_msg(load_edit("inertia: 0.0029}\nsheave", "inertia: 0}\nsheave", &in, &e), &e,
             "counterweight.pulley.inertia", "> 0");
  expect_msg(load_edit("inertia: 0.0029}\ncounterweight", "inertia: -1}\ncounterweight", &in, &e),
             &e, "car.pulley.inertia", "> 0");
  expect_msg(load_edit("  pulley: {radius: 0.08, inertia: 0.0029}\ncounterweight",
                       "  pulley: 0.08\ncounterweight", &in, &e),
             &e, "car.pulley", NULL);
  expect_msg(load_edit("  pulley: {radius: 0.08, inertia: 0.0029}\ncounterweight",
                       "  pulley: {radius: 0.08}\ncounterweight", &in, &e),
             &e, "car.pulley.inertia", "missing");
  /* the sheave height: the hoist sum must stay positive */
  expect_msg(load_edit("height_above_anchors: 0.5", "height_above_anchors: 12", &in, &e), &e,
             "sheave.height_above_anchors", "rope.length / 2 = 11.5 m");
  /* the travel lies inside (0, l1 + l2) */
  static char buf[4096];
  snprintf(buf, sizeof buf, "%stravel: {from_car_rope: 8.5, to_car_rope: 11, speed: 0.47, "
                            "acceleration: 0.5, jerk: 1}\n", FILE21);
  expect_msg(lv_installation_load_string(buf, strlen(buf), "t.yaml", &in, &e), &e,
             "travel.to_car_rope", "(0, 11) m (2:1");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_network_geometry),
      cmocka_unit_test(test_rigid_body_mode),
      cmocka_unit_test(test_dpm_roots_of_both_determinants),
      cmocka_unit_test(test_dpm_complete_against_thesis_scan),
      cmocka_unit_test(test_shapes_match_thesis),
      cmocka_unit_test(test_count_matches_roots),
      cmocka_unit_test(test_fe_converges_at_second_order),
      cmocka_unit_test(test_fe_richardson_agrees_with_dpm),
      cmocka_unit_test(test_lpm_converges_at_first_order),
      cmocka_unit_test(test_mirror_symmetry),
      cmocka_unit_test(test_close_pairs_at_level),
      cmocka_unit_test(test_stiffness_scaling),
      cmocka_unit_test(test_light_rope_limit),
      cmocka_unit_test(test_heavy_sheave_limit),
      cmocka_unit_test(test_orthogonality),
      cmocka_unit_test(test_discrete_shapes_match_dpm),
      cmocka_unit_test(test_mrl_example),
      cmocka_unit_test(test_1to1_regression),
      cmocka_unit_test(test_position_validation),
      cmocka_unit_test(test_file_validation),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
