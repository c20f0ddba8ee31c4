/* Natural frequency and damping ratio of a free decay: Burg spectral peak, logarithmic
 * decrement over the peaks (eq 5.52, exact form) and a fit to the Hilbert envelope
 * (docs/measurements.md, "Damping from a free decay"). */
#include <complex.h>
#include <fftw3.h>
#include <gsl/gsl_fit.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/identify.h"
#include "liftvib/signal.h"

void lv_identify_decay_opts_default(lv_identify_decay_opts *o) {
  o->from = o->to = (double)NAN;
  o->fmin = o->fmax = (double)NAN;
  o->burg_order = 20;
  o->bandpass = 1;
  o->floor = 0.05;
}

double lv_identify_guide_damper(double zeta, double f_hz, double mass) {
  return 2.0 * zeta * 2.0 * M_PI * f_hz * mass;
}

/* Rough frequency of the dominant mode: maximum of the Hann periodogram of the window (mean
 * removed, zero-padded 4x), above 3 / duration so that a residual drift is not taken. Used only
 * to choose the decimation and the band searched by the Burg spectrum. */
static lv_status rough_frequency(const double *x, size_t n, double fs, double *f0,
                                 lv_error *err) {
  lv_signal_welch_opts o;
  lv_signal_welch_opts_default(&o);
  o.segment = n;
  o.overlap = 0.0;
  size_t nfft = 1;
  while (nfft < 4 * n) nfft *= 2;
  o.nfft = nfft;
  double *f = NULL, *p = NULL;
  size_t nf = 0;
  lv_status st = lv_signal_welch(x, n, fs, &o, &f, &p, &nf, err);
  if (st != LV_OK) return st;
  double flo = 3.0 * fs / (double)n;
  size_t jm = 0;
  for (size_t j = 1; j < nf; j++)
    if (f[j] >= flo && (jm == 0 || p[j] > p[jm])) jm = j;
  *f0 = jm ? f[jm] : 0.0;
  free(f);
  free(p);
  return LV_OK;
}

/* Envelope |x + j H{x}| and unwrapped phase by the FFT (analytic signal: positive frequencies
 * doubled, negative ones removed). */
static lv_status envelope(const double *x, size_t n, double *env, double *phase, lv_error *err) {
  size_t nh = n / 2 + 1;
  fftw_complex *X = fftw_malloc(n * sizeof *X);
  double *in = fftw_malloc(n * sizeof *in);
  if (!X || !in) {
    fftw_free(X);
    fftw_free(in);
    return lv_error_set(err, LV_ERR_NOMEM, "decay: out of memory");
  }
  memcpy(in, x, n * sizeof *in);
  lv_signal_fft_planner_lock();
  fftw_plan p1 = fftw_plan_dft_r2c_1d((int)n, in, X, FFTW_ESTIMATE);
  fftw_plan p2 = fftw_plan_dft_1d((int)n, X, X, FFTW_BACKWARD, FFTW_ESTIMATE);
  lv_signal_fft_planner_unlock();
  fftw_execute(p1);
  for (size_t k = 1; k < nh; k++)
    if (!(n % 2 == 0 && k == n / 2)) X[k] *= 2.0;
  for (size_t k = nh; k < n; k++) X[k] = 0.0;
  fftw_execute(p2);
  for (size_t i = 0; i < n; i++) {
    env[i] = cabs(X[i]) / (double)n;
    double ph = carg(X[i]);
    if (i > 0) ph += 2.0 * M_PI * round((phase[i - 1] - ph) / (2.0 * M_PI));
    phase[i] = ph;
  }
  lv_signal_fft_planner_lock();
  fftw_destroy_plan(p1);
  fftw_destroy_plan(p2);
  lv_signal_fft_planner_unlock();
  fftw_free(X);
  fftw_free(in);
  return LV_OK;
}

/* Burg spectral peak of the window in [fmin, fmax], refined by a parabola through the
 * log-density of the three grid points around the maximum. */
static lv_status burg_peak(const double *w, size_t nw, double fs, int order, double fmin,
                           double fmax, double *fpk, lv_error *err) {
  enum { NG = 8192 };
  double *xc = malloc(nw * sizeof *xc), *a = malloc(((size_t)order + 1) * sizeof *a);
  double *f = malloc(NG * sizeof *f), *p = malloc(NG * sizeof *p), v;
  lv_status st = LV_OK;
  if (!xc || !a || !f || !p) st = lv_error_set(err, LV_ERR_NOMEM, "decay: out of memory");
  if (st == LV_OK) {
    memcpy(xc, w, nw * sizeof *xc);
    lv_signal_detrend_apply(LV_SIGNAL_DETREND_MEAN, xc, nw);
    st = lv_signal_burg(xc, nw, order, a, &v, NULL, NULL, err);
  }
  for (size_t j = 0; j < NG; j++) f[j] = fmin + (fmax - fmin) * (double)j / (NG - 1);
  if (st == LV_OK) st = lv_signal_burg_psd(a, order, v, fs, f, NG, p, err);
  if (st == LV_OK) {
    size_t jm = 0;
    for (size_t j = 1; j < NG; j++)
      if (p[j] > p[jm]) jm = j;
    double fp = f[jm];
    if (jm > 0 && jm + 1 < NG && p[jm - 1] > 0 && p[jm + 1] > 0) {
      double l0 = log(p[jm - 1]), l1 = log(p[jm]), l2 = log(p[jm + 1]);
      double den = l0 - 2.0 * l1 + l2;
      if (den < 0.0) fp += 0.5 * (l0 - l2) / den * (f[1] - f[0]);
    }
    if (jm == 0 || jm == NG - 1)
      st = lv_error_set(err, LV_ERR_NUMERIC,
                        "decay: the spectrum has its maximum at the edge of the band searched "
                        "(%g Hz in %g..%g Hz): give --fmin/--fmax around the mode", fp, fmin,
                        fmax);
    *fpk = fp;
  }
  free(xc);
  free(a);
  free(f);
  free(p);
  return st;
}

lv_status lv_identify_decay(const double *x, size_t n, double fs,
                            const lv_identify_decay_opts *opts, lv_identify_decay_result *res,
                            lv_error *err) {
  lv_identify_decay_opts o;
  if (opts) o = *opts; else lv_identify_decay_opts_default(&o);
  memset(res, 0, sizeof *res);
  if (!(fs > 0.0)) return lv_error_set(err, LV_ERR_INPUT, "decay: sampling rate must be > 0");
  if (n < 64)
    return lv_error_set(err, LV_ERR_INPUT, "decay: %zu samples; a decay needs at least 64", n);
  for (size_t i = 0; i < n; i++)
    if (!isfinite(x[i]))
      return lv_error_set(err, LV_ERR_INPUT, "decay: sample %zu is not finite", i + 1);
  if (!(o.floor > 0.0 && o.floor < 1.0))
    return lv_error_set(err, LV_ERR_INPUT, "decay: floor %g must be in (0, 1)", o.floor);

  /* window: by default from the largest excursion (the impact or the stop) to the end */
  double mean = 0.0;
  for (size_t i = 0; i < n; i++) mean += x[i];
  mean /= (double)n;
  size_t i0 = 0, i1 = n;
  if (isfinite(o.from)) {
    if (o.from < 0.0 || o.from * fs >= (double)n)
      return lv_error_set(err, LV_ERR_INPUT, "decay: --from %g s is outside the record (0..%g s)",
                          o.from, (double)(n - 1) / fs);
    i0 = (size_t)ceil(o.from * fs);
  } else {
    for (size_t i = 1; i < n; i++)
      if (fabs(x[i] - mean) > fabs(x[i0] - mean)) i0 = i;
  }
  if (isfinite(o.to)) {
    if (o.to * fs <= (double)i0)
      return lv_error_set(err, LV_ERR_INPUT, "decay: --to %g s is not after the start %g s",
                          o.to, (double)i0 / fs);
    i1 = (size_t)floor(o.to * fs) + 1;
    if (i1 > n) i1 = n;
  }
  size_t nw = i1 - i0;
  double wmean = 0.0;
  for (size_t i = i0; i < i1; i++) wmean += x[i];
  wmean /= (double)(nw ? nw : 1);
  double fz = 0.0;
  if (nw >= 64) {
    lv_status st0 = rough_frequency(x + i0, nw, fs, &fz, err);
    if (st0 != LV_OK) return st0;
  }
  if (nw < 64 || !(fz > 0.0) || (double)nw < 3.0 * fs / fz)
    return lv_error_set(err, LV_ERR_INPUT,
                        "decay: the window %g..%g s is too short: it must hold at least 3 "
                        "periods and 64 samples", (double)i0 / fs, (double)i1 / fs);
  res->t_from = (double)i0 / fs;
  res->t_to = (double)(i1 - 1) / fs;

  /* frequency: Burg spectrum of the window, decimated so that the mode is well resolved */
  double fmin = isfinite(o.fmin) ? o.fmin : 0.5 * fz;
  double fmax_req = isfinite(o.fmax) ? o.fmax : 2.0 * fz;
  if (fmax_req > 0.5 * fs) fmax_req = 0.5 * fs;
  if (!(fmin >= 0.0 && fmin < fmax_req))
    return lv_error_set(err, LV_ERR_INPUT, "decay: band %g..%g Hz is empty", fmin, fmax_req);
  int q = lv_signal_decimation_factor(fs, fmax_req);
  if ((size_t)q * 64 > nw) q = (int)(nw / 64) > 1 ? (int)(nw / 64) : 1;
  double *xd = NULL, *z = NULL, *env = NULL, *phase = NULL;
  size_t nd = n;
  lv_status st = LV_OK;
  const double *xa = x;
  if (q > 1) {
    st = lv_signal_decimate(x, n, q, &xd, &nd, err);
    xa = xd;
  }
  double fsa = fs / q;
  size_t j0 = i0 / (size_t)q, j1 = (i1 + (size_t)q - 1) / (size_t)q;
  if (j1 > nd) j1 = nd;
  int order = o.burg_order;
  if ((size_t)order >= (j1 - j0) / 3) order = (int)((j1 - j0) / 3);
  if (order < 2) order = 2;
  double fpk = NAN;
  if (st == LV_OK)
    st = burg_peak(xa + j0, j1 - j0, fsa, order, fmin, fmax_req < 0.5 * fsa ? fmax_req : 0.5 * fsa,
                   &fpk, err);
  res->decimation = q;
  res->burg_frequency_hz = fpk;
  free(xd);
  if (st != LV_OK) return st;

  /* isolate the mode: zero-phase band-pass of the whole record (no transient at the window) */
  z = malloc(n * sizeof *z);
  env = malloc(nw * sizeof *env);
  phase = malloc(nw * sizeof *phase);
  if (!z || !env || !phase) st = lv_error_set(err, LV_ERR_NOMEM, "decay: out of memory");
  if (st == LV_OK && o.bandpass) {
    double f1 = fpk / 1.6, f2 = fpk * 1.6;
    if (f2 > 0.45 * fs) f2 = 0.45 * fs;
    lv_signal_sos sos = {0};
    st = lv_signal_butter(2, LV_SIGNAL_BANDPASS, f1, f2, fs, &sos, err);
    if (st == LV_OK) st = lv_signal_filtfilt(&sos, x, n, z, err);
    lv_signal_sos_free(&sos);
  } else if (st == LV_OK) {
    for (size_t i = 0; i < n; i++) z[i] = x[i] - wmean;
  }
  double period = 1.0 / fpk;
  /* logarithmic decrement: positive peaks, at least 0.6 periods apart, parabolic refinement */
  size_t cap = (size_t)((double)nw / (0.6 * period * fs)) + 2, np = 0;
  double *tp = st == LV_OK ? malloc(cap * sizeof *tp) : NULL;
  double *ap = st == LV_OK ? malloc(cap * sizeof *ap) : NULL;
  if (st == LV_OK && (!tp || !ap)) st = lv_error_set(err, LV_ERR_NOMEM, "decay: out of memory");
  double amax = 0.0;
  for (size_t i = i0 + 1; st == LV_OK && i + 1 < i1; i++) {
    if (!(z[i] > 0.0 && z[i] > z[i - 1] && z[i] >= z[i + 1])) continue;
    double den = z[i - 1] - 2.0 * z[i] + z[i + 1], d = 0.0, a = z[i];
    if (den < 0.0) {
      d = 0.5 * (z[i - 1] - z[i + 1]) / den;
      a = z[i] - 0.25 * (z[i - 1] - z[i + 1]) * d;
    }
    double t = ((double)i + d) / fs;
    if (np > 0 && t - tp[np - 1] < 0.6 * period) {
      if (a > ap[np - 1]) {
        tp[np - 1] = t;
        ap[np - 1] = a;
      }
    } else if (np < cap) {
      tp[np] = t;
      ap[np] = a;
      np++;
    }
  }
  /* The band-pass rings for about 3 periods after a discontinuity such as the impact (its
   * lowest poles lose 75 % per period of the mode): skip the peaks there. */
  double t_skip = 0.0;
  if (o.bandpass) {
    size_t im = 0;
    for (size_t i = 1; i < n; i++)
      if (fabs(x[i] - mean) > fabs(x[im] - mean)) im = i;
    t_skip = (double)im / fs + 3.0 * period;
  }
  size_t k0 = 0;
  while (k0 < np && tp[k0] < t_skip) k0++;
  for (size_t k = k0; k < np; k++) amax = fmax(amax, ap[k]);
  while (k0 < np && ap[k0] < 0.999 * amax) k0++; /* start at the largest peak */
  size_t k1 = k0;
  while (k1 < np && ap[k1] >= o.floor * amax) k1++;
  size_t kp = k1 - k0;
  if (st == LV_OK && kp < 3)
    st = lv_error_set(err, LV_ERR_INPUT,
                      "decay: only %zu cycles above %g of the largest peak in %g..%g s; a "
                      "decrement needs at least 3 (window too short, or the record is noise)",
                      kp, o.floor, res->t_from, res->t_to);
  if (st == LV_OK) {
    double *la = malloc(kp * sizeof *la);
    if (!la) st = lv_error_set(err, LV_ERR_NOMEM, "decay: out of memory");
    for (size_t k = 0; la && k < kp; k++) la[k] = log(ap[k0 + k]);
    if (la) {
      double c0, c1, c00, c01, c11, ss;
      gsl_fit_linear(tp + k0, 1, la, 1, kp, &c0, &c1, &c00, &c01, &c11, &ss);
      double td = (tp[k1 - 1] - tp[k0]) / (double)(kp - 1);
      double delta = -c1 * td;
      res->zeta_logdec = delta / sqrt(4.0 * M_PI * M_PI + delta * delta);
      res->peak_frequency_hz = 1.0 / td;
      /* a decay is a straight line in ln A; noise or beating scatters it */
      if (sqrt(ss / (double)kp) > 0.3)
        st = lv_error_set(err, LV_ERR_NUMERIC,
                          "decay: the peak amplitudes in %g..%g s do not decay exponentially "
                          "(rms deviation %.2f in ln A from the fitted line): no free decay of "
                          "one mode found; choose the window (--from/--to) or the band "
                          "(--fmin/--fmax)", tp[k0], tp[k1 - 1], sqrt(ss / (double)kp));
      double s = 0.0, s2 = 0.0;
      for (size_t k = 0; k + 1 < kp; k++) {
        double dk = la[k] - la[k + 1];

        double zk = dk / sqrt(4.0 * M_PI * M_PI + dk * dk);
        s += zk;
        s2 += zk * zk;
      }
      double m1 = s / (double)(kp - 1);
      res->zeta_logdec_std = kp > 2 ? sqrt(fmax(0.0, (s2 - (double)(kp - 1) * m1 * m1) /
                                                         (double)(kp - 2)))
                                    : (double)NAN;
      res->n_peaks = kp;
      free(la);
    }
  }
  /* envelope: ln |analytic signal| is a straight line of slope -zeta omega_n; fitted from one
   * period after the largest peak to one period before it falls below the floor */
  if (st == LV_OK) st = envelope(z + i0, nw, env, phase, err);
  if (st == LV_OK) {
    size_t per = (size_t)ceil(period * fs);
    size_t e0 = (size_t)llround(tp[k0] * fs) - i0 + per, e1 = e0;
    double emax = 0.0;
    for (size_t i = e0; i < nw; i++) emax = fmax(emax, env[i]);
    while (e1 < nw && env[e1] >= o.floor * emax) e1++;
    e1 = e1 > e0 + per ? e1 - per : e0;
    if (e1 < e0 + 2 * per) {
      st = lv_error_set(err, LV_ERR_INPUT,
                        "decay: the envelope stays above the floor for less than 2 periods; "
                        "the window %g..%g s is too short", res->t_from, res->t_to);
    } else {
      size_t ne = e1 - e0;
      double *te = malloc(ne * sizeof *te), *le = malloc(ne * sizeof *le);
      if (!te || !le) st = lv_error_set(err, LV_ERR_NOMEM, "decay: out of memory");
      for (size_t i = 0; te && le && i < ne; i++) {
        te[i] = (double)(e0 + i) / fs;
        le[i] = log(env[e0 + i]);
      }
      if (st == LV_OK) {
        double c0, c1, c00, c01, c11, ss;
        gsl_fit_linear(te, 1, phase + e0, 1, ne, &c0, &c1, &c00, &c01, &c11, &ss);
        double wd = fabs(c1);
        res->frequency_hz = wd / (2.0 * M_PI);
        gsl_fit_linear(te, 1, le, 1, ne, &c0, &c1, &c00, &c01, &c11, &ss);
        double sigma = -c1;
        res->zeta_envelope = sigma / sqrt(sigma * sigma + wd * wd);
        res->zeta_envelope_se = sqrt(c11) / sqrt(sigma * sigma + wd * wd);
      }
      free(te);
      free(le);
    }
  }
  if (st == LV_OK) {
    res->damping_ratio = 0.5 * (res->zeta_logdec + res->zeta_envelope);
    res->spread = fabs(res->zeta_logdec - res->zeta_envelope);
    res->natural_frequency_hz = res->frequency_hz / sqrt(1.0 - res->damping_ratio * res->damping_ratio);
  }
  free(tp);
  free(ap);
  free(z);
  free(env);
  free(phase);
  return st;
}
