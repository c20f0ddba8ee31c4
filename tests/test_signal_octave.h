/* Helpers for the signal tests: a deterministic noise generator and a bridge
 * to GNU Octave (with the signal package) used as the independent reference.
 *
 * Each test file writes its input signals to the scratch directory, runs ONE
 * Octave script that computes every reference result it needs (Octave starts
 * in about 0.3-2 s, so calls are batched), and reads the results back.
 * Octave missing is a failure, not a silent skip, unless LIFTVIB_NO_OCTAVE=1
 * is set, in which case the Octave tests are reported as skipped. */
#ifndef LIFTVIB_TEST_SIGNAL_OCTAVE_H
#define LIFTVIB_TEST_SIGNAL_OCTAVE_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_support.h"

#define TS_PI 3.14159265358979323846

/* xorshift64* with Box-Muller: reproducible Gaussian noise, no libc rand(). */
typedef struct {
  uint64_t s;
  int have;
  double spare;
} ts_rng;

static inline double ts_uniform(ts_rng *r) {
  r->s ^= r->s >> 12;
  r->s ^= r->s << 25;
  r->s ^= r->s >> 27;
  uint64_t v = r->s * 2685821657736338717ULL;
  return ((double)(v >> 11) + 0.5) / 9007199254740992.0; /* (0, 1) */
}

static inline double ts_gauss(ts_rng *r) {
  if (r->have) {
    r->have = 0;
    return r->spare;
  }
  double u1 = ts_uniform(r), u2 = ts_uniform(r), m = sqrt(-2.0 * log(u1));
  r->spare = m * sin(2.0 * TS_PI * u2);
  r->have = 1;
  return m * cos(2.0 * TS_PI * u2);
}

/* Writes x[0..n-1] with 17 significant digits (exact round trip). */
static inline void ts_write_vec(const char *path, const double *x, size_t n) {
  FILE *fp = fopen(path, "w");
  if (!fp) fail_msg("cannot write %s", path);
  for (size_t i = 0; i < n; i++) fprintf(fp, "%.17g\n", x[i]);
  if (fclose(fp) != 0) fail_msg("cannot write %s", path);
}

/* Reads whitespace-separated numbers (Octave prints Inf/NaN, strtod parses them). */
static inline double *ts_read_vec(const char *path, size_t *n) {
  FILE *fp = fopen(path, "r");
  if (!fp) fail_msg("Octave result %s missing", path);
  size_t cap = 1024, k = 0;
  double *v = malloc(cap * sizeof *v);
  char tok[128];
  while (fscanf(fp, "%127s", tok) == 1) {
    if (k == cap) v = realloc(v, (cap *= 2) * sizeof *v);
    v[k++] = strtod(tok, NULL);
  }
  fclose(fp);
  *n = k;
  return v;
}

/* Skips (LIFTVIB_NO_OCTAVE=1) or fails loudly when Octave with the signal
 * package cannot run. */
static inline void ts_require_octave(void) {
  const char *no = getenv("LIFTVIB_NO_OCTAVE");
  if (no && strcmp(no, "1") == 0) {
    fprintf(stderr, "LIFTVIB_NO_OCTAVE=1: Octave reference comparison skipped\n");
    skip();
  }
  if (system("octave --no-gui --quiet --norc --eval \"pkg load signal\" >/dev/null 2>&1") != 0)
    fail_msg("GNU Octave with the signal package is required for the reference comparisons "
             "(Debian: apt-get install octave octave-signal); set LIFTVIB_NO_OCTAVE=1 to skip");
}

/* Runs an Octave script body (with `pkg load signal` first); DIR inside the
 * body is replaced by nothing: pass absolute paths. Fails with the log on error. */
static inline void ts_run_octave(const char *script_path, const char *body) {
  FILE *fp = fopen(script_path, "w");
  if (!fp) fail_msg("cannot write %s", script_path);
  fprintf(fp, "%s\n", body);
  fclose(fp);
  char cmd[8192], log[4200];
  snprintf(log, sizeof log, "%s.log", script_path);
  snprintf(cmd, sizeof cmd,
           "octave --no-gui --quiet --norc --eval \"pkg load signal; source('%s')\" >'%s' 2>&1",
           script_path, log);
  if (system(cmd) != 0) {
    char text[2048] = {0};
    FILE *lf = fopen(log, "r");
    if (lf) {
      size_t m = fread(text, 1, sizeof text - 1, lf);
      text[m] = 0;
      fclose(lf);
    }
    fail_msg("Octave failed on %s:\n%s", script_path, text);
  }
}

/* max |a - b| / max |b| over n values. */
static inline double ts_max_rel_err(const double *a, const double *b, size_t n) {
  double e = 0.0, s = 0.0;
  for (size_t i = 0; i < n; i++) {
    e = fmax(e, fabs(a[i] - b[i]));
    s = fmax(s, fabs(b[i]));
  }
  return s > 0.0 ? e / s : e;
}

/* max over i of |a_i - b_i| / |b_i| (pointwise relative, for spectra spanning
 * decades), with |b_i| floored at 1e-12 max|b|: bins that are exactly zero in
 * exact arithmetic (the DC bin after detrending) hold only rounding noise. */
static inline double ts_max_pointwise_rel(const double *a, const double *b, size_t n) {
  double e = 0.0, s = 0.0;
  for (size_t i = 0; i < n; i++) s = fmax(s, fabs(b[i]));
  for (size_t i = 0; i < n; i++) e = fmax(e, fabs(a[i] - b[i]) / fmax(fabs(b[i]), 1e-12 * s));
  return e;
}

#endif
