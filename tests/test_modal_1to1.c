/* 1:1 natural frequencies and mode shapes: the exact DPM against independent
 * references (closed-form limits, the thesis's own characteristic function
 * 4.26 multiplied out, FE convergence, Wittrick-Williams counts), and the
 * LPM/FE models against the DPM. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "liftvib/liftvib.h"
#include "test_support.h"

static lv_network lab_network(double lw) {
  lv_installation in;
  lv_installation_default(&in);
  lv_position p;
  lv_error e;
  assert_int_equal(lv_position_from_counterweight_rope(&in, lw, &p, &e), LV_OK);
  lv_network net;
  assert_int_equal(lv_network_build(&in, &p, &net, &e), LV_OK);
  return net;
}

/* ---- the thesis's characteristic equation 4.26, multiplied by
 * (m_w gamma / mu)(m_c gamma / mu) so that it has no poles ---------------- */
typedef struct {
  double mu, ea, mw, mc, msh, lw, lt;
} rig;

static rig rig_of(const lv_network *net) {
  rig r;
  r.mu = net->spans[0].linear_density;
  r.ea = net->spans[0].axial_stiffness;
  r.mw = net->coords[0].mass;
  double rad = fabs(net->spans[0].end[1].coef[0]);
  r.msh = net->coords[1].mass / (rad * rad);
  r.mc = net->coords[2].mass;
  r.lw = net->spans[0].length;
  r.lt = r.lw + net->spans[1].length;
  return r;
}

static double thesis_char(double omega, void *p) {
  const rig *r = p;
  double g = omega * sqrt(r->mu / r->ea);
  double lc = r->lt - r->lw;
  double G1 = cos(g * r->lw) - r->mw * g / r->mu * sin(g * r->lw);
  double G1p = -g * sin(g * r->lw) - r->mw * g * g / r->mu * cos(g * r->lw);
  double G2 = cos(g * lc) - r->mc * g / r->mu * sin(g * lc);
  double G2p = g * sin(g * lc) + r->mc * g * g / r->mu * cos(g * lc);
  return -G1 * G2p + G2 * G1p - r->msh / r->mu * g * g * G1 * G2;
}

/* The DPM frequencies are roots of the thesis's (corrected, pole-free)
 * characteristic function to 1e-12: an independent closed form. */
static void test_dpm_matches_thesis_characteristic(void **state) {
  (void)state;
  const double lws[] = {0.3, 2.0, 4.3, 6.1, 8.2};
  for (size_t k = 0; k < sizeof lws / sizeof lws[0]; k++) {
    lv_network net = lab_network(lws[k]);
    rig r = rig_of(&net);
    lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 12, false);
    assert_int_equal(m.n_rigid, 1);
    assert_true(m.frequency_hz[0] == 0.0);
    for (size_t i = 1; i < m.n_modes; i++) {
      double w = 2.0 * M_PI * m.frequency_hz[i];
      double root = test_brent(thesis_char, &r, w * (1 - 1e-7), w * (1 + 1e-7));
      assert_close(w, root, 1e-12, 0.0);
    }
    lv_modal_modes_free(&m);
  }
}

/* The interfaces document quotes 9.2499 Hz at car rope 6.6 m. */
static void test_lab_second_frequency(void **state) {
  (void)state;
  lv_network net = lab_network(2.0);
  lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 3, false);
  assert_close(m.frequency_hz[1], 9.2499, 1e-5, 0.0);
  lv_modal_modes_free(&m);
}

/* Count below a frequency equals the index of the roots around it. */
static void test_count_matches_roots(void **state) {
  (void)state;
  const double lws[] = {0.5, 2.0, 4.3, 7.0};
  for (size_t k = 0; k < 4; k++) {
    lv_network net = lab_network(lws[k]);
    test_counts_step_at_roots(&net, 20);
  }
}

/* FE (consistent mass) is a Rayleigh-Ritz method: its frequencies bound the
 * exact ones from above and converge as O(h^2). The observed order must be 2. */
static void test_fe_converges_at_second_order(void **state) {
  (void)state;
  lv_network net = lab_network(2.0);
  test_fe_second_order(&net, 7, 10, 160, 0.1);
}

/* Richardson extrapolation of two FE solutions removes the h^2 term; what is
 * left is O(h^4), far below 1e-9 at these resolutions, so the DPM must agree
 * to that level: an independent check of its 1e-10 accuracy claim. */
static void test_fe_richardson_agrees_with_dpm(void **state) {
  (void)state;
  lv_network net = lab_network(6.1);
  test_richardson_agrees_with_dpm(&net, 6, 2e-9);
}

/* The thesis's 5-DOF LPM reproduces the first three frequencies (Fig 4.7):
 * within 1 % over the whole travel. With more lumped masses it converges to
 * the DPM at first order: the lumping leaves the half segments next to the
 * bodies without rope mass, an O(h) error in the mass distribution. */
static void test_thesis_lpm_first_three(void **state) {
  (void)state;
  for (double lw = 0.2; lw < 8.5; lw += 0.7) {
    lv_network net = lab_network(lw);
    lv_modes d = test_solve_modes(&net, LV_MODAL_DPM, 0, 5, false);
    lv_modes l1 = test_solve_modes(&net, LV_MODAL_LPM, 1, 3, false);
    for (size_t i = 1; i < 3; i++)
      assert_true(fabs(l1.frequency_hz[i] - d.frequency_hz[i]) < 0.01 * d.frequency_hz[i]);
    double prev[5] = {0};
    for (int n = 8; n <= 128; n *= 2) {
      lv_modes l = test_solve_modes(&net, LV_MODAL_LPM, n, 5, false);
      for (size_t i = 1; i < 5; i++) {
        double e = fabs(l.frequency_hz[i] - d.frequency_hz[i]) / d.frequency_hz[i];
        if (n > 8) {
          double order = log2(prev[i] / e);
          if (order < 0.85 || order > 1.15) fail_msg("l_w %g mode %zu N=%d: order %.3f", lw, i + 1, n, order);
        }
        prev[i] = e;
      }
      lv_modal_modes_free(&l);
    }
    lv_modal_modes_free(&d), lv_modal_modes_free(&l1);
  }
}

/* The 5-DOF LPM matrices of thesis eqs 4.40-4.41 (with K(3,2) = -k_w) written
 * out by hand give the same spectrum as the LPM assembled on the network. */
static void test_lpm_matches_thesis_matrices(void **state) {
  (void)state;
  lv_network net = lab_network(2.0);
  rig r = rig_of(&net);
  double lc = r.lt - r.lw, kw = 2 * r.ea / r.lw, kc = 2 * r.ea / lc;
  double m1 = r.mu * r.lw, m2 = r.mu * lc;
  double M[5] = {r.mw, m1, r.msh, m2, r.mc};
  double K[5][5] = {{kw, -kw, 0, 0, 0},
                    {-kw, 2 * kw, -kw, 0, 0},
                    {0, -kw, kw + kc, -kc, 0},
                    {0, 0, -kc, 2 * kc, -kc},
                    {0, 0, 0, -kc, kc}};
  /* Symmetric scaling M^-1/2 K M^-1/2 and Jacobi-free check via the
   * characteristic polynomial: det(K - lambda M) must vanish at each LPM
   * eigenvalue. Evaluate it by Gaussian elimination (5x5, no pivoting needed
   * away from the root; relative residual compared to a nearby value). */
  lv_modes l = test_solve_modes(&net, LV_MODAL_LPM, 1, 5, false);
  for (size_t i = 1; i < 5; i++) {
    double lam = pow(2 * M_PI * l.frequency_hz[i], 2);
    double vals[2];
    for (int side = 0; side < 2; side++) {
      double x = lam * (side ? 1.0 + 1e-6 : 1.0);
      double A[5][5];
      for (int a = 0; a < 5; a++)
        for (int b = 0; b < 5; b++) A[a][b] = K[a][b] - (a == b ? x * M[a] : 0.0);
      double det = 1.0;
      for (int c = 0; c < 5; c++) {
        int piv = c;
        for (int a = c + 1; a < 5; a++)
          if (fabs(A[a][c]) > fabs(A[piv][c])) piv = a;
        if (piv != c) {
          for (int b = 0; b < 5; b++) {
            double t = A[c][b];
            A[c][b] = A[piv][b];
            A[piv][b] = t;
          }
          det = -det;
        }
        det *= A[c][c];
        for (int a = c + 1; a < 5; a++) {
          double f = A[a][c] / A[c][c];
          for (int b = c; b < 5; b++) A[a][b] -= f * A[c][b];
        }
      }
      vals[side] = det;
    }
    /* at the root the determinant is ~1e6 times smaller than 1e-6 away */
    assert_true(fabs(vals[0]) < 1e-5 * fabs(vals[1]));
  }
  lv_modal_modes_free(&l);
}

/* Very heavy sheave: the sides decouple into rods fixed at the sheave with an
 * end mass, beta tan(beta) = mu l / m, f = beta / (2 pi l) sqrt(EA / mu). */
typedef struct {
  double c;
} bt_ctx;
static double beta_tan(double b, void *p) { return b * sin(b) - ((bt_ctx *)p)->c * cos(b); }

static void test_heavy_sheave_limit(void **state) {
  (void)state;
  lv_network net = lab_network(3.1);
  net.coords[1].mass = 1e12 * 0.065 * 0.065; /* equivalent rim mass 1e12 kg */
  rig r = rig_of(&net);
  double expected[12];
  size_t ne = 0;
  for (int side = 0; side < 2; side++) {
    double l = side ? r.lt - r.lw : r.lw, m = side ? r.mc : r.mw;
    bt_ctx c = {r.mu * l / m};
    for (int k = 0; k < 6; k++) { /* 6 per side: the lowest 6 overall are among them */
      double b = test_brent(beta_tan, &c, k * M_PI + 1e-12, k * M_PI + M_PI / 2 - 1e-12);
      expected[ne++] = b / (2 * M_PI * l) * sqrt(r.ea / r.mu);
    }
  }
  /* sort */
  for (size_t i = 0; i < ne; i++)
    for (size_t j = i + 1; j < ne; j++)
      if (expected[j] < expected[i]) {
        double t = expected[i];
        expected[i] = expected[j];
        expected[j] = t;
      }
  /* Modes: rigid (all bodies together), then the decoupled rod modes with the
   * sheave standing still. Coupling error is O(m_side / m_sheave) = 1e-10. */
  lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 1 + 6, false);
  for (size_t i = 0; i < 6; i++) assert_close(m.frequency_hz[1 + i], expected[i], 1e-8, 0.0);
  lv_modal_modes_free(&m);
}

/* Very light rope: the three-mass spring system m_w - k_w - m_sh - k_c - m_c,
 * k = EA/l, whose non-zero eigenvalues solve
 * l^2 - l (k_w (1/m_w + 1/m_sh) + k_c (1/m_sh + 1/m_c)) + k_w k_c M/(m_w m_sh m_c) = 0. */
static void test_light_rope_limit(void **state) {
  (void)state;
  lv_network net = lab_network(2.7);
  for (size_t s = 0; s < net.n_spans; s++) net.spans[s].linear_density = 1e-9;
  rig r = rig_of(&net);
  double kw = r.ea / r.lw, kc = r.ea / (r.lt - r.lw);
  double b = kw * (1 / r.mw + 1 / r.msh) + kc * (1 / r.msh + 1 / r.mc);
  double c = kw * kc * (r.mw + r.msh + r.mc) / (r.mw * r.msh * r.mc);
  double l1 = (b - sqrt(b * b - 4 * c)) / 2, l2 = (b + sqrt(b * b - 4 * c)) / 2;
  lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 3, false);
  /* rope mass / body mass ~ 1e-10: that is the size of the neglected effect */
  assert_close(m.frequency_hz[1], sqrt(l1) / (2 * M_PI), 1e-8, 0.0);
  assert_close(m.frequency_hz[2], sqrt(l2) / (2 * M_PI), 1e-8, 0.0);
  lv_modal_modes_free(&m);
}

/* Equal end masses: mirrored positions have the same spectrum. */
static void test_mirror_symmetry(void **state) {
  (void)state;
  for (double lw = 0.4; lw < 4.3; lw += 0.9) {
    lv_network a = lab_network(lw), b = lab_network(8.6 - lw);
    a.coords[0].mass = a.coords[2].mass = 50.0;
    b.coords[0].mass = b.coords[2].mass = 50.0;
    lv_modes ma = test_solve_modes(&a, LV_MODAL_DPM, 0, 10, false), mb = test_solve_modes(&b, LV_MODAL_DPM, 0, 10, false);
    for (size_t i = 1; i < 10; i++) assert_close(ma.frequency_hz[i], mb.frequency_hz[i], 1e-12, 0.0);
    lv_modal_modes_free(&ma), lv_modal_modes_free(&mb);
  }
}

/* Close pairs near l_w = l_t / 2 (model-notes: two modes < 0.5 Hz apart near
 * 378 Hz): found both, as the count proves, and confirmed by fine FE. */
static void test_close_pair_found(void **state) {
  (void)state;
  lv_network net = lab_network(4.3);
  lv_modes d = test_solve_modes(&net, LV_MODAL_DPM, 0, 12, false);
  double min_gap = 1e9;
  size_t at = 0;
  for (size_t i = 2; i < d.n_modes; i++) {
    double gap = d.frequency_hz[i] - d.frequency_hz[i - 1];
    assert_true(gap > 0.0);
    if (gap < min_gap) min_gap = gap, at = i;
  }
  assert_true(min_gap < 1.0);
  lv_error e;
  size_t c_lo, c_hi;
  double f_lo = d.frequency_hz[at - 1], f_hi = d.frequency_hz[at];
  lv_modal_dpm_count_below(&net, 2 * M_PI * (f_lo - 0.01 * min_gap), &c_lo, &e);
  lv_modal_dpm_count_below(&net, 2 * M_PI * (f_hi + 0.01 * min_gap), &c_hi, &e);
  assert_int_equal(c_hi - c_lo, 2);
  lv_modes f = test_solve_modes(&net, LV_MODAL_FE, 800, 12, false); /* O(h^2) error ~1e-5 here */
  for (size_t i = 1; i < d.n_modes; i++) assert_close(f.frequency_hz[i], d.frequency_hz[i], 2e-5, 0.0);
  lv_modal_modes_free(&d), lv_modal_modes_free(&f);
}

/* Mass orthogonality (thesis eq 4.34) by independent numerical quadrature of
 * the sampled shapes: composite Simpson on 4001 points per side. */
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
  const double lws[] = {2.0, 4.3, 7.7};
  for (size_t k = 0; k < 3; k++) {
    lv_network net = lab_network(lws[k]);
    lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 8, true);
    for (size_t i = 0; i < m.n_modes; i++)
      for (size_t j = 0; j <= i; j++) {
        double p = quad_product(&m, &net, i, j);
        /* Simpson error with 4000 panels on ~1 kHz shapes is below 1e-9 */
        if (fabs(p - (i == j ? 1.0 : 0.0)) > 1e-8)
          fail_msg("l_w %g: <%zu,%zu> = %.3e", lws[k], i, j, p);
      }
    /* the span tables agree with the coefficient form and the coordinates */
    for (size_t i = 0; i < m.n_modes; i++) {
      double u_cw = m.spans[0].u[i * m.spans[0].n_points];
      assert_close(u_cw, m.coord_shape[i * 3 + 0], 1e-9, 1e-9);
      double u_car = m.spans[1].u[i * m.spans[1].n_points + m.spans[1].n_points - 1];
      assert_close(u_car, -m.coord_shape[i * 3 + 2], 1e-9, 1e-9);
    }
    lv_modal_modes_free(&m);
  }
}

/* Degenerate position: the sheave at a node of both sides. It occurs where the
 * fixed-end-mass rod frequencies of the two sides coincide; the thesis's
 * closed-form shape vanishes there, ours must not. */
typedef struct {
  rig r;
} deg_ctx;
static double side_freq(double l, double m, const rig *r) {
  bt_ctx c = {r->mu * l / m};
  double b = test_brent(beta_tan, &c, 1e-12, M_PI / 2 - 1e-12);
  return b / (2 * M_PI * l) * sqrt(r->ea / r->mu);
}
static double freq_gap(double lw, void *p) {
  const rig *r = &((deg_ctx *)p)->r;
  return side_freq(lw, r->mw, r) - side_freq(r->lt - lw, r->mc, r);
}

static void test_sheave_at_node(void **state) {
  (void)state;
  lv_network net0 = lab_network(2.0);
  deg_ctx c = {rig_of(&net0)};
  double lw = test_brent(freq_gap, &c, 0.5, 8.0);
  double f_node = side_freq(lw, c.r.mw, &c.r);
  lv_network net = lab_network(lw);
  lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 8, true);
  size_t hit = 99;
  for (size_t i = 0; i < m.n_modes; i++)
    if (fabs(m.frequency_hz[i] - f_node) < 1e-9 * f_node) hit = i;
  assert_true(hit != 99);
  /* the sheave does not move, the shape is normalised and orthogonal */
  double rim = 0.065 * fabs(m.coord_shape[hit * 3 + 1]);
  assert_true(rim < 1e-7 * (fabs(m.coord_shape[hit * 3]) + fabs(m.coord_shape[hit * 3 + 2])));
  assert_close(quad_product(&m, &net, hit, hit), 1.0, 1e-8, 0.0);
  for (size_t j = 0; j < m.n_modes; j++)
    if (j != hit) assert_true(fabs(quad_product(&m, &net, hit, j)) < 1e-8);
  lv_modal_modes_free(&m);
}

/* FE and LPM shapes approach the DPM shapes (same sign convention). */
static void test_discrete_shapes_match_dpm(void **state) {
  (void)state;
  lv_network net = lab_network(2.0);
  lv_modes d = test_solve_modes(&net, LV_MODAL_DPM, 0, 5, true);
  lv_modes f = test_solve_modes(&net, LV_MODAL_FE, 200, 5, true);
  for (size_t i = 0; i < 5; i++) {
    double scale = 0.0, diff = 0.0;
    for (size_t s = 0; s < 2; s++)
      for (size_t j = 0; j < f.spans[s].n_points; j++) {
        double x = f.spans[s].x[j];
        double ud = lv_modal_dpm_displacement(&d, &net, i, s, x);
        double uf = f.spans[s].u[i * f.spans[s].n_points + j];
        scale = fmax(scale, fabs(ud));
        diff = fmax(diff, fabs(ud - uf));
      }
    /* O(h^2) with h = l/200: well under 1e-3 of the amplitude */
    if (diff > 1e-3 * scale) fail_msg("mode %zu: shape difference %.3e of %.3e", i, diff, scale);
  }
  lv_modal_modes_free(&d), lv_modal_modes_free(&f);
}

/* All modes below a frequency limit: the same list as by count. */
static void test_fmax_mode(void **state) {
  (void)state;
  lv_network net = lab_network(2.0);
  lv_modal_options o = lv_modal_options_default();
  o.count = 0;
  o.fmax_hz = 750.0;
  o.shapes = false;
  lv_modes m;
  lv_error e;
  assert_int_equal(lv_modal_solve(&net, &o, &m, &e), LV_OK);
  lv_modes c = test_solve_modes(&net, LV_MODAL_DPM, 0, m.n_modes + 1, false);
  for (size_t i = 0; i < m.n_modes; i++) assert_close(m.frequency_hz[i], c.frequency_hz[i], 1e-14, 1e-300);
  assert_true(m.frequency_hz[m.n_modes - 1] <= 750.0);
  assert_true(c.frequency_hz[m.n_modes] > 750.0);
  /* FE with a fine mesh finds the same number below the limit */
  o.model = LV_MODAL_FE;
  o.elements = 400;
  lv_modes f;
  assert_int_equal(lv_modal_solve(&net, &o, &f, &e), LV_OK);
  assert_int_equal(f.n_modes, m.n_modes);
  lv_modal_modes_free(&m), lv_modal_modes_free(&c), lv_modal_modes_free(&f);
}

static void test_bad_options(void **state) {
  (void)state;
  lv_network net = lab_network(2.0);
  lv_modal_options o = lv_modal_options_default();
  lv_modes m;
  lv_error e;
  o.count = 0;
  o.fmax_hz = 0.0;
  assert_int_equal(lv_modal_solve(&net, &o, &m, &e), LV_ERR_INPUT);
  o = lv_modal_options_default();
  o.model = LV_MODAL_FE;
  o.elements = 0;
  assert_int_equal(lv_modal_solve(&net, &o, &m, &e), LV_ERR_INPUT);
  net.spans[0].length = -1.0;
  o = lv_modal_options_default();
  assert_int_equal(lv_modal_solve(&net, &o, &m, &e), LV_ERR_INPUT);
}

/* no_modal_mass skips only the modal-mass scan: frequencies, coordinate
 * shapes and span coefficients are bit-identical to the default solve. */
static void test_no_modal_mass_changes_nothing_else(void **state) {
  (void)state;
  lv_network net = lab_network(2.0);
  lv_modal_options o = lv_modal_options_default();
  lv_modes a, b;
  lv_error e = {0};
  assert_int_equal(lv_modal_solve(&net, &o, &a, &e), LV_OK);
  o.no_modal_mass = true;
  assert_int_equal(lv_modal_solve(&net, &o, &b, &e), LV_OK);
  assert_int_equal(a.n_modes, b.n_modes);
  for (size_t m = 0; m < a.n_modes; m++) {
    assert_true(a.frequency_hz[m] == b.frequency_hz[m]);
    for (size_t k = 0; k < a.n_coords; k++)
      assert_true(a.coord_shape[m * a.n_coords + k] == b.coord_shape[m * b.n_coords + k]);
    for (size_t k = 0; k < 2 * net.n_spans; k++)
      assert_true(a.dpm_coef[m * 2 * net.n_spans + k] == b.dpm_coef[m * 2 * net.n_spans + k]);
    assert_true(b.modal_mass[m] == 0.0);
    if (a.frequency_hz[m] > 0.0) assert_true(a.modal_mass[m] > 0.0);
  }
  lv_modal_modes_free(&a);
  lv_modal_modes_free(&b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_no_modal_mass_changes_nothing_else),
      cmocka_unit_test(test_dpm_matches_thesis_characteristic),
      cmocka_unit_test(test_lab_second_frequency),
      cmocka_unit_test(test_count_matches_roots),
      cmocka_unit_test(test_fe_converges_at_second_order),
      cmocka_unit_test(test_fe_richardson_agrees_with_dpm),
      cmocka_unit_test(test_thesis_lpm_first_three),
      cmocka_unit_test(test_lpm_matches_thesis_matrices),
      cmocka_unit_test(test_heavy_sheave_limit),
      cmocka_unit_test(test_light_rope_limit),
      cmocka_unit_test(test_mirror_symmetry),
      cmocka_unit_test(test_close_pair_found),
      cmocka_unit_test(test_orthogonality),
      cmocka_unit_test(test_sheave_at_node),
      cmocka_unit_test(test_discrete_shapes_match_dpm),
      cmocka_unit_test(test_fmax_mode),
      cmocka_unit_test(test_bad_options),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
