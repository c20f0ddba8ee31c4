/* ISO 2631-1 / ISO 8041 frequency weightings Wk and Wd: the analog definition and its digital
 * second-order sections (bilinear high-pass, magnitude-matched low-pass, H_t and H_s). Why the
 * matched design and how the zeros are found: docs/ride-quality.md, "Digital weighting filters". */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/weighting.h"
#include "signal/signal_internal.h"

lv_status lv_weighting_params_get(lv_weighting_type type, lv_weighting_params *p, lv_error *err) {
  memset(p, 0, sizeof *p);
  /* ISO 8041 / ISO 2631-1 Annex A, Table A.2 (band limiting is common to both) */
  p->f1 = 0.4;
  p->f2 = 100.0;
  p->q4 = 0.63;
  p->k = 1.0;
  switch (type) {
  case LV_WEIGHTING_WK:
    p->f3 = p->f4 = 12.5;
    p->f5 = 2.37;
    p->q5 = 0.91;
    p->f6 = 3.35;
    p->q6 = 0.91;
    return LV_OK;
  case LV_WEIGHTING_WD:
    p->f3 = p->f4 = 2.0;
    return LV_OK;
  }
  return lv_error_set(err, LV_ERR_INPUT, "weighting: unknown weighting %d", (int)type);
}

const char *lv_weighting_name(lv_weighting_type type) {
  return type == LV_WEIGHTING_WK ? "Wk" : type == LV_WEIGHTING_WD ? "Wd" : "?";
}

/* An analog section (n0 + n1 s + n2 s^2) / (d0 + d1 s + d2 s^2), s in rad/s. */
typedef struct {
  double n[3], d[3];
} analog_section;

/* The sections of the definition: high-pass, low-pass, H_t, H_s (when present). */
static size_t analog_sections(const lv_weighting_params *p, analog_section *s) {
  double w1 = 2.0 * LV_PI * p->f1, w2 = 2.0 * LV_PI * p->f2;
  double w3 = 2.0 * LV_PI * p->f3, w4 = 2.0 * LV_PI * p->f4;
  size_t k = 0;
  s[k++] = (analog_section){{0.0, 0.0, 1.0}, {w1 * w1, M_SQRT2 * w1, 1.0}};
  s[k++] = (analog_section){{w2 * w2, 0.0, 0.0}, {w2 * w2, M_SQRT2 * w2, 1.0}};
  s[k++] = (analog_section){{1.0, 1.0 / w3, 0.0}, {1.0, 1.0 / (p->q4 * w4), 1.0 / (w4 * w4)}};
  if (p->f5 > 0.0 && p->f6 > 0.0) {
    double w5 = 2.0 * LV_PI * p->f5, w6 = 2.0 * LV_PI * p->f6, g = (w5 / w6) * (w5 / w6);
    s[k++] = (analog_section){{g, g / (p->q5 * w5), g / (w5 * w5)},
                              {1.0, 1.0 / (p->q6 * w6), 1.0 / (w6 * w6)}};
  }
  for (size_t i = 0; i < 3; i++) s[0].n[i] *= p->k; /* the overall gain goes into one section */
  return k;
}

static double complex section_at(const analog_section *s, double f) {
  double complex jw = CMPLX(0.0, 2.0 * LV_PI * f);
  return (s->n[0] + jw * (s->n[1] + jw * s->n[2])) / (s->d[0] + jw * (s->d[1] + jw * s->d[2]));
}

void lv_weighting_analog(const lv_weighting_params *p, double f, double *re, double *im) {
  analog_section s[4];
  size_t ns = analog_sections(p, s);
  double complex h = 1.0;
  for (size_t i = 0; i < ns; i++) h *= section_at(&s[i], f);
  *re = creal(h);
  *im = cimag(h);
}

double lv_weighting_analog_mag(const lv_weighting_params *p, double f) {
  double re, im;
  lv_weighting_analog(p, f, &re, &im);
  return hypot(re, im);
}

/* ------------------------------------------------------------ digital sections */

/* Bilinear transform with pre-warping at f_w: s = K (1 - z^-1) / (1 + z^-1) with
 * K = w_w / tan(w_w / (2 fs)), so that the response at f_w is exact. */
static void bilinear_section(const analog_section *s, double fs, double fw, double c[6]) {
  double ww = 2.0 * LV_PI * fw, K = ww / tan(ww / (2.0 * fs)), K2 = K * K;
  const double *n = s->n, *d = s->d;
  double b0 = n[0] + n[1] * K + n[2] * K2, b1 = 2.0 * (n[0] - n[2] * K2),
         b2 = n[0] - n[1] * K + n[2] * K2;
  double a0 = d[0] + d[1] * K + d[2] * K2, a1 = 2.0 * (d[0] - d[2] * K2),
         a2 = d[0] - d[1] * K + d[2] * K2;
  c[0] = b0 / a0;
  c[1] = b1 / a0;
  c[2] = b2 / a0;
  c[3] = 1.0;
  c[4] = a1 / a0;
  c[5] = a2 / a0;
}

static double complex digital_at(const double c[6], double f, double fs) {
  double complex z1 = cexp(CMPLX(0.0, -2.0 * LV_PI * f / fs));
  return (c[0] + z1 * (c[1] + z1 * c[2])) / (1.0 + z1 * (c[4] + z1 * c[5]));
}

/* Matched poles: A(z) = 1 + a1 z^-1 + a2 z^-2 with roots exp(p / fs) of the analog poles p. */
static void matched_poles(const analog_section *s, double fs, double *a1, double *a2) {
  const double *d = s->d;
  double T = 1.0 / fs, disc = d[1] * d[1] - 4.0 * d[2] * d[0];
  if (disc < 0.0) {
    double sigma = d[1] / (2.0 * d[2]), wd = sqrt(-disc) / (2.0 * d[2]);
    *a1 = -2.0 * exp(-sigma * T) * cos(wd * T);
    *a2 = exp(-2.0 * sigma * T);
  } else { /* real poles, computed without cancellation */
    double q = -0.5 * (d[1] + copysign(sqrt(disc), d[1]));
    double p1 = q / d[2], p2 = d[0] / q;
    *a1 = -(exp(p1 * T) + exp(p2 * T));
    *a2 = exp((p1 + p2) * T);
  }
}

/* The design of section k of a cascade whose sections 0..k-1 are already digital: section k
 * is fitted to its analog magnitude times the error left by the earlier ones, so the cascade
 * (not each section) follows the analog weighting. */
typedef struct {
  const analog_section *s; /* all analog sections */
  const double *coef;      /* digital sections 0..k-1 */
  size_t k;
  double fs;
} design_ctx;

/* |digital| / |analog| of the sections designed so far, at f (a section that is zero there,
 * the high-pass at DC, counts as exact). */
static double earlier_ratio(const design_ctx *x, double f) {
  double r = 1.0;
  for (size_t i = 0; i < x->k; i++) {
    double ha = cabs(section_at(&x->s[i], f));
    if (ha > 0.0) r *= cabs(digital_at(x->coef + 6 * i, f, x->fs)) / ha;
  }
  return r;
}

/* Upper end of the band over which the cascade is fitted and judged. */
#define FIT_FRACTION 0.3

/* Worst relative magnitude error of the cascade up to section k (digital c) against the
 * analog one on a log grid 0.1 Hz .. FIT_FRACTION fs. */
static double cascade_error(const design_ctx *x, const double c[6]) {
  double worst = 0.0, lo = log(0.1), hi = log(FIT_FRACTION * x->fs);
  for (int i = 0; i <= 120; i++) {
    double f = exp(lo + (hi - lo) * i / 120.0);
    double ha = cabs(section_at(&x->s[x->k], f)), hd = cabs(digital_at(c, f, x->fs));
    double e = fabs(earlier_ratio(x, f) * hd / ha - 1.0);
    if (e > worst) worst = e;
  }
  return worst;
}

/* |A(e^jw)|^2 |H_a(j w fs)|^2 / ratio^2 at f: the squared magnitude the numerator must have
 * (ratio: the error of the earlier sections, to be compensated). */
static double numerator_target(const design_ctx *x, double a1, double a2, double f) {
  double complex z1 = cexp(CMPLX(0.0, -2.0 * LV_PI * f / x->fs));
  double am = cabs(1.0 + z1 * (a1 + z1 * a2)), ha = cabs(section_at(&x->s[x->k], f));
  double r = earlier_ratio(x, f);
  return ha * ha * am * am / (r * r);
}

/* Numerator b0 + b1 z^-1 + b2 z^-2 for matched poles a1, a2 whose squared magnitude is the
 * quadratic P(c) = q0 + q1 c + q2 c^2 in c = cos w (|B|^2 = r0 + 2 r1 c + 2 r2 cos 2w with
 * r2 = b0 b2, so q2 = 4 b0 b2, P(1) = (b0 + b1 + b2)^2, P(-1) = (b0 - b1 + b2)^2).
 * b follows from S+ = b0 + b1 + b2 = sqrt(P(1)), S- = b0 - b1 + b2 = sgn sqrt(P(-1)) and
 * b0 b2 = q2 / 4; the zeros are then made minimum phase. Returns 0 when no real numerator has
 * this squared magnitude. */
static int numerator_from_q(const double q[3], double a1, double a2, double sgn, double c[6]) {
  double p1 = q[0] + q[1] + q[2], pm1 = q[0] - q[1] + q[2];
  if (p1 < 0.0 || pm1 < 0.0) return 0;
  double sp = sqrt(p1), sm = sgn * sqrt(pm1);
  double m = 0.5 * (sp + sm), b1 = 0.5 * (sp - sm), disc = m * m - q[2];
  if (disc < 0.0 || m == 0.0) return 0;
  double b0 = 0.5 * (m + copysign(sqrt(disc), m)), b2 = q[2] / (4.0 * b0);
  /* minimum phase: reflect a real zero outside the unit circle (|B|^2 is unchanged when a zero
   * z0 is replaced by 1/z0 and the gain multiplied by |z0|) */
  double dz = b1 * b1 - 4.0 * b0 * b2;
  if (dz > 0.0) {
    double r = -0.5 * (b1 + copysign(sqrt(dz), b1)); /* b0 z^2 + b1 z + b2 = b0 (z-z1)(z-z2) */
    double z1 = r / b0, z2 = b2 / r, g = b0;
    if (fabs(z1) > 1.0) { g *= fabs(z1); z1 = 1.0 / z1; }
    if (fabs(z2) > 1.0) { g *= fabs(z2); z2 = 1.0 / z2; }
    b0 = g;
    b1 = -g * (z1 + z2);
    b2 = g * z1 * z2;
  } else if (fabs(b2) > fabs(b0)) { /* complex pair outside: reverse the polynomial */
    double t = b0;
    b0 = b2;
    b2 = t;
  }
  c[0] = b0;
  c[1] = b1;
  c[2] = b2;
  c[3] = 1.0;
  c[4] = a1;
  c[5] = a2;
  return 1;
}

/* q from three matching conditions: P = target at DC, fs/2 and fm. */
static void q_three_point(const design_ctx *x, double a1, double a2, double fm, double q[3]) {
  double g0 = numerator_target(x, a1, a2, 0.0), gn = numerator_target(x, a1, a2, 0.5 * x->fs);
  double gm = numerator_target(x, a1, a2, fm), cm = cos(2.0 * LV_PI * fm / x->fs);
  q[1] = 0.5 * (g0 - gn);
  double sum = 0.5 * (g0 + gn);
  q[2] = (gm - q[1] * cm - sum) / (cm * cm - 1.0);
  q[0] = sum - q[2];
}

/* q by least squares of the relative error of P on a log grid 0.1 Hz .. fmax, with P(1) equal
 * to the target (exact DC gain): P = g0 + q1 (c - 1) + q2 (c^2 - 1). */
static void q_least_squares(const design_ctx *x, double a1, double a2, double fmax, double q[3]) {
  double fs = x->fs, g0 = numerator_target(x, a1, a2, 0.0);
  double m11 = 0.0, m12 = 0.0, m22 = 0.0, r1 = 0.0, r2 = 0.0, lo = log(0.1), hi = log(fmax);
  for (int i = 0; i <= 200; i++) {
    double f = exp(lo + (hi - lo) * i / 200.0), c = cos(2.0 * LV_PI * f / fs);
    double g = numerator_target(x, a1, a2, f), w = 1.0 / (g * g);
    double u = c - 1.0, v = c * c - 1.0, y = g - g0;
    m11 += w * u * u;
    m12 += w * u * v;
    m22 += w * v * v;
    r1 += w * u * y;
    r2 += w * v * y;
  }
  double det = m11 * m22 - m12 * m12;
  q[1] = (r1 * m22 - r2 * m12) / det;
  q[2] = (m11 * r2 - m12 * r1) / det;
  q[0] = g0 - q[1] - q[2];
}

/* The best magnitude-matched section: the third matching frequency and the sign of the
 * Nyquist value are chosen, among a few candidates, for the smallest worst-case error. Falls
 * back to the bilinear transform (pre-warped at the section's natural frequency or fs/4) if
 * that is better, which it never is for the ISO sections but keeps the design total. */
static void matched_section(const design_ctx *x, double c[6]) {
  const analog_section *s = &x->s[x->k];
  double fs = x->fs;
  double f0 = sqrt(s->d[0] / s->d[2]) / (2.0 * LV_PI);
  double fw = f0 < 0.4 * fs ? f0 : 0.25 * fs;
  bilinear_section(s, fs, fw, c);
  double best = cascade_error(x, c);
  double a1, a2;
  matched_poles(s, fs, &a1, &a2);
  /* candidates: three-point matches (DC, fs/2 and a third frequency) and least-squares fits
   * up to a few band edges; each with both signs of the numerator at z = -1 */
  double q[20][3];
  int nq = 0;
  if (f0 < 0.45 * fs) q_three_point(x, a1, a2, f0, q[nq++]);
  for (int k = 1; k <= 9; k++) q_three_point(x, a1, a2, 0.05 * k * fs, q[nq++]);
  for (int k = 1; k <= 9; k++) q_least_squares(x, a1, a2, 0.05 * k * fs, q[nq++]);
  for (int i = 0; i < nq; i++)
    for (int sg = 0; sg < 2; sg++) {
      double t[6];
      if (!numerator_from_q(q[i], a1, a2, sg ? -1.0 : 1.0, t)) continue;
      double e = cascade_error(x, t);
      if (e < best) {
        best = e;
        memcpy(c, t, sizeof t);
      }
    }
}

lv_status lv_weighting_design(lv_weighting_type type, double fs, lv_signal_sos *sos,
                              lv_error *err) {
  memset(sos, 0, sizeof *sos);
  lv_weighting_params p;
  lv_status st = lv_weighting_params_get(type, &p, err);
  if (st != LV_OK) return st;
  if (!(fs >= LV_WEIGHTING_MIN_FS) || !isfinite(fs))
    return lv_error_set(err, LV_ERR_INPUT,
                        "weighting %s: sampling rate %g Hz is too low; at least %g Hz is needed "
                        "(the weighting's main band 4-8 Hz must lie well below fs/2)",
                        lv_weighting_name(type), fs, LV_WEIGHTING_MIN_FS);
  analog_section s[4];
  size_t ns = analog_sections(&p, s);
  sos->coef = malloc(6 * ns * sizeof *sos->coef);
  if (!sos->coef) return lv_error_set(err, LV_ERR_NOMEM, "weighting: out of memory");
  sos->nsections = ns;
  sos->order = 2 * (int)ns;
  /* the high-pass corner (0.4 Hz) is at most 0.02 fs: the bilinear transform pre-warped there
   * is exact at the corner and within 1e-4 everywhere (checked by the tests) */
  bilinear_section(&s[0], fs, p.f1, sos->coef);
  for (size_t i = 1; i < ns; i++) {
    design_ctx x = {s, sos->coef, i, fs};
    matched_section(&x, sos->coef + 6 * i);
  }
  return LV_OK;
}

lv_status lv_weighting_apply(lv_weighting_type type, double fs, const double *x, size_t n,
                             double *y, lv_error *err) {
  lv_signal_sos sos;
  lv_status st = lv_weighting_design(type, fs, &sos, err);
  if (st != LV_OK) return st;
  st = lv_signal_sosfilt(&sos, x, n, y, NULL, err);
  lv_signal_sos_free(&sos);
  return st;
}
