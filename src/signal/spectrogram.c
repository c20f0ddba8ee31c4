/* Spectrograms: the signal is decimated to the band of interest, cut into
 * overlapping blocks, and each block's spectrum (Burg AR or windowed FFT) is
 * evaluated on a common frequency grid. Workspaces and FFT plans are made once
 * and reused for every block. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/limits.h"
#include "liftvib/signal.h"
#include "signal/signal_internal.h"

void lv_signal_spec_opts_default(lv_signal_spec_opts *o) {
  memset(o, 0, sizeof *o);
  o->method = LV_SIGNAL_SPEC_BURG;
  o->block = 200;
  o->overlap = 0.9;
  o->order = 150;
  o->fmax = 0.0;
  o->decimation = 0;
  o->nfft = 0;
  o->window = LV_SIGNAL_WINDOW_HANN;
  o->detrend = LV_SIGNAL_DETREND_MEAN;
}

void lv_signal_spectrogram_free(lv_signal_spectrogram *s) {
  if (!s) return;
  free(s->t);
  free(s->f);
  free(s->psd);
  memset(s, 0, sizeof *s);
}

static lv_status check_opts(const lv_signal_spec_opts *o, double fs, size_t n, lv_error *err) {
  if (!(fs > 0.0) || !isfinite(fs))
    return lv_error_set(err, LV_ERR_INPUT, "spectrogram: sampling rate must be > 0 Hz (got %g)",
                        fs);
  if (o->method != LV_SIGNAL_SPEC_BURG && o->method != LV_SIGNAL_SPEC_STFT)
    return lv_error_set(err, LV_ERR_INPUT, "spectrogram: unknown method %d", (int)o->method);
  if (o->block < 4)
    return lv_error_set(err, LV_ERR_INPUT, "spectrogram: block must be >= 4 samples (got %zu)",
                        o->block);
  if (!(o->overlap >= 0.0 && o->overlap < 1.0))
    return lv_error_set(err, LV_ERR_INPUT, "spectrogram: overlap must be in [0, 1) (got %g)",
                        o->overlap);
  if (o->method == LV_SIGNAL_SPEC_BURG && (o->order < 1 || (size_t)o->order >= o->block))
    return lv_error_set(err, LV_ERR_INPUT,
                        "spectrogram: AR order must be in [1, %zu] for blocks of %zu (got %d)",
                        o->block - 1, o->block, o->order);
  if (!(o->fmax <= 0.5 * fs) || !isfinite(o->fmax))
    return lv_error_set(err, LV_ERR_INPUT,
                        "spectrogram: fmax must be <= fs/2 = %g Hz (got %g)", 0.5 * fs, o->fmax);
  if (o->decimation < 0)
    return lv_error_set(err, LV_ERR_INPUT, "spectrogram: decimation must be >= 0 (got %d)",
                        o->decimation);
  if (n == 0) return lv_error_set(err, LV_ERR_INPUT, "spectrogram: empty signal");
  return LV_OK;
}

lv_status lv_signal_spectrogram_compute(const double *x, size_t n, double fs,
                                        const lv_signal_spec_opts *o, lv_signal_spectrogram *out,
                                        lv_error *err) {
  memset(out, 0, sizeof *out);
  lv_status st = check_opts(o, fs, n, err);
  if (st != LV_OK) return st;
  int q = 1;
  if (o->fmax > 0.0) q = o->decimation > 0 ? o->decimation : lv_signal_decimation_factor(fs, o->fmax);
  double fsa = fs / q;
  double fmax = o->fmax > 0.0 ? o->fmax : 0.5 * fsa;
  if (fmax > 0.5 * fsa * (1.0 + 1e-12))
    return lv_error_set(err, LV_ERR_INPUT,
                        "spectrogram: decimation by %d gives fs/2 = %g Hz, below fmax = %g Hz", q,
                        0.5 * fsa, fmax);

  double *xa = NULL; /* analysis-rate signal (owned only when decimated) */
  size_t na = n;
  if (q > 1) {
    st = lv_signal_decimate(x, n, q, &xa, &na, err);
    if (st != LV_OK) return st;
  }
  const double *sig = q > 1 ? xa : x;
  size_t L = o->block, step = L - (size_t)floor((double)L * o->overlap);
  if (na < L) {
    free(xa);
    return lv_error_set(err, LV_ERR_INPUT,
                        "spectrogram: %zu samples at %g Hz are fewer than one block (%zu)", na,
                        fsa, L);
  }
  size_t nt = (na - L) / step + 1;
  size_t nfft = o->nfft;
  if (nfft == 0) {
    nfft = lv_signal_next_pow2(2 * L);
    while ((double)nfft * fmax / fsa < 255.0) nfft *= 2;
  }
  if (nfft < L) {
    free(xa);
    return lv_error_set(err, LV_ERR_INPUT, "spectrogram: nfft (%zu) must be >= the block (%zu)",
                        nfft, L);
  }
  size_t nf = (size_t)floor(fmax * (double)nfft / fsa * (1.0 + 1e-12)) + 1;
  if (nf > nfft / 2 + 1) nf = nfft / 2 + 1;

  /* The result and the per-block buffers, checked before they are allocated. */
  double bytes = 8.0 * ((double)nt * (double)nf + (double)nt + (double)nf + 3.0 * (double)L +
                        3.0 * (double)nfft);
  char what[96];
  snprintf(what, sizeof what, "spectrogram (%zu blocks x %zu bins)", nt, nf);
  if ((st = lv_mem_check(bytes, o->max_bytes, what, err)) != LV_OK) {
    free(xa);
    return st;
  }
  out->t = malloc(nt * sizeof *out->t);
  out->f = malloc(nf * sizeof *out->f);
  out->psd = malloc(nt * nf * sizeof *out->psd);
  double *blk = malloc(3 * L * sizeof *blk); /* block + Burg workspace */
  double *a = malloc(((size_t)(o->order > 0 ? o->order : 0) + 1) * sizeof *a);
  double *row = malloc((nfft / 2 + 1) * sizeof *row);
  lv_signal_arpsd_plan *arp = NULL;
  lv_signal_welch_plan *wp = NULL;
  if (!out->t || !out->f || !out->psd || !blk || !a || !row)
    st = lv_error_set(err, LV_ERR_NOMEM, "spectrogram: out of memory (%zu x %zu)", nt, nf);
  if (st == LV_OK && o->method == LV_SIGNAL_SPEC_BURG)
    st = lv_signal_arpsd_plan_create(nfft, o->order, &arp, err);
  if (st == LV_OK && o->method == LV_SIGNAL_SPEC_STFT) {
    lv_signal_welch_opts wo;
    lv_signal_welch_opts_default(&wo);
    wo.segment = L;
    wo.overlap = 0.0;
    wo.window = o->window;
    wo.detrend = o->detrend;
    wo.nfft = nfft;
    st = lv_signal_welch_plan_create(&wo, &wp, err);
  }
  for (size_t i = 0; st == LV_OK && i < nt; i++) {
    const double *src = sig + i * step;
    double *dst = out->psd + i * nf;
    if (o->method == LV_SIGNAL_SPEC_BURG) {
      memcpy(blk, src, L * sizeof *blk);
      lv_signal_detrend_apply(o->detrend, blk, L);
      double v;
      st = lv_signal_burg(blk, L, o->order, a, &v, NULL, blk + L, err);
      if (st == LV_OK) st = lv_signal_arpsd_execute(arp, a, o->order, v, fsa, nf, dst, err);
      /* A noise-free block (simulated data, a decaying transient) is predicted to rounding
       * level and its AR model can put a pole on the unit circle: at that grid point |A|^2
       * is 0 and the density infinite (or 0/0 when the prediction error is 0 as well). Such a
       * point gets the largest value the density averaged over its bin can have, the block's
       * power / df (the one-sided density integrates to the power); finite values, however
       * sharp the peak, are left as they are. */
      double pw = 0.0;
      for (size_t k = 0; k < L; k++) pw += blk[k] * blk[k];
      double cap = pw / (double)L / (fsa / (double)nfft);
      for (size_t j = 0; st == LV_OK && isfinite(cap) && j < nf; j++)
        if (!isfinite(dst[j])) dst[j] = cap;
    } else {
      st = lv_signal_welch_execute(wp, src, L, fsa, row, NULL, err);
      if (st == LV_OK) memcpy(dst, row, nf * sizeof *dst);
    }
    /* An infinite density (an AR pole on the unit circle: Burg fitting the rounding of a
     * noise-free signal) or an overflow (samples near 1e308) is a numerical failure. */
    for (size_t j = 0; st == LV_OK && j < nf; j++)
      if (!isfinite(dst[j]))
        st = lv_error_set(err, LV_ERR_NUMERIC,
                          "spectrogram: the %s density of block %zu is %s at %g Hz (%s)",
                          o->method == LV_SIGNAL_SPEC_BURG ? "Burg" : "STFT", i + 1,
                          isnan(dst[j]) ? "nan" : "infinite", (double)j * fsa / (double)nfft,
                          isnan(dst[j]) ? "the block's values overflow: samples near 1e308?"
                          : o->method == LV_SIGNAL_SPEC_BURG
                              ? "an AR pole on the unit circle: a noise-free signal, or an order "
                                "too high for the block?"
                              : "values too large?");
    /* time of analysis sample m is m * q / fs; the block centre is at
     * m = start + (L - 1) / 2 */
    out->t[i] = ((double)(i * step) + 0.5 * (double)(L - 1)) * q / fs;
  }
  for (size_t j = 0; j < nf; j++) out->f[j] = (double)j * fsa / (double)nfft;
  lv_signal_arpsd_plan_free(arp);
  lv_signal_welch_plan_free(wp);
  free(blk);
  free(a);
  free(row);
  free(xa);
  if (st != LV_OK) {
    lv_signal_spectrogram_free(out);
    return st;
  }
  out->nt = nt;
  out->nf = nf;
  out->fs_analysis = fsa;
  out->decimation = q;
  out->nfft = nfft;
  out->step = step;
  return LV_OK;
}

lv_status lv_signal_spectrogram_burg(const double *x, size_t n, double fs, size_t block,
                                     double overlap, int order, double fmax,
                                     lv_signal_spectrogram *out, lv_error *err) {
  lv_signal_spec_opts o;
  lv_signal_spec_opts_default(&o);
  o.block = block;
  o.overlap = overlap;
  o.order = order;
  o.fmax = fmax;
  return lv_signal_spectrogram_compute(x, n, fs, &o, out, err);
}

lv_status lv_signal_spectrogram_stft(const double *x, size_t n, double fs, size_t block,
                                     double overlap, lv_signal_window window, double fmax,
                                     lv_signal_spectrogram *out, lv_error *err) {
  lv_signal_spec_opts o;
  lv_signal_spec_opts_default(&o);
  o.method = LV_SIGNAL_SPEC_STFT;
  o.block = block;
  o.overlap = overlap;
  o.window = window;
  o.fmax = fmax;
  return lv_signal_spectrogram_compute(x, n, fs, &o, out, err);
}
