/* Private helpers shared by the files of the signal module. */
#ifndef LIFTVIB_SIGNAL_INTERNAL_H
#define LIFTVIB_SIGNAL_INTERNAL_H

#include <stddef.h>

#define LV_PI 3.14159265358979323846

/* Smallest power of two >= n (n >= 1). */
static inline size_t lv_signal_next_pow2(size_t n) {
  size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

#endif
