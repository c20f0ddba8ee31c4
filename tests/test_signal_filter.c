/* Butterworth design, causal and zero-phase filtering, decimation.
 * Independent references: the analog Butterworth response evaluated directly
 * (the bilinear transform with pre-warping maps it exactly onto the digital
 * one), steady-state sinusoid responses, and GNU Octave's butter, filtfilt and
 * sosfilt (one batched Octave run). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "liftvib/signal.h"
#include "test_signal_octave.h"
#include "test_support.h"

#define EPS 2.220446049250313e-16
#define J CMPLX(0.0, 1.0)

/* |a - b| <= tol */
#define assert_abs(a, b, tol)                                                                    \
  do {                                                                                          \
    double a_ = (a), b_ = (b);                                                                  \
    if (!(fabs(a_ - b_) <= (tol))) fail_msg("%s = %.17g, expected %.17g +- %g", #a, a_, b_, (double)(tol)); \
  } while (0)

/* Analog prototype response at the pre-warped frequency, with the digital
 * frequency f: H_d(exp(j w)) = H_a(j tan(w / 2)) exactly (T = 2). */
static double complex analog_response(int n, lv_signal_band type, double f1, double f2,
                                      double f, double fs) {
  double W = tan(TS_PI * f / fs), w1 = tan(TS_PI * f1 / fs), w2 = tan(TS_PI * f2 / fs);
  double complex s = J * W, sl; /* s mapped to the low-pass prototype variable */
  if (type == LV_SIGNAL_LOWPASS)
    sl = s / w1;
  else if (type == LV_SIGNAL_HIGHPASS)
    sl = w1 / s;
  else
    sl = (s * s + w1 * w2) / (s * (w2 - w1));
  double complex h = 1.0;
  for (int k = 1; k <= n; k++) h /= (sl - cexp(J * TS_PI * (2.0 * k + n - 1) / (2.0 * n)));
  return h;
}

static void check_against_analog(int n, lv_signal_band type, double f1, double f2, double fs,
                                 double tol) {
  lv_signal_sos sos;
  lv_error e;
  assert_int_equal(lv_signal_butter(n, type, f1, f2, fs, &sos, &e), LV_OK);
  assert_int_equal(sos.order, type == LV_SIGNAL_BANDPASS ? 2 * n : n);
  for (int i = 1; i < 400; i++) {
    double f = 0.5 * fs * i / 400.0;
    double re, im;
    lv_signal_sos_freqz(&sos, f, fs, &re, &im);
    double complex ha = analog_response(n, type, f1, f2, f, fs);
    /* complex difference relative to max(|H|, 1e-6): covers magnitude and
     * phase; below -120 dB only the magnitude floor matters */
    double d = cabs((re + J * im) - ha), scale = fmax(cabs(ha), 1e-6);
    if (d > tol * scale)
      fail_msg("order %d type %d f1 %g: at %g Hz |dH| = %g, |H| = %g", n, (int)type, f1, f, d,
               cabs(ha));
  }
  lv_signal_sos_free(&sos);
}

static void test_butter_matches_analog(void **state) {
  (void)state;
  /* Tolerance: each section's coefficients are rounded (eps); the response
   * error is then about eps / |1 - p|^2 near clustered poles. For cut-offs of
   * 0.01 fs and above, |1 - p| > 0.03 and 1e-11 is a safe bound. */
  for (int n = 1; n <= 12; n++) {
    check_against_analog(n, LV_SIGNAL_LOWPASS, 100.0, 0.0, 1000.0, 1e-11);
    check_against_analog(n, LV_SIGNAL_HIGHPASS, 37.0, 0.0, 1000.0, 1e-11);
    check_against_analog(n, LV_SIGNAL_BANDPASS, 50.0, 180.0, 1000.0, 1e-11);
  }
  check_against_analog(20, LV_SIGNAL_LOWPASS, 400.0, 0.0, 1000.0, 1e-11);
  /* Extreme: 8 poles at 1 Hz sampled at 16384 Hz: |1 - p| ~ 4e-4, so the
   * coefficient rounding limit is eps / 1.6e-7 ~ 1.4e-9 per section. */
  check_against_analog(8, LV_SIGNAL_LOWPASS, 1.0, 0.0, 16384.0, 8 * 1.4e-9);
  check_against_analog(4, LV_SIGNAL_HIGHPASS, 1.0, 0.0, 16384.0, 4 * 1.4e-9);
}

static void test_butter_edges_and_phase(void **state) {
  (void)state;
  lv_signal_sos sos;
  double re, im;
  for (int n = 1; n <= 9; n++) {
    /* -3 dB at the cut-off and phase -n pi/4 (analog value, kept by the
     * pre-warped bilinear transform) */
    assert_int_equal(lv_signal_butter(n, LV_SIGNAL_LOWPASS, 200.0, 0.0, 1000.0, &sos, NULL), LV_OK);
    lv_signal_sos_freqz(&sos, 200.0, 1000.0, &re, &im);
    assert_close(hypot(re, im), sqrt(0.5), 1e-13, 0.0);
    double ph = atan2(im, re), want = -n * TS_PI / 4.0;
    assert_abs(remainder(ph - want, 2.0 * TS_PI), 0.0, 1e-12);
    lv_signal_sos_freqz(&sos, 0.0, 1000.0, &re, &im); /* unit DC gain */
    assert_close(re, 1.0, 1e-14, 0.0);
    lv_signal_sos_free(&sos);
    assert_int_equal(lv_signal_butter(n, LV_SIGNAL_HIGHPASS, 200.0, 0.0, 1000.0, &sos, NULL), LV_OK);
    lv_signal_sos_freqz(&sos, 200.0, 1000.0, &re, &im);
    assert_close(hypot(re, im), sqrt(0.5), 1e-13, 0.0);
    assert_abs(remainder(atan2(im, re) - n * TS_PI / 4.0, 2.0 * TS_PI), 0.0, 1e-12);
    lv_signal_sos_freqz(&sos, 500.0, 1000.0, &re, &im);
    assert_close(re, 1.0, 1e-14, 0.0);
    lv_signal_sos_free(&sos);
    /* band-pass: -3 dB at both edges, gain 1 with zero phase at the centre */
    assert_int_equal(lv_signal_butter(n, LV_SIGNAL_BANDPASS, 60.0, 240.0, 1000.0, &sos, NULL), LV_OK);
    lv_signal_sos_freqz(&sos, 60.0, 1000.0, &re, &im);
    assert_close(hypot(re, im), sqrt(0.5), 1e-13, 0.0);
    lv_signal_sos_freqz(&sos, 240.0, 1000.0, &re, &im);
    assert_close(hypot(re, im), sqrt(0.5), 1e-13, 0.0);
    double fc = 1000.0 / TS_PI * atan(sqrt(tan(TS_PI * 0.06) * tan(TS_PI * 0.24)));
    lv_signal_sos_freqz(&sos, fc, 1000.0, &re, &im);
    assert_close(re, 1.0, 1e-13, 0.0);
    assert_abs(im, 0.0, 1e-13);
    lv_signal_sos_free(&sos);
  }
}

static void test_sosfilt_sinusoid_and_state(void **state) {
  (void)state;
  lv_signal_sos sos;
  assert_int_equal(lv_signal_butter(6, LV_SIGNAL_LOWPASS, 50.0, 0.0, 1000.0, &sos, NULL), LV_OK);
  size_t n = 4000;
  double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y), *y2 = malloc(n * sizeof *y2);
  double f = 42.0, w = 2.0 * TS_PI * f / 1000.0, re, im;
  for (size_t i = 0; i < n; i++) x[i] = cos(w * (double)i);
  assert_int_equal(lv_signal_sosfilt(&sos, x, n, y, NULL, NULL), LV_OK);
  lv_signal_sos_freqz(&sos, f, 1000.0, &re, &im);
  /* steady state: |H| cos(w i + arg H); the start-up transient decays like
   * r^i with pole radius r < 0.86 here, so after 2000 samples it is < 1e-100 */
  for (size_t i = 2000; i < n; i++)
    assert_abs(y[i], hypot(re, im) * cos(w * (double)i + atan2(im, re)), 1e-12);
  /* feeding the signal in two pieces with the state carried over is identical */
  double st[2 * 8] = {0};
  assert_int_equal(lv_signal_sosfilt(&sos, x, 1234, y2, st, NULL), LV_OK);
  assert_int_equal(lv_signal_sosfilt(&sos, x + 1234, n - 1234, y2 + 1234, st, NULL), LV_OK);
  for (size_t i = 0; i < n; i++) assert_true(y2[i] == y[i]);
  /* zero-phase filtering: the interior of a passband or stopband sinusoid is
   * scaled by |H|^2 with no phase shift (edge transients decay within ~300
   * samples for these poles) */
  for (int c = 0; c < 2; c++) {
    double fr = c == 0 ? 30.0 : 70.0, wr = 2.0 * TS_PI * fr / 1000.0;
    for (size_t i = 0; i < n; i++) x[i] = sin(wr * (double)i + 0.3);
    assert_int_equal(lv_signal_filtfilt(&sos, x, n, y, NULL), LV_OK);
    lv_signal_sos_freqz(&sos, fr, 1000.0, &re, &im);
    double g = re * re + im * im;
    for (size_t i = 500; i < n - 500; i++) assert_abs(y[i], g * x[i], 1e-12);
  }
  /* a constant passes exactly: the initial states are the filter's steady state */
  for (size_t i = 0; i < n; i++) x[i] = 3.5;
  assert_int_equal(lv_signal_filtfilt(&sos, x, n, y, NULL), LV_OK);
  for (size_t i = 0; i < n; i++) assert_close(y[i], 3.5, 1e-13, 0.0);
  free(x);
  free(y);
  free(y2);
  lv_signal_sos_free(&sos);
}

static void test_decimate(void **state) {
  (void)state;
  /* 16384 Hz to 512 Hz (factor 32): anti-alias cut-off 0.4 * 512 = 204.8 Hz,
   * 8 poles, applied forward and backward: amplitude factor
   * 1 / (1 + (tan(pi f / fs) / tan(pi fc / fs))^16). */
  double fs = 16384.0;
  int q = lv_signal_decimation_factor(fs, 128.0);
  assert_int_equal(q, 32);
  size_t n = 16384 * 4;
  double *x = malloc(n * sizeof *x), *y;
  size_t ny;
  double freqs[] = {100.0, 128.0, 384.0, 450.0};
  for (int c = 0; c < 4; c++) {
    double f = freqs[c];
    for (size_t i = 0; i < n; i++) x[i] = cos(2.0 * TS_PI * f * (double)i / fs);
    assert_int_equal(lv_signal_decimate(x, n, q, &y, &ny, NULL), LV_OK);
    assert_int_equal(ny, n / 32);
    double r = tan(TS_PI * f / fs) / tan(TS_PI * 204.8 / fs);
    double g = 1.0 / (1.0 + pow(r, 16.0));
    /* interior samples: y[i] = g cos(2 pi f i q / fs); the edge transients of
     * the 16384 Hz filter last a few hundred input samples = ~20 output ones */
    double emax = 0.0;
    for (size_t i = 64; i < ny - 64; i++)
      emax = fmax(emax, fabs(y[i] - g * cos(2.0 * TS_PI * f * (double)(i * 32) / fs)));
    if (emax > 1e-9) fail_msg("decimate %g Hz: error %g (gain %g)", f, emax, g);
    /* 384 Hz folds onto 128 Hz: suppressed by > 80 dB as documented */
    if (f >= 384.0) assert_true(g < 1e-4);
    if (f <= 128.0) assert_true(g > 0.999); /* -0.005 dB at 128 Hz */
    free(y);
  }
  assert_int_equal(lv_signal_decimate(x, n, 1, &y, &ny, NULL), LV_OK);
  assert_int_equal(ny, n);
  assert_true(y[7] == x[7]);
  free(y);
  assert_int_equal(lv_signal_decimate(x, n, 3, &y, &ny, NULL), LV_OK);
  assert_int_equal(ny, (n + 2) / 3);
  free(y);
  free(x);
}

static void test_bad_input(void **state) {
  (void)state;
  lv_signal_sos sos;
  lv_error e;
  assert_int_equal(lv_signal_butter(0, LV_SIGNAL_LOWPASS, 10, 0, 100, &sos, &e), LV_ERR_INPUT);
  assert_int_equal(lv_signal_butter(2, LV_SIGNAL_LOWPASS, 50, 0, 100, &sos, &e), LV_ERR_INPUT);
  assert_int_equal(lv_signal_butter(2, LV_SIGNAL_BANDPASS, 20, 10, 100, &sos, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "upper edge"));
  assert_int_equal(lv_signal_butter(4, LV_SIGNAL_LOWPASS, 10, 0, 100, &sos, &e), LV_OK);
  double x[12] = {0}, *y;
  size_t ny;
  assert_int_equal(lv_signal_filtfilt(&sos, x, 12, x, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "too short"));
  lv_signal_sos_free(&sos);
  assert_int_equal(lv_signal_decimate(x, 12, 0, &y, &ny, &e), LV_ERR_INPUT);
}

/* ------------------------------------------------------------ Octave */

typedef struct {
  int n;
  lv_signal_band type;
  double f1, f2, fs;
  const char *oct; /* Octave butter arguments */
} design_case;

static const design_case cases[] = {
    {1, LV_SIGNAL_LOWPASS, 100.0, 0.0, 1000.0, "1, 0.2"},
    {4, LV_SIGNAL_LOWPASS, 100.0, 0.0, 1000.0, "4, 0.2"},
    {5, LV_SIGNAL_LOWPASS, 300.0, 0.0, 1000.0, "5, 0.6"},
    {3, LV_SIGNAL_HIGHPASS, 20.0, 0.0, 1000.0, "3, 0.04, 'high'"},
    {6, LV_SIGNAL_HIGHPASS, 150.0, 0.0, 1000.0, "6, 0.3, 'high'"},
    {2, LV_SIGNAL_BANDPASS, 50.0, 150.0, 1000.0, "2, [0.1 0.3]"},
    {3, LV_SIGNAL_BANDPASS, 100.0, 300.0, 1000.0, "3, [0.2 0.6]"},
    {8, LV_SIGNAL_LOWPASS, 128.0, 0.0, 16384.0, "8, 128/8192"},
    {10, LV_SIGNAL_BANDPASS, 40.0, 90.0, 16384.0, "10, [40 90]/8192"},
};
#define NCASES (sizeof cases / sizeof cases[0])
/* cases whose [b, a] polynomials are accurate enough for Octave's filtfilt to
 * be a reference (few poles, cut-offs >= 0.02 fs) */
#define NTF 7

/* max over our poles of the distance to the nearest reference pole */
static double match_roots(const double *re, const double *im, const double *rre,
                          const double *rim, size_t n) {
  double worst = 0.0;
  for (size_t i = 0; i < n; i++) {
    double best = INFINITY;
    for (size_t j = 0; j < n; j++) best = fmin(best, hypot(re[i] - rre[j], im[i] - rim[j]));
    worst = fmax(worst, best);
  }
  return worst;
}

static void poly_from_sos(const lv_signal_sos *sos, double *b, double *a) {
  size_t len = 1;
  b[0] = a[0] = 1.0;
  for (size_t s = 0; s < sos->nsections; s++) {
    const double *c = sos->coef + 6 * s;
    double nb[200] = {0}, na[200] = {0};
    for (size_t i = 0; i < len; i++)
      for (int k = 0; k < 3; k++) {
        nb[i + k] += b[i] * c[k];
        na[i + k] += a[i] * c[3 + k];
      }
    len += 2;
    for (size_t i = 0; i < len; i++) b[i] = nb[i], a[i] = na[i];
  }
}

/* Reference for a zero-phase Butterworth high-pass far below fs: the textbook route (poles
 * from the analog prototype, bilinear transform, [1 a1 a2] sections in transposed direct
 * form II, filtfilt's odd-reflection padding and steady-state start) in long double, whose
 * 64-bit mantissa resolves poles 6e-7 from z = 1 (Im(p)^2 = 4e-13 >> 1e-19). The library
 * computes in double with the delta-operator form: a second method. */
static void ld_highpass_filtfilt(int order, double fc, double fs, const double *x, size_t n,
                                 double *y) {
  long double pi = 3.141592653589793238462643383279503L;
  long double w = tanl(pi * fc / fs);
  size_t nsec = (size_t)(order + 1) / 2;
  long double c[32][5]; /* b0 b1 b2 a1 a2 */
  for (int k = 1, s = 0; k <= order / 2; k++, s++) {
    long double th = pi * (2.0L * k + order - 1) / (2.0L * order);
    long double complex pa = cexpl(th * (long double complex)J);
    long double complex sp = w / pa; /* high-pass transformation */
    long double complex zp = (1.0L + sp) / (1.0L - sp);
    c[s][3] = -2.0L * creall(zp);
    c[s][4] = creall(zp) * creall(zp) + cimagl(zp) * cimagl(zp);
    long double g = 4.0L / (1.0L - c[s][3] + c[s][4]); /* unit gain at Nyquist */
    c[s][0] = 1.0L / g, c[s][1] = -2.0L / g, c[s][2] = 1.0L / g;
  }
  if (order % 2) {
    long double zp = (1.0L - w) / (1.0L + w);
    size_t s = nsec - 1;
    c[s][3] = -zp, c[s][4] = 0.0L;
    long double g = 2.0L / (1.0L + zp);
    c[s][0] = 1.0L / g, c[s][1] = -1.0L / g, c[s][2] = 0.0L;
  }
  size_t pad = 3 * (size_t)order, nv = n + 2 * pad;
  long double *v = malloc(nv * sizeof *v);
  for (size_t i = 0; i < pad; i++) v[i] = 2.0L * x[0] - x[pad - i];
  for (size_t i = 0; i < n; i++) v[pad + i] = x[i];
  for (size_t i = 0; i < pad; i++) v[pad + n + i] = 2.0L * x[n - 1] - x[n - 2 - i];
  for (int pass = 0; pass < 2; pass++) {
    long double u = v[0]; /* steady state for a constant input: DC gain 0 after section 1 */
    for (size_t s = 0; s < nsec; s++) {
      long double z1 = (c[s][1] + c[s][2]) * u, z2 = c[s][2] * u;
      for (size_t i = 0; i < nv; i++) {
        long double xi = v[i], yi = c[s][0] * xi + z1;
        z1 = c[s][1] * xi - c[s][3] * yi + z2;
        z2 = c[s][2] * xi - c[s][4] * yi;
        v[i] = yi;
      }
      u = 0.0L;
    }
    for (size_t i = 0, j = nv - 1; i < j; i++, j--) {
      long double t = v[i];
      v[i] = v[j], v[j] = t;
    }
  }
  for (size_t i = 0; i < n; i++) y[i] = (double)v[pad + i];
  free(v);
}

/* Issue 18: `filter --highpass 1e-6` on 1 kHz data wrote only nan (the steady state divided
 * 0 by 1 + a1 + a2, which had cancelled to 0), and 1e-4 offset a +-1.1 signal by 2.65 (the
 * [1 a1 a2] sections cannot resolve poles that close to z = 1). */
static void test_highpass_far_below_fs(void **state) {
  (void)state;
  enum { N = 10000 };
  const double fs = 1000.0;
  double *x = malloc(N * sizeof *x), *y = malloc(N * sizeof *y), *r = malloc(N * sizeof *r);
  for (size_t i = 0; i < N; i++) x[i] = 1.1 * sin(2.0 * TS_PI * 5.0 * (double)i / fs + 0.3);
  const double cuts[] = {1e-4, 1e-3, 1e-1};
  const int orders[] = {2, 4, 5};
  for (size_t ic = 0; ic < 3; ic++)
    for (size_t io = 0; io < 3; io++) {
      lv_signal_sos sos;
      assert_int_equal(lv_signal_butter(orders[io], LV_SIGNAL_HIGHPASS, cuts[ic], 0, fs, &sos,
                                        NULL), LV_OK);
      assert_int_equal(lv_signal_filtfilt(&sos, x, N, y, NULL), LV_OK);
      ld_highpass_filtfilt(orders[io], cuts[ic], fs, x, N, r);
      double e = 0.0;
      for (size_t i = 0; i < N; i++) e = fmax(e, fabs(y[i] - r[i]));
      printf("high-pass %g Hz order %d at 1 kHz: max |double delta form - long double| = %.2e\n",
             cuts[ic], orders[io], e);
      /* double rounding amplified by the pole distance: eps / |1 - p| = 4e-10 at 1e-4 Hz */
      assert_true(e < 1e-9);
      lv_signal_sos_free(&sos);
    }
  /* 1e-6 Hz: beyond the long double reference as well (Im(p)^2 = 4e-17); what must hold:
   * finite, and the 5 Hz tone passed unchanged (|H|^2 = 1 - 1e-45) up to an offset that is
   * constant over the record (it drifts with time constant 1 / (2 pi fc) = 1.6e5 s). */
  for (size_t io = 0; io < 3; io++) {
    lv_signal_sos sos;
    assert_int_equal(lv_signal_butter(orders[io], LV_SIGNAL_HIGHPASS, 1e-6, 0, fs, &sos, NULL),
                     LV_OK);
    assert_int_equal(lv_signal_filtfilt(&sos, x, N, y, NULL), LV_OK);
    double off0 = y[0] - x[0], var = 0.0;
    for (size_t i = 0; i < N; i++) {
      assert_true(isfinite(y[i]));
      var = fmax(var, fabs(y[i] - x[i] - off0));
    }
    /* the drift over 10 s of a 1.6e5 s time constant: about 10 / 1.6e5 of the offset */
    assert_true(var < 1e-3 * fabs(off0) + 1e-9);
    assert_true(fabs(off0) <= 2.0 * 1.1 * 2.0);
    lv_signal_sos_free(&sos);
  }
  /* a constant input gives zero output (the DC gain of a high-pass), exactly enough */
  for (size_t i = 0; i < N; i++) x[i] = 3.0;
  lv_signal_sos sos;
  assert_int_equal(lv_signal_butter(4, LV_SIGNAL_HIGHPASS, 1e-6, 0, fs, &sos, NULL), LV_OK);
  assert_int_equal(lv_signal_filtfilt(&sos, x, N, y, NULL), LV_OK);
  for (size_t i = 0; i < N; i++) assert_true(fabs(y[i]) < 1e-12);
  lv_signal_sos_free(&sos);
  free(x);
  free(y);
  free(r);
}

static void test_octave_reference(void **state) {
  (void)state;
  ts_require_octave();
  size_t n = 3000;
  double *x = malloc(n * sizeof *x);
  ts_rng r = {0x9e3779b97f4a7c15ULL, 0, 0.0};
  for (size_t i = 0; i < n; i++) x[i] = ts_gauss(&r) + 2.0 * sin(0.05 * (double)i) + 0.5;
  ts_write_vec(test_scratch_path("sigf_x.txt"), x, n);
  char body[16384], *p = body;
  p += sprintf(p, "x = load('%s');\n", test_scratch_path("sigf_x.txt"));
  p += sprintf(p, "function w(name, v) fid = fopen(name, 'w'); fprintf(fid, '%%.17g\\n', v); "
                  "fclose(fid); end\n");
  for (size_t c = 0; c < NCASES; c++) {
    const char *base = test_scratch_path("sigf");
    p += sprintf(p, "[z, pp, k] = butter(%s); w('%s_p%zu.txt', [real(pp(:)) imag(pp(:))]');\n",
                 cases[c].oct, base, c);
    p += sprintf(p, "w('%s_z%zu.txt', [real(z(:)) imag(z(:))]'); w('%s_k%zu.txt', k);\n", base, c,
                 base, c);
    p += sprintf(p, "w('%s_sos%zu.txt', sosfilt(zp2sos(z, pp, k), x));\n", base, c);
    if (c < NTF) {
      p += sprintf(p, "[b, a] = butter(%s); w('%s_ba%zu.txt', [b(:); a(:)]);\n", cases[c].oct,
                   base, c);
      p += sprintf(p, "w('%s_ff%zu.txt', filtfilt(b, a, x));\n", base, c);
    }
  }
  ts_run_octave(test_scratch_path("sigf_ref.m"), body);

  double *y = malloc(n * sizeof *y);
  char name[64];
  for (size_t c = 0; c < NCASES; c++) {
    const design_case *d = &cases[c];
    size_t np, m;
    assert_int_equal(lv_signal_butter_zpk(d->n, d->type, d->f1, d->f2, d->fs, NULL, NULL, NULL,
                                          NULL, NULL, &np, NULL),
                     LV_OK);
    double pre[128], pim[128], zre[128], zim[128], k;
    assert_int_equal(lv_signal_butter_zpk(d->n, d->type, d->f1, d->f2, d->fs, zre, zim, pre, pim,
                                          &k, &np, NULL),
                     LV_OK);
    snprintf(name, sizeof name, "sigf_p%zu.txt", c);
    double *rp = ts_read_vec(test_scratch_path(name), &m);
    assert_int_equal(m, 2 * np);
    double rre[128], rim[128];
    for (size_t i = 0; i < np; i++) rre[i] = rp[2 * i], rim[i] = rp[2 * i + 1];
    /* same formulas in the same order: poles agree to a few ulps of |p| <= 1 */
    double dp = match_roots(pre, pim, rre, rim, np);
    snprintf(name, sizeof name, "sigf_z%zu.txt", c);
    double *rz = ts_read_vec(test_scratch_path(name), &m);
    for (size_t i = 0; i < np; i++) rre[i] = rz[2 * i], rim[i] = rz[2 * i + 1];
    double dz = match_roots(zre, zim, rre, rim, np);
    snprintf(name, sizeof name, "sigf_k%zu.txt", c);
    double *rk = ts_read_vec(test_scratch_path(name), &m);
    printf("case %zu (%s): poles %.2e, zeros %.2e, gain rel %.2e\n", c, d->oct, dp, dz,
           fabs(k - rk[0]) / fabs(rk[0]));
    if (dp > 1e-14 || dz > 1e-14) fail_msg("case %zu: pole/zero mismatch %g %g", c, dp, dz);
    assert_close(k, rk[0], 1e-13, 0.0);

    lv_signal_sos sos;
    assert_int_equal(lv_signal_butter(d->n, d->type, d->f1, d->f2, d->fs, &sos, NULL), LV_OK);
    /* the product of the section gains is the design gain k */
    double gprod = 1.0;
    for (size_t s = 0; s < sos.nsections; s++) gprod *= sos.coef[6 * s];
    assert_close(gprod, rk[0], 1e-12, 0.0);
    /* causal filtering against Octave's zp2sos + sosfilt: different section
     * pairing and order, so agreement is at rounding level times the gain
     * from the noise at the poles (< 1e-10 of the output scale here) */
    assert_int_equal(lv_signal_sosfilt(&sos, x, n, y, NULL, NULL), LV_OK);
    snprintf(name, sizeof name, "sigf_sos%zu.txt", c);
    double *ry = ts_read_vec(test_scratch_path(name), &m);
    assert_int_equal(m, n);
    double es = ts_max_rel_err(y, ry, n);
    printf("   sosfilt vs Octave sosfilt: %.2e\n", es);
    if (es > 1e-10) fail_msg("case %zu: sosfilt differs from Octave by %g", c, es);
    if (c < NTF) {
      snprintf(name, sizeof name, "sigf_ba%zu.txt", c);
      double *rba = ts_read_vec(test_scratch_path(name), &m);
      size_t len = (size_t)sos.order + 1;
      assert_int_equal(m, 2 * len);
      double b[200], a[200];
      poly_from_sos(&sos, b, a);
      double eb = ts_max_rel_err(b, rba, len), ea = ts_max_rel_err(a, rba + len, len);
      assert_int_equal(lv_signal_filtfilt(&sos, x, n, y, NULL), LV_OK);
      snprintf(name, sizeof name, "sigf_ff%zu.txt", c);
      double *rf = ts_read_vec(test_scratch_path(name), &m);
      double ef = ts_max_rel_err(y, rf, n);
      printf("   [b,a] %.2e %.2e, filtfilt vs Octave filtfilt: %.2e\n", eb, ea, ef);
      /* polynomial coefficients: rounding in products of <= 7 sections */
      if (eb > 1e-13 || ea > 1e-13) fail_msg("case %zu: [b,a] differ %g %g", c, eb, ea);
      /* same padding and initial conditions; the remaining difference is the
       * rounding of the direct-form polynomial filter Octave runs */
      if (ef > 1e-11) fail_msg("case %zu: filtfilt differs from Octave by %g", c, ef);
      free(rba);
      free(rf);
    }
    free(rp);
    free(rz);
    free(rk);
    free(ry);
    lv_signal_sos_free(&sos);
  }
  free(x);
  free(y);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_butter_matches_analog),
      cmocka_unit_test(test_butter_edges_and_phase),
      cmocka_unit_test(test_sosfilt_sinusoid_and_state),
      cmocka_unit_test(test_decimate),
      cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_octave_reference),
      cmocka_unit_test(test_highpass_far_below_fs),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
