/* The axes of a spectrogram figure chosen from the installation and the data: the frequency
 * range that holds the machine's orders and the lowest natural frequencies, and a colour range
 * spent on what the data hold. */
#include <math.h>
#include <stdlib.h>

#include "liftvib/plots.h"

static double nice_up(double f) {
  /* next multiple of 10 Hz below 200 Hz, of 25 Hz up to 500 Hz, of 50 Hz above */
  double step = f <= 200.0 ? 10.0 : f <= 500.0 ? 25.0 : 50.0;
  return step * ceil(f / step - 1e-9);
}

double lv_plot_spectrogram_fmax(const double *excitation_hz, size_t n_exc,
                                const double *natural_hz, size_t n_nat, double user_fmax,
                                double nyquist) {
  double top = 0.0;
  if (user_fmax > 0.0) {
    top = user_fmax;
  } else {
    for (size_t k = 0; k < n_exc; k++)
      if (isfinite(excitation_hz[k]) && excitation_hz[k] > top) top = excitation_hz[k];
    for (size_t k = 0; k < n_nat; k++)
      if (isfinite(natural_hz[k]) && natural_hz[k] > top) top = natural_hz[k];
    /* 15 % headroom (the highest order is a ridge, not the frame), rounded, at least 10 Hz */
    top = top > 0.0 ? nice_up(1.15 * top) : 128.0;
    if (top < 10.0) top = 10.0;
  }
  if (nyquist > 0.0 && top > nyquist) top = nyquist;
  return top;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int lv_plot_color_range(const double *z, size_t n, double range, double *lo, double *hi) {
  double *v = malloc((n + 1) * sizeof *v);
  if (!v) return -1;
  size_t m = 0;
  for (size_t k = 0; k < n; k++)
    if (isfinite(z[k])) v[m++] = z[k];
  if (m == 0) {
    free(v);
    return -1;
  }
  qsort(v, m, sizeof *v, cmp_double);
  if (!(range > 0.0)) range = 60.0;
  /* top: the 99.9th percentile (a handful of peak cells may saturate; a single strong
   * transient must not push every ridge into the dark end); bottom: `range` below it, but not
   * below the data's 5th percentile, so that colours are not spent on values no cell has. */
  *hi = v[(size_t)floor(0.999 * (double)(m - 1))];
  double p05 = v[(size_t)floor(0.05 * (double)(m - 1))];
  *lo = fmax(*hi - range, p05);
  if (!(*hi > *lo)) *lo = *hi - 1.0;
  free(v);
  return 0;
}
