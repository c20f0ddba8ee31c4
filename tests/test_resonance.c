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
    lv_modes_free(&m);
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
    lv_modes_free(&m);
  }
  assert_true(found);
  lv_resonance_map_free(&map);
  in.has_motor = false;
  assert_int_equal(lv_resonance_map_compute(&in, 400, 0.0, 0.1, &map, &e), LV_ERR_INPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_frequencies_along_travel),
      cmocka_unit_test(test_modes_leaving_the_band_are_nan),
      cmocka_unit_test(test_resonance_map_lab),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
