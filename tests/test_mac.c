/* MAC pairing of mode shapes (src/modal/mac.c): the MAC against its closed form, pairing that
 * follows the shapes when two models order their modes differently, and the rim radius of a
 * rotation coordinate read from the network. */
#include <math.h>
#include <stdlib.h>

#include "liftvib/modal.h"
#include "liftvib/model.h"
#include "liftvib/network.h"
#include "test_support.h"

static const double PI = 3.14159265358979323846;

/* MAC of (1, 0) and (cos t, sin t) is cos^2 t; scale and sign do not matter. */
static void test_mac_closed_form(void **state) {
  (void)state;
  double a[2] = {1, 0};
  for (double t = 0; t < PI; t += 0.3) {
    double b[2] = {-3 * cos(t), -3 * sin(t)};
    assert_close(lv_modal_mac(a, b, 2), cos(t) * cos(t), 1e-14, 1e-14);
  }
  double z[2] = {0, 0};
  assert_close(lv_modal_mac(a, z, 2), 0.0, 0.0, 0.0);
}

/* Model b holds model a's sine shapes in another order, scaled and with flipped signs, plus a
 * small perturbation: each a mode is paired with its own shape, MAC close to 1. */
static void test_mac_pair_swapped(void **state) {
  (void)state;
  enum { LEN = 21, NA = 3, NB = 4 };
  double a[NA * LEN], b[NB * LEN];
  /* a: sin(k pi x), k = 1, 2, 3; b: order 3, 1, (a shape of neither), 2 */
  static const int kb[NB] = {3, 1, 0, 2};
  for (int i = 0; i < LEN; i++) {
    double x = (double)i / (LEN - 1);
    for (int k = 0; k < NA; k++) a[k * LEN + i] = sin((k + 1) * PI * x);
    for (int j = 0; j < NB; j++)
      b[j * LEN + i] = kb[j] ? (j % 2 ? -2.0 : 0.5) * sin(kb[j] * PI * x) + 0.01 * cos(7 * x)
                             : x * x; /* not a sine mode */
  }
  size_t pair[NA];
  double mac[NA];
  lv_modal_mac_pair(a, NA, b, NB, LEN, pair, mac);
  assert_int_equal(pair[0], 1); /* sin(pi x) is b's second */
  assert_int_equal(pair[1], 3);
  assert_int_equal(pair[2], 0);
  for (int k = 0; k < NA; k++) {
    assert_true(mac[k] > 0.99);
    assert_close(mac[k], lv_modal_mac(a + k * LEN, b + pair[k] * LEN, LEN), 1e-15, 1e-15);
  }
  /* by index the first pair would be sin(pi x) against sin(3 pi x): orthogonal */
  assert_true(lv_modal_mac(a, b, LEN) < 0.01);
  /* fewer b than a: the unmatched a mode says so */
  lv_modal_mac_pair(a, NA, b, 1, LEN, pair, mac);
  assert_int_equal(pair[2], 0);
  assert_int_equal(pair[0], (size_t)-1);
}

/* The lab rig's sheave: the rope leaves it at its radius. */
static void test_rim_radius(void **state) {
  (void)state;
  lv_installation inst;
  lv_installation_default(&inst);
  lv_position pos;
  lv_error err;
  assert_int_equal(lv_position_from_car_rope(&inst, 3.0, &pos, &err), LV_OK);
  lv_network net;
  assert_int_equal(lv_network_build(&inst, &pos, &net, &err), LV_OK);
  int rot = 0;
  for (size_t k = 0; k < net.n_coords; k++) {
    if (net.coords[k].kind == LV_COORD_ROTATION) {
      assert_close(lv_modal_rim_radius(&net, k), inst.sheave.radius, 1e-15, 1e-15);
      rot++;
    } else {
      assert_close(lv_modal_rim_radius(&net, k), 1.0, 0.0, 0.0);
    }
  }
  assert_int_equal(rot, 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mac_closed_form),
      cmocka_unit_test(test_mac_pair_swapped),
      cmocka_unit_test(test_rim_radius),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
