/* Tests of the reference motion: the jerk-limited S-curve (exact distance,
 * continuity, bounds, short trips, symmetry, derivatives) and the
 * interpolated speed tables (exact integrals of the interpolant). */
#include <math.h>
#include <string.h>

#include "liftvib/drive.h"
#include "test_support.h"

/* Simpson's rule is exact for cubics, and the speed of each S-curve segment
 * is a quadratic: summing Simpson over the segments gives the exact distance,
 * computed independently of the profile's own closed-form positions. */
static double simpson_speed(const lv_drive_profile *p, double t0, double t1) {
  double s = 0.0;
  for (int k = 0; k < 7; k++) {
    double a = fmax(p->t_seg[k], t0), b = fmin(p->t_seg[k + 1], t1);
    if (b <= a) continue;
    /* v is continuous, so the end values need no one-sided evaluation */
    double va, vm, vb;
    lv_drive_profile_eval(p, a, NULL, &va, NULL, NULL);
    lv_drive_profile_eval(p, 0.5 * (a + b), NULL, &vm, NULL, NULL);
    lv_drive_profile_eval(p, b, NULL, &vb, NULL, NULL);
    s += (b - a) / 6.0 * (va + 4.0 * vm + vb);
  }
  return s;
}

static void check_profile(const lv_drive_profile *p) {
  /* Distance: Simpson over the segments, exact up to rounding (a few ulps
   * per segment times 7 segments: 1e-13 relative). */
  assert_close(simpson_speed(p, 0.0, p->total_time), p->distance, 1e-13, 1e-20);
  double s_end;
  lv_drive_profile_eval(p, p->total_time, &s_end, NULL, NULL, NULL);
  assert_true(s_end == p->distance);

  /* Continuity at every boundary: jumps over 2 eps bounded by slope * 2 eps. */
  const double eps = 1e-9;
  for (int k = 0; k < 8; k++) {
    double t = p->t_seg[k], s0, v0, a0, s1, v1, a1;
    lv_drive_profile_eval(p, t - eps, &s0, &v0, &a0, NULL);
    lv_drive_profile_eval(p, t + eps, &s1, &v1, &a1, NULL);
    assert_true(fabs(s1 - s0) <= 2.0 * eps * p->speed_max + 1e-12 * (1.0 + p->distance));
    assert_true(fabs(v1 - v0) <= 2.0 * eps * p->accel_max + 1e-12);
    assert_true(fabs(a1 - a0) <= 2.0 * eps * p->jerk_max + 1e-12);
  }

  /* Bounds and derivatives on a fine grid. Inside a segment s is a cubic, so
   * the central difference (s(t+h) - s(t-h)) / 2h differs from v by exactly
   * h^2 jerk / 6 (and v's difference from a by 0, a's from jerk by 0), plus
   * rounding ~ 1e-16 s / h. Points within h of a boundary are skipped. */
  const double h = 1e-4;
  double vmax_seen = 0.0, amax_seen = 0.0;
  for (int i = 0; i <= 4000; i++) {
    double t = p->total_time * i / 4000.0, s, v, a, j;
    lv_drive_profile_eval(p, t, &s, &v, &a, &j);
    assert_true(v >= -1e-15 && v <= p->speed_max * (1 + 1e-12));
    assert_true(fabs(a) <= p->accel_max * (1 + 1e-12));
    assert_true(fabs(j) <= p->jerk_max);
    assert_true(s >= -1e-15 && s <= p->distance * (1 + 1e-15));
    vmax_seen = fmax(vmax_seen, v);
    amax_seen = fmax(amax_seen, fabs(a));
    int near = 0;
    for (int k = 0; k < 8; k++) near |= fabs(t - p->t_seg[k]) < 2 * h;
    if (near) continue;
    double sp, vp, ap, sm, vm, am;
    lv_drive_profile_eval(p, t + h, &sp, &vp, &ap, NULL);
    lv_drive_profile_eval(p, t - h, &sm, &vm, &am, NULL);
    double tol = h * h * p->jerk_max / 6.0 + 1e-15 * (1.0 + p->distance) / h;
    assert_true(fabs((sp - sm) / (2 * h) - v) <= 1.01 * tol);
    assert_true(fabs((vp - vm) / (2 * h) - a) <= 1e-15 * (1.0 + p->speed_max) / h);
    assert_true(fabs((ap - am) / (2 * h) - j) <= 1e-15 * (1.0 + p->accel_max) / h);
  }
  /* The grid (spacing total/4000) comes within its spacing of the peaks: the
   * speed plateau (or vertex) is flat to second order there. */
  assert_true(vmax_seen <= p->speed_peak * (1 + 1e-12));
  assert_true(vmax_seen >= p->speed_peak * (1 - 1e-3));

  /* Symmetry about the middle of the motion. */
  double tm = 0.5 * (p->t_seg[0] + p->t_seg[7]);
  for (int i = 1; i <= 50; i++) {
    double tau = 0.5 * (p->t_seg[7] - p->t_seg[0]) * i / 50.0, s1, v1, a1, s2, v2, a2;
    lv_drive_profile_eval(p, tm + tau, &s1, &v1, &a1, NULL);
    lv_drive_profile_eval(p, tm - tau, &s2, &v2, &a2, NULL);
    assert_close(v1, v2, 1e-9, p->speed_max); /* abs floor 1e-9 v_max */
    assert_close(a1, -a2, 1e-9, p->accel_max);
    assert_close(s1 + s2, p->distance, 1e-12, 0);
  }
}

static void test_long_trip(void **state) {
  (void)state;
  lv_drive_profile p;
  /* Lab rig: 4.5 m at 0.4 m/s, 0.5 m/s^2, 1 m/s^3: t_j = 0.5, t_a = 0.3 s,
   * 0.26 m for each of acceleration and deceleration, cruise 9.95 s. */
  assert_int_equal(lv_drive_profile_init(&p, 4.5, 0.4, 0.5, 1.0, 0.5, NULL), LV_OK);
  assert_close(p.speed_peak, 0.4, 1e-15, 0);
  assert_close(p.accel_peak, 0.5, 1e-15, 0);
  assert_close(p.t_seg[1] - p.t_seg[0], 0.5, 1e-14, 0);
  assert_close(p.t_seg[2] - p.t_seg[1], 0.3, 1e-14, 0);
  assert_close(p.t_seg[4] - p.t_seg[3], 9.95, 1e-14, 0);
  assert_close(p.total_time, 0.5 + 2 * 1.3 + 9.95 + 0.5, 1e-14, 0);
  assert_close(p.s_seg[3], 0.26, 1e-14, 0);
  check_profile(&p);
  /* A real lift: 100 m at 6 m/s, 1 m/s^2, 1.5 m/s^3. */
  assert_int_equal(lv_drive_profile_init(&p, 100.0, 6.0, 1.0, 1.5, 1.0, NULL), LV_OK);
  check_profile(&p);
}

static void test_short_trips(void **state) {
  (void)state;
  lv_drive_profile p;
  /* Speed not reached, full acceleration: 0.25 <= D = 0.4 < 0.52. */
  assert_int_equal(lv_drive_profile_init(&p, 0.4, 0.4, 0.5, 1.0, 0.0, NULL), LV_OK);
  assert_true(p.speed_peak < 0.4);
  assert_close(p.accel_peak, 0.5, 1e-15, 0);
  assert_true(fabs((p.t_seg[4]) - (p.t_seg[3])) <= 1e-15); /* no cruise */
  /* The closed form satisfies D = v_p (v_p / a + a / j). */
  assert_close(p.speed_peak * (p.speed_peak / 0.5 + 0.5), 0.4, 1e-14, 0);
  check_profile(&p);
  /* Acceleration not reached: D = 0.1 < 2 a^3 / j^2 = 0.25, a_p^3 = D j^2 / 2. */
  assert_int_equal(lv_drive_profile_init(&p, 0.1, 0.4, 0.5, 1.0, 0.0, NULL), LV_OK);
  assert_close(p.accel_peak, cbrt(0.05), 1e-14, 0);
  assert_close(p.speed_peak, cbrt(0.05) * cbrt(0.05), 1e-14, 0);
  assert_true(fabs((p.t_seg[2]) - (p.t_seg[1])) <= 1e-15);
  check_profile(&p);
  /* Continuity of the solution across the branch point D = 0.25. */
  lv_drive_profile q;
  assert_int_equal(lv_drive_profile_init(&p, 0.25 * (1 + 1e-9), 0.4, 0.5, 1.0, 0.0, NULL), LV_OK);
  assert_int_equal(lv_drive_profile_init(&q, 0.25 * (1 - 1e-9), 0.4, 0.5, 1.0, 0.0, NULL), LV_OK);
  assert_close(p.speed_peak, q.speed_peak, 1e-8, 0);
  assert_close(p.accel_peak, q.accel_peak, 1e-8, 0);
  /* Continuity at the full-speed threshold D = 0.52. */
  assert_int_equal(lv_drive_profile_init(&p, 0.52 * (1 - 1e-9), 0.4, 0.5, 1.0, 0.0, NULL), LV_OK);
  assert_close(p.speed_peak, 0.4, 1e-8, 0);
  /* Rated speed reached before full acceleration (v j < a^2): a_p = sqrt(v j). */
  assert_int_equal(lv_drive_profile_init(&p, 3.0, 0.2, 1.0, 1.0, 0.0, NULL), LV_OK);
  assert_close(p.accel_peak, sqrt(0.2), 1e-15, 0);
  assert_close(p.speed_peak, 0.2, 1e-15, 0);
  check_profile(&p);
  /* ... and a short trip of that kind: D < 2 v sqrt(v / j) = 0.179. */
  assert_int_equal(lv_drive_profile_init(&p, 0.1, 0.2, 1.0, 1.0, 0.0, NULL), LV_OK);
  assert_close(p.accel_peak, cbrt(0.05), 1e-14, 0);
  check_profile(&p);
  /* Tiny trip: no cancellation trouble. */
  assert_int_equal(lv_drive_profile_init(&p, 1e-9, 0.4, 0.5, 1.0, 0.0, NULL), LV_OK);
  check_profile(&p);
}

static void test_installation_travel(void **state) {
  (void)state;
  lv_installation inst;
  memset(&inst, 0, sizeof inst);
  inst.has_travel = true;
  inst.travel.from_car_rope = 6.6;
  inst.travel.to_car_rope = 2.1;
  inst.travel.speed = 0.4;
  inst.travel.acceleration = 0.5;
  inst.travel.jerk = 1.0;
  inst.travel.dwell = 0.5;
  lv_drive_profile p;
  assert_int_equal(lv_drive_profile_from_installation(&inst, &p, NULL), LV_OK);
  assert_true(p.direction == 1.0); /* car rope shortens: car goes up */
  lv_drive_car_motion m;
  lv_drive_profile_car(&p, 0.0, &m);
  assert_true(m.car_rope == 6.6 && m.speed == 0.0);
  lv_drive_profile_car(&p, p.t_seg[3] + 1.0, &m);
  assert_close(m.speed, 0.4, 1e-14, 0);
  lv_drive_profile_car(&p, p.total_time, &m);
  assert_close(m.car_rope, 2.1, 1e-15, 0);
  /* Downwards: negative speed, car rope lengthens. */
  inst.travel.from_car_rope = 2.1;
  inst.travel.to_car_rope = 6.6;
  assert_int_equal(lv_drive_profile_from_installation(&inst, &p, NULL), LV_OK);
  lv_drive_profile_car(&p, p.t_seg[1] + 0.1, &m);
  assert_true(m.speed < 0 && m.accel < 0 && m.car_rope > 2.1);
  lv_drive_profile_car(&p, 1e9, &m);
  assert_close(m.car_rope, 6.6, 1e-15, 0);
  /* No travel: at rest throughout. */
  inst.travel.to_car_rope = 2.1;
  assert_int_equal(lv_drive_profile_from_installation(&inst, &p, NULL), LV_OK);
  assert_true(p.direction == 0.0 && p.total_time == 1.0);
  lv_drive_profile_car(&p, 0.7, &m);
  assert_true(m.speed == 0.0 && m.car_rope == 2.1);
  inst.has_travel = false;
  lv_error err;
  assert_int_equal(lv_drive_profile_from_installation(&inst, &p, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "travel"));
}

static void test_bad_profile(void **state) {
  (void)state;
  lv_drive_profile p;
  lv_error err;
  assert_int_equal(lv_drive_profile_init(&p, -1, 1, 1, 1, 0, &err), LV_ERR_INPUT);
  assert_int_equal(lv_drive_profile_init(&p, 1, 0, 1, 1, 0, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "speed"));
  assert_int_equal(lv_drive_profile_init(&p, 1, 1, -1, 1, 0, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "acceleration"));
  assert_int_equal(lv_drive_profile_init(&p, 1, 1, 1, NAN, 0, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "jerk"));
  assert_int_equal(lv_drive_profile_init(&p, 1, 1, 1, 1, -0.1, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "dwell"));
}

static void test_table_linear(void **state) {
  (void)state;
  const double t[] = {1.0, 2.0, 3.0, 4.0}, v[] = {0.0, 1.0, 1.0, 0.0};
  lv_drive_table *tab;
  assert_int_equal(lv_drive_table_create(t, v, 4, LV_DRIVE_INTERP_LINEAR, &tab, NULL), LV_OK);
  /* Trapezoid areas by hand. */
  assert_close(lv_drive_table_integral(tab, 4.0), 2.0, 1e-15, 0);
  assert_close(lv_drive_table_integral(tab, 1.5), 0.125, 1e-15, 0);
  assert_close(lv_drive_table_integral(tab, 2.5), 1.0, 1e-15, 0);
  assert_close(lv_drive_table_integral(tab, 3.5), 1.875, 1e-15, 0);
  assert_close(lv_drive_table_eval(tab, 1.25), 0.25, 1e-15, 0);
  assert_close(lv_drive_table_deriv(tab, 1.25), 1.0, 1e-14, 0);
  assert_close(lv_drive_table_deriv(tab, 3.5), -1.0, 1e-14, 0);
  assert_true(lv_drive_table_deriv2(tab, 1.5) == 0.0);
  /* Held ends. */
  assert_true(lv_drive_table_eval(tab, 0.0) == 0.0 && lv_drive_table_integral(tab, 0.0) == 0.0);
  assert_close(lv_drive_table_integral(tab, 10.0), 2.0, 1e-15, 0);
  assert_true(lv_drive_table_deriv(tab, 10.0) == 0.0);
  lv_drive_car_motion m;
  lv_drive_table_car(tab, 6.6, 2.5, &m);
  assert_close(m.car_rope, 5.6, 1e-15, 0);
  assert_close(m.speed, 1.0, 1e-15, 0);
  lv_drive_table_free(tab);
}

static void test_table_monotone(void **state) {
  (void)state;
  /* The S-curve speed sampled coarsely: non-uniform plateaus and ramps. */
  lv_drive_profile p;
  assert_int_equal(lv_drive_profile_init(&p, 4.5, 0.4, 0.5, 1.0, 0.5, NULL), LV_OK);
  enum { N = 61 };
  double t[N], v[N];
  for (int i = 0; i < N; i++) {
    t[i] = p.total_time * i / (N - 1) + 0.01 * sin(i); /* uneven spacing */
    if (i == 0) t[i] = 0.0;
    lv_drive_profile_eval(&p, t[i], NULL, &v[i], NULL, NULL);
  }
  lv_drive_table *tab;
  assert_int_equal(lv_drive_table_create(t, v, N, LV_DRIVE_INTERP_MONOTONE, &tab, NULL), LV_OK);
  for (int i = 0; i + 1 < N; i++) {
    double a = t[i], b = t[i + 1], m = 0.5 * (a + b);
    /* Simpson is exact on the cubic of each interval: the table integral
     * must equal it to rounding of the running integral (~1e-15 of 4.5 m,
     * differenced: 1e-12 m is generous). */
    double simpson = (b - a) / 6.0 *
                     (lv_drive_table_eval(tab, a) + 4.0 * lv_drive_table_eval(tab, m) +
                      lv_drive_table_eval(tab, b));
    double di = lv_drive_table_integral(tab, b) - lv_drive_table_integral(tab, a);
    assert_close(di, simpson, 1e-11, 0.1); /* floor: 1e-12 m */
    /* Monotone: no overshoot between the samples. */
    double lo = fmin(v[i], v[i + 1]), hi = fmax(v[i], v[i + 1]);
    for (int k = 1; k < 10; k++) {
      double y = lv_drive_table_eval(tab, a + (b - a) * k / 10.0);
      assert_true(y >= lo - 1e-15 && y <= hi + 1e-15);
    }
    /* Derivatives against central differences of the cubic: error of the
     * first derivative is h^2 y''' / 6, y''' below ~1e2 m/s^4 for this table:
     * 2e-9; rounding 1e-16 / h = 1e-11; tolerance 1e-6 m/s^2. The second
     * derivative's difference is exact on the cubic up to rounding
     * 1e-16 / h^2 ~ 1e-6: tolerance 1e-5 m/s^3. */
    double hh = 1e-5;
    double d1 = (lv_drive_table_eval(tab, m + hh) - lv_drive_table_eval(tab, m - hh)) / (2 * hh);
    assert_close(lv_drive_table_deriv(tab, m), d1, 1e-6, 1.0);
    double d2 = (lv_drive_table_deriv(tab, m + hh) - lv_drive_table_deriv(tab, m - hh)) / (2 * hh);
    assert_close(lv_drive_table_deriv2(tab, m), d2, 1e-5, 1.0);
  }
  /* The reconstructed distance of a coarse table approaches the true one;
   * the end value is held so the position stays at the end. */
  assert_close(lv_drive_table_integral(tab, p.total_time), 4.5, 2e-2, 0);
  lv_drive_table_free(tab);
}

static void test_table_errors(void **state) {
  (void)state;
  lv_drive_table *tab = (lv_drive_table *)1;
  lv_error err;
  const double t[] = {0.0, 1.0, 1.0}, v[] = {0, 1, 2};
  assert_int_equal(lv_drive_table_create(t, v, 3, LV_DRIVE_INTERP_LINEAR, &tab, &err),
                   LV_ERR_INPUT);
  assert_null(tab);
  assert_non_null(strstr(err.message, "increase"));
  assert_int_equal(lv_drive_table_create(t, v, 2, LV_DRIVE_INTERP_MONOTONE, &tab, &err),
                   LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "at least 3"));
  const double tn[] = {0.0, NAN}, vn[] = {0, 1};
  assert_int_equal(lv_drive_table_create(tn, vn, 2, LV_DRIVE_INTERP_LINEAR, &tab, &err),
                   LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "finite"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_long_trip),          cmocka_unit_test(test_short_trips),
      cmocka_unit_test(test_installation_travel), cmocka_unit_test(test_bad_profile),
      cmocka_unit_test(test_table_linear),       cmocka_unit_test(test_table_monotone),
      cmocka_unit_test(test_table_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
