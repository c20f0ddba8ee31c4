/* libFuzzer harness: the import mapping loader (it reads a file: the input is written to a
 * private temporary file first). */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "liftvib/identify.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static char path[64];
  if (!path[0]) {
    snprintf(path, sizeof path, "/tmp/liftvib-fuzz-map.%ld.yaml", (long)getpid());
  }
  FILE *fp = fopen(path, "wb");
  if (!fp) abort();
  if (size && fwrite(data, 1, size, fp) != size) abort();
  fclose(fp);
  lv_identify_map m;
  lv_error err;
  lv_identify_map_load(path, &m, &err);
  return 0;
}
