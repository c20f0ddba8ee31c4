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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_frequencies_along_travel),
      cmocka_unit_test(test_modes_leaving_the_band_are_nan),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
