/* See test_support.h. */
#include "test_support.h"

#include <math.h>
#include <stdio.h>

const char *test_scratch_path(const char *name) {
  static char buf[8][4096];
  static int k;
  k = (k + 1) % 8;
  snprintf(buf[k], sizeof buf[k], "%s/%s", LIFTVIB_TEST_SCRATCH, name);
  return buf[k];
}

const char *test_source_path(const char *rel) {
  static char buf[8][4096];
  static int k;
  k = (k + 1) % 8;
  snprintf(buf[k], sizeof buf[k], "%s/%s", LIFTVIB_SOURCE_DIR, rel);
  return buf[k];
}

int test_close(double a, double b, double rel_tol, double abs_floor) {
  if (!isfinite(a) || !isfinite(b)) return 0;
  double scale = fabs(b) > abs_floor ? fabs(b) : abs_floor;
  return fabs(a - b) <= rel_tol * scale;
}
