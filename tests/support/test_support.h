/* Small helpers shared by the cmocka tests. */
#ifndef LIFTVIB_TEST_SUPPORT_H
#define LIFTVIB_TEST_SUPPORT_H

#include <setjmp.h> /* cmocka needs these before its header */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

/* A path inside the test scratch directory (created by CMake); not thread-safe. */
const char *test_scratch_path(const char *name);

/* Path of a file in the source tree, e.g. test_source_path("examples/lab-1to1.yaml"). */
const char *test_source_path(const char *rel);

/* |a - b| <= tol * max(|b|, floor): relative comparison with an absolute floor. */
int test_close(double a, double b, double rel_tol, double abs_floor);

#include <stdbool.h>

#include "liftvib/modal.h"

/* Modes of a network by one model (fails the test on error): count modes,
 * `elements` per span for LPM/FE, shapes when asked. */
lv_modes test_solve_modes(const lv_network *net, lv_modal_model model, int elements, size_t count,
                          bool shapes);

/* Richardson extrapolation of FE solutions with 200 and 400 elements per
 * span removes the h^2 term; the O(h^4) rest is below 1e-9 for the lab
 * rigs, so the elastic DPM frequencies (modes 1..count-1) must agree with it
 * to rel_tol: an independent check of the DPM's accuracy. */
void test_richardson_agrees_with_dpm(const lv_network *net, size_t count, double rel_tol);

/* FE bounds the DPM's elastic frequencies (modes 1..count-1, count <= 32) from
 * above and converges at O(h^2): with n_lo, 2 n_lo, ..., n_hi elements per span
 * the observed order must lie in [2 - order_tol, 2 + order_tol] wherever the
 * coarser error is above 1e-11. */
void test_fe_second_order(const lv_network *net, size_t count, int n_lo, int n_hi,
                          double order_tol);

/* Wittrick-Williams consistency of the lowest `count` DPM frequencies: just
 * below the i-th (relative 1e-9) the count is i, just above it i + 1, so none
 * is missed or counted twice. */
void test_counts_step_at_roots(const lv_network *net, size_t count);

/* Root of f in [lo, hi] (a sign change is asserted) by GSL's Brent, to 1e-15. */
double test_brent(double (*f)(double, void *), void *p, double lo, double hi);

#define assert_close(a, b, rel, floor_)                                                          \
  do {                                                                                          \
    double a_ = (a), b_ = (b);                                                                  \
    if (!test_close(a_, b_, (rel), (floor_)))                                                   \
      fail_msg("%s = %.17g, expected %.17g (rel tol %g)", #a, a_, b_, (double)(rel));          \
  } while (0)

#endif
