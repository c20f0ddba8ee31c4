/* Welch's averaged modified periodogram on FFTW, with the scaling of Octave's
 * pwelch: density = sum_k |FFT(w x_k)|^2 / (K fs sum w^2), one-sided with the
 * DC bin (and the Nyquist bin of an even FFT) not doubled. */
#include <fftw3.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/limits.h"
#include "liftvib/signal.h"

struct lv_signal_welch_plan {
  lv_signal_welch_opts opts;
  size_t seg, nfft, noverlap, nfreq;
  double *win, wss; /* window and sum of its squares */
  double *in;       /* nfft real samples (FFTW-aligned) */
  fftw_complex *out;
  fftw_plan plan;
};

void lv_signal_welch_opts_default(lv_signal_welch_opts *opts) {
  memset(opts, 0, sizeof *opts);
  opts->segment = 256;
  opts->overlap = 0.5;
  opts->window = LV_SIGNAL_WINDOW_HANN;
  opts->periodic = 0;
  opts->detrend = LV_SIGNAL_DETREND_MEAN;
  opts->nfft = 0;
}

double lv_signal_welch_bytes(const lv_signal_welch_opts *opts) {
  double nfft = (double)(opts->nfft ? opts->nfft : opts->segment);
  /* window, FFT input, FFT output (complex), and the result's f and psd arrays */
  return 8.0 * (double)opts->segment + 8.0 * nfft + 4.0 * 8.0 * (nfft / 2.0 + 1.0);
}

void lv_signal_welch_plan_free(lv_signal_welch_plan *p) {
  if (!p) return;
  if (p->plan) {
    lv_signal_fft_planner_lock();
    fftw_destroy_plan(p->plan);
    lv_signal_fft_planner_unlock();
  }
  fftw_free(p->in);
  fftw_free(p->out);
  free(p->win);
  free(p);
}

lv_status lv_signal_welch_plan_create(const lv_signal_welch_opts *opts,
                                      lv_signal_welch_plan **plan, lv_error *err) {
  *plan = NULL;
  if (opts->segment < 2)
    return lv_error_set(err, LV_ERR_INPUT, "welch: segment must be >= 2 samples (got %zu)",
                        opts->segment);
  if (!(opts->overlap >= 0.0 && opts->overlap < 1.0))
    return lv_error_set(err, LV_ERR_INPUT, "welch: overlap must be in [0, 1) (got %g)",
                        opts->overlap);
  if (opts->nfft != 0 && opts->nfft < opts->segment)
    return lv_error_set(err, LV_ERR_INPUT, "welch: nfft (%zu) must be >= the segment (%zu)",
                        opts->nfft, opts->segment);
  if (opts->detrend != LV_SIGNAL_DETREND_NONE && opts->detrend != LV_SIGNAL_DETREND_MEAN &&
      opts->detrend != LV_SIGNAL_DETREND_LINEAR)
    return lv_error_set(err, LV_ERR_INPUT, "welch: unknown detrend type %d", (int)opts->detrend);
  size_t nfft_ = opts->nfft ? opts->nfft : opts->segment;
  char what[96];
  snprintf(what, sizeof what, "welch (segment %zu, nfft %zu)", opts->segment, nfft_);
  lv_status st = lv_mem_check(lv_signal_welch_bytes(opts), opts->max_bytes, what, err);
  if (st != LV_OK) return st;
  lv_signal_welch_plan *p = calloc(1, sizeof *p);
  if (!p) return lv_error_set(err, LV_ERR_NOMEM, "welch: out of memory");
  p->opts = *opts;
  p->seg = opts->segment;
  p->nfft = opts->nfft ? opts->nfft : opts->segment;
  p->noverlap = (size_t)floor((double)p->seg * opts->overlap); /* as pwelch's fix() */
  p->nfreq = p->nfft / 2 + 1;
  p->win = malloc(p->seg * sizeof *p->win);
  p->in = fftw_malloc(p->nfft * sizeof *p->in);
  p->out = fftw_malloc(p->nfreq * sizeof *p->out);
  if (!p->win || !p->in || !p->out) {
    size_t nfft = p->nfft;
    lv_signal_welch_plan_free(p);
    return lv_error_set(err, LV_ERR_NOMEM, "welch: out of memory (nfft %zu)", nfft);
  }
  st = lv_signal_window_fill(opts->window, opts->periodic, p->seg, p->win, err);
  if (st != LV_OK) {
    lv_signal_welch_plan_free(p);
    return st;
  }
  p->wss = 0.0;
  for (size_t i = 0; i < p->seg; i++) p->wss += p->win[i] * p->win[i];
  if (!(p->wss > 0.0)) {
    size_t seg = p->seg;
    lv_signal_welch_plan_free(p);
    return lv_error_set(err, LV_ERR_INPUT,
                        "welch: the window of a %zu-sample segment is all zero (a segment too "
                        "short for this window: use more samples, or --window rect)",
                        seg);
  }
  /* FFTW_ESTIMATE: planning in microseconds; MEASURE would cost more than a
   * typical analysis saves. */
  lv_signal_fft_planner_lock();
  p->plan = fftw_plan_dft_r2c_1d((int)p->nfft, p->in, p->out, FFTW_ESTIMATE);
  lv_signal_fft_planner_unlock();
  if (!p->plan) {
    size_t nfft = p->nfft;
    lv_signal_welch_plan_free(p);
    return lv_error_set(err, LV_ERR_NUMERIC, "welch: FFTW could not plan size %zu", nfft);
  }
  *plan = p;
  return LV_OK;
}

size_t lv_signal_welch_plan_nfreq(const lv_signal_welch_plan *plan) { return plan->nfreq; }

lv_status lv_signal_welch_execute(lv_signal_welch_plan *p, const double *x, size_t n, double fs,
                                  double *psd, size_t *nseg, lv_error *err) {
  if (!(fs > 0.0) || !isfinite(fs))
    return lv_error_set(err, LV_ERR_INPUT, "welch: sampling rate must be > 0 Hz (got %g)", fs);
  if (n < p->seg)
    return lv_error_set(err, LV_ERR_INPUT,
                        "welch: signal of %zu samples is shorter than one segment (%zu)", n,
                        p->seg);
  size_t step = p->seg - p->noverlap, k = 0;
  memset(psd, 0, p->nfreq * sizeof *psd);
  for (size_t start = 0; start + p->seg <= n; start += step, k++) {
    memcpy(p->in, x + start, p->seg * sizeof *p->in);
    lv_signal_detrend_apply(p->opts.detrend, p->in, p->seg);
    for (size_t i = 0; i < p->seg; i++) p->in[i] *= p->win[i];
    memset(p->in + p->seg, 0, (p->nfft - p->seg) * sizeof *p->in);
    fftw_execute(p->plan);
    for (size_t j = 0; j < p->nfreq; j++)
      psd[j] += p->out[j][0] * p->out[j][0] + p->out[j][1] * p->out[j][1];
  }
  double scale = 1.0 / ((double)k * fs * p->wss);
  for (size_t j = 0; j < p->nfreq; j++) {
    /* the negative-frequency twin of bin j adds the same power, except for DC
     * and (even nfft) Nyquist, which have none */
    int single = j == 0 || (p->nfft % 2 == 0 && j == p->nfft / 2);
    psd[j] *= single ? scale : 2.0 * scale;
  }
  if (nseg) *nseg = k;
  return LV_OK;
}

lv_status lv_signal_welch(const double *x, size_t n, double fs, const lv_signal_welch_opts *opts,
                          double **f, double **psd, size_t *nf, lv_error *err) {
  *f = NULL;
  *psd = NULL;
  *nf = 0;
  /* Checked before the plan allocates anything: a segment of 2^26 on 4096 samples. */
  if (n < opts->segment)
    return lv_error_set(err, LV_ERR_INPUT,
                        "welch: signal of %zu samples is shorter than one segment (%zu)", n,
                        opts->segment);
  lv_signal_welch_plan *p;
  lv_status st = lv_signal_welch_plan_create(opts, &p, err);
  if (st != LV_OK) return st;
  double *ff = malloc(p->nfreq * sizeof *ff), *pp = malloc(p->nfreq * sizeof *pp);
  if (!ff || !pp) {
    st = lv_error_set(err, LV_ERR_NOMEM, "welch: out of memory");
  } else {
    st = lv_signal_welch_execute(p, x, n, fs, pp, NULL, err);
    for (size_t j = 0; j < p->nfreq; j++) ff[j] = (double)j * fs / (double)p->nfft;
  }
  if (st == LV_OK) {
    *f = ff;
    *psd = pp;
    *nf = p->nfreq;
  } else {
    free(ff);
    free(pp);
  }
  lv_signal_welch_plan_free(p);
  return st;
}
