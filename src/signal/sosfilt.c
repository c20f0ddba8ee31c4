/* Filtering with second-order sections: causal (transposed direct form II),
 * zero-phase forward-backward with Octave's filtfilt edge handling, and
 * decimation with a zero-phase anti-alias filter. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/signal.h"
#include "signal/signal_internal.h"

static lv_status check_sos(const lv_signal_sos *sos, lv_error *err) {
  if (!sos || !sos->coef || sos->nsections == 0)
    return lv_error_set(err, LV_ERR_INPUT, "filter: empty second-order-section filter");
  for (size_t s = 0; s < sos->nsections; s++)
    if (sos->coef[6 * s + 3] != 1.0)
      return lv_error_set(err, LV_ERR_INPUT,
                          "filter: section %zu is not normalised (a0 = %g, must be 1)", s,
                          sos->coef[6 * s + 3]);
  return LV_OK;
}

/* The hot loop: one section over the whole signal keeps its two states in
 * registers, which is faster than passing each sample through all sections. */
static void run_section(const double *c, const double *x, size_t n, double *y, double *st) {
  double b0 = c[0], b1 = c[1], b2 = c[2], a1 = c[4], a2 = c[5];
  double z1 = st[0], z2 = st[1];
  for (size_t i = 0; i < n; i++) {
    double xi = x[i];
    double yi = b0 * xi + z1;
    z1 = b1 * xi - a1 * yi + z2;
    z2 = b2 * xi - a2 * yi;
    y[i] = yi;
  }
  st[0] = z1;
  st[1] = z2;
}

/* The same section in delta-operator form (see lv_signal_sos): observer canonical states,
 * w1 += -alpha1 w1 + w2 + c1 x, w2 += -alpha0 w1 + c0 x, y = w1 + d x. Near z = 1 the
 * increments are small and carry full relative precision. */
static void run_section_delta(const double *c, const double *x, size_t n, double *y, double *st) {
  double d = c[0], c1 = c[1], c0 = c[2], al1 = c[3], al0 = c[4];
  double w1 = st[0], w2 = st[1];
  for (size_t i = 0; i < n; i++) {
    double xi = x[i];
    double yi = w1 + d * xi;
    double dw1 = w2 + c1 * xi - al1 * w1;
    double dw2 = c0 * xi - al0 * w1;
    w1 += dw1;
    w2 += dw2;
    y[i] = yi;
  }
  st[0] = w1;
  st[1] = w2;
}

static void section(const lv_signal_sos *sos, size_t s, const double *x, size_t n, double *y,
                    double *st) {
  if (sos->delta)
    run_section_delta(sos->delta + 5 * s, x, n, y, st);
  else
    run_section(sos->coef + 6 * s, x, n, y, st);
}

lv_status lv_signal_sosfilt(const lv_signal_sos *sos, const double *x, size_t n, double *y,
                            double *state, lv_error *err) {
  lv_status st = check_sos(sos, err);
  if (st != LV_OK) return st;
  for (size_t s = 0; s < sos->nsections; s++) {
    double zero[2] = {0.0, 0.0};
    section(sos, s, s == 0 ? x : y, n, y, state ? state + 2 * s : zero);
  }
  return LV_OK;
}

/* Steady state of every section for a constant unit input to the cascade:
 * with section input u and DC gain G (output G u), the transposed direct form
 * II states are z2 = (b2 - a2 G) u and z1 = (b1 + b2 - (a1 + a2) G) u. This is
 * what Octave's filtfilt computes for the whole [b, a] polynomial (the
 * cumulative sums of b - G a); the cascade of section steady states is the
 * same state of the same system. */
static void steady_state(const lv_signal_sos *sos, double *zi) {
  double u = 1.0;
  /* Delta form: the increments vanish, w1 = c0 u / alpha0, w2 = alpha1 w1 - c1 u, and the
   * section's DC gain is d + c0 / alpha0 (alpha0 = |1 - p|^2 is accurate, so a high-pass far
   * below fs gets exactly zero gain instead of 0/0). */
  for (size_t s = 0; sos->delta && s < sos->nsections; s++) {
    const double *c = sos->delta + 5 * s;
    double w1 = c[2] * u / c[4];
    zi[2 * s] = w1;
    zi[2 * s + 1] = c[3] * w1 - c[1] * u;
    u *= c[0] + c[2] / c[4];
  }
  for (size_t s = 0; !sos->delta && s < sos->nsections; s++) {
    const double *c = sos->coef + 6 * s;
    double g = (c[0] + c[1] + c[2]) / (1.0 + c[4] + c[5]);
    zi[2 * s + 1] = (c[2] - c[5] * g) * u;
    zi[2 * s] = (c[1] + c[2] - (c[4] + c[5]) * g) * u;
    u *= g;
  }
}

static void cascade(const lv_signal_sos *sos, double *v, size_t n, const double *zi, double scale,
                    double *st) {
  for (size_t s = 0; s < 2 * sos->nsections; s++) st[s] = zi[s] * scale;
  for (size_t s = 0; s < sos->nsections; s++) section(sos, s, v, n, v, st + 2 * s);
}

static void reverse(double *v, size_t n) {
  for (size_t i = 0, j = n - 1; i < j; i++, j--) {
    double t = v[i];
    v[i] = v[j], v[j] = t;
  }
}

/* Forward-backward filtering into a newly allocated extended buffer *v; the
 * result is v[pad .. pad + n - 1]. */
static lv_status filtfilt_ext(const lv_signal_sos *sos, const double *x, size_t n, double **vout,
                              size_t *padout, lv_error *err) {
  *vout = NULL;
  lv_status st = check_sos(sos, err);
  if (st != LV_OK) return st;
  size_t pad = 3 * (size_t)sos->order;
  if (n <= pad)
    return lv_error_set(err, LV_ERR_INPUT,
                        "filtfilt: signal of %zu samples too short for a %d-pole filter "
                        "(needs more than %zu)",
                        n, sos->order, pad);
  size_t nv = n + 2 * pad;
  double *v = malloc(nv * sizeof *v);
  double *zi = malloc(4 * sos->nsections * sizeof *zi);
  if (!v || !zi) {
    free(v);
    free(zi);
    return lv_error_set(err, LV_ERR_NOMEM, "filtfilt: out of memory (%zu samples)", nv);
  }
  /* Odd reflection about the end samples keeps value and slope continuous, so
   * the start-up transient of each pass is small and lies in the extension. */
  for (size_t i = 0; i < pad; i++) v[i] = 2.0 * x[0] - x[pad - i];
  memcpy(v + pad, x, n * sizeof *v);
  for (size_t i = 0; i < pad; i++) v[pad + n + i] = 2.0 * x[n - 1] - x[n - 2 - i];
  steady_state(sos, zi);
  double *state = zi + 2 * sos->nsections;
  cascade(sos, v, nv, zi, v[0], state);
  reverse(v, nv);
  cascade(sos, v, nv, zi, v[0], state);
  reverse(v, nv);
  free(zi);
  *vout = v;
  *padout = pad;
  return LV_OK;
}

lv_status lv_signal_filtfilt(const lv_signal_sos *sos, const double *x, size_t n, double *y,
                             lv_error *err) {
  double *v;
  size_t pad;
  lv_status st = filtfilt_ext(sos, x, n, &v, &pad, err);
  if (st != LV_OK) return st;
  memcpy(y, v + pad, n * sizeof *y);
  free(v);
  return LV_OK;
}

int lv_signal_decimation_factor(double fs, double fmax) {
  if (!(fs > 0.0) || !(fmax > 0.0)) return 1;
  double q = floor(fs / (4.0 * fmax));
  return q < 1.0 ? 1 : q > 1e6 ? 1000000 : (int)q;
}

lv_status lv_signal_decimate(const double *x, size_t n, int factor, double **y, size_t *ny,
                             lv_error *err) {
  *y = NULL;
  *ny = 0;
  if (factor < 1)
    return lv_error_set(err, LV_ERR_INPUT, "decimate: factor must be >= 1 (got %d)", factor);
  if (n == 0) return lv_error_set(err, LV_ERR_INPUT, "decimate: empty signal");
  size_t m = (n + (size_t)factor - 1) / (size_t)factor;
  double *out = malloc(m * sizeof *out);
  if (!out) return lv_error_set(err, LV_ERR_NOMEM, "decimate: out of memory");
  if (factor == 1) {
    memcpy(out, x, n * sizeof *out);
    *y = out;
    *ny = n;
    return LV_OK;
  }
  /* The cut-off is given relative to fs = 1: 0.8 of the new Nyquist. */
  lv_signal_sos aa;
  double *v = NULL;
  size_t pad = 0;
  lv_status st = lv_signal_butter(8, LV_SIGNAL_LOWPASS, 0.4 / factor, 0.0, 1.0, &aa, err);
  if (st == LV_OK) st = filtfilt_ext(&aa, x, n, &v, &pad, err);
  if (st == LV_OK)
    for (size_t i = 0; i < m; i++) out[i] = v[pad + i * (size_t)factor];
  free(v);
  lv_signal_sos_free(&aa);
  if (st != LV_OK) {
    free(out);
    return st;
  }
  *y = out;
  *ny = m;
  return LV_OK;
}
