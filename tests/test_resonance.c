/* Natural and excitation frequencies along a travel. */
#include <math.h>
#include <string.h>

#include "liftvib/liftvib.h"
#include "test_support.h"

static void test_frequencies_along_travel(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  double t[3] = {0.0, 1.0, 2.0}, rope[3] = {6.6, 4.3, 2.1}, v[3] = {0.0, 0.4, -0.4};
  lv_travel_frequencies f;
  lv_error e;
  assert_int_equal(lv_travel_frequencies_compute(&in, t, rope, v, 3, 40.0, &f, &e), LV_OK);
  /* below 40 Hz the lab rig has its two body modes everywhere (thesis Fig 4.7) */
  assert_int_equal(f.n_modes, 2);
  for (size_t i = 0; i < 3; i++) {
    lv_position p;
    lv_network net;
    lv_modes m;
    lv_modal_options o = lv_modal_options_default();
    o.count = 3;
    o.shapes = false;
    lv_position_from_car_rope(&in, rope[i], &p, &e);
    lv_network_build(&in, &p, &net, &e);
    lv_modal_solve(&net, &o, &m, &e);
    assert_close(f.natural_hz[i * 2 + 0], m.frequency_hz[1], 1e-14, 0.0);
    assert_close(f.natural_hz[i * 2 + 1], m.frequency_hz[2], 1e-14, 0.0);
    lv_modal_modes_free(&m);
  }
  /* excitation: shaft f_m = |v| / (2 pi r), electrical p f_m (model-notes section 4:
   * 0.98 Hz and 5.9 Hz at 0.4 m/s on the rig) */
  assert_int_equal(f.n_orders, in.n_ripple);
  for (size_t k = 0; k < f.n_orders; k++) {
    double fm = 0.4 / (2 * M_PI * 0.065);
    double expect = in.ripple[k].order * (in.ripple[k].reference == LV_RIPPLE_ELECTRICAL ? 6 * fm : fm);
    assert_close(f.excitation_hz[1 * f.n_orders + k], expect, 1e-14, 0.0);
    assert_close(f.excitation_hz[2 * f.n_orders + k], expect, 1e-14, 0.0); /* |v| */
    assert_true(f.excitation_hz[k] == 0.0);                                 /* at rest */
  }
  assert_close(0.4 / (2 * M_PI * 0.065), 0.98, 0.01, 0.0);
  lv_travel_frequencies_free(&f);
}

static void test_modes_leaving_the_band_are_nan(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  /* the second elastic mode is ~104 Hz at car rope 8.5 m and ~17 Hz mid-travel */
  double t[2] = {0.0, 1.0}, rope[2] = {8.5, 4.3}, v[2] = {0.0, 0.0};
  lv_travel_frequencies f;
  lv_error e;
  assert_int_equal(lv_travel_frequencies_compute(&in, t, rope, v, 2, 50.0, &f, &e), LV_OK);
  assert_int_equal(f.n_modes, 2);
  assert_true(isnan(f.natural_hz[0 * 2 + 1]));
  assert_true(f.natural_hz[1 * 2 + 1] < 50.0);
  lv_travel_frequencies_free(&f);
  rope[1] = 9.0; /* outside the 8.6 m rope */
  assert_int_equal(lv_travel_frequencies_compute(&in, t, rope, v, 2, 50.0, &f, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "t = 1 s"));
}


/* The thesis (section 5.3.3) finds the 12 Hz radial-force order (2x electrical)
 * close to the second natural frequency of the lab rig during the constant
 * speed stage: the map must show that near approach. Every crossing must be a
 * real one: the natural frequency recomputed at its rope length and the
 * excitation frequency at its speed agree with the reported value to the
 * interpolation error between the 400 samples. */
static void test_resonance_map_lab(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  lv_resonance_map map;
  lv_error e;
  assert_int_equal(lv_resonance_map_compute(&in, 400, 0.0, 0.1, &map, &e), LV_OK);
  int found = 0;
  lv_drive_params par;
  assert_int_equal(lv_drive_params_from_installation(&in, 1.0, &par, &e), LV_OK);
  for (size_t i = 0; i < map.n_resonances; i++) {
    const lv_resonance *r = &map.resonances[i];
    if (i > 0) assert_true(r->time >= map.resonances[i - 1].time);
    if (!r->crossing && r->order == 2.0 && r->reference == LV_RIPPLE_ELECTRICAL && r->mode == 2) {
      assert_true(r->separation < 0.1);
      assert_close(r->car_speed, 0.4, 1e-9, 0.0); /* constant-speed stage */
      found = 1;
    }
    if (!r->crossing) continue;
    lv_position p;
    lv_network net;
    lv_modes m;
    lv_modal_options o = lv_modal_options_default();
    o.count = r->mode;
    o.shapes = false;
    assert_int_equal(lv_position_from_car_rope(&in, r->car_rope, &p, &e), LV_OK);
    lv_network_build(&in, &p, &net, &e);
    lv_modal_solve(&net, &o, &m, &e);
    assert_close(r->natural_hz, m.frequency_hz[r->mode - 1], 2e-3, 0.0);
    assert_close(r->excitation_hz, lv_drive_ripple_frequency(&par, r->order_index, r->car_speed), 1e-12, 0.0);
    lv_modal_modes_free(&m);
  }
  assert_true(found);
  lv_resonance_map_free(&map);
  in.has_motor = false;
  assert_int_equal(lv_resonance_map_compute(&in, 400, 0.0, 0.1, &map, &e), LV_ERR_INPUT);
}

/* The map's natural frequencies against `modes` (DPM with shapes, every mode
 * up to the map's band) at every one of the 400 sampled positions of each
 * example with a travel block. Before the rigid-body mode was counted from the
 * kinematics, 2 of the 400 positions of mrl-2to1 (car rope 32.499 and 32.413 m)
 * returned that mode at 2.3e-7 Hz as the first elastic one, shifting every
 * mode index by one there and creating crossings with 0.03-5 Hz "natural"
 * frequencies near 32.5 m. Independent checks at each position: mode 1 strains
 * no span (kinematics of the shape, not the count), and FE with 20 elements
 * per span bounds the first (up to) three elastic frequencies from above (Rayleigh-Ritz)
 * within its h^2 error (at most ~1e-3 for these ropes and modes), so within
 * 1 %: an index shift is a 100 % error. */
static void check_map_against_modes(const char *file) {
  lv_installation in;
  lv_error e;
  assert_int_equal(lv_installation_load(test_source_path(file), &in, &e), LV_OK);
  lv_resonance_map map;
  assert_int_equal(lv_resonance_map_compute(&in, 400, 0.0, 0.1, &map, &e), LV_OK);
  const lv_travel_frequencies *F = &map.freq;
  assert_int_equal(F->n_times, 400);
  assert_true(F->n_modes >= 2);
  for (size_t i = 0; i < F->n_times; i++) {
    lv_position p;
    lv_network net;
    assert_int_equal(lv_position_from_car_rope(&in, F->car_rope[i], &p, &e), LV_OK);
    assert_int_equal(lv_network_build(&in, &p, &net, &e), LV_OK);
    lv_modal_options o = lv_modal_options_default();
    o.count = 0;
    o.fmax_hz = map.fmax_hz;
    o.shapes = true;
    lv_modes m;
    assert_int_equal(lv_modal_solve(&net, &o, &m, &e), LV_OK);
    assert_int_equal(m.n_rigid, 1); /* the free sheave rotation carrying car and counterweight */
    assert_true(m.frequency_hz[0] == 0.0);
    assert_true(m.n_modes - 1 <= F->n_modes);
    for (size_t j = 0; j < F->n_modes; j++) {
      double fn = F->natural_hz[i * F->n_modes + j];
      if (1 + j < m.n_modes) assert_close(fn, m.frequency_hz[1 + j], 1e-12, 0.0);
      else assert_true(isnan(fn));
    }
    double umax = 0.0, strain = 0.0;
    for (size_t s = 0; s < net.n_spans; s++) {
      double u[2] = {0.0, 0.0};
      for (int end = 0; end < 2; end++)
        for (int t = 0; t < net.spans[s].end[end].n_terms; t++)
          u[end] += net.spans[s].end[end].coef[t] * m.coord_shape[net.spans[s].end[end].coord[t]];
      umax = fmax(umax, fmax(fabs(u[0]), fabs(u[1])));
      strain = fmax(strain, fabs(u[1] - u[0]));
    }
    assert_true(umax > 0.0 && strain <= 1e-9 * umax);
    size_t nfe = m.n_modes < 4 ? m.n_modes : 4;
    lv_modes fe = test_solve_modes(&net, LV_MODAL_FE, 20, nfe, false);
    for (size_t j = 1; j < nfe; j++) {
      assert_true(fe.frequency_hz[j] >= m.frequency_hz[j] * (1.0 - 1e-12));
      assert_true(fe.frequency_hz[j] <= m.frequency_hz[j] * 1.01);
    }
    lv_modal_modes_free(&fe);
    lv_modal_modes_free(&m);
  }
  /* Every listed frequency is a natural frequency of its mode at its position:
   * exactly at a sample for a near approach, to the interpolation error
   * between samples for a crossing. */
  for (size_t r = 0; r < map.n_resonances; r++) {
    const lv_resonance *res = &map.resonances[r];
    lv_position p;
    lv_network net;
    assert_int_equal(lv_position_from_car_rope(&in, res->car_rope, &p, &e), LV_OK);
    assert_int_equal(lv_network_build(&in, &p, &net, &e), LV_OK);
    lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, res->mode, false);
    assert_close(res->natural_hz, m.frequency_hz[res->mode - 1], res->crossing ? 2e-3 : 1e-12, 0.0);
    lv_modal_modes_free(&m);
  }
  lv_resonance_map_free(&map);
}

static void test_map_matches_modes_mrl_2to1(void **state) {
  (void)state;
  check_map_against_modes("examples/mrl-2to1.yaml");
}

static void test_map_matches_modes_passenger_1to1(void **state) {
  (void)state;
  check_map_against_modes("examples/passenger-1to1.yaml");
}

static void test_map_matches_modes_lab_rigs(void **state) {
  (void)state;
  check_map_against_modes("examples/lab-1to1.yaml");
  check_map_against_modes("examples/lab-2to1.yaml");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_frequencies_along_travel),
      cmocka_unit_test(test_modes_leaving_the_band_are_nan),
      cmocka_unit_test(test_resonance_map_lab),
      cmocka_unit_test(test_map_matches_modes_mrl_2to1),
      cmocka_unit_test(test_map_matches_modes_passenger_1to1),
      cmocka_unit_test(test_map_matches_modes_lab_rigs),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
