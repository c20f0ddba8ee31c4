/* libFuzzer harness: the UFF 58/58b reader and the recording it becomes (lv_recording_read
 * with the UFF format: the reader takes a path, so the input goes to a private temporary
 * file first). Every column of a recording read must be as long as the table says and
 * finite (UFF values are decoded from text or IEEE 754 bytes: NaN and infinities in the
 * file are bad input). */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "fuzz_file.h"
#include "liftvib/recording.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = fuzz_file("uff", data, size);
  lv_recording rec;
  lv_recording_options o = {0};
  o.format = LV_RECORDING_UFF;
  lv_error err;
  if (lv_recording_read(path, &o, &rec, &err) == LV_OK) {
    const lv_table *t = rec.table;
    if (!t || t->n_cols < 2) abort();
    for (size_t j = 0; j < t->n_cols; j++)
      for (size_t i = 0; i < t->n_rows; i++)
        if (!isfinite(t->cols[j][i])) abort();
  }
  lv_recording_free(&rec);
  return 0;
}
