/* Butterworth design: analog prototype -> frequency transformation ->
 * bilinear transform with pre-warping (the same steps and formulas as Octave's
 * butter/sftrans/bilinear), then grouping of the poles into second-order
 * sections with unit gain at the pass-band reference frequency. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/signal.h"
#include "signal/signal_internal.h"

#define LV_J CMPLX(0.0, 1.0)

static lv_status check_design(int order, lv_signal_band type, double f1, double f2, double fs,
                              lv_error *err) {
  if (order < 1 || order > 64)
    return lv_error_set(err, LV_ERR_INPUT, "butter: order must be in [1, 64] (got %d)", order);
  if (!(fs > 0.0) || !isfinite(fs))
    return lv_error_set(err, LV_ERR_INPUT, "butter: sampling rate must be > 0 Hz (got %g)", fs);
  if (!(f1 > 0.0 && f1 < 0.5 * fs))
    return lv_error_set(err, LV_ERR_INPUT,
                        "butter: cut-off must be in (0, %g) Hz, below fs/2 (got %g)", 0.5 * fs,
                        f1);
  if (type == LV_SIGNAL_BANDPASS && !(f2 > f1 && f2 < 0.5 * fs))
    return lv_error_set(err, LV_ERR_INPUT,
                        "butter: band-pass upper edge must be in (%g, %g) Hz (got %g)", f1,
                        0.5 * fs, f2);
  if (type != LV_SIGNAL_LOWPASS && type != LV_SIGNAL_HIGHPASS && type != LV_SIGNAL_BANDPASS)
    return lv_error_set(err, LV_ERR_INPUT, "butter: unknown filter type %d", (int)type);
  return LV_OK;
}

/* Digital zeros, poles and gain; arrays of np = order or 2*order entries. */
static void design_zpk(int order, lv_signal_band type, double f1, double f2, double fs,
                       double complex *zz, double complex *zp, double complex *zd, double *gain,
                       size_t *np) {
  int n = order;
  /* Pre-warping: the analog edge tan(pi f / fs) maps exactly onto f under the
   * bilinear transform s = (z - 1) / (z + 1) (Octave's T = 2 convention). */
  double w1 = tan(LV_PI * f1 / fs), w2 = type == LV_SIGNAL_BANDPASS ? tan(LV_PI * f2 / fs) : 0.0;
  double complex proto[128];
  for (int k = 1; k <= n; k++) proto[k - 1] = cexp(LV_J * LV_PI * (2.0 * k + n - 1) / (2.0 * n));
  if (n % 2 == 1) proto[(n + 1) / 2 - 1] = -1.0; /* exactly real */

  double complex sp[128], sz[128];
  size_t nsp = 0, nsz = 0;
  double complex sg = 1.0;
  if (type == LV_SIGNAL_LOWPASS) {
    for (int k = 0; k < n; k++) sp[nsp++] = w1 * proto[k];
    sg = pow(w1, n);
  } else if (type == LV_SIGNAL_HIGHPASS) {
    double complex prod = 1.0;
    for (int k = 0; k < n; k++) prod *= -proto[k];
    sg = creal(1.0 / prod);
    for (int k = 0; k < n; k++) sp[nsp++] = w1 / proto[k];
    for (int k = 0; k < n; k++) sz[nsz++] = 0.0;
  } else {
    double bw = w2 - w1, w0sq = w1 * w2;
    sg = pow(bw, n);
    for (int k = 0; k < n; k++) {
      double complex b = proto[k] * (bw / 2.0);
      sp[k] = b + csqrt(b * b - w0sq);
      sp[k + n] = b - csqrt(b * b - w0sq);
    }
    nsp = 2 * (size_t)n;
    for (int k = 0; k < n; k++) sz[nsz++] = 0.0;
  }
  /* Bilinear transform with T = 2: z = (1 + s) / (1 - s); zeros at infinity
   * go to z = -1. */
  double complex num = 1.0, den = 1.0;
  for (size_t i = 0; i < nsz; i++) num *= (1.0 - sz[i]);
  for (size_t i = 0; i < nsp; i++) den *= (1.0 - sp[i]);
  *gain = creal(sg * num / den);
  for (size_t i = 0; i < nsp; i++) zp[i] = (1.0 + sp[i]) / (1.0 - sp[i]);
  /* 1 - p without the cancellation of 1 - zp[i] (p near 1 far below fs) */
  for (size_t i = 0; zd && i < nsp; i++) zd[i] = -2.0 * sp[i] / (1.0 - sp[i]);
  for (size_t i = 0; i < nsp; i++) zz[i] = i < nsz ? (1.0 + sz[i]) / (1.0 - sz[i]) : -1.0;
  *np = nsp;
}

lv_status lv_signal_butter_zpk(int order, lv_signal_band type, double f1, double f2, double fs,
                               double *z_re, double *z_im, double *p_re, double *p_im,
                               double *gain, size_t *npoles, lv_error *err) {
  lv_status st = check_design(order, type, f1, f2, fs, err);
  if (st != LV_OK) return st;
  double complex zz[128], zp[128];
  double g;
  size_t np;
  design_zpk(order, type, f1, f2, fs, zz, zp, NULL, &g, &np);
  for (size_t i = 0; i < np; i++) {
    if (z_re) z_re[i] = creal(zz[i]);
    if (z_im) z_im[i] = cimag(zz[i]);
    if (p_re) p_re[i] = creal(zp[i]);
    if (p_im) p_im[i] = cimag(zp[i]);
  }
  if (gain) *gain = g;
  *npoles = np;
  return LV_OK;
}

static double complex section_response(const double *c, double complex zinv) {
  return (c[0] + zinv * (c[1] + zinv * c[2])) / (c[3] + zinv * (c[4] + zinv * c[5]));
}

static int cmp_radius(const void *a, const void *b) {
  double ra = cabs(*(const double complex *)a), rb = cabs(*(const double complex *)b);
  return (ra > rb) - (ra < rb);
}

lv_status lv_signal_butter(int order, lv_signal_band type, double f1, double f2, double fs,
                           lv_signal_sos *sos, lv_error *err) {
  memset(sos, 0, sizeof *sos);
  lv_status st = check_design(order, type, f1, f2, fs, err);
  if (st != LV_OK) return st;
  double complex zz[128], zp[128], zd[128];
  double g;
  size_t np;
  design_zpk(order, type, f1, f2, fs, zz, zp, zd, &g, &np);

  /* One section per conjugate pair (leader: Im > 0), and real poles two by
   * two. A pole counts as real when its imaginary part is at rounding level;
   * the designs above produce real poles with exactly zero imaginary part.
   * Each pole travels with its accurate 1 - p. */
  double complex lead[128], real_p[128], lead_d[128], real_d[128];
  size_t nlead = 0, nreal = 0;
  for (size_t i = 0; i < np; i++) {
    double tol = 1e-12 * cabs(zp[i]);
    if (fabs(cimag(zp[i])) <= tol) {
      real_d[nreal] = creal(zd[i]);
      real_p[nreal++] = creal(zp[i]);
    } else if (cimag(zp[i]) > 0.0) {
      lead_d[nlead] = zd[i];
      lead[nlead++] = zp[i];
    }
  }
  if (2 * nlead + nreal != np)
    return lv_error_set(err, LV_ERR_NUMERIC, "butter: poles do not form conjugate pairs");
  /* sort the real poles by radius, keeping each 1 - p with its pole */
  for (size_t i = 1; i < nreal; i++)
    for (size_t j = i; j > 0 && cmp_radius(&real_p[j - 1], &real_p[j]) > 0; j--) {
      double complex t = real_p[j], u = real_d[j];
      real_p[j] = real_p[j - 1], real_d[j] = real_d[j - 1];
      real_p[j - 1] = t, real_d[j - 1] = u;
    }
  size_t nsec = nlead + (nreal + 1) / 2;
  /* Entries: for ordering, the largest radius of the section's poles. */
  double *coef = calloc(nsec * 6, sizeof *coef);
  double *delta = calloc(nsec * 5, sizeof *delta);
  double *rad = calloc(nsec, sizeof *rad);
  /* per section, the delta-form denominator delta^2 + al1 delta + al0 from 1 - p */
  double *al = calloc(nsec * 2, sizeof *al);
  if (!coef || !rad || !delta || !al) {
    free(coef);
    free(rad);
    free(delta);
    free(al);
    return lv_error_set(err, LV_ERR_NOMEM, "butter: out of memory");
  }
  size_t s = 0;
  for (size_t i = 0; i < nlead; i++, s++) {
    double *c = coef + 6 * s;
    c[3] = 1.0;
    c[4] = -2.0 * creal(lead[i]);
    c[5] = creal(lead[i]) * creal(lead[i]) + cimag(lead[i]) * cimag(lead[i]);
    rad[s] = cabs(lead[i]);
    al[2 * s] = 2.0 * creal(lead_d[i]);
    al[2 * s + 1] = creal(lead_d[i]) * creal(lead_d[i]) + cimag(lead_d[i]) * cimag(lead_d[i]);
  }
  for (size_t i = 0; i < nreal; i += 2, s++) {
    double *c = coef + 6 * s;
    c[3] = 1.0;
    if (i + 1 < nreal) {
      c[4] = -(creal(real_p[i]) + creal(real_p[i + 1]));
      c[5] = creal(real_p[i]) * creal(real_p[i + 1]);
      rad[s] = fmax(fabs(creal(real_p[i])), fabs(creal(real_p[i + 1])));
      al[2 * s] = creal(real_d[i]) + creal(real_d[i + 1]);
      al[2 * s + 1] = creal(real_d[i]) * creal(real_d[i + 1]);
    } else {
      c[4] = -creal(real_p[i]);
      c[5] = 0.0;
      rad[s] = fabs(creal(real_p[i]));
      /* a first-order section is z (z - p) / z^2: the second pole at z = 0, 1 - 0 = 1 */
      al[2 * s] = creal(real_d[i]) + 1.0;
      al[2 * s + 1] = creal(real_d[i]);
    }
  }
  /* Zeros of each section and the reference point where |H| = 1 exactly. */
  double complex zref;
  if (type == LV_SIGNAL_LOWPASS)
    zref = 1.0;
  else if (type == LV_SIGNAL_HIGHPASS)
    zref = -1.0;
  else /* analog band centre sqrt(w1 w2) mapped back through the bilinear transform */
    zref = cexp(LV_J * 2.0 * atan(sqrt(tan(LV_PI * f1 / fs) * tan(LV_PI * f2 / fs))));
  for (s = 0; s < nsec; s++) {
    double *c = coef + 6 * s;
    int first_order = type != LV_SIGNAL_BANDPASS && s >= nlead &&
                      s == nsec - 1 && nreal % 2 == 1;
    if (type == LV_SIGNAL_LOWPASS) {
      c[0] = 1.0, c[1] = first_order ? 1.0 : 2.0, c[2] = first_order ? 0.0 : 1.0;
    } else if (type == LV_SIGNAL_HIGHPASS) {
      c[0] = 1.0, c[1] = first_order ? -1.0 : -2.0, c[2] = first_order ? 0.0 : 1.0;
    } else {
      c[0] = 1.0, c[1] = 0.0, c[2] = -1.0;
    }
    /* Gain at zref from the delta form: its denominator, from 1 - p, is accurate where
     * 1 + a1 + a2 (the low-pass reference z = 1) has cancelled to nothing. */
    double complex dz = zref - 1.0;
    double complex num = c[0] * dz * dz + (2.0 * c[0] + c[1]) * dz + (c[0] + c[1] + c[2]);
    double complex den = dz * dz + al[2 * s] * dz + al[2 * s + 1];
    double m = cabs(num / den);
    c[0] /= m, c[1] /= m, c[2] /= m;
    /* numerator in delta: exact, the b are small integers times 1/m */
    double be2 = c[0], be1 = 2.0 * c[0] + c[1], be0 = c[0] + c[1] + c[2];
    double *d = delta + 5 * s;
    d[0] = be2;
    d[1] = be1 - al[2 * s] * be2;
    d[2] = be0 - al[2 * s + 1] * be2;
    d[3] = al[2 * s];
    d[4] = al[2 * s + 1];
  }
  free(al);
  /* Insertion sort by radius (few sections): poles near the unit circle last. */
  for (size_t i = 1; i < nsec; i++)
    for (size_t j = i; j > 0 && rad[j - 1] > rad[j]; j--) {
      double t = rad[j];
      rad[j] = rad[j - 1], rad[j - 1] = t;
      for (int q = 0; q < 6; q++) {
        double u = coef[6 * j + q];
        coef[6 * j + q] = coef[6 * (j - 1) + q], coef[6 * (j - 1) + q] = u;
      }
      for (int q = 0; q < 5; q++) {
        double u = delta[5 * j + q];
        delta[5 * j + q] = delta[5 * (j - 1) + q], delta[5 * (j - 1) + q] = u;
      }
    }
  free(rad);
  (void)g; /* the product of the section gains reproduces g; see the tests */
  sos->nsections = nsec;
  sos->order = (int)np;
  sos->coef = coef;
  sos->delta = delta;
  return LV_OK;
}

void lv_signal_sos_free(lv_signal_sos *sos) {
  if (!sos) return;
  free(sos->coef);
  free(sos->delta);
  sos->coef = NULL;
  sos->delta = NULL;
  sos->nsections = 0;
  sos->order = 0;
}

void lv_signal_sos_freqz(const lv_signal_sos *sos, double f, double fs, double *re, double *im) {
  double complex zinv = cexp(-LV_J * 2.0 * LV_PI * f / fs), h = 1.0;
  for (size_t s = 0; s < sos->nsections; s++) h *= section_response(sos->coef + 6 * s, zinv);
  *re = creal(h);
  *im = cimag(h);
}
