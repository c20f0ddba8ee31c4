/* libFuzzer harness: the study file loader on arbitrary bytes (keys, design expansion, every
 * case's installation validated). The base installation is read relative to the study file
 * name "examples/studies/fuzz.yaml" and the harness runs from the source tree
 * (scripts/fuzz.sh), so the seeds (copies of the example studies) find their installations. Inputs naming device or process files
 * (/dev, /proc, /sys) are skipped: reading a FIFO or a terminal would block the fuzzer. The
 * design is bounded to 500 cases (st_load_string), the one difference from lv_study_load. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "study/study_internal.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int mentions(const uint8_t *data, size_t size, const char *s) {
  size_t n = strlen(s);
  for (size_t i = 0; i + n <= size; i++)
    if (memcmp(data + i, s, n) == 0) return 1;
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (mentions(data, size, "/dev") || mentions(data, size, "/proc") || mentions(data, size, "/sys"))
    return 0;
  lv_study s;
  lv_error err;
  /* at most 500 cases: each case's installation is validated on loading, and a million of
   * them (the loader's bound) take minutes, over the fuzzer's time-out */
  if (st_load_string((const char *)data, size, "examples/studies/fuzz.yaml", 500, &s, &err) ==
      LV_OK)
    lv_study_free(&s);
  return 0;
}
