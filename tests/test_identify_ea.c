/* Rope EA from suspended-mass tests: the rope-mass characteristic equation against an
 * independent finite-element discretisation, the exact inversion f -> EA, and the fits on
 * synthetic tables with known EA(T) and termination stiffness; the thesis's Table 6.2. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/identify.h"
#include "test_support.h"

/* Lowest natural frequency of a consistent-mass FE rod of ne elements, node 0 fixed (k_t
 * infinite) or on a spring k_t to ground, point mass m on the last node. Converges as h^2. */
static double fe_frequency(double ea, double mu, double l, double m, double kt, int ne) {
  int nn = ne + 1, off = isfinite(kt) ? 0 : 1, nd = nn - off;
  double *K = calloc((size_t)nd * nd, sizeof *K), *M = calloc((size_t)nd * nd, sizeof *M);
  double *w = malloc((size_t)nd * sizeof *w), h = l / ne;
  for (int e = 0; e < ne; e++) {
    int idx[2] = {e - off, e + 1 - off};
    double ke[2][2] = {{ea / h, -ea / h}, {-ea / h, ea / h}};
    double me[2][2] = {{mu * h / 3, mu * h / 6}, {mu * h / 6, mu * h / 3}};
    for (int a = 0; a < 2; a++)
      for (int b = 0; b < 2; b++)
        if (idx[a] >= 0 && idx[b] >= 0) {
          K[idx[a] * nd + idx[b]] += ke[a][b];
          M[idx[a] * nd + idx[b]] += me[a][b];
        }
  }
  if (isfinite(kt)) K[0] += kt;
  M[(nd - 1) * nd + nd - 1] += m;
  lapack_int info = LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'N', 'U', nd, K, nd, M, nd, w);
  assert_int_equal(info, 0);
  double f = sqrt(w[0]) / (2 * M_PI);
  free(K);
  free(M);
  free(w);
  return f;
}

static void test_beta(void **state) {
  (void)state;
  double b;
  /* x tan x = 1 has the classical first root 0.8603335890193798 (Abramowitz & Stegun 4.3.2 table) */
  assert_int_equal(lv_identify_rod_beta(1.0, &b, NULL), LV_OK);
  assert_close(b, 0.8603335890193798, 1e-15, 0);
  /* residual of the defining equation over 12 decades; near pi/2 (large q) b tan b amplifies
   * a rounding error of b by the condition number ~ q, hence the tolerance 1e-14 max(1, q) */
  for (double q = 1e-8; q < 1e4; q *= 3.7) {
    assert_int_equal(lv_identify_rod_beta(q, &b, NULL), LV_OK);
    assert_true(b > 0 && b < M_PI / 2);
    assert_close(b * tan(b), q, 1e-14 * fmax(1.0, q), 0);
  }
  lv_error e;
  assert_int_equal(lv_identify_rod_beta(0.0, &b, &e), LV_ERR_INPUT);
  assert_int_equal(lv_identify_rod_beta(-1.0, &b, &e), LV_ERR_INPUT);
}

static void test_frequency_vs_fe(void **state) {
  (void)state;
  /* laboratory rope with light and heavy masses, rigid and compliant terminations; 400 linear
   * elements: FE error ~ (gamma h)^2 / 12 < 1e-8 relative for these cases, so 1e-7 checks the
   * closed form (and its compliance term) well beyond the modelling accuracy. */
  const double cases[][4] = {{1e6, 0.095, 6.0, 33.0}, {1e6, 0.095, 2.0, 201.0},
                             {5e5, 0.5, 30.0, 10.0}, {2e7, 1.2, 100.0, 2000.0}};
  const double kts[] = {INFINITY, 1.6e6, 2e5};
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
    for (size_t k = 0; k < 3; k++) {
      double f, fe;
      assert_int_equal(lv_identify_rod_frequency(cases[c][0], cases[c][1], cases[c][2],
                                                 cases[c][3], kts[k], &f, NULL),
                       LV_OK);
      fe = fe_frequency(cases[c][0], cases[c][1], cases[c][2], cases[c][3], kts[k], 400);
      assert_close(f, fe, 1e-7, 0);
    }
  /* heavy-mass limit: spring EA / l in series with k_t and mass m + mu l / 3 (Rayleigh),
   * relative error O(q) = mu l / m = 1e-5 here */
  double f, ea = 1e6, mu = 0.095, l = 2.0, m = 19000.0, kt = 1e6;
  assert_int_equal(lv_identify_rod_frequency(ea, mu, l, m, kt, &f, NULL), LV_OK);
  double keff = 1.0 / (l / ea + 1.0 / kt);
  assert_close(f, sqrt(keff / (m + mu * l / 3)) / (2 * M_PI), 1e-5, 0);
}

static void test_ea_inverse(void **state) {
  (void)state;
  const double kts[] = {INFINITY, 3e6, 4e5};
  for (size_t k = 0; k < 3; k++)
    for (double m = 10; m < 3000; m *= 2.3)
      for (double l = 1; l < 200; l *= 3.1) {
        double f, ea;
        assert_int_equal(lv_identify_rod_frequency(1.3e6, 0.2, l, m, kts[k], &f, NULL), LV_OK);
        assert_int_equal(lv_identify_rod_ea(f, 0.2, l, m, kts[k], &ea, NULL), LV_OK);
        /* rigid: closed form; compliant: Brent to 1e-13 in ln EA */
        assert_close(ea, 1.3e6, 1e-10, 0);
      }
  /* a termination softer than the measured frequency allows: no EA exists */
  lv_error e;
  double ea;
  double fmax = sqrt(1e4 / 33.0) / (2 * M_PI); /* mass on the termination alone */
  assert_int_equal(lv_identify_rod_ea(1.5 * fmax, 0.095, 2.0, 33.0, 1e4, &ea, &e), LV_ERR_NUMERIC);
  assert_non_null(strstr(e.message, "too soft"));
}

/* deterministic uniform noise in [-1, 1] */
static double noise(unsigned *s) {
  *s = *s * 1103515245u + 12345u;
  return ((*s >> 8) & 0xffff) / 32767.5 - 1.0;
}

static void synth(lv_identify_ea_row *r, double a, double b, double kt, double mu, double g,
                  double rel_noise) {
  const double masses[] = {33, 57, 105, 153, 201}, lengths[] = {6, 4, 2};
  unsigned s = 7;
  for (int i = 0; i < 5; i++)
    for (int j = 0; j < 3; j++) {
      lv_identify_ea_row *q = &r[i * 3 + j];
      q->mass = masses[i];
      q->length = lengths[j];
      double T = (q->mass + 0.5 * mu * q->length) * g;
      assert_int_equal(lv_identify_rod_frequency(a + b * T, mu, q->length, q->mass, kt,
                                                 &q->frequency, NULL), LV_OK);
      q->frequency *= 1.0 + rel_noise * noise(&s);
      q->damping_ratio = NAN;
    }
}

static void test_fits_exact(void **state) {
  (void)state;
  lv_identify_ea_row r[15];
  lv_identify_ea_result res;
  /* rigid termination, EA linear in tension: per-row EA exact, linear fit exact */
  synth(r, 6e5, 300.0, INFINITY, 0.095, 9.81, 0.0);
  assert_int_equal(lv_identify_ea(r, 15, 0.095, 9.81, 0, &res, NULL), LV_OK);
  for (size_t i = 0; i < 15; i++)
    assert_close(res.axial_stiffness[i], 6e5 + 300.0 * res.tension[i], 1e-12, 0);
  assert_close(res.linear.a, 6e5, 1e-9, 0);
  assert_close(res.linear.b, 300.0, 1e-9, 0);
  assert_true(res.rigid_rms_rel < 1e-12);
  lv_identify_ea_result_free(&res);

  /* compliant termination: both termination fits recover the truth (noise-free data; the
   * optimiser stops at 1e-12 relative steps, 1e-6 leaves room for the finite-difference
   * Jacobian near the optimum) */
  synth(r, 1.0e6, 0.0, 1.5e6, 0.095, 9.81, 0.0);
  assert_int_equal(lv_identify_ea(r, 15, 0.095, 9.81, 1, &res, NULL), LV_OK);
  assert_int_equal(res.has_termination, 1);
  assert_close(res.term_ea, 1.0e6, 1e-6, 0);
  assert_close(res.term_k, 1.5e6, 1e-6, 0);
  assert_true(res.term_rms_rel < 1e-9);
  /* the rigid per-row EA shows the length dependence a compliance causes: shorter, softer */
  assert_true(res.axial_stiffness[2] < res.axial_stiffness[1]);
  assert_true(res.axial_stiffness[1] < res.axial_stiffness[0]);
  for (size_t i = 0; i < 15; i++) assert_close(res.ea_corrected[i], 1.0e6, 1e-5, 0);
  lv_identify_ea_result_free(&res);

  synth(r, 6e5, 400.0, 2e6, 0.095, 9.81, 0.0);
  assert_int_equal(lv_identify_ea(r, 15, 0.095, 9.81, 1, &res, NULL), LV_OK);
  assert_close(res.term_lin_a, 6e5, 1e-6, 0);
  assert_close(res.term_lin_b, 400.0, 1e-5, 0);
  assert_close(res.term_lin_k, 2e6, 1e-5, 0);
  lv_identify_ea_result_free(&res);
}

static void test_fits_noise(void **state) {
  (void)state;
  lv_identify_ea_row r[15];
  lv_identify_ea_result res;
  /* 0.5 % frequency noise (about the resolution of a 1-2 s Burg window): the truth must lie
   * within 4 standard errors of the estimates (a 4-sigma band is missed with probability
   * < 1e-4 for Gaussian errors; the noise here is uniform and deterministic) */
  synth(r, 6e5, 400.0, 2e6, 0.095, 9.81, 0.005);
  assert_int_equal(lv_identify_ea(r, 15, 0.095, 9.81, 1, &res, NULL), LV_OK);
  assert_true(fabs(res.term_lin_a - 6e5) < 4 * res.term_lin_a_se);
  assert_true(fabs(res.term_lin_b - 400.0) < 4 * res.term_lin_b_se);
  assert_true(fabs(res.term_lin_k - 2e6) < 4 * res.term_lin_k_se);
  assert_true(res.term_lin_rms_rel < 0.005);
  lv_identify_ea_result_free(&res);
}

static void test_thesis_table(void **state) {
  (void)state;
  lv_identify_ea_row *r;
  size_t n;
  lv_error e;
  assert_int_equal(lv_identify_ea_read(test_source_path("examples/suspended-mass-tests.csv"), &r,
                                       &n, &e), LV_OK);
  assert_int_equal(n, 15);
  assert_close(r[0].damping_ratio, 0.041, 1e-12, 0);
  lv_identify_ea_result res;
  assert_int_equal(lv_identify_ea(r, n, 0.095, 9.81, 1, &res, &e), LV_OK);
  /* Row 1 by hand: q = 0.095 * 6 / 33, beta = 0.13106, EA = mu (2 pi 6 9.6 / beta)^2 */
  double b;
  lv_identify_rod_beta(0.095 * 6 / 33, &b, NULL);
  assert_close(res.axial_stiffness[0], 0.095 * pow(2 * M_PI * 6 * 9.6 / b, 2), 1e-14, 0);
  /* The thesis assumes the average EA = 1e6 N from these tests; its frequencies have 2-3
   * digits and the average is its rounding: 15 % */
  assert_close(res.ea_mean, 1e6, 0.15, 0);
  /* "as the tension of the rope increases the value of EA increases as well. The slope of the
   * curve decreases as the value of the mass increases": positive slope, exponent below 1 */
  assert_true(res.linear.b > 0);
  assert_true(res.power.b > 0 && res.power.b < 1);
  /* the termination compliance explains part of the length dependence: a better fit */
  assert_true(res.term_lin_rms_rel < res.rigid_rms_rel);
  lv_identify_ea_result_free(&res);
  free(r);
}

static void test_errors(void **state) {
  (void)state;
  lv_identify_ea_row *r;
  size_t n;
  lv_error e;
  const char *p = test_scratch_path("ea_bad.csv");
  FILE *fp = fopen(p, "w");
  fputs("mass,length\n33,6\n", fp);
  fclose(fp);
  assert_int_equal(lv_identify_ea_read(p, &r, &n, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "frequency"));
  fp = fopen(p, "w");
  fputs("mass,length,frequency\n33,6,9\n-1,4,10\n", fp);
  fclose(fp);
  assert_int_equal(lv_identify_ea_read(p, &r, &n, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "row 2"));
  assert_non_null(strstr(e.message, "mass"));
  lv_identify_ea_row one[4] = {{33, 6, 9.6, NAN}, {57, 6, 8.4, NAN}, {105, 6, 6.6, NAN},
                               {153, 6, 5.7, NAN}};
  lv_identify_ea_result res;
  assert_int_equal(lv_identify_ea(one, 4, 0.095, 9.81, 1, &res, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "one length"));
  assert_int_equal(lv_identify_ea(one, 4, 0.0, 9.81, 0, &res, &e), LV_ERR_INPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_beta),         cmocka_unit_test(test_frequency_vs_fe),
      cmocka_unit_test(test_ea_inverse),   cmocka_unit_test(test_fits_exact),
      cmocka_unit_test(test_fits_noise),   cmocka_unit_test(test_thesis_table),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
