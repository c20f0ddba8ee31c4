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

#define assert_close(a, b, rel, floor_)                                                          \
  do {                                                                                          \
    double a_ = (a), b_ = (b);                                                                  \
    if (!test_close(a_, b_, (rel), (floor_)))                                                   \
      fail_msg("%s = %.17g, expected %.17g (rel tol %g)", #a, a_, b_, (double)(rel));          \
  } while (0)

#endif
