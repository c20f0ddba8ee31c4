/* Signal analysis: Butterworth filters (second-order sections), zero-phase
 * filtering, decimation, Welch and Burg power spectral densities, Burg and
 * short-time-FFT spectrograms.
 *
 * Plain signals only: samples, sampling rates (Hz) and frequencies (Hz). This
 * module knows nothing about lifts. Methods, scaling conventions and the GNU
 * Octave cross-checks are described in docs/signal-analysis.md.
 *
 * Conventions
 * - PSDs are one-sided densities in (unit)^2/Hz: integrating over [0, fs/2]
 *   gives the variance of the signal. Welch follows Octave's pwelch exactly
 *   (the DC bin, and the Nyquist bin of an even FFT, are not doubled); the AR
 *   (Burg) density is a continuous function, 2 * var / (fs |A(f)|^2), doubled
 *   everywhere as Octave's pburg does.
 * - Filters are second-order sections (SOS), one row [b0 b1 b2 1 a1 a2] per
 *   section, the same layout as Octave's zp2sos/sosfilt. Sections are robust
 *   for high orders and cut-offs far below fs/2 where [b, a] polynomials lose
 *   all precision.
 * - Arrays are caller-owned unless a function says it allocates; what the
 *   library allocates is released with the matching _free function (or free()
 *   for plain double arrays, as documented).
 * - Plan objects (Welch, AR spectrum) wrap FFTW plans: create once, execute
 *   many times. FFTW's planner is not thread-safe, so create plans from one
 *   thread; executing different plans concurrently is safe. */
#ifndef LIFTVIB_SIGNAL_H
#define LIFTVIB_SIGNAL_H

#include <stddef.h>

#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- windows */

typedef enum {
  LV_SIGNAL_WINDOW_RECT = 0,
  LV_SIGNAL_WINDOW_HANN,     /* 0.5 - 0.5 cos */
  LV_SIGNAL_WINDOW_HAMMING,  /* 0.54 - 0.46 cos */
  LV_SIGNAL_WINDOW_BLACKMAN  /* 0.42 - 0.5 cos + 0.08 cos 2 */
} lv_signal_window;

/* Fills w[0..n-1]. Symmetric windows (periodic = 0) divide the phase by n-1,
 * as Octave's hann(n), hamming(n), blackman(n); periodic windows divide by n,
 * as hann(n, "periodic"). n = 1 gives w = 1. */
lv_status lv_signal_window_fill(lv_signal_window type, int periodic, size_t n, double *w,
                                lv_error *err);
/* Parses "rect"/"rectangular"/"boxcar", "hann"/"hanning", "hamming", "blackman". */
lv_status lv_signal_window_parse(const char *name, lv_signal_window *type, lv_error *err);

typedef enum {
  LV_SIGNAL_DETREND_NONE = 0,
  LV_SIGNAL_DETREND_MEAN,   /* subtract the mean */
  LV_SIGNAL_DETREND_LINEAR  /* subtract the least-squares straight line */
} lv_signal_detrend;

/* In-place detrending of x[0..n-1]. */
void lv_signal_detrend_apply(lv_signal_detrend type, double *x, size_t n);

/* 10 log10(p): a density in (unit)^2/Hz expressed in dB re 1 (unit)^2/Hz.
 * p = 0 gives -inf. */
double lv_signal_db(double p);
/* In place over an array. */
void lv_signal_db_array(double *p, size_t n);

/* ---------------------------------------------------------------- filters */

typedef enum { LV_SIGNAL_LOWPASS = 0, LV_SIGNAL_HIGHPASS, LV_SIGNAL_BANDPASS } lv_signal_band;

typedef struct {
  size_t nsections; /* rows of coef */
  int order;        /* number of poles of the whole filter */
  double *coef;     /* nsections x 6, row-major: b0 b1 b2 1 a1 a2 */
  /* NULL, or nsections x 5: the same sections in delta-operator form (delta = z - 1),
   * [d c1 c0 alpha1 alpha0] for H = d + (c1 delta + c0) / (delta^2 + alpha1 delta + alpha0),
   * with alpha computed from the poles (alpha0 = |1 - p|^2). Set by lv_signal_butter; the
   * filters use it when present. Far below fs the poles crowd z = 1 and a1, a2 no longer
   * resolve them (at 1e-6 fs, Im(p)^2 = 4e-17 is below the rounding of a2), while the delta
   * form keeps full relative precision and sums only small increments. */
  double *delta;
} lv_signal_sos;

/* Digital Butterworth filter by the bilinear transform with pre-warping, so
 * that the -3 dB points fall exactly on the requested frequencies.
 *   type LOWPASS / HIGHPASS: cut-off f1 (Hz), f2 ignored; `order` poles.
 *   type BANDPASS: pass band [f1, f2] (Hz); 2 * `order` poles, as Octave's
 *   butter(order, [w1 w2]).
 * Requires order >= 1 and 0 < f1 (< f2) < fs/2. sos->coef is allocated;
 * release with lv_signal_sos_free. Sections are ordered with the poles
 * closest to the unit circle last. Each section has unit gain at the pass-band
 * reference frequency (DC, Nyquist, or the band centre), which is exactly the
 * gain of the whole filter there. */
lv_status lv_signal_butter(int order, lv_signal_band type, double f1, double f2, double fs,
                           lv_signal_sos *sos, lv_error *err);
void lv_signal_sos_free(lv_signal_sos *sos);

/* Zeros, poles and gain of the same design (as Octave's [z, p, k] = butter):
 * arrays of npoles = order (low/high) or 2*order (band) entries, real and
 * imaginary parts separately. Any output may be NULL except npoles. Call with
 * all arrays NULL to learn *npoles. */
lv_status lv_signal_butter_zpk(int order, lv_signal_band type, double f1, double f2, double fs,
                               double *z_re, double *z_im, double *p_re, double *p_im,
                               double *gain, size_t *npoles, lv_error *err);

/* Complex frequency response H(exp(j 2 pi f / fs)) of the cascade. */
void lv_signal_sos_freqz(const lv_signal_sos *sos, double f, double fs, double *re, double *im);

/* Causal filtering, transposed direct form II per section (the delta-operator
 * form when sos->delta is set). y may equal x.
 * state: NULL (zero initial state), or 2 * nsections values used as initial
 * conditions and replaced by the final ones (so a long signal can be fed in
 * pieces). */
lv_status lv_signal_sosfilt(const lv_signal_sos *sos, const double *x, size_t n, double *y,
                            double *state, lv_error *err);

/* Zero-phase forward-backward filtering (magnitude |H|^2, no phase), matching
 * Octave's filtfilt: the signal is extended at both ends by odd reflection
 * (2 x[0] - x[padlen..1], and likewise at the end) with padlen = 3 * order,
 * each pass starts from the steady state of the filter for a constant input
 * equal to the first sample of the extended signal, and the extension is
 * dropped at the end. Requires n > 3 * order. y may equal x. */
lv_status lv_signal_filtfilt(const lv_signal_sos *sos, const double *x, size_t n, double *y,
                             lv_error *err);

/* Decimation by an integer factor: zero-phase anti-alias low-pass (8-pole
 * Butterworth, cut-off 0.8 of the new Nyquist frequency 0.4 fs/factor, applied
 * with lv_signal_filtfilt, so 16 poles in effect), then every factor-th
 * sample starting with x[0] (sample i of the result is at time i*factor/fs).
 * factor = 1 copies. *y is allocated with malloc (free it), *ny = ceil(n /
 * factor). Requires n > 24 when factor > 1. */
lv_status lv_signal_decimate(const double *x, size_t n, int factor, double **y, size_t *ny,
                             lv_error *err);

/* Automatic decimation factor for analysing the band [0, fmax] of a signal
 * sampled at fs: the largest q >= 1 with fs / q >= 4 fmax. With the anti-alias
 * filter above, the band is passed within 0.005 dB and whatever could fold
 * into it is attenuated by more than 80 dB. 16384 Hz and 128 Hz give q = 32
 * (512 Hz). */
int lv_signal_decimation_factor(double fs, double fmax);

/* ------------------------------------------------------------------ Welch */

typedef struct {
  size_t segment;           /* samples per segment (>= 2) */
  double overlap;           /* fraction in [0, 1): overlap = floor(segment * overlap) samples */
  lv_signal_window window;  /* default Hann */
  int periodic;             /* 0: symmetric window (default, as Octave hann(n)) */
  lv_signal_detrend detrend;/* per segment; default MEAN */
  size_t nfft;              /* FFT length >= segment (zero padding); 0 means segment */
  size_t max_bytes;         /* memory budget of the plan and result; 0: LV_MAX_MEMORY_DEFAULT */
} lv_signal_welch_opts;

/* Bytes a Welch plan and its result take (window, FFT buffers, f and psd), checked against
 * opts->max_bytes before anything is allocated. */
double lv_signal_welch_bytes(const lv_signal_welch_opts *opts);

/* segment 256, overlap 0.5, Hann symmetric, detrend mean, nfft = segment. */
void lv_signal_welch_opts_default(lv_signal_welch_opts *opts);

typedef struct lv_signal_welch_plan lv_signal_welch_plan;

lv_status lv_signal_welch_plan_create(const lv_signal_welch_opts *opts,
                                      lv_signal_welch_plan **plan, lv_error *err);
void lv_signal_welch_plan_free(lv_signal_welch_plan *plan);
/* Number of one-sided frequencies: nfft/2 + 1; bin k is at k fs / nfft. */
size_t lv_signal_welch_plan_nfreq(const lv_signal_welch_plan *plan);
/* Averaged modified periodogram of x[0..n-1] (n >= segment) into
 * psd[0..nfreq-1], (unit)^2/Hz: sum |FFT(w x_seg)|^2 / (K fs sum w^2), with
 * the non-DC, non-Nyquist bins doubled. *nseg (may be NULL) receives K.
 * Segments start at 0, step, 2 step, ... (step = segment - overlap) while they
 * fit; trailing samples that do not fill a segment are not used (as pwelch). */
lv_status lv_signal_welch_execute(lv_signal_welch_plan *plan, const double *x, size_t n,
                                  double fs, double *psd, size_t *nseg, lv_error *err);

/* One-shot convenience: allocates *f and *psd (free them) of *nf entries. */
lv_status lv_signal_welch(const double *x, size_t n, double fs, const lv_signal_welch_opts *opts,
                          double **f, double **psd, size_t *nf, lv_error *err);

/* ------------------------------------------------------------------- Burg */

/* Burg's method: AR model x[t] + a1 x[t-1] + ... + ap x[t-p] = e[t], fitted by
 * minimising the sum of forward and backward prediction error powers with the
 * reflection coefficients constrained to |k| <= 1 (a stable model). Same
 * recursion as Octave's arburg:
 *   a[0..order] receives [1 a1 ... ap]; *noise_var the final prediction error
 *   power (Octave's second output, starting from sum x^2 / n; the mean is NOT
 *   removed); refl[0..order-1] (may be NULL) the reflection coefficients.
 *   work: NULL (allocates) or 2 n doubles reused across calls.
 * Requires 1 <= order < n. O(order * n) operations. A zero denominator (an
 * all-zero or fully predicted signal) gives k = 0 for the remaining stages. */
lv_status lv_signal_burg(const double *x, size_t n, int order, double *a, double *noise_var,
                         double *refl, double *work, lv_error *err);

/* AR spectrum, one-sided density 2 noise_var / (fs |A(exp(j 2 pi f / fs))|^2)
 * in (unit)^2/Hz, at arbitrary frequencies freq[0..nf-1] (Hz, in [0, fs/2]),
 * by direct evaluation of the polynomial (cost nf * order). Equals Octave's
 * pburg(x, p, freq, fs) / ar_psd(a, v, freq, fs). */
lv_status lv_signal_burg_psd(const double *a, int order, double noise_var, double fs,
                             const double *freq, size_t nf, double *psd, lv_error *err);

/* The same on the FFT grid f_k = k fs / nfft, k = 0 .. nbins-1 (nbins <=
 * nfft/2 + 1), by one real FFT of the zero-padded coefficients: a plan made
 * once for a given nfft and maximum order. Equals Octave's pburg(x, p, nfft/2,
 * fs) on its bins. */
typedef struct lv_signal_arpsd_plan lv_signal_arpsd_plan;
lv_status lv_signal_arpsd_plan_create(size_t nfft, int max_order, lv_signal_arpsd_plan **plan,
                                      lv_error *err);
void lv_signal_arpsd_plan_free(lv_signal_arpsd_plan *plan);
lv_status lv_signal_arpsd_execute(lv_signal_arpsd_plan *plan, const double *a, int order,
                                  double noise_var, double fs, size_t nbins, double *psd,
                                  lv_error *err);

/* ------------------------------------------------------------ spectrograms */

typedef enum { LV_SIGNAL_SPEC_BURG = 0, LV_SIGNAL_SPEC_STFT } lv_signal_spec_method;

typedef struct {
  lv_signal_spec_method method;
  size_t block;            /* samples per block at the analysis rate (default 200) */
  double overlap;          /* fraction in [0, 1) (default 0.9); step = block - floor(block*overlap) */
  int order;               /* Burg AR order (default 150), < block */
  double fmax;             /* upper band edge in Hz; <= 0 means fs/2 of the input (no decimation) */
  int decimation;          /* 0: automatic (lv_signal_decimation_factor), else the factor to use */
  size_t nfft;             /* frequency grid: bins k fs_a / nfft; 0: automatic (see below) */
  lv_signal_window window; /* STFT window (default Hann); Burg uses none */
  lv_signal_detrend detrend; /* per block before analysis (default MEAN) */
  size_t max_bytes;        /* memory budget of the result; 0: LV_MAX_MEMORY_DEFAULT */
} lv_signal_spec_opts;

/* Burg, block 200, overlap 0.9, order 150 (the reference thesis's settings),
 * fmax 0 (full band), automatic decimation and grid, Hann, detrend mean. */
void lv_signal_spec_opts_default(lv_signal_spec_opts *opts);

/* A spectrogram: nt blocks x nf frequencies, row-major psd[i * nf + j] at time
 * t[i] (block centre, s, measured from the first input sample) and frequency
 * f[j] (Hz), one-sided density in (unit)^2/Hz. */
typedef struct {
  size_t nt, nf;
  double *t, *f, *psd;
  double fs_analysis; /* sampling rate after decimation: fs / decimation */
  int decimation;     /* factor actually used (1 = none) */
  size_t nfft;        /* grid actually used: f[j] = j fs_analysis / nfft */
  size_t step;        /* block step in analysis samples */
} lv_signal_spectrogram;

/* Decimates (when fmax is well below fs/2: factor from opts->decimation or
 * lv_signal_decimation_factor; the factor used is reported in out->decimation
 * and out->fs_analysis), cuts blocks, and evaluates each block's spectrum on
 * the grid f_j = j fs_a / nfft for f_j <= fmax (all bins up to fs_a/2 when
 * fmax <= 0). Automatic nfft: the smallest power of two >= 2 * block with at
 * least 256 bins in [0, fmax]. Burg blocks: density 2 v / (fs_a |A|^2).
 * STFT blocks: a one-segment Welch periodogram of the windowed block,
 * zero-padded to nfft. Release with lv_signal_spectrogram_free. */
lv_status lv_signal_spectrogram_compute(const double *x, size_t n, double fs,
                                        const lv_signal_spec_opts *opts,
                                        lv_signal_spectrogram *out, lv_error *err);
void lv_signal_spectrogram_free(lv_signal_spectrogram *s);

/* Shorthands for the two methods with the other options at their defaults. */
lv_status lv_signal_spectrogram_burg(const double *x, size_t n, double fs, size_t block,
                                     double overlap, int order, double fmax,
                                     lv_signal_spectrogram *out, lv_error *err);
lv_status lv_signal_spectrogram_stft(const double *x, size_t n, double fs, size_t block,
                                     double overlap, lv_signal_window window, double fmax,
                                     lv_signal_spectrogram *out, lv_error *err);

/* ---- the PSD of one series as `liftvib psd` computes it ------------------------------- */

typedef struct {
  int burg;                 /* nonzero: Burg AR spectrum; 0: Welch (default) */
  int order;                /* Burg AR order (150) */
  double overlap;           /* Welch overlap fraction (0.5) */
  lv_signal_window window;  /* Welch window (hann) */
  size_t nfft;              /* frequency grid k fs/nfft; 0: Welch the segment, Burg 4096 */
  double fmax;              /* > 0: decimate to the band 0..fmax first and cut there */
  size_t max_bytes;         /* memory budget; 0: LV_MAX_MEMORY_DEFAULT */
} lv_signal_psd_opts;

typedef struct {
  double *f, *psd, *db;     /* nf frequencies (Hz), densities, dB re 1 (unit)^2/Hz */
  size_t nf;
  size_t bins;              /* bins of the grid before the cut at fmax */
  size_t n;                 /* samples analysed (after decimation) */
  double fs;                /* their rate */
  int decimation;           /* the factor applied (1: none) */
  size_t segment;           /* Welch segment used (0 for Burg) */
  double resolution;        /* bin width, Hz */
} lv_signal_psd;

void lv_signal_psd_opts_default(lv_signal_psd_opts *o);
/* The default Welch segment for series of at least n_min samples at fs: the largest power of
 * two <= n/4 (at most 65536) of the samples left after the decimation fmax implies. */
lv_status lv_signal_psd_segment(size_t n_min, double fs, double fmax, size_t *segment,
                                lv_error *err);
/* PSD of x[0..n-1] at fs with the Welch segment `segment`; `label` names the series in
 * messages (a constant series is LV_ERR_INPUT: its PSD is zero). Free with lv_signal_psd_free
 * (also after a failure). */
lv_status lv_signal_psd_compute(const double *x, size_t n, double fs, const lv_signal_psd_opts *o,
                                size_t segment, const char *label, lv_signal_psd *out,
                                lv_error *err);
void lv_signal_psd_free(lv_signal_psd *p);

/* The sampling rate of n samples (at least 2) stamped t[0..n-1] (s): fs_given when > 0 (t0
 * then 0, t unused), else 1 / the mean step, each step within 1 % of it (uniform sampling);
 * t0 the first stamp. `file` and `time_column` name the input in messages (with fs_given,
 * where no time column is read, pass the value column's name). */
lv_status lv_signal_sampling(const double *t, size_t n, double fs_given, const char *file,
                             const char *time_column, double *fs, double *t0, lv_error *err);

/* FFTW's planner is not thread-safe: liftvib creates and destroys every FFTW plan between
 * these two calls (one process-wide lock); code that plans its own FFTs beside liftvib's
 * threads should do the same. */
void lv_signal_fft_planner_lock(void);
void lv_signal_fft_planner_unlock(void);

/* ------------------------------------------------------------ time column */

/* Checks the time column t[0..n-1] of a recording: at least min_n (>= 2) rows, finite,
 * strictly increasing and, when uniform_tol > 0, every step within uniform_tol of the mean
 * step (relative). Bad input names the file, the column and the cause: no data, a single
 * row or too few samples; all time stamps equal (a constant column); a repeated time
 * stamp; time going back at a row, or a whole column in reverse order; a non-uniform step. */
lv_status lv_signal_time_check(const double *t, size_t n, size_t min_n, double uniform_tol,
                               const char *file, const char *column, lv_error *err);

#ifdef __cplusplus
}
#endif
#endif
