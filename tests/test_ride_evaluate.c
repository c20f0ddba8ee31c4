/* ISO 18738-1 evaluation (lv_ride_evaluate) on synthetic travels whose values are known in
 * closed form: a jerk-limited profile with raised-cosine acceleration ramps (acceleration,
 * speed, jerk and the time at which the speed reaches a fraction of its maximum all analytic),
 * plus a known sinusoidal vibration whose weighted peak-to-peak value is 2 A |W(f)| with |W|
 * from the analog ISO 8041 formula written out here. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/ride.h"
#include "test_support.h"

#define PI 3.14159265358979323846

/* |a - b| <= tol */
#define assert_abs(a, b, tol)                                                                    \
  do {                                                                                          \
    double a_ = (a), b_ = (b);                                                                  \
    if (!(fabs(a_ - b_) <= (tol)))                                                              \
      fail_msg("%s = %.17g, expected %.17g +- %g", #a, a_, b_, (double)(tol));                  \
  } while (0)

/* A travel: rest, acceleration (ramp up Tr, hold Ta, ramp down Tr), constant speed Tc,
 * deceleration (the mirror image), rest. dir = +1 up, -1 down. */
typedef struct {
  double rest, tr, ta, tc, am, dir;
} profile;

/* Acceleration and speed at t by pieces; returns the acceleration. */
static double profile_at(const profile *p, double t, double *v, double *j) {
  double edges[8], a = 0.0, speed = 0.0, jerk = 0.0;
  double d[7] = {p->rest, p->tr, p->ta, p->tr, p->tc, p->tr, p->ta};
  edges[0] = 0.0;
  for (int k = 0; k < 7; k++) edges[k + 1] = edges[k] + d[k];
  /* pieces after the rest: 1 up-ramp +, 2 hold +, 3 down-ramp +, 4 constant, 5 ramp to -am,
   * 6 hold -, 7 ramp back to 0 */
  double tt[9] = {edges[0], edges[1], edges[2], edges[3], edges[4], edges[5], edges[6], edges[7],
                  edges[7] + p->tr};
  double w = PI / p->tr;
  for (int k = 1; k <= 7; k++) {
    double t0 = tt[k], t1 = tt[k + 1];
    if (t <= t0) break;
    double tau = (t < t1 ? t : t1) - t0;
    int in = t <= t1;
    switch (k) {
    case 1:
    case 5: { /* ramp 0 -> s am */
      double s = k == 1 ? 1.0 : -1.0;
      speed += s * p->am / 2 * (tau - sin(w * tau) / w);
      if (in) { a = s * p->am / 2 * (1 - cos(w * tau)); jerk = s * p->am / 2 * w * sin(w * tau); }
      break;
    }
    case 2:
    case 6: {
      double s = k == 2 ? 1.0 : -1.0;
      speed += s * p->am * tau;
      if (in) { a = s * p->am; jerk = 0.0; }
      break;
    }
    case 3:
    case 7: { /* ramp s am -> 0 */
      double s = k == 3 ? 1.0 : -1.0;
      speed += s * p->am / 2 * (tau + sin(w * tau) / w);
      if (in) { a = s * p->am / 2 * (1 + cos(w * tau)); jerk = -s * p->am / 2 * w * sin(w * tau); }
      break;
    }
    default:
      if (in) { a = 0.0; jerk = 0.0; }
    }
    if (in) break;
    if (k == 7) { a = 0.0; jerk = 0.0; }
  }
  if (v) *v = p->dir * speed;
  if (j) *j = p->dir * jerk;
  return p->dir * a;
}

static double profile_end(const profile *p) {
  return 2 * p->rest + 4 * p->tr + 2 * p->ta + p->tc;
}

/* First time after the travel start at which the analytic speed reaches frac v_max (rising);
 * bisection on the analytic speed over the acceleration stage (monotonic there). */
static double time_at_fraction(const profile *p, double frac) {
  double vm = p->am * (p->tr + p->ta), lo = p->rest, hi = p->rest + 2 * p->tr + p->ta;
  for (int i = 0; i < 200; i++) {
    double mid = 0.5 * (lo + hi), v;
    profile_at(p, mid, &v, NULL);
    if (fabs(v) < frac * vm) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

static double *make_signal(const profile *p, double fs, double offset, double amp, double fv,
                           size_t *n) {
  *n = (size_t)floor(profile_end(p) * fs) + 1;
  double *a = malloc(*n * sizeof *a);
  assert_non_null(a);
  for (size_t i = 0; i < *n; i++) {
    double t = (double)i / fs;
    a[i] = offset + profile_at(p, t, NULL, NULL) + amp * sin(2 * PI * fv * t);
  }
  return a;
}

/* |Wk(f)| or |Wd(f)| from the ISO 8041 definition, written out independently. */
static double weighting_mag(int wk, double f) {
  double complex s = CMPLX(0.0, 2 * PI * f);
  double w1 = 2 * PI * 0.4, w2 = 2 * PI * 100, w34 = 2 * PI * (wk ? 12.5 : 2.0);
  double complex h = s * s / (s * s + sqrt(2.0) * w1 * s + w1 * w1) *
                     w2 * w2 / (s * s + sqrt(2.0) * w2 * s + w2 * w2) *
                     (1.0 + s / w34) / (1.0 + s / (0.63 * w34) + s * s / (w34 * w34));
  if (wk) {
    double w5 = 2 * PI * 2.37, w6 = 2 * PI * 3.35;
    h *= (1.0 + s / (0.91 * w5) + s * s / (w5 * w5)) / (1.0 + s / (0.91 * w6) + s * s / (w6 * w6)) *
         (w5 / w6) * (w5 / w6);
  }
  return cabs(h);
}

static const profile WITH_CONSTANT = {2.0, 1.0, 1.0, 8.0, 0.8, 1.0};

/* Profile only (with a gravity offset): acceleration, jerk, speed, regions, travel time.
 * Tolerances: the 10 Hz zero-phase low-pass alters the raised-cosine profile (content below
 * 2 Hz, gain 1 - (f/11.2)^8 > 1 - 1e-3) by < 1e-3 relative; boundaries are found on the sample
 * grid (1 ms) and the start/stop zero crossings of the low-passed acceleration lie within the
 * filter's reach (~0.05 s) of the analytic corners. */
static void test_profile_values(void **state) {
  (void)state;
  for (int dir = -1; dir <= 1; dir += 2) {
    profile p = WITH_CONSTANT;
    p.dir = dir;
    double fs = 1000.0;
    size_t n;
    double *a = make_signal(&p, fs, 9.80665, 0.0, 0.0, &n);
    lv_ride_options o;
    lv_ride_options_default(&o);
    lv_ride_result r;
    lv_error err;
    assert_int_equal(lv_ride_evaluate(a, n, fs, &o, &r, &err), LV_OK);
    double vm = p.am * (p.tr + p.ta), jm = p.am * PI / (2 * p.tr);
    assert_int_equal(r.direction, dir);
    assert_true(r.has_constant_speed);
    assert_close(r.offset, 9.80665, 1e-9, 0.0);
    assert_close(r.acceleration_max, p.am, 1e-3, 0.0);
    assert_close(r.deceleration_max, p.am, 1e-3, 0.0);
    assert_close(r.jerk_max, jm, 2e-3, 0.0);
    assert_close(r.speed_max, vm, 1e-3, 0.0);
    /* V95 of a flat plateau bounded at 95 %: the top values are v_max */
    assert_close(r.speed_v95, vm, 1e-3, 0.0);
    /* A95 of the acceleration region: 95 % of the samples of [start, constant_start] lie at
     * or below am: the hold (1 s) is 1/2.4 of that region; A95 = am within the low-pass error */
    assert_close(r.acceleration_a95, p.am, 1e-3, 0.0);
    assert_close(r.deceleration_a95, p.am, 1e-3, 0.0);
    double tc1 = time_at_fraction(&p, 0.95);
    double tc2 = profile_end(&p) - tc1; /* symmetric profile */
    assert_abs(r.regions.start, p.rest, 0.05);
    assert_abs(r.regions.stop, profile_end(&p) - p.rest, 0.05);
    assert_abs(r.regions.constant_start, tc1, 2e-3);
    assert_abs(r.regions.constant_end, tc2, 2e-3);
    assert_abs(r.regions.accel_end, tc1, 2e-3);
    assert_abs(r.regions.decel_start, tc2, 2e-3);
    assert_abs(r.travel_time, profile_end(&p) - 2 * p.rest, 0.1);
    /* no vibration: the weighted profile in the constant-speed region is a slow transient of
     * the 0.4 Hz high-pass, far below the acceleration */
    assert_true(!(r.vibration_max_pk_pk > 0.05 * p.am));
    lv_ride_result_free(&r);

    /* the same travel in g, with a different offset: the same values */
    for (size_t i = 0; i < n; i++) a[i] = (a[i] - 9.80665 + 9.81) / LV_RIDE_G;
    o.units_g = 1;
    assert_int_equal(lv_ride_evaluate(a, n, fs, &o, &r, &err), LV_OK);
    assert_close(r.offset, 9.81, 1e-9, 0.0);
    assert_close(r.acceleration_max, p.am, 1e-3, 0.0);
    assert_close(r.speed_max, vm, 1e-3, 0.0);
    lv_ride_result_free(&r);
    free(a);
  }
}

/* Profile plus a sinusoid A sin(2 pi f t) through the whole record (z: on the vertical
 * travel signal; x: in a horizontal signal, the travel in the vertical one) over a 60 s
 * constant-speed stage. Every half-period pair of a steady sinusoid has the peak-to-peak value
 * 2 A |W(f)|.
 * - Steady tone: A95 = 2 A |W(f)|. On z, the weighted profile transient of the 0.4 Hz
 *   high-pass (up to 0.11 m/s^2 at the region start, decaying as exp(-1.8 t)) tilts or lifts
 *   the pairs of the first ~3 s (< 5 % of the values, about half of them above), so A95 is
 *   still the steady value; the maximum is only checked on x, where there is no transient.
 * - With a burst of amplitude 3 A (2 s, raised-cosine edges of 1 s, slow enough that the
 *   sidebands of the envelope are weighted like the tone) in the middle: maximum 6 A |W(f)|.
 *   (At the z region start the transient can join the tone into one pair of up to ~0.12
 *   m/s^2, see docs/ride-quality.md, "Profile transient": the burst keeps above that.)
 * Tolerance 1.5 %: the digital weighting is within 1 % of the analog one (test_weighting), and
 * the sampled peaks of a tone up to 25 Hz at 1 kHz lie within 1 - cos(pi f / fs) < 0.31 % of
 * the true ones. */
static void test_vibration_values(void **state) {
  (void)state;
  double freqs[] = {5.0, 12.5, 25.0};
  profile p = {2.0, 1.0, 1.0, 60.0, 0.8, 1.0};
  double fs = 1000.0, tmid = 0.5 * profile_end(&p);
  for (int axis = 0; axis < 2; axis++)
    for (int k = 0; k < 3; k++)
      for (int burst = 0; burst < 2; burst++) {
        /* amplitude: 0.05 m/s^2 weighted, ten times the default hysteresis */
        double f = freqs[k], w = weighting_mag(!axis, f), A = 0.05 / w;
        size_t n;
        double *a = make_signal(&p, fs, 9.80665, 0.0, 0.0, &n), *h = malloc(n * sizeof *h);
        assert_non_null(h);
        for (size_t i = 0; i < n; i++) {
          double t = (double)i / fs, u = fabs(t - tmid), amp = A;
          if (burst && u < 1.0) amp = 3 * A;
          else if (burst && u < 2.0) amp = A * (2.0 + cos(PI * (u - 1.0)));
          if (axis) h[i] = 0.3 + amp * sin(2 * PI * f * t); /* with a sensor offset */
          else a[i] += amp * sin(2 * PI * f * t);
        }
        lv_ride_options o;
        lv_ride_options_default(&o);
        o.axis = axis ? LV_RIDE_AXIS_X : LV_RIDE_AXIS_Z;
        o.vertical = axis ? a : NULL;
        lv_ride_result r;
        lv_error err;
        assert_int_equal(lv_ride_evaluate(axis ? h : a, n, fs, &o, &r, &err), LV_OK);
        if (burst) {
          if (!test_close(r.vibration_max_pk_pk, 6 * A * w, 0.015, 0.0))
            fail_msg("axis %d, %g Hz, burst: max %.6g, expected %.6g", axis, f,
                     r.vibration_max_pk_pk, 6 * A * w);
          /* the maximum lies in the burst top (the envelope is within 1.5 % of 3 A up to 0.1 s
           * beyond it; the weighting delays by a few ms) */
          assert_true(fabs(r.max_pk_pk.t1 - tmid) < 1.15 && fabs(r.max_pk_pk.t2 - tmid) < 1.15);
        } else {
          if (!test_close(r.vibration_a95_pk_pk, 2 * A * w, 0.015, 0.0) ||
              (axis && !test_close(r.vibration_max_pk_pk, 2 * A * w, 0.015, 0.0)))
            fail_msg("axis %d, %g Hz: max %.6g, A95 %.6g, expected %.6g", axis, f,
                     r.vibration_max_pk_pk, r.vibration_a95_pk_pk, 2 * A * w);
          /* two peak-to-peak values per period over the constant-speed region, less 3 (the
           * half-periods cut at the region edges and the pairs they would form), except (z) in
           * its first <= 3 s, where the transient lifts the tone so that it does not cross */
          double len = r.regions.constant_end - r.regions.constant_start;
          double lost = axis ? 0.05 : 3.0;
          if (!((double)r.n_pk_pk <= 2 * f * len + 1 && (double)r.n_pk_pk >= 2 * f * (len - lost) - 3))
            fail_msg("axis %d, %g Hz: %zu peak-to-peak values in %g s", axis, f, r.n_pk_pk, len);
          /* the maximum acceleration adds the low-passed vibration to am on the hold (1 s,
           * whole periods); low-pass gain |H|^2 = 1 / (1 + (f/fc)^8), fc = 11.165 Hz */
          double fc = 10.0 / pow(sqrt(2.0) - 1.0, 1.0 / 8.0), g = 1.0 / (1.0 + pow(f / fc, 8.0));
          assert_close(r.acceleration_max, p.am + (axis ? 0.0 : g * A), 2e-3, 0.0);
          assert_close(r.speed_max, p.am * (p.tr + p.ta), 0.01, 0.0);
        }
        lv_ride_result_free(&r);
        free(a);
        free(h);
      }
}

/* A short travel that never holds a constant speed: the speed peaks and the constant-speed
 * region is absent; acceleration and deceleration regions meet at the speed maximum. */
static void test_no_constant_speed(void **state) {
  (void)state;
  profile p = {2.0, 1.0, 0.5, 0.0, 0.8, -1.0};
  double fs = 500.0;
  size_t n;
  double *a = make_signal(&p, fs, 9.80665, 0.0, 0.0, &n);
  lv_ride_options o;
  lv_ride_options_default(&o);
  o.keep_signals = 1;
  lv_ride_result r;
  lv_error err;
  assert_int_equal(lv_ride_evaluate(a, n, fs, &o, &r, &err), LV_OK);
  assert_false(r.has_constant_speed);
  assert_true(isnan(r.regions.constant_start) && isnan(r.regions.constant_end));
  assert_true(isnan(r.vibration_max_pk_pk) && isnan(r.speed_v95));
  double tpeak = p.rest + 2 * p.tr + p.ta; /* symmetric: the speed peaks half-way */
  assert_abs(r.regions.accel_end, tpeak, 2.0 / fs);
  assert_abs(r.regions.decel_start, tpeak, 2.0 / fs);
  assert_int_equal(r.direction, -1);
  assert_close(r.speed_max, p.am * (p.tr + p.ta), 1e-3, 0.0);
  assert_close(r.acceleration_max, p.am, 1e-3, 0.0);
  assert_true(r.warnings.n >= 1);
  /* the kept signals: speed is zero outside the travel and matches the analytic speed */
  assert_non_null(r.speed);
  for (size_t i = 0; i < r.n; i += 50) {
    double v;
    profile_at(&p, (double)i / fs, &v, NULL);
    assert_abs(r.speed[i], v, 2e-3 * r.speed_max);
  }
  lv_ride_result_free(&r);
  free(a);

  /* with a constant stage of only 1 s, the plateau is still recognised */
  profile q = {2.0, 1.0, 0.5, 1.0, 0.8, 1.0};
  a = make_signal(&q, fs, 0.0, 0.0, 0.0, &n);
  o.remove_offset = 0;
  assert_int_equal(lv_ride_evaluate(a, n, fs, &o, &r, &err), LV_OK);
  assert_true(r.has_constant_speed);
  lv_ride_result_free(&r);
  free(a);
}

/* Values by name, display units, the check against limits, the n/a reasons and the jerk
 * ratio, on a hand-filled result (the definitions, not the evaluation). */
static void test_limits_units(void **state) {
  (void)state;
  lv_ride_result r;
  memset(&r, 0, sizeof r);
  r.vibration_max_pk_pk = NAN;
  r.vibration_a95_pk_pk = NAN;
  r.vibration_travel_max_pk_pk = 0.2;
  r.vibration_travel_a95_pk_pk = 0.1;
  r.acceleration_max = 0.9;
  r.jerk_max = 3.0;
  r.travel_time = 12.0;
  r.has_constant_speed = 1;
  for (int k = 0; k < LV_RIDE_LIMIT_COUNT; k++)
    assert_int_equal(lv_ride_limit_index(lv_ride_limit_names[k]), k);
  assert_true(lv_ride_value(&r, 2) == 0.2 && lv_ride_value(&r, 8) == 3.0 &&
              lv_ride_value(&r, 11) == 12.0);
  /* 1 mg = 9.80665e-3 m/s^2: 0.2 m/s^2 = 20.394 mg; jerk and time keep their units */
  assert_close(0.2 * lv_ride_display_scale(2, LV_RIDE_UNITS_MG), 20.394324, 1e-6, 0);
  assert_true(lv_ride_display_scale(8, LV_RIDE_UNITS_MG) == 1.0);
  assert_string_equal(lv_ride_display_unit(0, LV_RIDE_UNITS_MG), "mg");
  assert_string_equal(lv_ride_display_unit(8, LV_RIDE_UNITS_MG), "m/s³");
  lv_ride_units u;
  assert_true(lv_ride_units_parse("mg", &u) && u == LV_RIDE_UNITS_MG);
  assert_false(lv_ride_units_parse("g", &u));
  double lim[LV_RIDE_LIMIT_COUNT] = {0};
  lv_ride_check_row rows[LV_RIDE_LIMIT_COUNT];
  int verdict;
  assert_int_equal(lv_ride_check(&r, lim, rows, &verdict), 0);
  assert_int_equal(verdict, -1);
  lim[1] = 0.15; /* n/a: NaN value */
  lim[2] = 0.25; /* pass */
  assert_int_equal(lv_ride_check(&r, lim, rows, &verdict), 2);
  assert_int_equal(rows[0].verdict, -1);
  assert_int_equal(rows[1].verdict, 1);
  assert_int_equal(verdict, 1);
  lim[8] = 2.0; /* fail: 3 > 2 */
  assert_int_equal(lv_ride_check(&r, lim, rows, &verdict), 3);
  assert_int_equal(rows[2].verdict, 0);
  assert_int_equal(verdict, 0);
  lim[8] = 3.0; /* equal passes */
  lv_ride_check(&r, lim, rows, &verdict);
  assert_int_equal(verdict, 1);
  char buf[96];
  assert_non_null(strstr(lv_ride_vibration_na(&r, 0, 0.005, buf, sizeof buf), "hysteresis"));
  assert_null(lv_ride_vibration_na(&r, 1, 0.005, buf, sizeof buf));
  r.has_constant_speed = 0;
  assert_non_null(strstr(lv_ride_vibration_na(&r, 0, 0.005, buf, sizeof buf), "no constant"));
  assert_close(lv_ride_jerk_ratio(&r, 1.2), 2.5, 1e-15, 0);
  assert_true(isnan(lv_ride_jerk_ratio(&r, 0.0)));
}

/* Half-period peak-to-peak values on hand-made signals. */
static void test_pk_pk_definition(void **state) {
  (void)state;
  /* peaks +1, -2, +3, -1 between zero crossings, cut half-periods at both ends */
  double x[] = {0.5, -0.1, -0.5, 0.2, 1.0, 0.3, -1.0, -2.0, -0.5, 1.0, 3.0, 0.5, -1.0, -0.2, 0.4};
  lv_ride_pkpk *pp;
  size_t np;
  assert_int_equal(lv_ride_pk_pk(x, 0, 14, 1.0, 0.0, 0.0, &pp, &np, NULL), LV_OK);
  /* half-periods: [0.5] cut, [-0.1 -0.5], [0.2 1 0.3], [-1 -2 -0.5], [1 3 0.5], [-1 -0.2],
   * [0.4] cut: extremes -0.5, 1, -2, 3, -1 */
  assert_int_equal((int)np, 4);
  assert_close(pp[0].value, 1.5, 1e-15, 0.0);
  assert_close(pp[1].value, 3.0, 1e-15, 0.0);
  assert_close(pp[2].value, 5.0, 1e-15, 0.0);
  assert_close(pp[3].value, 4.0, 1e-15, 0.0);
  assert_abs(pp[2].t1, 7.0, 0.0);
  assert_abs(pp[2].t2, 10.0, 0.0);
  free(pp);
  /* a positive half-period split by a small dip (-0.1): without hysteresis it gives the
   * values 2.1, 1.6, 2.5; with hysteresis 0.2 the dip does not count and the true
   * peak-to-peak 2.0 - (-1.0) = 3.0 appears */
  double y[] = {-1.0, 0.5, 2.0, 0.1, -0.1, 0.1, 1.5, -0.3, -1.0, 0.5};
  assert_int_equal(lv_ride_pk_pk(y, 0, 9, 1.0, 0.0, 0.0, &pp, &np, NULL), LV_OK);
  assert_int_equal((int)np, 3);
  assert_close(pp[0].value, 2.1, 1e-15, 0.0);
  assert_close(pp[1].value, 1.6, 1e-15, 0.0);
  assert_close(pp[2].value, 2.5, 1e-15, 0.0);
  free(pp);
  assert_int_equal(lv_ride_pk_pk(y, 0, 9, 1.0, 0.0, 0.2, &pp, &np, NULL), LV_OK);
  assert_int_equal((int)np, 1);
  assert_close(pp[0].value, 3.0, 1e-15, 0.0);
  free(pp);
  /* nearest-rank percentile */
  double v[20];
  for (int i = 0; i < 20; i++) v[i] = 20 - i; /* 1..20 */
  assert_abs(lv_ride_percentile(v, 20, 95), 19.0, 0.0);
  assert_abs(lv_ride_percentile(v, 20, 100), 20.0, 0.0);
  assert_abs(lv_ride_percentile(v, 20, 50), 10.0, 0.0);
  assert_abs(lv_ride_percentile(v, 1, 95), 20.0, 0.0);
  assert_true(isnan(lv_ride_percentile(v, 0, 95)));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_profile_values),
      cmocka_unit_test(test_vibration_values),
      cmocka_unit_test(test_no_constant_speed),
      cmocka_unit_test(test_pk_pk_definition),
      cmocka_unit_test(test_limits_units),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
