/* The travel's fast torque ripple and phase-current transform
 * (src/travel/ripple_fast.c: every harmonic from one sin/cos pair of the
 * shaft angle) against the drive's direct formulas (lv_drive_ripple,
 * lv_drive_dq_to_abc: one sin per harmonic). Angles up to 2000 rad (far
 * beyond a travel's ~100 rad of shaft rotation). Bound per harmonic of
 * shaft order k (order times pole pairs when electrical) and amplitude A:
 * the direct formula's argument k theta carries a rounding of ~ |k theta|
 * eps, and the binary powers lose ~ 2 eps of phase per multiplication
 * (under 30 for k < 128, each multiplication also scaling the error of the
 * previous by at most k): A (4 |k theta| + 300) eps. A wrong harmonic or
 * phase would be off by O(A). */
#include <math.h>

#include "liftvib/liftvib.h"
#include "test_support.h"
#include "travel/runner.h"

static void test_ripple_matches_direct(void **state) {
  (void)state;
  lv_installation in;
  lv_installation_default(&in);
  /* the lab ripple set plus a negative order, a phase and an i_q-proportional term */
  in.ripple[in.n_ripple++] = (lv_ripple_term){.order = -3, .reference = LV_RIPPLE_ELECTRICAL,
                                               .amplitude = 0.7, .phase = 0.4};
  in.ripple[in.n_ripple++] = (lv_ripple_term){.order = 18, .reference = LV_RIPPLE_ELECTRICAL,
                                               .proportional_to_iq = true, .per_ampere = 0.05,
                                               .phase = -1.1};
  lv_drive_params par;
  lv_error e = {0};
  assert_int_equal(lv_drive_params_from_installation(&in, 1.0, &par, &e), LV_OK);
  trv_ripple rp;
  trv_ripple_init(&rp, &par);
  assert_true(rp.fast);
  const double eps = 2.220446049250313e-16;
  for (int k = 0; k < 20000; k++) {
    const double th = -3.0 + 0.1000377 * k, iq = 20.0 * sin(0.01 * k);
    const double fast = trv_ripple_eval(&rp, th, iq, 0.0);
    const double direct = lv_drive_ripple(&par, th, iq, 0.0);
    double bound = 0.0;
    for (size_t j = 0; j < par.n_ripple; j++) {
      const lv_ripple_term *r = &par.ripple[j];
      const double a = r->proportional_to_iq ? fabs(r->per_ampere * iq) : fabs(r->amplitude);
      const double ko = fabs(r->order) * (r->reference == LV_RIPPLE_ELECTRICAL ? par.pole_pairs : 1);
      bound += a * (4.0 * fabs(ko * th) + 300.0) * eps;
    }
    if (!(fabs(fast - direct) <= bound))
      fail_msg("theta %g: fast %.17g, direct %.17g, bound %g", th, fast, direct, bound);
  }
}

static void test_abc_matches_direct(void **state) {
  (void)state;
  for (int k = 0; k < 2000; k++) {
    const double th = -50.0 + 0.0731 * k, d = 3.0 * cos(0.2 * k), q = 20.0 * sin(0.03 * k);
    double a, b, c, a0, b0, c0;
    trv_dq_to_abc(th, d, q, &a, &b, &c);
    lv_drive_dq_to_abc(th, d, q, &a0, &b0, &c0);
    assert_close(a, a0, 1e-12, 23.0);
    assert_close(b, b0, 1e-12, 23.0);
    assert_close(c, c0, 1e-12, 23.0);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ripple_matches_direct),
      cmocka_unit_test(test_abc_matches_direct),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
