/* libFuzzer harness: the installation loader on arbitrary bytes (docs/limits.md). */
#include <stddef.h>
#include <stdint.h>

#include "liftvib/model.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  lv_installation inst;
  lv_error err;
  lv_installation_load_string((const char *)data, size, "fuzz.yaml", &inst, &err);
  return 0;
}
