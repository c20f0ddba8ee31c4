/* Bounds on what liftvib accepts and produces: a memory budget checked before large
 * allocations, input size and nesting limits of the file loaders, and the finite-check of
 * results before they are written. docs/limits.md states the figures and the failure
 * behaviour. */
#ifndef LIFTVIB_LIMITS_H
#define LIFTVIB_LIMITS_H

#include <stddef.h>

#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Default memory budget of one large computation (resampling, PSD, spectrogram, travel
 * results): 2 GiB. Functions taking a `max_bytes` of 0 use this. */
#define LV_MAX_MEMORY_DEFAULT ((size_t)2 << 30)

/* Largest YAML file (installation, import mapping) and deepest nesting of maps and lists the
 * loaders accept. Real files are a few kB and 3 levels deep; the bounds keep libyaml (whose
 * cost grows with the square of the nesting depth) well under a second. */
#define LV_YAML_MAX_BYTES ((size_t)1 << 20)
#define LV_YAML_MAX_DEPTH 32

/* Most columns of a CSV header. */
#define LV_CSV_MAX_COLUMNS 10000

/* Checks an estimate of the bytes a computation will allocate against a budget (0: the
 * default). `bytes` is a double so that estimates from hostile input (1e21 samples) do not
 * overflow. Over budget (or not finite) is LV_ERR_INPUT: "WHAT needs about 7.5 GiB, more
 * than the memory budget of 2 GiB (raise it with --max-memory)". */
lv_status lv_mem_check(double bytes, size_t max_bytes, const char *what, lv_error *err);

/* Parses a byte count: a number with an optional suffix k, M, G, T (powers of 1024, an
 * optional trailing "B" or "iB"), e.g. "512M", "2G", "1.5GiB", "1e9". */
lv_status lv_mem_parse(const char *text, size_t *bytes, lv_error *err);

/* "1.5 GiB", "800 B": a short human-readable size into buf (>= 32 bytes). */
const char *lv_mem_format(double bytes, char *buf, size_t cap);

/* Numerical failure (LV_ERR_NUMERIC) when x[0..n-1] holds a NaN or an infinity: "WHAT:
 * value 13 of NAME is nan (numerical failure; nothing written)". */
lv_status lv_check_finite(const double *x, size_t n, const char *what, const char *name,
                          lv_error *err);

#ifdef __cplusplus
}
#endif
#endif
