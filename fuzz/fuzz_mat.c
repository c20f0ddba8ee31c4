/* libFuzzer harness: the MAT reader (matio) and the recording it becomes (lv_recording_read
 * with the MAT format, through a private temporary file since matio opens a path). Bounded
 * to MAT versions 4 and 5: a version 7.3 file is HDF5, whose parser is a third-party library
 * liftvib does not fuzz (docs/limits.md), so inputs whose header names version 0x0200 are
 * skipped. Every column read must be as long as the table says. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_file.h"
#include "liftvib/recording.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  /* the version field of a MAT 5 / 7.3 header: 2 bytes at 124, 0x0200 for 7.3 */
  if (size >= 128 && ((data[124] == 0x00 && data[125] == 0x02) ||
                      (data[124] == 0x02 && data[125] == 0x00)))
    return 0;
  const char *path = fuzz_file("mat", data, size);
  lv_recording rec;
  lv_recording_options o = {0};
  o.format = LV_RECORDING_MAT;
  lv_error err;
  if (lv_recording_read(path, &o, &rec, &err) == LV_OK) {
    const lv_table *t = rec.table;
    if (!t || t->n_cols < 1 || t->n_rows < 2) abort();
    volatile double sum = 0.0; /* touch every value: ASan checks the lengths */
    for (size_t j = 0; j < t->n_cols; j++)
      for (size_t i = 0; i < t->n_rows; i++) sum += t->cols[j][i];
    (void)sum;
  }
  lv_recording_free(&rec);
  return 0;
}
