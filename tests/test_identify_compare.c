/* lv_identify_compare, the pipeline of `liftvib compare`, on two synthetic travels with known
 * tones: a "measured" one at 512 Hz moving from 1.7 s (12 Hz at 0.06, 36 Hz at 0.02) and a
 * "simulated" one at 1024 Hz moving from 1.0 s (12 Hz at 0.05, 36 Hz at 0.02). The starts of
 * motion, the band RMS (a tone of amplitude A has RMS A / sqrt(2)), their ratios and the
 * matched peaks follow from the construction. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/identify.h"
#include "test_support.h"

typedef struct {
  size_t n;
  double fs, *t, *x, *v;
} rec;

static rec make(double fs, double dur, double on0, double on1, double a12) {
  rec r;
  r.fs = fs;
  r.n = (size_t)(fs * dur);
  r.t = malloc(r.n * sizeof(double));
  r.x = malloc(r.n * sizeof(double));
  r.v = malloc(r.n * sizeof(double));
  for (size_t i = 0; i < r.n; i++) {
    double t = (double)i / fs;
    int on = t > on0 && t < on1;
    r.t[i] = t;
    r.x[i] = on ? a12 * sin(2 * M_PI * 12 * t) + 0.02 * sin(2 * M_PI * 36 * t) : 0.0;
    r.v[i] = on ? 0.4 : 0.0;
  }
  return r;
}

static void drop(rec *r) {
  free(r->t);
  free(r->x);
  free(r->v);
}

static void test_compare(void **state) {
  (void)state;
  rec m = make(512, 12, 1.7, 10.7, 0.06), s = make(1024, 11, 1.0, 10.0, 0.05);
  lv_identify_compare_signal cm = {"meas", m.t, m.x, m.n, m.fs, m.v};
  lv_identify_compare_signal cs = {"sim", s.t, s.x, s.n, s.fs, s.v};
  lv_identify_compare_opts o;
  lv_identify_compare_opts_default(&o);
  lv_identify_compare_result r;
  lv_error err;
  assert_int_equal(lv_identify_compare(&cm, &cs, &o, &r, &err), LV_OK);
  /* the first sample above 2 % of the speed: just after 1.7 s and 1.0 s */
  assert_true(fabs((r.start[0]) - (1.7)) <= 1.0 / 512 + 1e-12);
  assert_true(fabs((r.start[1]) - (1.0)) <= 1.0 / 1024 + 1e-12);
  assert_true(fabs((r.fmax) - (128.0)) <= 0);
  assert_int_equal(r.n_bands, 5); /* 1-5, 5-10, 10-20, 20-50, 50-100: the last edge ends a band */
  /* 10-20 Hz: the 12 Hz tones, 20-50 Hz: the 36 Hz tones. The tones switch on and off within
   * the common span, which leaks a few per cent of broadband energy: 5 %. */
  assert_close(r.bands[2].rms_measured, 0.06 / sqrt(2.0), 0.05, 0);
  assert_close(r.bands[2].rms_simulated, 0.05 / sqrt(2.0), 0.05, 0);
  assert_close(r.bands[2].ratio, 0.05 / 0.06, 0.05, 0);
  assert_close(r.bands[3].ratio, 1.0, 0.05, 0);
  assert_true(r.bands[4].high_hz == 100.0);
  int m12 = 0, m36 = 0;
  for (size_t k = 0; k < r.n_peaks; k++) {
    const lv_identify_peak_pair *p = &r.peaks[k];
    if (fabs(p->frequency_measured_hz - 12) < 0.5) {
      m12 = 1;
      assert_true(fabs((p->frequency_simulated_hz) - (12)) <= 0.5);
      /* 20 log10(0.06 / 0.05) dB between the two */
      assert_true(fabs((p->level_measured_db - p->level_simulated_db) - (20 * log10(0.06 / 0.05))) <= 0.3);
    }
    if (fabs(p->frequency_measured_hz - 36) < 0.5) m36 = isfinite(p->frequency_simulated_hz);
  }
  assert_true(m12 && m36);
  lv_identify_compare_result_free(&r);
  /* a given shift instead: the measured time moved by -0.7 s gives the same span start */
  o.align = LV_IDENTIFY_ALIGN_SHIFT;
  o.shift = -0.7;
  assert_int_equal(lv_identify_compare(&cm, &cs, &o, &r, &err), LV_OK);
  assert_true(r.start[0] == 0.7 && r.start[1] == 0.0);
  assert_close(r.bands[2].ratio, 0.05 / 0.06, 0.05, 0);
  lv_identify_compare_result_free(&r);
  /* bad input */
  o.shift = 100;
  assert_int_equal(lv_identify_compare(&cm, &cs, &o, &r, &err), LV_ERR_INPUT);
  o.shift = 0;
  o.fmax = 400;
  assert_int_equal(lv_identify_compare(&cm, &cs, &o, &r, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "Nyquist"));
  drop(&m);
  drop(&s);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_compare)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
