/* Spectrograms: decimation bookkeeping, block times, band selection, tones
 * tracked in time, the STFT rows against one-segment Welch, and the Burg and
 * STFT blocks against loops of Octave's pburg and pwelch (one batched run). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/signal.h"
#include "test_signal_octave.h"
#include "test_support.h"

#define assert_abs(a, b, tol)                                                                    \
  do {                                                                                          \
    double a_ = (a), b_ = (b);                                                                  \
    if (!(fabs(a_ - b_) <= (tol)))                                                              \
      fail_msg("%s = %.17g, expected %.17g +- %g", #a, a_, b_, (double)(tol));                  \
  } while (0)

/* tone f1 for t < 2 s, then f2, in white noise of standard deviation sigma,
 * sampled at fs for 4 s. An AR(150) model of 200 samples of an almost
 * noise-free tone is nearly singular (its error power drops to rounding level),
 * so the tests use noise at -10 to -20 dB, as in measured accelerations. */
static double *stepped_tone(double fs, double f1, double f2, double sigma, size_t *n) {
  *n = (size_t)(4.0 * fs);
  double *x = malloc(*n * sizeof *x);
  ts_rng r = {12345, 0, 0.0};
  for (size_t i = 0; i < *n; i++) {
    double t = (double)i / fs;
    x[i] = sin(2.0 * TS_PI * (t < 2.0 ? f1 : f2) * t) + sigma * ts_gauss(&r);
  }
  return x;
}

static void test_burg_spectrogram_tracks_tones(void **state) {
  (void)state;
  double fs = 16384.0;
  size_t n;
  double *x = stepped_tone(fs, 40.0, 90.0, 0.1 * sqrt(fs / 512.0), &n);
  lv_signal_spectrogram s;
  lv_error e;
  /* the thesis's settings: 200-sample blocks, 90 % overlap, AR order 150, 0-128 Hz */
  assert_int_equal(lv_signal_spectrogram_burg(x, n, fs, 200, 0.9, 150, 128.0, &s, &e), LV_OK);
  assert_int_equal(s.decimation, 32);
  assert_close(s.fs_analysis, 512.0, 1e-15, 0.0);
  assert_int_equal(s.nfft, 1024);
  assert_int_equal(s.nf, 257);
  assert_close(s.f[256], 128.0, 1e-15, 0.0);
  assert_int_equal(s.step, 20);
  /* 4 s at 512 Hz = 2048 samples: (2048 - 200) / 20 + 1 blocks */
  assert_int_equal(s.nt, (2048 - 200) / 20 + 1);
  /* block i covers analysis samples 20 i .. 20 i + 199, centre at 20 i + 99.5,
   * each analysis sample being 32 input samples apart */
  for (size_t i = 0; i < s.nt; i++) assert_close(s.t[i], (20.0 * i + 99.5) / 512.0, 1e-14, 0.0);
  for (size_t i = 0; i < s.nt; i++) {
    double tc = s.t[i], half = 100.0 / 512.0;
    if (fabs(tc - 2.0) < half + 0.05 || tc < 0.1 || tc > 3.9) continue; /* mixed or edge blocks */
    size_t jm = 0;
    for (size_t j = 0; j < s.nf; j++)
      if (s.psd[i * s.nf + j] > s.psd[i * s.nf + jm]) jm = j;
    /* within half the Fourier resolution of a block, 1 / (2 * 200 / 512 s) =
     * 1.28 Hz: Burg's sinusoid frequency estimates carry a phase-dependent
     * bias of that order on short blocks */
    assert_abs(s.f[jm], tc < 2.0 ? 40.0 : 90.0, 1.28);
  }
  lv_signal_spectrogram_free(&s);
  free(x);
}

static void test_stft_rows_are_welch(void **state) {
  (void)state;
  double fs = 1000.0;
  size_t n;
  double *x = stepped_tone(fs, 100.0, 300.0, 0.1, &n);
  lv_signal_spectrogram s;
  assert_int_equal(lv_signal_spectrogram_stft(x, n, fs, 256, 0.5, LV_SIGNAL_WINDOW_HAMMING, 0.0,
                                              &s, NULL),
                   LV_OK);
  assert_int_equal(s.decimation, 1);
  assert_int_equal(s.step, 128);
  assert_int_equal(s.nfft, 512);
  assert_int_equal(s.nf, 257);
  lv_signal_welch_opts o;
  lv_signal_welch_opts_default(&o);
  o.segment = 256;
  o.window = LV_SIGNAL_WINDOW_HAMMING;
  o.nfft = 512;
  for (size_t i = 0; i < s.nt; i += 5) {
    double *f, *p;
    size_t nf;
    assert_int_equal(lv_signal_welch(x + i * 128, 256, fs, &o, &f, &p, &nf, NULL), LV_OK);
    assert_int_equal(nf, s.nf);
    for (size_t j = 0; j < nf; j++) assert_true(p[j] == s.psd[i * s.nf + j]);
    free(f);
    free(p);
  }
  lv_signal_spectrogram_free(&s);
  free(x);
}

static void test_bad_options(void **state) {
  (void)state;
  double x[1000] = {0};
  lv_signal_spectrogram s;
  lv_error e;
  lv_signal_spec_opts o;
  lv_signal_spec_opts_default(&o);
  o.order = 200;
  assert_int_equal(lv_signal_spectrogram_compute(x, 1000, 512.0, &o, &s, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "order"));
  lv_signal_spec_opts_default(&o);
  o.fmax = 300.0;
  assert_int_equal(lv_signal_spectrogram_compute(x, 1000, 512.0, &o, &s, &e), LV_ERR_INPUT);
  lv_signal_spec_opts_default(&o);
  o.fmax = 100.0;
  o.decimation = 4; /* 128 Hz, Nyquist 64 Hz < fmax */
  assert_int_equal(lv_signal_spectrogram_compute(x, 1000, 512.0, &o, &s, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "decimation"));
  lv_signal_spec_opts_default(&o);
  assert_int_equal(lv_signal_spectrogram_compute(x, 150, 512.0, &o, &s, &e), LV_ERR_INPUT);
  /* an all-zero signal is valid: density 0 (-inf dB), no NaN */
  assert_int_equal(lv_signal_spectrogram_compute(x, 1000, 512.0, &o, &s, &e), LV_OK);
  for (size_t i = 0; i < s.nt * s.nf; i++) assert_true(s.psd[i] == 0.0);
  lv_signal_spectrogram_free(&s);
}

static void test_octave_reference(void **state) {
  (void)state;
  ts_require_octave();
  /* Case 1: a 512 Hz signal, full band, detrend none (pburg does not remove
   * the mean). Case 2: 16384 Hz to 0-128 Hz; our decimated signal is handed to
   * Octave so that the block loop (indices, band, scaling) is what is compared;
   * the decimation filter itself is tested against its analytic response in
   * test_signal_filter. Case 3: STFT rows against pwelch of each block. */
  size_t n1, n2;
  double *x1 = stepped_tone(512.0, 60.0, 170.0, 0.3, &n1);
  double *x2 = stepped_tone(16384.0, 30.0, 110.0, 0.3 * sqrt(32.0), &n2);
  for (size_t i = 0; i < n1; i++) x1[i] += 0.3;
  double *xd;
  size_t nd;
  assert_int_equal(lv_signal_decimate(x2, n2, 32, &xd, &nd, NULL), LV_OK);
  ts_write_vec(test_scratch_path("sigsp_x1.txt"), x1, n1);
  ts_write_vec(test_scratch_path("sigsp_xd.txt"), xd, nd);
  const char *base = test_scratch_path("sigsp");
  char body[8192];
  snprintf(body, sizeof body,
           "x1 = load('%s_x1.txt'); xd = load('%s_xd.txt');\n"
           "function [S, C] = burgspec(x, L, step, p, nb, nfft, fs, demean)\n"
           "  nt = floor((numel(x) - L) / step) + 1; S = zeros(nb, nt); C = zeros(p + 2, nt);\n"
           "  for i = 1:nt\n"
           "    b = x((i-1)*step + (1:L)); if demean, b = b - mean(b); end\n"
           "    q = pburg(b, p, nfft/2, fs); S(:, i) = q(1:nb);\n"
           "    [a, v] = arburg(b, p); C(:, i) = [a(:); v];\n"
           "  end\n"
           "end\n"
           "function S = stftspec(x, L, step, nfft, fs)\n"
           "  nt = floor((numel(x) - L) / step) + 1; S = zeros(nfft/2+1, nt);\n"
           "  for i = 1:nt\n"
           "    S(:, i) = pwelch(x((i-1)*step + (1:L)), hann(L), 0, nfft, fs, 'onesided', 'mean');\n"
           "  end\n"
           "end\n"
           "function w(name, v) fid = fopen(name, 'w'); fprintf(fid, '%%.17g\\n', v); fclose(fid); end\n"
           "[S, C] = burgspec(x1, 200, 20, 150, 256, 512, 512, 0); w('%s_b1.txt', S); w('%s_c1.txt', C);\n"
           "[S, C] = burgspec(xd, 200, 20, 150, 257, 1024, 512, 1); w('%s_b2.txt', S); w('%s_c2.txt', C);\n"
           "w('%s_s1.txt', stftspec(x1, 128, 32, 256, 512));\n",
           base, base, base, base, base, base, base);
  ts_run_octave(test_scratch_path("sigsp_ref.m"), body);

  lv_signal_spec_opts o;
  lv_signal_spectrogram s;
  size_t m;
  for (int c = 0; c < 3; c++) {
    lv_signal_spec_opts_default(&o);
    const double *x = c == 1 ? x2 : x1;
    size_t n = c == 1 ? n2 : n1;
    double fs = c == 1 ? 16384.0 : 512.0;
    const char *file = c == 0 ? "sigsp_b1.txt" : c == 1 ? "sigsp_b2.txt" : "sigsp_s1.txt";
    if (c == 0) o.detrend = LV_SIGNAL_DETREND_NONE;
    if (c == 1) o.fmax = 128.0;
    if (c == 2) {
      o.method = LV_SIGNAL_SPEC_STFT;
      o.block = 128;
      o.overlap = 0.75;
      o.nfft = 256;
    }
    assert_int_equal(lv_signal_spectrogram_compute(x, n, fs, &o, &s, NULL), LV_OK);
    double *ref = ts_read_vec(test_scratch_path(file), &m);
    /* Octave's pburg grid stops below Nyquist: compare its 256 bins */
    size_t nfc = c == 0 ? 256 : s.nf;
    assert_int_equal(m, nfc * s.nt);
    double *coef = NULL;
    if (c != 2) {
      coef = ts_read_vec(test_scratch_path(c == 0 ? "sigsp_c1.txt" : "sigsp_c2.txt"), &m);
      assert_int_equal(m, 152 * s.nt);
    }
    double e = 0.0, en = 0.0, eamax = 0.0;
    for (size_t i = 0; i < s.nt; i++) {
      double ei = ts_max_pointwise_rel(s.psd + i * s.nf, ref + i * nfc, nfc);
      e = fmax(e, ei);
      if (c == 2) continue;
      /* Burg blocks: the coefficients and noise variance are compared
       * directly (near machine precision); the density 2v / (fs |A|^2) is then
       * ill-conditioned where |A| is small (sharp peaks): coefficient
       * differences da change P by the relative amount
       * 2 sum|da_k| / |A(f)| + |dv| / v to first order. The density
       * difference is normalised by that bound (plus 1e-13 for the FFT). */
      double blk[200], a[151], v, sda = 0.0, amax = 0.0;
      memcpy(blk, (c == 1 ? xd : x1) + i * s.step, sizeof blk);
      if (c == 1) lv_signal_detrend_apply(LV_SIGNAL_DETREND_MEAN, blk, 200);
      assert_int_equal(lv_signal_burg(blk, 200, 150, a, &v, NULL, NULL, NULL), LV_OK);
      const double *ra = coef + 152 * i;
      for (int k = 0; k <= 150; k++) {
        sda += fabs(a[k] - ra[k]);
        amax = fmax(amax, fabs(ra[k]));
      }
      double dv = fabs(v - ra[151]) / ra[151];
      eamax = fmax(eamax, fmax(ts_max_rel_err(a, ra, 151), dv));
      for (size_t j = 0; j < nfc; j++) {
        double P = ref[i * nfc + j], absA = sqrt(2.0 * ra[151] / (s.fs_analysis * P));
        double bound = 2.0 * sda / absA + dv + 1e-13;
        en = fmax(en, fabs(s.psd[i * s.nf + j] - P) / P / bound);
      }
    }
    printf("spectrogram case %d (%zu blocks x %zu bins): density max pointwise rel diff %.2e "
           "(%.2f of the first-order bound); AR coefficients and variance max rel diff %.2e\n",
           c, s.nt, nfc, e, en, eamax);
    /* STFT: as the Welch comparison, a few ulps. Burg: coefficients as in the
     * single-block arburg comparison (1e-11), and the density within twice
     * its first-order perturbation bound (second-order terms, FFT rounding). */
    if (c == 2 && e > 1e-12) fail_msg("STFT spectrogram differs from the Octave loop: %g", e);
    if (c != 2 && (eamax > 1e-11 || en > 2.0))
      fail_msg("Burg spectrogram case %d differs from the Octave loop: coefficients %g, "
               "density %g (%g of the bound)", c, eamax, e, en);
    free(coef);
    free(ref);
    lv_signal_spectrogram_free(&s);
  }
  free(x1);
  free(x2);
  free(xd);
}

/* Issue 18: a noise-free tone (samples printed with 12 digits) gave inf in the Burg
 * spectrogram (an AR pole on the unit circle at 0 Hz in some blocks); such points now hold the
 * bin bound power / df, and every value is finite and non-negative. */
static void test_burg_noise_free_is_finite(void **state) {
  (void)state;
  enum { N = 4 * 2048 };
  double *x = malloc(N * sizeof *x);
  for (size_t i = 0; i < N; i++) {
    double t = (double)i / 2048.0;
    char buf[40];
    snprintf(buf, sizeof buf, "%.12g", sin(2 * M_PI * 50 * t) + 0.5 * sin(2 * M_PI * 300 * t));
    x[i] = strtod(buf, NULL);
  }
  lv_signal_spec_opts o;
  lv_signal_spec_opts_default(&o);
  o.fmax = 128;
  lv_signal_spectrogram s;
  assert_int_equal(lv_signal_spectrogram_compute(x, N, 2048, &o, &s, NULL), LV_OK);
  for (size_t k = 0; k < s.nt * s.nf; k++) assert_true(isfinite(s.psd[k]) && s.psd[k] >= 0.0);
  lv_signal_spectrogram_free(&s);
  free(x);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_burg_spectrogram_tracks_tones),
      cmocka_unit_test(test_stft_rows_are_welch),
      cmocka_unit_test(test_bad_options),
      cmocka_unit_test(test_octave_reference),
      cmocka_unit_test(test_burg_noise_free_is_finite),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
