/* Welch and Burg spectral estimates. Independent references: Parseval
 * identities (exact for the periodogram, exact in the limit for the AR model),
 * sinusoids of known frequency and amplitude, AR processes of known
 * coefficients, and GNU Octave's pwelch, arburg and pburg (one batched run). */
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

static double *noise(size_t n, uint64_t seed, double sigma) {
  ts_rng r = {seed, 0, 0.0};
  double *x = malloc(n * sizeof *x);
  for (size_t i = 0; i < n; i++) x[i] = sigma * ts_gauss(&r);
  return x;
}

/* x[t] = -a1 x[t-1] - ... - ap x[t-p] + e[t], after a burn-in of 1000 samples */
static double *ar_process(const double *a, int p, size_t n, uint64_t seed) {
  double *e = noise(n + 1000, seed, 1.0), *x = calloc(n + 1000, sizeof *x);
  for (size_t t = 0; t < n + 1000; t++) {
    double v = e[t];
    for (int k = 1; k <= p && (size_t)k <= t; k++) v -= a[k] * x[t - k];
    x[t] = v;
  }
  memmove(x, x + 1000, n * sizeof *x);
  free(e);
  return x;
}

static void test_welch_parseval(void **state) {
  (void)state;
  /* Discrete Parseval: sum_j psd_j df = mean over segments of
   * sum_i (w_i x_i)^2 / sum_i w_i^2, exactly (rounding only), for any window,
   * even or odd nfft, with zero padding. */
  size_t n = 5000;
  double fs = 250.0, *x = noise(n, 42, 1.7);
  lv_signal_window wins[] = {LV_SIGNAL_WINDOW_RECT, LV_SIGNAL_WINDOW_HANN,
                             LV_SIGNAL_WINDOW_HAMMING, LV_SIGNAL_WINDOW_BLACKMAN};
  size_t nffts[] = {0, 301, 512};
  for (int wi = 0; wi < 4; wi++)
    for (int fi = 0; fi < 3; fi++) {
      lv_signal_welch_opts o;
      lv_signal_welch_opts_default(&o);
      o.segment = 300;
      o.overlap = 0.4;
      o.window = wins[wi];
      o.detrend = LV_SIGNAL_DETREND_NONE;
      o.nfft = nffts[fi];
      double *f, *psd;
      size_t nf;
      assert_int_equal(lv_signal_welch(x, n, fs, &o, &f, &psd, &nf, NULL), LV_OK);
      size_t nfft = o.nfft ? o.nfft : o.segment;
      assert_int_equal(nf, nfft / 2 + 1);
      double integral = 0.0;
      for (size_t j = 0; j < nf; j++) integral += psd[j] * fs / (double)nfft;
      double w[300], wss = 0.0, want = 0.0;
      lv_signal_window_fill(wins[wi], 0, 300, w, NULL);
      for (size_t i = 0; i < 300; i++) wss += w[i] * w[i];
      size_t step = 300 - 120, k = 0;
      for (size_t s = 0; s + 300 <= n; s += step, k++)
        for (size_t i = 0; i < 300; i++) want += w[i] * w[i] * x[s + i] * x[s + i];
      want /= (double)k * wss;
      assert_close(integral, want, 1e-12, 0.0);
      free(f);
      free(psd);
    }
  free(x);
}

static void test_welch_sinusoid(void **state) {
  (void)state;
  /* A tone on bin 40 of a 1024-point segment with a periodic Hann window
   * occupies exactly bins 39..41; their integral is the tone's power A^2/2. */
  size_t n = 8192;
  double fs = 1024.0, f0 = 40.0, A = 3.0;
  double *x = noise(n, 7, 0.05);
  double *clean = malloc(n * sizeof *clean);
  for (size_t i = 0; i < n; i++) clean[i] = A * sin(2.0 * TS_PI * f0 * (double)i / fs + 0.4);
  lv_signal_welch_opts o;
  lv_signal_welch_opts_default(&o);
  o.segment = 1024;
  o.periodic = 1;
  double *f, *psd;
  size_t nf;
  assert_int_equal(lv_signal_welch(clean, n, fs, &o, &f, &psd, &nf, NULL), LV_OK);
  double df = fs / 1024.0, pk = (psd[39] + psd[40] + psd[41]) * df;
  assert_close(pk, A * A / 2.0, 1e-12, 0.0);
  assert_abs(psd[45] * df, 0.0, 1e-20);
  free(f);
  free(psd);
  /* in white noise of variance s^2: the peak is at f0, the tone power is
   * recovered within the noise power in those 3 bins (3 df 2 s^2 / fs, far
   * below 1e-3), and away from the tone the density is 2 s^2 / fs within the
   * Welch estimate's scatter (15 segments x 3 neighbouring bins: ~ 1/sqrt(45)) */
  for (size_t i = 0; i < n; i++) x[i] += clean[i];
  assert_int_equal(lv_signal_welch(x, n, fs, &o, &f, &psd, &nf, NULL), LV_OK);
  size_t imax = 0;
  for (size_t j = 0; j < nf; j++)
    if (psd[j] > psd[imax]) imax = j;
  assert_close(f[imax], f0, 1e-12, 0.0);
  assert_close((psd[39] + psd[40] + psd[41]) * df, A * A / 2.0, 1e-3, 0.0);
  double level = 0.0;
  for (size_t j = 200; j < 500; j++) level += psd[j];
  level /= 300.0;
  assert_close(level, 2.0 * 0.05 * 0.05 / fs, 0.1, 0.0);
  free(f);
  free(psd);
  free(x);
  free(clean);
}

static void test_detrend_and_windows(void **state) {
  (void)state;
  double x[101], w[8];
  for (int i = 0; i < 101; i++) x[i] = 3.0 - 0.25 * i;
  lv_signal_detrend_apply(LV_SIGNAL_DETREND_LINEAR, x, 101);
  for (int i = 0; i < 101; i++) assert_abs(x[i], 0.0, 1e-13);
  for (int i = 0; i < 101; i++) x[i] = 3.0 + (i % 2);
  lv_signal_detrend_apply(LV_SIGNAL_DETREND_MEAN, x, 101);
  double s = 0.0;
  for (int i = 0; i < 101; i++) s += x[i];
  assert_abs(s, 0.0, 1e-12);
  /* symmetric Hann has zero end points, periodic only the first */
  assert_int_equal(lv_signal_window_fill(LV_SIGNAL_WINDOW_HANN, 0, 8, w, NULL), LV_OK);
  assert_abs(w[0], 0.0, 0.0);
  assert_abs(w[7], 0.0, 1e-16);
  assert_abs(w[3], w[4], 1e-16);
  assert_int_equal(lv_signal_window_fill(LV_SIGNAL_WINDOW_HANN, 1, 8, w, NULL), LV_OK);
  assert_abs(w[4], 1.0, 1e-16);
  lv_signal_window t;
  assert_int_equal(lv_signal_window_parse("Hamming", &t, NULL), LV_OK);
  assert_int_equal(t, LV_SIGNAL_WINDOW_HAMMING);
  assert_int_equal(lv_signal_window_parse("kaiser", &t, NULL), LV_ERR_INPUT);
  assert_abs(lv_signal_db(100.0), 20.0, 1e-14);
}

static void test_burg_recovers_ar(void **state) {
  (void)state;
  /* AR(2) and AR(4) processes of known coefficients and unit innovation
   * variance. The estimates' standard deviation is about sqrt(1/n) = 0.005
   * for n = 40000; the tolerance is 4 standard deviations. */
  const double a2[] = {1.0, -1.5, 0.75};
  const double a4[] = {1.0, -2.2137, 2.9403, -2.1697, 0.9606}; /* peaks near 0.11 and 0.2 fs */
  const double *as[] = {a2, a4};
  int ps[] = {2, 4};
  size_t n = 40000;
  for (int c = 0; c < 2; c++) {
    double *x = ar_process(as[c], ps[c], n, 1000 + c);
    double a[5], v, k[4];
    assert_int_equal(lv_signal_burg(x, n, ps[c], a, &v, k, NULL, NULL), LV_OK);
    assert_abs(a[0], 1.0, 0.0);
    for (int i = 1; i <= ps[c]; i++) assert_abs(a[i], as[c][i], 0.02);
    assert_close(v, 1.0, 0.03, 0.0);
    for (int i = 0; i < ps[c]; i++) assert_true(fabs(k[i]) < 1.0);
    free(x);
  }
}

/* AR model variance by a long impulse response: sum h^2 times v */
static double model_variance(const double *a, int p, double v) {
  size_t m = 200000;
  double *h = calloc(m, sizeof *h), s = 0.0;
  for (size_t t = 0; t < m; t++) {
    double y = t == 0 ? 1.0 : 0.0;
    for (int k = 1; k <= p && (size_t)k <= t; k++) y -= a[k] * h[t - k];
    h[t] = y;
    s += y * y;
  }
  free(h);
  return s * v;
}

static void test_burg_psd_parseval(void **state) {
  (void)state;
  /* The Burg model reproduces the zero-lag autocorrelation it started from:
   * R(0) = sum x^2 / n (inverse Levinson of v_p = R(0) prod(1 - k^2)). So the
   * integral of the density over [0, fs/2] is the mean square, and equals the
   * model variance from the impulse response. Trapezoidal integration of a
   * smooth periodic density converges exponentially: 2^16 points suffice. */
  double fs = 512.0;
  size_t n = 200;
  double *x = noise(n, 99, 0.8);
  for (size_t i = 0; i < n; i++) x[i] += 0.5 * sin(2.0 * TS_PI * 37.0 * (double)i / fs);
  double ms = 0.0;
  for (size_t i = 0; i < n; i++) ms += x[i] * x[i];
  ms /= (double)n;
  int orders[] = {4, 20};
  for (int c = 0; c < 2; c++) {
    int p = orders[c];
    double a[32], v;
    assert_int_equal(lv_signal_burg(x, n, p, a, &v, NULL, NULL, NULL), LV_OK);
    size_t nfft = 65536, nb = nfft / 2 + 1;
    double *psd = malloc(nb * sizeof *psd), *f = malloc(nb * sizeof *f);
    lv_signal_arpsd_plan *plan;
    assert_int_equal(lv_signal_arpsd_plan_create(nfft, p, &plan, NULL), LV_OK);
    assert_int_equal(lv_signal_arpsd_execute(plan, a, p, v, fs, nb, psd, NULL), LV_OK);
    double integral = 0.0, df = fs / (double)nfft;
    for (size_t j = 0; j < nb; j++) integral += psd[j] * df * (j == 0 || j == nb - 1 ? 0.5 : 1.0);
    assert_close(integral, ms, 1e-10, 0.0);
    assert_close(model_variance(a, p, v), ms, 1e-10, 0.0);
    /* direct evaluation on the same grid agrees with the FFT evaluation */
    for (size_t j = 0; j < nb; j++) f[j] = (double)j * df;
    double *psd2 = malloc(nb * sizeof *psd2);
    assert_int_equal(lv_signal_burg_psd(a, p, v, fs, f, nb, psd2, NULL), LV_OK);
    double e = ts_max_pointwise_rel(psd2, psd, nb);
    if (e > 1e-11) fail_msg("direct vs FFT AR spectrum: %g", e);
    lv_signal_arpsd_plan_free(plan);
    free(psd);
    free(psd2);
    free(f);
  }
  free(x);
}

static void test_burg_sinusoid_frequency(void **state) {
  (void)state;
  /* Two tones in weak noise: AR(20) peaks within one grid step (0.25 Hz) */
  double fs = 512.0;
  size_t n = 2048;
  double *x = noise(n, 5, 0.01);
  for (size_t i = 0; i < n; i++)
    x[i] += sin(2.0 * TS_PI * 50.0 * (double)i / fs) + 0.5 * sin(2.0 * TS_PI * 120.0 * (double)i / fs);
  double a[21], v;
  assert_int_equal(lv_signal_burg(x, n, 20, a, &v, NULL, NULL, NULL), LV_OK);
  size_t nf = 1025;
  double f[1025], psd[1025];
  for (size_t j = 0; j < nf; j++) f[j] = j * 0.25;
  assert_int_equal(lv_signal_burg_psd(a, 20, v, fs, f, nf, psd, NULL), LV_OK);
  size_t i1 = 0, i2 = 0;
  for (size_t j = 0; j < nf; j++) {
    if (f[j] < 85.0 && psd[j] > psd[i1]) i1 = j;
    if (f[j] > 85.0 && psd[j] > psd[i2]) i2 = j;
  }
  assert_abs(f[i1], 50.0, 0.25);
  assert_abs(f[i2], 120.0, 0.25);
  free(x);
  lv_error e;
  assert_int_equal(lv_signal_burg(f, 10, 10, a, &v, NULL, NULL, &e), LV_ERR_INPUT);
  assert_int_equal(lv_signal_burg_psd(a, 2, 1.0, fs, (double[]){300.0}, 1, psd, &e), LV_ERR_INPUT);
}

/* ------------------------------------------------------------ Octave */

typedef struct {
  size_t seg;
  double overlap;
  size_t nfft;
  lv_signal_window win;
  int periodic;
  lv_signal_detrend det;
  const char *owin, *odet;
} welch_case;

static const welch_case wcases[] = {
    {256, 0.5, 256, LV_SIGNAL_WINDOW_HANN, 0, LV_SIGNAL_DETREND_MEAN, "hann(256)", "mean"},
    {256, 0.5, 256, LV_SIGNAL_WINDOW_HANN, 1, LV_SIGNAL_DETREND_NONE, "hann(256, 'periodic')", "none"},
    {300, 0.25, 512, LV_SIGNAL_WINDOW_HAMMING, 0, LV_SIGNAL_DETREND_NONE, "hamming(300)", "none"},
    {128, 0.0, 128, LV_SIGNAL_WINDOW_RECT, 0, LV_SIGNAL_DETREND_LINEAR, "ones(128, 1)", "linear"},
    {200, 0.75, 255, LV_SIGNAL_WINDOW_BLACKMAN, 0, LV_SIGNAL_DETREND_MEAN, "abs(blackman(200))", "mean"},
    /* abs: the Blackman end points are -1.4e-17 by rounding and pwelch rejects
     * negative window values; the change is below the rounding of the sums */
};
#define NW (sizeof wcases / sizeof wcases[0])

typedef struct {
  size_t n;
  int order;
} burg_case;
static const burg_case bcases[] = {{1000, 4}, {500, 30}, {200, 150}, {3000, 150}};
#define NB (sizeof bcases / sizeof bcases[0])

static void test_octave_reference(void **state) {
  (void)state;
  ts_require_octave();
  double fs = 1000.0;
  size_t nx = 5000;
  double *x = noise(nx, 2024, 1.0);
  for (size_t i = 0; i < nx; i++)
    x[i] += 2.0 * sin(2.0 * TS_PI * 123.4 * (double)i / fs) + 0.001 * (double)i + 0.7;
  const double a4[] = {1.0, -2.2137, 2.9403, -2.1697, 0.9606};
  double *ar = ar_process(a4, 4, 3000, 77);
  for (size_t i = 0; i < 3000; i++) ar[i] += sin(0.3 * (double)i);
  ts_write_vec(test_scratch_path("sigs_x.txt"), x, nx);
  ts_write_vec(test_scratch_path("sigs_ar.txt"), ar, 3000);
  const char *base = test_scratch_path("sigs");
  char body[16384], *p = body;
  p += sprintf(p, "x = load('%s_x.txt'); ar = load('%s_ar.txt');\n", base, base);
  p += sprintf(p, "function w(name, v) fid = fopen(name, 'w'); fprintf(fid, '%%.17g\\n', v); "
                  "fclose(fid); end\n");
  for (size_t c = 0; c < NW; c++)
    p += sprintf(p, "w('%s_w%zu.txt', pwelch(x, %s, %g, %zu, %g, 'onesided', '%s'));\n", base, c,
                 wcases[c].owin, wcases[c].overlap, wcases[c].nfft, fs, wcases[c].odet);
  p += sprintf(p, "fq = linspace(0, 128, 333)';\n");
  for (size_t c = 0; c < NB; c++) {
    p += sprintf(p, "seg = ar(1:%zu); [a, v] = arburg(seg, %d); w('%s_a%zu.txt', [a(:); v]);\n",
                 bcases[c].n, bcases[c].order, base, c);
    p += sprintf(p, "w('%s_pf%zu.txt', pburg(seg, %d, 512, 512));\n", base, c, bcases[c].order);
    p += sprintf(p, "w('%s_pq%zu.txt', pburg(seg, %d, fq, 512));\n", base, c, bcases[c].order);
  }
  ts_run_octave(test_scratch_path("sigs_ref.m"), body);

  char name[64];
  size_t m;
  for (size_t c = 0; c < NW; c++) {
    const welch_case *d = &wcases[c];
    lv_signal_welch_opts o = {d->seg, d->overlap, d->win, d->periodic, d->det, d->nfft, 0};
    double *f, *psd;
    size_t nf;
    assert_int_equal(lv_signal_welch(x, nx, fs, &o, &f, &psd, &nf, NULL), LV_OK);
    snprintf(name, sizeof name, "sigs_w%zu.txt", c);
    double *ref = ts_read_vec(test_scratch_path(name), &m);
    assert_int_equal(m, nf);
    double e = ts_max_pointwise_rel(psd, ref, nf);
    printf("pwelch case %zu (%s, %s): max pointwise rel diff %.2e\n", c, d->owin, d->odet, e);
    /* same sums in a different order and FFTW plan: a few ulps per bin; bins
     * far below the peak (a 1e-10 dynamic range at most here) amplify the
     * absolute rounding of the FFT, hence 1e-9 pointwise */
    if (e > 1e-9) fail_msg("pwelch case %zu differs: %g", c, e);
    free(ref);
    free(f);
    free(psd);
  }
  double fq[333];
  for (int j = 0; j < 333; j++) fq[j] = 128.0 * j / 332.0;
  for (size_t c = 0; c < NB; c++) {
    int ord = bcases[c].order;
    double a[151], v, psd[512], psdq[333];
    assert_int_equal(lv_signal_burg(ar, bcases[c].n, ord, a, &v, NULL, NULL, NULL), LV_OK);
    snprintf(name, sizeof name, "sigs_a%zu.txt", c);
    double *ra = ts_read_vec(test_scratch_path(name), &m);
    assert_int_equal(m, (size_t)ord + 2);
    double ea = ts_max_rel_err(a, ra, (size_t)ord + 1), ev = fabs(v - ra[ord + 1]) / ra[ord + 1];
    lv_signal_arpsd_plan *plan;
    assert_int_equal(lv_signal_arpsd_plan_create(1024, ord, &plan, NULL), LV_OK);
    assert_int_equal(lv_signal_arpsd_execute(plan, a, ord, v, 512.0, 512, psd, NULL), LV_OK);
    lv_signal_arpsd_plan_free(plan);
    snprintf(name, sizeof name, "sigs_pf%zu.txt", c);
    double *rp = ts_read_vec(test_scratch_path(name), &m);
    assert_int_equal(m, 512);
    double ep = ts_max_pointwise_rel(psd, rp, 512);
    assert_int_equal(lv_signal_burg_psd(a, ord, v, 512.0, fq, 333, psdq, NULL), LV_OK);
    snprintf(name, sizeof name, "sigs_pq%zu.txt", c);
    double *rq = ts_read_vec(test_scratch_path(name), &m);
    assert_int_equal(m, 333);
    double eq = ts_max_pointwise_rel(psdq, rq, 333);
    printf("arburg n %zu order %d: coefficients %.2e, noise variance %.2e; "
           "pburg FFT grid %.2e, frequency list %.2e\n",
           bcases[c].n, ord, ea, ev, ep, eq);
    /* The recursion is the same; dot products are summed in another order.
     * Rounding differences of eps per stage propagate through the p stages
     * of the Levinson recursion: bound 1e-11 relative for coefficients and
     * densities (observed: see the printed figures). */
    if (ea > 1e-11 || ev > 1e-11 || ep > 1e-11 || eq > 1e-11)
      fail_msg("Burg case %zu differs from Octave: %g %g %g %g", c, ea, ev, ep, eq);
    free(ra);
    free(rp);
    free(rq);
  }
  free(x);
  free(ar);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_welch_parseval),      cmocka_unit_test(test_welch_sinusoid),
      cmocka_unit_test(test_detrend_and_windows), cmocka_unit_test(test_burg_recovers_ar),
      cmocka_unit_test(test_burg_psd_parseval),   cmocka_unit_test(test_burg_sinusoid_frequency),
      cmocka_unit_test(test_octave_reference),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
