/* Measured against simulated: filtering, alignment, PSDs, band RMS, peak matching
 * (lv_identify_compare in include/liftvib/identify.h; method in docs/measurements.md). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/identify.h"
#include "liftvib/signal.h"

void lv_identify_compare_opts_default(lv_identify_compare_opts *o) {
  static const double EDGES[6] = {1, 5, 10, 20, 50, 100};
  memset(o, 0, sizeof *o);
  o->highpass = 1.0;
  o->edges = EDGES;
  o->n_edges = 6;
}

void lv_identify_compare_result_free(lv_identify_compare_result *r) {
  if (!r) return;
  for (int k = 0; k < 2; k++) {
    free(r->y[k]);
    free(r->f[k]);
    free(r->psd[k]);
  }
  free(r->bands);
  free(r->peaks);
  memset(r, 0, sizeof *r);
}

/* Start of motion: the motion series above 2 % of its maximum, else the departure of the
 * 5 Hz low-passed signal from its first value by 10 % of its largest departure. */
static lv_status motion_start(const lv_identify_compare_signal *s, double *start, lv_error *err) {
  if (s->motion) {
    double mx = 0.0;
    for (size_t i = 0; i < s->n; i++) mx = fmax(mx, fabs(s->motion[i]));
    size_t i = 0;
    while (i < s->n && !(fabs(s->motion[i]) > 0.02 * mx)) i++;
    *start = s->t[i < s->n ? i : 0];
    return LV_OK;
  }
  double *lp = malloc(s->n * sizeof *lp);
  if (!lp) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  lv_signal_sos sos = {0};
  lv_status st = LV_OK;
  if (5.0 < 0.45 * s->fs) {
    st = lv_signal_butter(2, LV_SIGNAL_LOWPASS, 5.0, 0.0, s->fs, &sos, err);
    if (st == LV_OK) st = lv_signal_filtfilt(&sos, s->x, s->n, lp, err);
    lv_signal_sos_free(&sos);
  } else {
    memcpy(lp, s->x, s->n * sizeof *lp);
  }
  double mx = 0.0;
  for (size_t i = 0; st == LV_OK && i < s->n; i++) mx = fmax(mx, fabs(lp[i] - lp[0]));
  size_t i = 0;
  while (st == LV_OK && i < s->n && !(fabs(lp[i] - lp[0]) > 0.1 * mx)) i++;
  *start = s->t[i < s->n ? i : 0];
  free(lp);
  return st;
}

/* Welch PSD of y over [t0, t1] (aligned time), segments of about 4 s (resolution 0.25 Hz). */
static lv_status psd_of(const lv_identify_compare_signal *s, const double *y, double start,
                        double t0, double t1, double **f, double **psd, size_t *nf, lv_error *err) {
  size_t i0 = (size_t)fmax(0.0, ceil((t0 + start - s->t[0]) * s->fs));
  size_t i1 = (size_t)fmin((double)s->n, floor((t1 + start - s->t[0]) * s->fs) + 1);
  if (i1 < i0 + 64)
    return lv_error_set(err, LV_ERR_INPUT, "%s: fewer than 64 samples in the common time span",
                        s->name ? s->name : "signal");
  lv_signal_welch_opts o;
  lv_signal_welch_opts_default(&o);
  size_t seg = 64;
  while (seg * 2 <= (size_t)(4.0 * s->fs) && seg * 2 <= (i1 - i0) / 2) seg *= 2;
  o.segment = seg;
  return lv_signal_welch(y + i0, i1 - i0, s->fs, &o, f, psd, nf, err);
}

static double band_rms(const double *f, const double *psd, size_t nf, double lo, double hi) {
  double sum = 0.0, df = f[1] - f[0];
  for (size_t j = 0; j < nf; j++)
    if (f[j] >= lo && f[j] < hi) sum += psd[j] * df;
  return sqrt(sum);
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Spectral peaks: local maxima over +-1 Hz, 10 dB above the median of [flo, fhi]; the cap
 * strongest. */
static size_t peaks(const double *f, const double *psd, size_t nf, double flo, double fhi,
                    double *pf, double *pdb, size_t cap) {
  double df = f[1] - f[0];
  size_t w = (size_t)fmax(2.0, ceil(1.0 / df)), m = 0, np = 0;
  double *tmp = malloc(nf * sizeof *tmp);
  if (!tmp) return 0;
  for (size_t j = 0; j < nf; j++)
    if (f[j] >= flo && f[j] <= fhi) tmp[m++] = psd[j];
  double med = 0.0;
  if (m) {
    qsort(tmp, m, sizeof *tmp, cmp_double);
    med = tmp[m / 2];
  }
  free(tmp);
  for (size_t j = 1; j + 1 < nf; j++) {
    if (f[j] < flo || f[j] > fhi || !(psd[j] > 10.0 * med)) continue;
    int top = 1;
    for (size_t k = j >= w ? j - w : 0; k <= j + w && k < nf; k++)
      if (psd[k] > psd[j]) top = 0;
    if (!top) continue;
    if (np < cap) {
      pf[np] = f[j];
      pdb[np] = lv_signal_db(psd[j]);
      np++;
    } else { /* keep the strongest */
      size_t wk = 0;
      for (size_t k = 1; k < cap; k++)
        if (pdb[k] < pdb[wk]) wk = k;
      if (lv_signal_db(psd[j]) > pdb[wk]) {
        pf[wk] = f[j];
        pdb[wk] = lv_signal_db(psd[j]);
      }
    }
  }
  return np;
}

#define PEAKS_MAX 16

lv_status lv_identify_compare(const lv_identify_compare_signal *measured,
                              const lv_identify_compare_signal *simulated,
                              const lv_identify_compare_opts *o, lv_identify_compare_result *r,
                              lv_error *err) {
  memset(r, 0, sizeof *r);
  const lv_identify_compare_signal *sig[2] = {measured, simulated};
  double nyq = fmin(measured->fs, simulated->fs) / 2.0, fhi = o->fmax, hp = o->highpass;
  if (fhi <= 0.0) fhi = fmin(128.0, nyq);
  if (fhi > nyq)
    return lv_error_set(err, LV_ERR_INPUT, "fmax %g Hz is above the Nyquist frequency %g Hz", fhi, nyq);
  if (hp > 0.0 && hp >= 0.45 * fmin(measured->fs, simulated->fs))
    return lv_error_set(err, LV_ERR_INPUT, "highpass %g Hz is too close to fs/2", hp);
  r->fmax = fhi;
  lv_status st = LV_OK;
  for (int k = 0; k < 2 && st == LV_OK; k++) {
    const lv_identify_compare_signal *q = sig[k];
    if (!(r->y[k] = malloc((q->n ? q->n : 1) * sizeof(double)))) {
      st = lv_error_set(err, LV_ERR_NOMEM, "out of memory");
      break;
    }
    if (hp > 0.0) {
      lv_signal_sos sos = {0};
      st = lv_signal_butter(4, LV_SIGNAL_HIGHPASS, hp, 0.0, q->fs, &sos, err);
      if (st == LV_OK) st = lv_signal_filtfilt(&sos, q->x, q->n, r->y[k], err);
      lv_signal_sos_free(&sos);
    } else {
      memcpy(r->y[k], q->x, q->n * sizeof(double));
    }
    if (st != LV_OK) break;
    if (o->align == LV_IDENTIFY_ALIGN_MOTION) st = motion_start(q, &r->start[k], err);
    else r->start[k] = k == 0 ? -o->shift : 0.0;
  }
  if (st == LV_OK) {
    const lv_identify_compare_signal *m = measured, *s = simulated;
    r->from = fmax(m->t[0] - r->start[0], s->t[0] - r->start[1]);
    r->to = fmin(m->t[m->n - 1] - r->start[0], s->t[s->n - 1] - r->start[1]);
    if (!(r->to > r->from)) st = lv_error_set(err, LV_ERR_INPUT, "the aligned records do not overlap in time");
  }
  for (int k = 0; k < 2 && st == LV_OK; k++)
    st = psd_of(sig[k], r->y[k], r->start[k], r->from, r->to, &r->f[k], &r->psd[k], &r->nf[k], err);
  if (st == LV_OK) {
    r->bands = malloc((o->n_edges ? o->n_edges : 1) * sizeof *r->bands);
    r->peaks = malloc(PEAKS_MAX * sizeof *r->peaks);
    if (!r->bands || !r->peaks) st = lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  if (st == LV_OK) {
    for (size_t k = 0; k + 1 < o->n_edges && o->edges[k] < fhi; k++) {
      lv_identify_band_rms *b = &r->bands[r->n_bands++];
      b->low_hz = o->edges[k];
      b->high_hz = fmin(o->edges[k + 1], fhi);
      b->rms_measured = band_rms(r->f[0], r->psd[0], r->nf[0], b->low_hz, b->high_hz);
      b->rms_simulated = band_rms(r->f[1], r->psd[1], r->nf[1], b->low_hz, b->high_hz);
      b->ratio = b->rms_measured > 0 ? b->rms_simulated / b->rms_measured : (double)NAN;
    }
    double pfm[PEAKS_MAX], pdm[PEAKS_MAX], pfs[PEAKS_MAX], pds[PEAKS_MAX];
    double df = r->f[0][1] - r->f[0][0], flo = fmax(hp, 2.0 * df);
    size_t npm = peaks(r->f[0], r->psd[0], r->nf[0], flo, fhi, pfm, pdm, PEAKS_MAX);
    size_t nps = peaks(r->f[1], r->psd[1], r->nf[1], flo, fhi, pfs, pds, PEAKS_MAX);
    for (size_t a = 0; a < npm; a++) {
      size_t best = nps;
      double tol = fmax(3.0 * df, 0.05 * pfm[a]);
      for (size_t b = 0; b < nps; b++)
        if (fabs(pfs[b] - pfm[a]) <= tol &&
            (best == nps || fabs(pfs[b] - pfm[a]) < fabs(pfs[best] - pfm[a])))
          best = b;
      lv_identify_peak_pair *p = &r->peaks[r->n_peaks++];
      p->frequency_measured_hz = pfm[a];
      p->level_measured_db = pdm[a];
      p->frequency_simulated_hz = best < nps ? pfs[best] : (double)NAN;
      p->level_simulated_db = best < nps ? pds[best] : (double)NAN;
    }
  }
  if (st != LV_OK) lv_identify_compare_result_free(r);
  return st;
}

lv_status lv_identify_compare_spectrogram(const double *y, size_t n, double fs, double t0,
                                          double start, double f_max, lv_signal_spectrogram *sp,
                                          double *zmax, lv_error *err) {
  memset(sp, 0, sizeof *sp);
  lv_signal_spec_opts o;
  lv_signal_spec_opts_default(&o);
  o.fmax = f_max;
  lv_status st = lv_signal_spectrogram_compute(y, n, fs, &o, sp, err);
  if (st != LV_OK) return st;
  for (size_t i = 0; i < sp->nt; i++) sp->t[i] += t0 - start;
  lv_signal_db_array(sp->psd, sp->nt * sp->nf);
  for (size_t k = 0; k < sp->nt * sp->nf; k++)
    if (isfinite(sp->psd[k])) *zmax = fmax(*zmax, sp->psd[k]);
  return LV_OK;
}
