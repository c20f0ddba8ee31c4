/* Design studies: the installation YAML writer, the design (grid order,
 * distributions, Latin hypercube strata), editing a case's keys, the messages
 * for bad cases, the flattening of result lines and the closest approach of
 * orders to modes (against the modes solver at every sampled position). */
#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/liftvib.h"
#include "test_support.h"

static lv_status load_study(const char *text, lv_study *s, lv_error *e) {
  return lv_study_load_string(text, strlen(text), "t.yaml", s, e);
}

/* The numeric fields compared by the round trip. */
static size_t numbers(const lv_installation *a, double *v) {
  const double x[] = {a->gravity, a->rope.linear_density, a->rope.axial_stiffness,
                      a->rope.length, a->car.mass, a->counterweight.mass, a->car.pulley.radius,
                      a->counterweight.pulley.inertia, a->sheave.radius, a->sheave.inertia,
                      a->sheave.height_above_anchors, a->damping.modal_ratio,
                      a->damping.car_guides, a->damping.sheave, a->motor.resistance,
                      a->motor.torque_constant, a->motor.flux_linkage_rms,
                      a->control.speed_bandwidth, a->control.speed_kp, a->control.sample_rate,
                      a->travel.from_car_rope, a->travel.speed, a->travel.jerk,
                      a->travel.dwell};
  memcpy(v, x, sizeof x);
  return sizeof x / sizeof x[0];
}

/* Written and read back, each example is the same installation, bit for bit. */
static void test_yaml_round_trip(void **state) {
  (void)state;
  const char *files[] = {"examples/lab-1to1.yaml", "examples/lab-2to1.yaml",
                         "examples/passenger-1to1.yaml", "examples/mrl-2to1.yaml", NULL};
  lv_installation *a = malloc(sizeof *a), *b = malloc(sizeof *b);
  for (int i = -1; i < 0 || files[i]; i++) {
    lv_error e;
    if (i < 0) lv_installation_default(a);
    else assert_int_equal(lv_installation_load(test_source_path(files[i]), a, &e), LV_OK);
    char *text;
    size_t len;
    assert_int_equal(lv_installation_write_yaml(a, &text, &len, &e), LV_OK);
    assert_int_equal(lv_installation_load_string(text, len, "w", b, &e), LV_OK);
    free(text);
    assert_string_equal(a->name, b->name);
    assert_int_equal(a->roping, b->roping);
    double va[32], vb[32];
    size_t nf = numbers(a, va);
    assert_int_equal(numbers(b, vb), nf);
    for (size_t k = 0; k < nf; k++) assert_true(va[k] == vb[k]);
    assert_int_equal(a->motor.pole_pairs, b->motor.pole_pairs);
    assert_int_equal(a->damping.modal_modes, b->damping.modal_modes);
    assert_int_equal(a->n_ripple, b->n_ripple);
    for (size_t k = 0; k < a->n_ripple; k++) {
      assert_true(a->ripple[k].order == b->ripple[k].order);
      assert_true(a->ripple[k].amplitude == b->ripple[k].amplitude);
      assert_true(a->ripple[k].per_ampere == b->ripple[k].per_ampere);
      assert_true(a->ripple[k].phase == b->ripple[k].phase);
      assert_int_equal(a->ripple[k].reference, b->ripple[k].reference);
    }
  }
  free(a), free(b);
}

/* A grid: the first variable slowest, ranges with exact ends; each case is
 * the default with exactly the varied keys changed (one added, one in a list). */
static void test_grid_cases(void **state) {
  (void)state;
  lv_study s;
  lv_error e;
  assert_int_equal(load_study("vary:\n"
                              "  car.mass: [50, 60]\n"
                              "  travel.speed: {from: 0.1, to: 0.7, steps: 7}\n"
                              "  damping.modal_modes: [3]\n"
                              "  ripple.2.amplitude: [1.5]\n"
                              "compute: [resonance]\n",
                              &s, &e),
                   LV_OK);
  assert_int_equal(s.n_cases, 14);
  assert_true(s.values[0 * 4 + 0] == 50 && s.values[7 * 4 + 0] == 60);
  assert_true(s.values[0 * 4 + 1] == 0.1 && s.values[6 * 4 + 1] == 0.7); /* ends exact */
  assert_close(s.values[3 * 4 + 1], 0.4, 1e-15, 0.0);
  lv_installation d, c;
  lv_installation_default(&d);
  assert_int_equal(lv_study_case_installation(&s, 13, &c, &e), LV_OK);
  assert_true(c.car.mass == 60 && c.travel.speed == 0.7);
  assert_int_equal(c.damping.modal_modes, 3);
  assert_true(c.ripple[2].amplitude == 1.5);
  /* the rest is the default's */
  c.car.mass = d.car.mass;
  c.travel.speed = d.travel.speed;
  c.damping.modal_modes = d.damping.modal_modes;
  c.ripple[2].amplitude = d.ripple[2].amplitude;
  assert_true(c.rope.axial_stiffness == d.rope.axial_stiffness);
  assert_true(c.ripple[1].amplitude == d.ripple[1].amplitude);
  assert_true(c.travel.from_car_rope == d.travel.from_car_rope);
  assert_true(c.motor.torque_constant == d.motor.torque_constant);
  lv_study_free(&s);
}

/* Bad cases name the study file, the variable's line, the case, its values and the range. */
static void test_bad_case_messages(void **state) {
  (void)state;
  lv_study s;
  lv_error e;
  assert_int_equal(load_study("compute: [modes]\nmodes: {car_rope: [2]}\n"
                              "vary:\n  car.mass: [70, 0]\n",
                              &s, &e),
                   LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "t.yaml:4: vary.car.mass: case 1 (car.mass = 0): car.mass:"));
  assert_non_null(strstr(e.message, "> 0"));
  assert_int_equal(load_study("compute: [modes]\nmodes: {car_rope: [2]}\n"
                              "vary:\n  ripple.9.amplitude: [1]\n",
                              &s, &e),
                   LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "not an item of the list (0 to 4)"));
  assert_int_equal(load_study("compute: [modes]\nmodes: {car_rope: [2]}\n"
                              "vary:\n  car: [1]\n",
                              &s, &e),
                   LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "case 0 (car = 1)"));
  assert_int_equal(load_study("compute: [modes]\nmodes: {car_rope: [2]}\n"
                              "vary:\n  car.mass: {normal: {mean: 70, sd: 50}}\n"
                              "design: random\nsamples: 200\n",
                              &s, &e),
                   LV_ERR_INPUT); /* some draws are negative */
  assert_non_null(strstr(e.message, "vary.car.mass: case"));
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Random draws: sample mean and sd of normal and lognormal variables within
 * 5 standard errors of the asked ones; Latin hypercube: exactly one sample in
 * each of the n equally probable strata. */
static void test_distributions(void **state) {
  (void)state;
  lv_study s;
  lv_error e;
  const size_t n = 4000;
  char text[600];
  snprintf(text, sizeof text,
           "vary:\n  car.mass: {normal: {mean: 70, sd: 5}}\n"
           "  rope.axial_stiffness: {lognormal: {mean: 1.0e6, sd: 2.0e5}}\n"
           "  counterweight.mass: {uniform: {low: 30, high: 40}}\n"
           "design: %s\nsamples: %zu\nseed: 3\ncompute: [modes]\nmodes: {car_rope: [2]}\n",
           "random", n);
  assert_int_equal(load_study(text, &s, &e), LV_OK);
  const double mean[3] = {70, 1e6, 35}, sd[3] = {5, 2e5, 10 / sqrt(12.0)};
  /* kurtosis: the standard error of a sample sd is sd sqrt((kappa - 1) / (4 n)) */
  double s2 = log1p(0.04);
  const double kappa[3] = {3.0, exp(4 * s2) + 2 * exp(3 * s2) + 3 * exp(2 * s2) - 3, 1.8};
  for (size_t v = 0; v < 3; v++) {
    double m = 0, q = 0;
    for (size_t c = 0; c < n; c++) m += s.values[c * 3 + v] / (double)n;
    for (size_t c = 0; c < n; c++) q += pow(s.values[c * 3 + v] - m, 2) / (double)(n - 1);
    assert_true(fabs(m - mean[v]) < 5 * sd[v] / sqrt((double)n));
    assert_true(fabs(sqrt(q) - sd[v]) < 5 * sd[v] * sqrt((kappa[v] - 1) / (4.0 * (double)n)));
  }
  lv_study_free(&s);
  snprintf(text, sizeof text,
           "vary:\n  car.mass: {normal: {mean: 70, sd: 5}}\n"
           "  rope.axial_stiffness: {lognormal: {mean: 1.0e6, sd: 2.0e5}}\n"
           "design: lhs\nsamples: 50\nseed: 9\ncompute: [modes]\nmodes: {car_rope: [2]}\n");
  assert_int_equal(load_study(text, &s, &e), LV_OK);
  double sigma = sqrt(log1p(0.04)), mu = log(1e6) - 0.5 * sigma * sigma;
  for (size_t v = 0; v < 2; v++) {
    double u[50];
    for (size_t c = 0; c < 50; c++) {
      double x = s.values[c * 2 + v];
      u[c] = v == 0 ? gsl_cdf_gaussian_P(x - 70, 5) : gsl_cdf_lognormal_P(x, mu, sigma);
    }
    qsort(u, 50, sizeof u[0], cmp);
    for (size_t i = 0; i < 50; i++) assert_true(u[i] >= i / 50.0 - 1e-12 && u[i] < (i + 1) / 50.0 + 1e-12);
  }
  lv_study_free(&s);
}

/* Lists and distributions together: every grid point gets the same draws, in the same
 * order, the draws varying fastest. */
static void test_grid_times_draws(void **state) {
  (void)state;
  lv_study s;
  lv_error e;
  assert_int_equal(load_study("vary:\n  car.mass: [50, 60, 70]\n"
                              "  rope.axial_stiffness: {lognormal: {mean: 1.0e6, sd: 2.0e5}}\n"
                              "design: lhs\nsamples: 4\ncompute: [modes]\nmodes: {car_rope: [2]}\n",
                              &s, &e),
                   LV_OK);
  assert_int_equal(s.n_cases, 12);
  for (size_t c = 0; c < 12; c++) {
    assert_true(s.values[c * 2] == 50 + 10 * (double)(c / 4));
    assert_true(s.values[c * 2 + 1] == s.values[(c % 4) * 2 + 1]);
  }
  lv_study_free(&s);
  assert_int_equal(load_study("vary:\n  car.mass: [50]\nsamples: 3\ncompute: [modes]\n"
                              "modes: {car_rope: [2]}\n",
                              &s, &e),
                   LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "samples: only with a distribution"));
}

static void test_flatten(void **state) {
  (void)state;
  const char *j = "{\"case\":3,\"a.b\":0.1,\"status\":\"x, \\\"y\\\"\",\"m\":{\"2.1\":{\"f1\":0}},"
                  "\"l\":[1,2],\"n\":null,\"t\":true}";
  lv_study_flat f;
  lv_error e;
  assert_int_equal(lv_study_flatten(j, strlen(j), &f, &e), LV_OK);
  assert_int_equal(f.n, 6);
  const char *keys[] = {"case", "a.b", "status", "m.2.1.f1", "n", "t"};
  const char *vals[] = {"3", "0.1", "x, \"y\"", "0", "", "true"};
  for (size_t i = 0; i < 6; i++) {
    assert_string_equal(f.keys[i], keys[i]);
    assert_string_equal(f.vals[i], vals[i]);
  }
  lv_study_flat_free(&f);
}

/* The closest approach of each order to each mode is the smallest separation
 * over the sampled instants, with the natural frequency the modes solver gives
 * at that instant's rope length; a pair the map lists as crossing is a
 * crossing here too, at the map's first crossing of that pair. */
static void test_closest_approach(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  lv_resonance_map map;
  lv_error e;
  const size_t nm = 2, points = 60;
  assert_int_equal(lv_resonance_map_compute(&in, points, 0.0, 0.1, &map, &e), LV_OK);
  lv_resonance_closest *c = calloc(in.n_ripple * nm, sizeof *c);
  lv_resonance_closest *cc = calloc(in.n_ripple * nm, sizeof *cc);
  assert_int_equal(lv_resonance_closest_compute(&in, &map, nm, false, c, &e), LV_OK);
  assert_int_equal(lv_resonance_closest_compute(&in, &map, nm, true, cc, &e), LV_OK);
  const lv_travel_frequencies *F = &map.freq;
  /* natural frequencies from the modes solver at every sample */
  double *fn = malloc(points * nm * sizeof *fn);
  for (size_t i = 0; i < points; i++) {
    lv_position p;
    lv_network net;
    lv_modes m;
    lv_modal_options o = lv_modal_options_default();
    o.count = nm + 1;
    o.shapes = false;
    assert_int_equal(lv_position_from_car_rope(&in, F->car_rope[i], &p, &e), LV_OK);
    assert_int_equal(lv_network_build(&in, &p, &net, &e), LV_OK);
    assert_int_equal(lv_modal_solve(&net, &o, &m, &e), LV_OK);
    for (size_t k = 0; k < nm; k++) fn[i * nm + k] = m.frequency_hz[k + 1];
    lv_modal_modes_free(&m);
  }
  size_t crossings = 0;
  for (size_t k = 0; k < in.n_ripple; k++)
    for (size_t m = 0; m < nm; m++) {
      const lv_resonance_closest *q = &c[k * nm + m];
      assert_true(q->found);
      assert_int_equal(q->mode, m + 2);
      assert_true(q->order == in.ripple[k].order);
      const lv_resonance *first = NULL;
      for (size_t r = 0; r < map.n_resonances && !first; r++)
        if (map.resonances[r].order_index == k && map.resonances[r].mode == m + 2 &&
            map.resonances[r].crossing)
          first = &map.resonances[r];
      assert_int_equal(q->crossing, first != NULL);
      if (first) {
        crossings++;
        assert_true(q->separation == 0.0 && q->time == first->time);
        continue;
      }
      double best = INFINITY;
      for (size_t i = 0; i < points; i++) {
        double s = fabs(F->excitation_hz[i * F->n_orders + k] - fn[i * nm + m]) / fn[i * nm + m];
        if (s < best) best = s;
      }
      assert_close(q->separation, best, 1e-9, 1e-12);
      assert_close(q->natural_hz, fn[(size_t)llround((q->time - F->t[0]) / (F->t[1] - F->t[0])) * nm + m],
                   1e-12, 0.0);
    }
  assert_true(crossings > 0); /* the lab rig's orders cross its modes while accelerating */
  /* at constant speed: the smallest separation over the samples at the reached speed (the
   * excitation is constant there; a crossing only where a sign change lies inside) */
  size_t cruise = 0;
  for (size_t i = 0; i < points; i++) cruise += fabs(F->car_speed[i]) == in.travel.speed;
  assert_true(cruise > points / 2);
  for (size_t k = 0; k < in.n_ripple; k++)
    for (size_t m = 0; m < nm; m++) {
      const lv_resonance_closest *q = &cc[k * nm + m];
      double best = INFINITY, d0 = NAN;
      bool cross = false;
      for (size_t i = 0; i < points; i++) {
        if (fabs(F->car_speed[i]) != in.travel.speed) continue;
        double d = F->excitation_hz[i * F->n_orders + k] - fn[i * nm + m];
        if (d * d0 <= 0.0) cross = true;
        d0 = d;
        if (fabs(d) / fn[i * nm + m] < best) best = fabs(d) / fn[i * nm + m];
      }
      assert_int_equal(q->crossing, cross);
      if (!cross) assert_close(q->separation, best, 1e-9, 1e-12);
      assert_true(q->separation >= c[k * nm + m].separation); /* a subset of the travel */
    }
  free(cc);
  free(fn);
  free(c);
  lv_resonance_map_free(&map);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_yaml_round_trip),   cmocka_unit_test(test_grid_cases),
      cmocka_unit_test(test_bad_case_messages), cmocka_unit_test(test_distributions),
      cmocka_unit_test(test_flatten),           cmocka_unit_test(test_closest_approach),
      cmocka_unit_test(test_grid_times_draws),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
