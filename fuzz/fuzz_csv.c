/* libFuzzer harness: the CSV reader on arbitrary bytes, strict and with non-finite values
 * allowed (the first byte chooses), and every value read must be what the options allow. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "liftvib/csv.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1) return 0;
  lv_csv_read_options opt = {0};
  opt.allow_nonfinite = data[0] & 1;
  lv_table *t = NULL;
  lv_error err;
  if (lv_csv_parse((const char *)data + 1, size - 1, "fuzz.csv", &opt, &t, &err) == LV_OK) {
    for (size_t j = 0; j < t->n_cols; j++)
      for (size_t i = 0; i < t->n_rows; i++)
        if (!opt.allow_nonfinite && !isfinite(t->cols[j][i])) abort();
    lv_table_free(t);
  }
  return 0;
}
