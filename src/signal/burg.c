/* Burg's autoregressive estimator (the recursion of Octave's arburg) and the
 * AR power spectral density, evaluated directly on any frequency grid or by
 * one real FFT of the zero-padded coefficients on the FFT grid. */
#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/signal.h"
#include "signal/signal_internal.h"

lv_status lv_signal_burg(const double *x, size_t n, int order, double *a, double *noise_var,
                         double *refl, double *work, lv_error *err) {
  if (order < 1 || (size_t)order >= n)
    return lv_error_set(err, LV_ERR_INPUT,
                        "burg: order must be in [1, %zu] for %zu samples (got %d)",
                        n > 1 ? n - 1 : 0, n, order);
  double *own = NULL;
  if (!work) {
    own = work = malloc(2 * n * sizeof *work);
    if (!own) return lv_error_set(err, LV_ERR_NOMEM, "burg: out of memory (%zu samples)", n);
  }
  /* f: forward prediction errors, b: backward ones, both of length len,
   * aligned so that f[i] and b[i] belong to the same pair of samples. */
  double *f = work, *b = work + n;
  size_t len = n - 1;
  double v = 0.0;
  for (size_t i = 0; i < n; i++) v += x[i] * x[i];
  v /= (double)n;
  memcpy(f, x + 1, len * sizeof *f);
  memcpy(b, x, len * sizeof *b);
  double num = 0.0, den = 0.0;
  for (size_t i = 0; i < len; i++) {
    num += b[i] * f[i];
    den += f[i] * f[i] + b[i] * b[i];
  }
  a[0] = 1.0;
  for (int p = 1; p <= order; p++) {
    /* The reflection coefficient minimising forward + backward error power;
     * |k| <= 1 by Cauchy-Schwarz, so the model is stable. */
    double k = den > 0.0 ? -2.0 * num / den : 0.0;
    v *= 1.0 - k * k;
    if (refl) refl[p - 1] = k;
    /* Levinson update a_i += k a_{p-i}, in place by symmetric pairs. */
    for (int i = 1, j = p - 1; i <= j; i++, j--) {
      double ai = a[i], aj = a[j];
      a[i] = ai + k * aj;
      if (i != j) a[j] = aj + k * ai;
    }
    a[p] = k;
    if (p == order) break;
    /* Errors of the next stage (one shorter), and its dot products fused in
     * the same pass. In place: f[i] takes the old f[i+1], b[i] the old b[i]. */
    num = den = 0.0;
    for (size_t i = 0; i + 1 < len; i++) {
      double fn = f[i + 1] + k * b[i + 1];
      double bn = b[i] + k * f[i];
      f[i] = fn;
      b[i] = bn;
      num += bn * fn;
      den += fn * fn + bn * bn;
    }
    len--;
  }
  *noise_var = v;
  free(own);
  return LV_OK;
}

lv_status lv_signal_burg_psd(const double *a, int order, double noise_var, double fs,
                             const double *freq, size_t nf, double *psd, lv_error *err) {
  if (order < 0 || !(fs > 0.0))
    return lv_error_set(err, LV_ERR_INPUT, "burg_psd: need order >= 0 and fs > 0 (got %d, %g)",
                        order, fs);
  double c = 2.0 * noise_var / fs;
  for (size_t j = 0; j < nf; j++) {
    if (!(freq[j] >= 0.0 && freq[j] <= 0.5 * fs))
      return lv_error_set(err, LV_ERR_INPUT,
                          "burg_psd: frequency %g Hz outside [0, fs/2 = %g Hz]", freq[j],
                          0.5 * fs);
    /* Horner in z^-1 = exp(-j w): A = sum a_k z^-k. */
    double w = 2.0 * LV_PI * freq[j] / fs, cr = cos(w), ci = -sin(w);
    double re = a[order], im = 0.0;
    for (int k = order - 1; k >= 0; k--) {
      double tr = re * cr - im * ci + a[k];
      im = re * ci + im * cr;
      re = tr;
    }
    psd[j] = c / (re * re + im * im);
  }
  return LV_OK;
}

struct lv_signal_arpsd_plan {
  size_t nfft;
  int max_order;
  double *in;
  fftw_complex *out;
  fftw_plan plan;
};

void lv_signal_arpsd_plan_free(lv_signal_arpsd_plan *p) {
  if (!p) return;
  if (p->plan) {
    lv_signal_fft_planner_lock();
    fftw_destroy_plan(p->plan);
    lv_signal_fft_planner_unlock();
  }
  fftw_free(p->in);
  fftw_free(p->out);
  free(p);
}

lv_status lv_signal_arpsd_plan_create(size_t nfft, int max_order, lv_signal_arpsd_plan **plan,
                                      lv_error *err) {
  *plan = NULL;
  if (max_order < 0 || nfft < 2 || nfft < (size_t)max_order + 1)
    return lv_error_set(err, LV_ERR_INPUT,
                        "arpsd: nfft (%zu) must be >= 2 and > the AR order (%d)", nfft,
                        max_order);
  lv_signal_arpsd_plan *p = calloc(1, sizeof *p);
  if (!p) return lv_error_set(err, LV_ERR_NOMEM, "arpsd: out of memory");
  p->nfft = nfft;
  p->max_order = max_order;
  p->in = fftw_malloc(nfft * sizeof *p->in);
  p->out = fftw_malloc((nfft / 2 + 1) * sizeof *p->out);
  if (p->in && p->out) {
    lv_signal_fft_planner_lock();
    p->plan = fftw_plan_dft_r2c_1d((int)nfft, p->in, p->out, FFTW_ESTIMATE);
    lv_signal_fft_planner_unlock();
  }
  if (!p->plan) {
    lv_signal_arpsd_plan_free(p);
    return lv_error_set(err, LV_ERR_NOMEM, "arpsd: could not allocate or plan an FFT of %zu",
                        nfft);
  }
  *plan = p;
  return LV_OK;
}

lv_status lv_signal_arpsd_execute(lv_signal_arpsd_plan *p, const double *a, int order,
                                  double noise_var, double fs, size_t nbins, double *psd,
                                  lv_error *err) {
  if (order < 0 || order > p->max_order || nbins > p->nfft / 2 + 1 || !(fs > 0.0))
    return lv_error_set(err, LV_ERR_INPUT,
                        "arpsd: order %d (max %d), %zu bins (max %zu), fs %g invalid", order,
                        p->max_order, nbins, p->nfft / 2 + 1, fs);
  memcpy(p->in, a, ((size_t)order + 1) * sizeof *p->in);
  memset(p->in + order + 1, 0, (p->nfft - (size_t)order - 1) * sizeof *p->in);
  fftw_execute(p->plan);
  double c = 2.0 * noise_var / fs;
  for (size_t j = 0; j < nbins; j++)
    psd[j] = c / (p->out[j][0] * p->out[j][0] + p->out[j][1] * p->out[j][1]);
  return LV_OK;
}
