/* Harmonics of a (ripple) signal: one Hann-windowed FFT, peak picking, exact Hann two-bin
 * interpolation of frequency and amplitude (docs/measurements.md, "Harmonic table"). */
#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/identify.h"
#include "liftvib/signal.h"

void lv_identify_harmonic_opts_default(lv_identify_harmonic_opts *o) {
  o->fmin = o->fmax = (double)NAN;
  o->snr = 10.0;
  o->min_amplitude = 0.0;
  o->rel_amplitude = 1e-3;
  o->max_harmonics = 30;
}

static int cmp_amp_desc(const void *a, const void *b) {
  double x = ((const lv_identify_harmonic *)a)->amplitude;
  double y = ((const lv_identify_harmonic *)b)->amplitude;
  return (x < y) - (x > y);
}

static int cmp_freq(const void *a, const void *b) {
  double x = ((const lv_identify_harmonic *)a)->frequency_hz;
  double y = ((const lv_identify_harmonic *)b)->frequency_hz;
  return (x > y) - (x < y);
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Normalised Hann main-lobe magnitude at an offset of d bins (|d| < 2): sinc(d) / (1 - d^2). */
static double hann_lobe(double d) {
  if (fabs(d) < 1e-12) return 1.0;
  if (fabs(fabs(d) - 1.0) < 1e-12) return 0.5;
  return sin(M_PI * d) / (M_PI * d * (1.0 - d * d));
}

lv_status lv_identify_harmonics(const double *x, size_t n, double fs,
                                const lv_identify_harmonic_opts *opts, double f_electrical,
                                double f_mechanical, lv_identify_harmonic **out, size_t *count,
                                double **freq, double **amp, size_t *nf_out, lv_error *err) {
  lv_identify_harmonic_opts o;
  if (opts) o = *opts; else lv_identify_harmonic_opts_default(&o);
  *out = NULL;
  *count = 0;
  if (freq) *freq = NULL;
  if (amp) *amp = NULL;
  if (n < 16 || !(fs > 0.0))
    return lv_error_set(err, LV_ERR_INPUT, "harmonics: %zu samples at %g Hz; need >= 16", n, fs);
  size_t nf = n / 2 + 1;
  double *w = fftw_malloc(n * sizeof *w);
  fftw_complex *X = fftw_malloc(nf * sizeof *X);
  double *A = malloc(nf * sizeof *A), *srt = malloc(nf * sizeof *srt);
  lv_identify_harmonic *h = malloc(nf / 2 * sizeof *h + sizeof *h);
  lv_status st = LV_OK;
  if (!w || !X || !A || !srt || !h) st = lv_error_set(err, LV_ERR_NOMEM, "harmonics: out of memory");
  if (st == LV_OK) {
    memcpy(w, x, n * sizeof *w);
    lv_signal_detrend_apply(LV_SIGNAL_DETREND_LINEAR, w, n);
    /* periodic Hann: its DFT kernel is exactly three bins wide, which the interpolation
     * below relies on; coherent gain sum(w) = n / 2 */
    for (size_t i = 0; i < n; i++) w[i] *= 0.5 - 0.5 * cos(2.0 * M_PI * (double)i / (double)n);
    lv_signal_fft_planner_lock();
    fftw_plan p = fftw_plan_dft_r2c_1d((int)n, w, X, FFTW_ESTIMATE);
    lv_signal_fft_planner_unlock();
    fftw_execute(p);
    lv_signal_fft_planner_lock();
    fftw_destroy_plan(p);
    lv_signal_fft_planner_unlock();
    for (size_t k = 0; k < nf; k++) A[k] = 2.0 * cabs(X[k]) / (0.5 * (double)n);
  }
  double df = fs / (double)n;
  size_t klo = 3, khi = nf >= 3 ? nf - 2 : 0; /* bins 0..2 hold the leakage of the mean/trend */
  if (isfinite(o.fmin) && o.fmin / df > (double)klo) klo = (size_t)ceil(o.fmin / df);
  if (isfinite(o.fmax) && o.fmax / df < (double)khi) khi = (size_t)floor(o.fmax / df);
  size_t nh = 0;
  if (st == LV_OK && khi > klo) {
    memcpy(srt, A + klo, (khi - klo) * sizeof *srt);
    qsort(srt, khi - klo, sizeof *srt, cmp_double);
    double median = srt[(khi - klo) / 2];
    double amax = 0.0;
    for (size_t k = klo; k < khi; k++) amax = fmax(amax, A[k]);
    double thr = fmax(fmax(o.min_amplitude, o.snr * median), o.rel_amplitude * amax);
    for (size_t k = klo; k < khi; k++) {
      if (!(A[k] > A[k - 1] && A[k] >= A[k + 1] && A[k] > thr)) continue;
      /* side lobe of a stronger peak nearby: the Hann side lobes are <= -31 dB */
      int side = 0;
      for (size_t j = k >= 6 ? k - 6 : 0; j <= k + 6 && j < nf; j++)
        if (j != k && A[j] > 20.0 * A[k]) side = 1;
      if (side) continue;
      double r, d;
      if (A[k + 1] >= A[k - 1]) {
        r = A[k + 1] / A[k];
        d = (2.0 * r - 1.0) / (r + 1.0);
      } else {
        r = A[k - 1] / A[k];
        d = -(2.0 * r - 1.0) / (r + 1.0);
      }
      if (d > 0.5) d = 0.5;
      if (d < -0.5) d = -0.5;
      lv_identify_harmonic *q = &h[nh++];
      q->frequency_hz = ((double)k + d) * df;
      q->amplitude = A[k] / hann_lobe(d);
      q->order_electrical = q->frequency_hz / f_electrical;
      q->order_mechanical = q->frequency_hz / f_mechanical;
    }
  }
  if (st == LV_OK) {
    qsort(h, nh, sizeof *h, cmp_amp_desc);
    if (nh > o.max_harmonics) nh = o.max_harmonics;
    qsort(h, nh, sizeof *h, cmp_freq);
    *out = h;
    *count = nh;
    h = NULL;
    if (freq && amp) {
      *freq = malloc(nf * sizeof **freq);
      if (!*freq) {
        st = lv_error_set(err, LV_ERR_NOMEM, "harmonics: out of memory");
      } else {
        for (size_t k = 0; k < nf; k++) (*freq)[k] = (double)k * df;
        *amp = A;
        A = NULL;
        if (nf_out) *nf_out = nf;
      }
    }
  }
  free(h);
  free(A);
  free(srt);
  fftw_free(w);
  fftw_free(X);
  if (st != LV_OK) {
    free(*out);
    *out = NULL;
    *count = 0;
  }
  return st;
}
