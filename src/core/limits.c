/* Memory budget and finite-checks (see include/liftvib/limits.h). */
#include "liftvib/limits.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *lv_mem_format(double bytes, char *buf, size_t cap) {
  static const char *const unit[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  double v = bytes;
  while (v >= 1024.0 && u < 6) {
    v /= 1024.0;
    u++;
  }
  if (!isfinite(bytes))
    snprintf(buf, cap, "an unbounded amount");
  else if (u == 0)
    snprintf(buf, cap, "%.0f B", v);
  else if (u == 6 && v >= 1024.0)
    snprintf(buf, cap, "%.3g bytes", bytes);
  else
    snprintf(buf, cap, "%.3g %s", v, unit[u]);
  return buf;
}

lv_status lv_mem_check(double bytes, size_t max_bytes, const char *what, lv_error *err) {
  size_t budget = max_bytes ? max_bytes : LV_MAX_MEMORY_DEFAULT;
  if (isfinite(bytes) && bytes <= (double)budget) return LV_OK;
  char need[48], have[48];
  return lv_error_set(err, LV_ERR_INPUT,
                      "%s needs about %s, more than the memory budget of %s (raise it with "
                      "--max-memory)",
                      what, lv_mem_format(bytes, need, sizeof need),
                      lv_mem_format((double)budget, have, sizeof have));
}

lv_status lv_mem_parse(const char *text, size_t *bytes, lv_error *err) {
  char *end = NULL;
  double v = text ? strtod(text, &end) : (double)NAN;
  double scale = 1.0;
  if (end && end != text) {
    switch (toupper((unsigned char)*end)) {
    case 'K': scale = 1024.0; end++; break;
    case 'M': scale = 1024.0 * 1024.0; end++; break;
    case 'G': scale = 1024.0 * 1024.0 * 1024.0; end++; break;
    case 'T': scale = 1024.0 * 1024.0 * 1024.0 * 1024.0; end++; break;
    default: break;
    }
    if (scale > 1.0 && *end == 'i') end++;
    if (*end == 'B' || *end == 'b') end++;
  }
  v *= scale;
  /* 1 kB .. 1 EiB: below that nothing works, above it size_t is near its end. */
  if (!end || end == text || *end != '\0' || !(v >= 1024.0) || !(v <= 0x1p60))
    return lv_error_set(err, LV_ERR_INPUT,
                        "--max-memory '%s': expected a size such as 512M, 2G or 1e9 (1 KiB to "
                        "1 EiB)",
                        text ? text : "");
  *bytes = (size_t)v;
  return LV_OK;
}

lv_status lv_check_finite(const double *x, size_t n, const char *what, const char *name,
                          lv_error *err) {
  for (size_t i = 0; i < n; i++)
    if (!isfinite(x[i]))
      return lv_error_set(err, LV_ERR_NUMERIC,
                          "%s: value %zu of %s is %s (numerical failure; nothing written)", what,
                          i + 1, name ? name : "the result",
                          isnan(x[i]) ? "nan" : (x[i] > 0 ? "inf" : "-inf"));
  return LV_OK;
}
