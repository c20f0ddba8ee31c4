/* Rigid-body modes: counted from the kinematics, the same with and without
 * shapes, and a Wittrick-Williams count that is exact right above 0 Hz for
 * long ropes and heavy cars (1:1 and 2:1), for networks with no rigid-body
 * mode and with two. */
#include <math.h>
#include <string.h>

#include "liftvib/liftvib.h"
#include "test_support.h"

/* A 500 m rise 1:1 lift and a 300 m hoist 2:1 one with heavy cars: the static
 * stiffness of the shortest span near the ends of travel (EA / 0.05 m ~ 2e9
 * N/m) is ~1e7 times that of the longest, the case where the rounding of K(0)
 * is largest against the rigid-body inertia. */
static const char *TALL_1TO1 = "roping: \"1:1\"\n"
                               "rope: {linear_density: 8.0, axial_stiffness: 1.2e8, length: 520}\n"
                               "car: {mass: 9000}\n"
                               "counterweight: {mass: 11000}\n"
                               "sheave: {radius: 0.5, inertia: 400}\n";
static const char *TALL_2TO1 = "roping: \"2:1\"\n"
                               "rope: {linear_density: 4.0, axial_stiffness: 8.0e7, length: 601}\n"
                               "car: {mass: 12000, pulley: {radius: 0.4, inertia: 20}}\n"
                               "counterweight: {mass: 14000, pulley: {radius: 0.4, inertia: 20}}\n"
                               "sheave: {radius: 0.35, inertia: 150, height_above_anchors: 0.5}\n";

static size_t count_below(const lv_network *net, double omega) {
  size_t c = 0;
  lv_error e;
  assert_int_equal(lv_modal_dpm_count_below(net, omega, &c, &e), LV_OK);
  return c;
}

/* At each position: one rigid-body mode, at exactly 0 Hz, whether shapes are
 * computed or not, with identical frequencies; J(omega) = 1 from 1e-15 of the
 * first elastic frequency up to it and 2 right above it; and FE with 20
 * elements per span bounds that frequency from above within 1 % (Rayleigh-Ritz;
 * its h^2 error is ~1e-5 for the tall lifts, at most ~1e-3 for the examples):
 * the first elastic mode is not the rigid-body mode under another name. */
static void check_positions(const lv_installation *in, const double *rope, size_t n) {
  lv_error e;
  for (size_t i = 0; i < n; i++) {
    lv_position p;
    lv_network net;
    assert_int_equal(lv_position_from_car_rope(in, rope[i], &p, &e), LV_OK);
    assert_int_equal(lv_network_build(in, &p, &net, &e), LV_OK);
    lv_modes a = test_solve_modes(&net, LV_MODAL_DPM, 0, 3, false);
    lv_modes b = test_solve_modes(&net, LV_MODAL_DPM, 0, 3, true);
    assert_int_equal(a.n_rigid, 1);
    assert_int_equal(b.n_rigid, 1);
    assert_true(a.frequency_hz[0] == 0.0 && b.frequency_hz[0] == 0.0);
    for (size_t j = 0; j < 3; j++) assert_true(a.frequency_hz[j] == b.frequency_hz[j]);
    double w1 = 2.0 * M_PI * a.frequency_hz[1];
    assert_true(w1 > 0.0 && a.frequency_hz[2] > a.frequency_hz[1] * (1.0 + 1e-6));
    for (int k = 1; k <= 15; k++) assert_int_equal(count_below(&net, w1 * pow(10.0, -k)), 1);
    assert_int_equal(count_below(&net, w1 * (1.0 - 1e-9)), 1);
    assert_int_equal(count_below(&net, w1 * (1.0 + 1e-9)), 2);
    lv_modes fe = test_solve_modes(&net, LV_MODAL_FE, 20, 2, false);
    assert_int_equal(fe.n_rigid, 1);
    assert_true(fe.frequency_hz[1] >= a.frequency_hz[1] * (1.0 - 1e-12));
    assert_true(fe.frequency_hz[1] <= a.frequency_hz[1] * 1.01);
    lv_modal_modes_free(&fe);
    lv_modal_modes_free(&a);
    lv_modal_modes_free(&b);
  }
}

static void check_travel(const lv_installation *in) {
  enum { N = 301 };
  double sum = lv_installation_hoist_sum(in), rope[N + 2];
  for (size_t i = 0; i < N; i++) rope[i] = sum * (0.001 + 0.998 * (double)i / (N - 1));
  rope[N] = 0.05;
  rope[N + 1] = sum - 0.05;
  check_positions(in, rope, N + 2);
}

static void load_string(const char *yaml, lv_installation *in) {
  lv_error e;
  assert_int_equal(lv_installation_load_string(yaml, strlen(yaml), "t.yaml", in, &e), LV_OK);
}

static void load_file(const char *rel, lv_installation *in) {
  lv_error e;
  assert_int_equal(lv_installation_load(test_source_path(rel), in, &e), LV_OK);
}

static void test_tall_1to1(void **state) {
  (void)state;
  lv_installation in;
  load_string(TALL_1TO1, &in);
  check_travel(&in);
}

static void test_tall_2to1(void **state) {
  (void)state;
  lv_installation in;
  load_string(TALL_2TO1, &in);
  check_travel(&in);
}

/* The examples, including the two positions of the MRL resonance map where
 * the count at lv_network_omega_tiny used to be 0. */
static void test_examples(void **state) {
  (void)state;
  lv_installation in;
  load_file("examples/mrl-2to1.yaml", &in);
  const double bad[] = {32.49929532, 32.41337073};
  check_positions(&in, bad, 2);
  check_travel(&in);
  load_file("examples/passenger-1to1.yaml", &in);
  check_travel(&in);
}

/* No rigid-body mode: a mass m between two anchored rods (lengths a, b) has
 * EA g (cot(g a) + cot(g b)) = m omega^2 (end forces of each rod). */
static double clamped_mass_char(double w, void *p) {
  const double *q = p; /* ea, mu, m, a, b */
  double g = w * sqrt(q[1] / q[0]);
  return q[0] * g * (cos(g * q[3]) * sin(g * q[4]) + cos(g * q[4]) * sin(g * q[3])) -
         q[2] * w * w * sin(g * q[3]) * sin(g * q[4]);
}

static void test_no_rigid_mode(void **state) {
  (void)state;
  const double q[5] = {1e6, 0.1, 50.0, 3.0, 5.0};
  lv_network net;
  lv_network_init(&net);
  int c = lv_network_add_coord(&net, "mass", LV_COORD_TRANSLATION, q[2]);
  lv_network_add_span(&net, "below", q[3], q[0], q[1], 0.0, lv_span_end_fixed(), lv_span_end_one(c, 1.0));
  lv_network_add_span(&net, "above", q[4], q[0], q[1], q[3], lv_span_end_one(c, 1.0), lv_span_end_fixed());
  lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 4, true);
  assert_int_equal(m.n_rigid, 0);
  /* first root: below that of the static spring on the mass, sqrt(k/m) */
  double ws = sqrt(q[0] * (1 / q[3] + 1 / q[4]) / q[2]);
  assert_close(2 * M_PI * m.frequency_hz[0], test_brent(clamped_mass_char, (void *)q, 0.5 * ws, ws), 1e-12, 0.0);
  assert_int_equal(count_below(&net, 1e-9 * ws), 0);
  lv_modes fe = test_solve_modes(&net, LV_MODAL_FE, 40, 2, false);
  assert_int_equal(fe.n_rigid, 0);
  assert_true(fe.frequency_hz[0] > 0.0);
  lv_modal_modes_free(&fe);
  lv_modal_modes_free(&m);
}

/* Two rigid-body modes: two equal free rods of length l with end masses m,
 * not connected. Each has its rigid mode and the elastic ones of
 * cot(a/2) = k a (u odd about the middle) and tan(a/2) = -k a (even),
 * a = g l, k = m / (mu l); every frequency of the pair is double. */
static double odd_char(double a, void *p) {
  double k = *(const double *)p;
  return cos(a / 2) - k * a * sin(a / 2);
}

static void test_two_rigid_modes(void **state) {
  (void)state;
  const double ea = 2e6, mu = 0.3, l = 4.0, mass = 30.0, k = mass / (mu * l);
  lv_network net;
  lv_network_init(&net);
  for (int r = 0; r < 2; r++) {
    int c0 = lv_network_add_coord(&net, r ? "c" : "a", LV_COORD_TRANSLATION, mass);
    int c1 = lv_network_add_coord(&net, r ? "d" : "b", LV_COORD_TRANSLATION, mass);
    lv_network_add_span(&net, r ? "cd" : "ab", l, ea, mu, 0.0, lv_span_end_one(c0, 1.0), lv_span_end_one(c1, 1.0));
  }
  lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 4, true);
  assert_int_equal(m.n_rigid, 2);
  assert_true(m.frequency_hz[0] == 0.0 && m.frequency_hz[1] == 0.0);
  /* lowest elastic: the odd mode, a in (0, pi) where cot(a/2) falls from +inf to 0 */
  double a1 = test_brent(odd_char, (void *)&k, 1e-6, M_PI - 1e-9);
  double f1 = a1 / l * sqrt(ea / mu) / (2 * M_PI);
  assert_close(m.frequency_hz[2], f1, 1e-10, 0.0);
  assert_close(m.frequency_hz[3], f1, 1e-10, 0.0);
  for (int j = 1; j <= 15; j++) assert_int_equal(count_below(&net, 2 * M_PI * f1 * pow(10.0, -j)), 2);
  assert_int_equal(count_below(&net, 2 * M_PI * f1 * (1 + 1e-9)), 4);
  lv_modes fe = test_solve_modes(&net, LV_MODAL_LPM, 4, 4, false);
  assert_int_equal(fe.n_rigid, 2);
  assert_true(fe.frequency_hz[1] == 0.0 && fe.frequency_hz[2] > 0.0);
  lv_modal_modes_free(&fe);
  lv_modal_modes_free(&m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_tall_1to1),      cmocka_unit_test(test_tall_2to1),
      cmocka_unit_test(test_examples),       cmocka_unit_test(test_no_rigid_mode),
      cmocka_unit_test(test_two_rigid_modes),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
