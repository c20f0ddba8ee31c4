/* The PSD of one series as `liftvib psd` computes it: optional decimation to a band, Welch
 * or Burg on the chosen grid, the band cut at fmax, dB values; the default Welch segment. */
#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/limits.h"
#include "liftvib/signal.h"

void lv_signal_psd_opts_default(lv_signal_psd_opts *o) {
  memset(o, 0, sizeof *o);
  o->order = 150;
  o->overlap = 0.5;
  o->window = LV_SIGNAL_WINDOW_HANN;
}

lv_status lv_signal_psd_segment(size_t n_min, double fs, double fmax, size_t *segment,
                                lv_error *err) {
  int q = fmax > 0.0 ? lv_signal_decimation_factor(fs, fmax) : 1;
  size_t nd = q > 1 ? n_min / (size_t)q : n_min;
  if (nd < 8) /* a 2-sample Hann window is all zero: say what is short */
    return lv_error_set(err, LV_ERR_INPUT, "%zu samples%s are too few for a spectrum (at least 8)",
                        nd, q > 1 ? " after decimation" : "");
  size_t s2 = 2;
  while (s2 * 2 <= nd / 4 && s2 * 2 <= 65536) s2 *= 2;
  *segment = nd / 4 >= 2 ? s2 : nd;
  return LV_OK;
}

static lv_status burg_psd(const double *x, size_t n, double fs, const lv_signal_psd_opts *o,
                          lv_signal_psd *out, lv_error *err) {
  if ((size_t)o->order >= n)
    return lv_error_set(err, LV_ERR_INPUT, "--order %d must be below the %zu samples analysed",
                        o->order, n);
  size_t grid = o->nfft ? o->nfft : 4096;
  if (grid < (size_t)o->order + 1) grid = (size_t)o->order + 1;
  size_t nf = grid / 2 + 1;
  char what[64];
  snprintf(what, sizeof what, "burg (nfft %zu)", grid);
  /* the plan's FFT input and output, and f and psd */
  lv_status st = lv_mem_check(8.0 * (double)grid + 32.0 * (double)nf + 16.0 * (double)n,
                              o->max_bytes ? o->max_bytes : LV_MAX_MEMORY_DEFAULT, what, err);
  if (st != LV_OK) return st;
  double *a_ = malloc(((size_t)o->order + 1) * sizeof *a_), *xc = malloc(n * sizeof *xc), v;
  out->f = malloc(nf * sizeof *out->f);
  out->psd = malloc(nf * sizeof *out->psd);
  lv_signal_arpsd_plan *plan = NULL;
  if (!a_ || !xc || !out->f || !out->psd) st = lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  if (st == LV_OK) {
    memcpy(xc, x, n * sizeof *xc);
    lv_signal_detrend_apply(LV_SIGNAL_DETREND_MEAN, xc, n);
    st = lv_signal_burg(xc, n, o->order, a_, &v, NULL, NULL, err);
  }
  if (st == LV_OK) st = lv_signal_arpsd_plan_create(grid, o->order, &plan, err);
  if (st == LV_OK) st = lv_signal_arpsd_execute(plan, a_, o->order, v, fs, nf, out->psd, err);
  for (size_t j = 0; out->f && j < nf; j++) out->f[j] = (double)j * fs / (double)grid;
  lv_signal_arpsd_plan_free(plan);
  free(a_);
  free(xc);
  out->nf = out->bins = nf;
  out->resolution = fs / (double)grid;
  return st;
}

lv_status lv_signal_psd_compute(const double *x_in, size_t n_in, double fs_in,
                                const lv_signal_psd_opts *o, size_t segment, const char *label,
                                lv_signal_psd *out, lv_error *err) {
  memset(out, 0, sizeof *out);
  const double *x = x_in;
  size_t n = n_in;
  double fs = fs_in, *xd = NULL;
  int q = 1;
  lv_status st = LV_OK;
  if (o->fmax > 0.0) {
    q = lv_signal_decimation_factor(fs_in, o->fmax);
    if (q > 1) {
      st = lv_signal_decimate(x_in, n_in, q, &xd, &n, err);
      x = xd;
      fs = fs_in / q;
    }
  }
  out->n = n;
  out->fs = fs;
  out->decimation = q;
  if (st == LV_OK && o->burg) {
    st = burg_psd(x, n, fs, o, out, err);
  } else if (st == LV_OK) {
    lv_signal_welch_opts w;
    lv_signal_welch_opts_default(&w);
    w.segment = segment;
    w.overlap = o->overlap;
    w.window = o->window;
    w.nfft = o->nfft;
    w.max_bytes = o->max_bytes;
    st = lv_signal_welch(x, n, fs, &w, &out->f, &out->psd, &out->nf, err);
    out->segment = w.segment;
    out->bins = out->nf;
    out->resolution = fs / (double)(w.nfft ? w.nfft : w.segment);
  }
  if (st == LV_OK && o->fmax > 0.0)
    while (out->nf > 1 && out->f[out->nf - 1] > o->fmax * (1.0 + 1e-12)) out->nf--;
  /* A constant series has a PSD of exactly zero, which has no dB value: say why. */
  int nonzero = 0;
  for (size_t j = 0; st == LV_OK && j < out->nf && !nonzero; j++) nonzero = out->psd[j] != 0.0;
  if (st == LV_OK && !nonzero)
    st = lv_error_set(err, LV_ERR_INPUT,
                      "%s is constant (after removing its mean): its PSD is zero everywhere",
                      label);
  if (st == LV_OK) {
    out->db = malloc(out->nf * sizeof *out->db);
    if (!out->db) st = lv_error_set(err, LV_ERR_NOMEM, "out of memory");
    /* an exact zero: -3077 dB (the smallest normal double), not -inf */
    for (size_t j = 0; out->db && j < out->nf; j++) out->db[j] = lv_signal_db(out->psd[j] > DBL_MIN ? out->psd[j] : DBL_MIN);
  }
  free(xd);
  if (st != LV_OK) lv_signal_psd_free(out);
  return st;
}

void lv_signal_psd_free(lv_signal_psd *p) {
  free(p->f);
  free(p->psd);
  free(p->db);
  p->f = p->psd = p->db = NULL;
  p->nf = 0;
}
