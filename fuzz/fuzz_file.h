/* The harnesses of readers that take a path: the input goes to a private temporary file
 * (one per process and harness, rewritten on every input). */
#ifndef LIFTVIB_FUZZ_FILE_H
#define LIFTVIB_FUZZ_FILE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

static inline const char *fuzz_file(const char *ext, const uint8_t *data, size_t size) {
  static char path[96];
  if (!path[0]) snprintf(path, sizeof path, "/tmp/liftvib-fuzz.%ld.%s", (long)getpid(), ext);
  FILE *fp = fopen(path, "wb");
  if (!fp) abort();
  if (size && fwrite(data, 1, size, fp) != size) abort();
  if (fclose(fp) != 0) abort();
  return path;
}

#endif
