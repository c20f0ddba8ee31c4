/* The computing parts of the report's figures: the spectrogram's frequency range from the
 * orders and natural frequencies, its colour range from the data, the torque ripple's
 * amplitude spectrum scaling (a sine of known amplitude reads as that amplitude in N m), and
 * the vibration with the travel profile removed. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/identify.h"
#include "liftvib/plots.h"
#include "liftvib/travel.h"
#include "test_support.h"

static const double PI = 3.14159265358979323846;

static void test_spectrogram_fmax(void **state) {
  (void)state;
  /* office lift: orders at 2.0, 39.9, 119.6 and 239.3 Hz, lowest natural up to 26 Hz:
   * 1.15 * 239.3 = 275.2, rounded up in 25 Hz steps (above 200 Hz): 300 Hz */
  const double exc[4] = {2.0, 39.9, 119.6, 239.3}, nat[2] = {22.8, 26.0};
  assert_close(lv_plot_spectrogram_fmax(exc, 4, nat, 2, 0.0, 4000.0), 300.0, 0, 0);
  const double exc2[1] = {95.5}; /* 1.15 * 95.5 = 109.8 -> 110 Hz */
  assert_close(lv_plot_spectrogram_fmax(exc2, 1, nat, 2, 0.0, 4000.0), 110.0, 0, 0);
  /* a natural frequency above the orders sets the range */
  const double nat2[1] = {180.0}; /* 207 -> 225 */
  assert_close(lv_plot_spectrogram_fmax(exc2, 1, nat2, 1, 0.0, 4000.0), 225.0, 0, 0);
  /* the user's --fmax wins, Nyquist caps, NaN ignored, nothing known: 128 Hz */
  assert_close(lv_plot_spectrogram_fmax(exc, 4, nat, 2, 50.0, 4000.0), 50.0, 0, 0);
  assert_close(lv_plot_spectrogram_fmax(exc, 4, nat, 2, 0.0, 250.0), 250.0, 0, 0);
  const double nan1[1] = {NAN};
  assert_close(lv_plot_spectrogram_fmax(nan1, 1, NULL, 0, 0.0, 4000.0), 128.0, 0, 0);
  /* very low orders: at least 10 Hz */
  const double low[1] = {1.0};
  assert_close(lv_plot_spectrogram_fmax(low, 1, NULL, 0, 0.0, 4000.0), 10.0, 0, 0);
}

static void test_color_range(void **state) {
  (void)state;
  enum { N = 10000 };
  double *z = malloc(N * sizeof *z);
  /* background uniform in -200..-100 dB, 1 % ridge cells at -20 dB, one transient at +30 */
  for (int i = 0; i < N; i++) z[i] = -200.0 + 100.0 * (double)i / (N - 1);
  for (int i = 0; i < N / 100; i++) z[i * 100] = -20.0;
  z[5] = 30.0;
  z[7] = NAN;
  double lo, hi;
  assert_int_equal(lv_plot_color_range(z, N, 60.0, &lo, &hi), 0);
  /* the top follows the ridges (99.9th percentile), not the single transient */
  assert_close(hi, -20.0, 0, 0);
  assert_close(lo, -80.0, 0, 0);
  /* a narrow data spread: the bottom stops at the 5th percentile, no colour below the data */
  for (int i = 0; i < N; i++) z[i] = -50.0 + 10.0 * (double)i / (N - 1);
  assert_int_equal(lv_plot_color_range(z, N, 60.0, &lo, &hi), 0);
  assert_close(hi, -50.0 + 10.0 * floor(0.999 * (N - 1)) / (N - 1), 1e-12, 0);
  assert_close(lo, -50.0 + 10.0 * floor(0.05 * (N - 1)) / (N - 1), 1e-12, 0);
  for (int i = 0; i < N; i++) z[i] = NAN;
  assert_int_equal(lv_plot_color_range(z, N, 60.0, &lo, &hi), -1);
  free(z);
}

/* The spectrum the report draws: 2.5 N m at 95.5 Hz (between bins) and 0.8 N m at 31.8 Hz on
 * a 500 N m offset read as those amplitudes (window-corrected harmonics), and the spectrum's
 * peak bin within the Hann scalloping loss (at most 1.42 dB low). */
static void test_amplitude_spectrum_scaling(void **state) {
  (void)state;
  const double fs = 2000.0;
  const size_t n = 21830; /* 10.915 s, as a constant-speed stage */
  double *x = malloc(n * sizeof *x);
  for (size_t i = 0; i < n; i++) {
    double t = (double)i / fs;
    x[i] = 500.0 + 2.5 * sin(2 * PI * 95.5 * t + 0.3) + 0.8 * sin(2 * PI * 31.8 * t);
  }
  lv_identify_harmonic_opts o;
  lv_identify_harmonic_opts_default(&o);
  lv_identify_harmonic *h = NULL;
  size_t nh = 0, nf = 0;
  double *f = NULL, *amp = NULL;
  lv_error err;
  assert_int_equal(lv_identify_harmonics(x, n, fs, &o, NAN, NAN, &h, &nh, &f, &amp, &nf, &err),
                   LV_OK);
  int seen = 0;
  for (size_t k = 0; k < nh; k++) {
    if (fabs(h[k].frequency_hz - 95.5) < 0.01) {
      assert_close(h[k].amplitude, 2.5, 1e-3, 0);
      seen++;
    }
    if (fabs(h[k].frequency_hz - 31.8) < 0.01) {
      assert_close(h[k].amplitude, 0.8, 1e-3, 0);
      seen++;
    }
  }
  assert_int_equal(seen, 2);
  double peak = 0.0;
  for (size_t k = 0; k < nf; k++)
    if (fabs(f[k] - 95.5) < 0.5) peak = fmax(peak, amp[k]);
  assert_true(peak <= 2.5 * 1.001 && peak >= 2.5 * pow(10.0, -1.43 / 20.0));
  free(x), free(h), free(f), free(amp);
}

/* Vibration = acceleration minus the profile: car a_car - a_ref, counterweight a_cw + a_ref. */
static void test_vibration(void **state) {
  (void)state;
  enum { N = 50 };
  double a_car[N], a_cw[N], a_ref[N], out[N];
  for (int i = 0; i < N; i++) {
    a_ref[i] = 0.8 * sin(0.1 * i);
    a_car[i] = a_ref[i] + 0.07 * cos(1.3 * i);
    a_cw[i] = -a_ref[i] + 0.05 * sin(2.1 * i);
  }
  lv_travel_result r;
  memset(&r, 0, sizeof r);
  r.n = N;
  r.a_car = a_car;
  r.a_cw = a_cw;
  r.a_ref = a_ref;
  assert_int_equal(lv_travel_vibration(&r, 0, out), LV_OK);
  for (int i = 0; i < N; i++) assert_close(out[i], 0.07 * cos(1.3 * i), 1e-12, 1e-15);
  assert_int_equal(lv_travel_vibration(&r, 1, out), LV_OK);
  for (int i = 0; i < N; i++) assert_close(out[i], 0.05 * sin(2.1 * i), 1e-12, 1e-15);
  r.a_ref = NULL;
  assert_int_equal(lv_travel_vibration(&r, 0, out), LV_ERR_INPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_spectrogram_fmax),
      cmocka_unit_test(test_color_range),
      cmocka_unit_test(test_amplitude_spectrum_scaling),
      cmocka_unit_test(test_vibration),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
