/* Rope fixed at the top (optionally through a compliant termination) carrying a point mass at
 * the bottom: the first natural frequency and its inversion for EA (docs/measurements.md,
 * "Rope stiffness from suspended-mass tests"). */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <float.h>
#include <math.h>

#include "liftvib/identify.h"

lv_status lv_identify_rod_beta(double q, double *beta, lv_error *err) {
  if (!(q > 0.0) || !isfinite(q))
    return lv_error_set(err, LV_ERR_INPUT, "rod: mu l / m = %g must be positive and finite", q);
  /* g(b) = b sin b - q cos b has no poles (unlike b tan b - q), g(0) = -q < 0 and
   * g(pi/2) = pi/2 > 0, and g is increasing there: safeguarded Newton converges. */
  double lo = 0.0, hi = M_PI / 2.0;
  double b = q < 1.0 ? sqrt(q / (1.0 + q / 3.0)) : M_PI / 2.0 * q / (1.0 + q);
  for (int it = 0; it < 100; it++) {
    double s = sin(b), c = cos(b);
    double g = b * s - q * c;
    if (g < 0.0) lo = b; else hi = b;
    double dg = s + b * c + q * s;
    double nb = b - g / dg;
    if (!(nb > lo && nb < hi)) nb = 0.5 * (lo + hi);
    if (fabs(nb - b) <= 4.0 * DBL_EPSILON * nb) {
      *beta = nb;
      return LV_OK;
    }
    b = nb;
  }
  *beta = b;
  return LV_OK; /* the bracket has shrunk to rounding level by now */
}

typedef struct {
  double ea, mu, l, m, k;
} rod_par;

/* Characteristic function of the first mode, increasing in gamma from -pi/2 (gamma -> 0):
 * gamma l + atan(EA gamma / k_t) + atan(m gamma / mu) - pi/2. */
static double rod_char(double gamma, void *vp) {
  const rod_par *p = vp;
  double v = gamma * p->l + atan(p->m * gamma / p->mu) - M_PI / 2.0;
  if (isfinite(p->k)) v += atan(p->ea * gamma / p->k);
  return v;
}

static lv_status check_rod(double ea, double mu, double l, double m, double k, lv_error *err) {
  if (!(mu > 0.0) || !(l > 0.0) || !(m > 0.0) || !(ea > 0.0) || !isfinite(mu) || !isfinite(l) ||
      !isfinite(m) || !isfinite(ea))
    return lv_error_set(err, LV_ERR_INPUT,
                        "rod: EA = %g N, mu = %g kg/m, length = %g m, mass = %g kg must all be "
                        "positive and finite", ea, mu, l, m);
  if (!(k > 0.0))
    return lv_error_set(err, LV_ERR_INPUT, "rod: termination stiffness %g N/m must be positive",
                        k);
  return LV_OK;
}

lv_status lv_identify_rod_frequency(double ea, double mu, double length, double mass,
                                    double k_term, double *f, lv_error *err) {
  lv_status st = check_rod(ea, mu, length, mass, k_term, err);
  if (st != LV_OK) return st;
  double c = sqrt(ea / mu); /* wave speed */
  if (!isfinite(k_term)) {
    double beta;
    st = lv_identify_rod_beta(mu * length / mass, &beta, err);
    if (st == LV_OK) *f = beta / (2.0 * M_PI * length) * c;
    return st;
  }
  rod_par p = {ea, mu, length, mass, k_term};
  gsl_function F = {rod_char, &p};
  double hi = M_PI / (2.0 * length), lo = hi * 1e-9;
  if (rod_char(lo, &p) >= 0.0) lo = hi * 1e-15;
  gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!s) return lv_error_set(err, LV_ERR_NOMEM, "rod: out of memory");
  gsl_error_handler_t *old = gsl_set_error_handler_off();
  int rc = gsl_root_fsolver_set(s, &F, lo, hi);
  double g = (double)NAN;
  for (int it = 0; rc == GSL_SUCCESS && it < 200; it++) {
    rc = gsl_root_fsolver_iterate(s);
    g = gsl_root_fsolver_root(s);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 0.0,
                               1e-15) == GSL_SUCCESS)
      break;
  }
  gsl_set_error_handler(old);
  gsl_root_fsolver_free(s);
  if (rc != GSL_SUCCESS || !isfinite(g))
    return lv_error_set(err, LV_ERR_NUMERIC, "rod: characteristic equation not solved (%s)",
                        gsl_strerror(rc));
  *f = g * c / (2.0 * M_PI);
  return LV_OK;
}

typedef struct {
  double f, mu, l, m, k;
  lv_status st;
} ea_par;

/* log(f_model(EA)) - log(f) as a function of u = ln EA. */
static double ea_resid(double u, void *vp) {
  ea_par *p = vp;
  double fm;
  lv_status st = lv_identify_rod_frequency(exp(u), p->mu, p->l, p->m, p->k, &fm, NULL);
  if (st != LV_OK) {
    p->st = st;
    return (double)NAN;
  }
  return log(fm / p->f);
}

lv_status lv_identify_rod_ea(double f, double mu, double length, double mass, double k_term,
                             double *ea, lv_error *err) {
  if (!(f > 0.0) || !isfinite(f))
    return lv_error_set(err, LV_ERR_INPUT, "rod: frequency %g Hz must be positive", f);
  lv_status st = check_rod(1.0, mu, length, mass, k_term, err);
  if (st != LV_OK) return st;
  double beta;
  st = lv_identify_rod_beta(mu * length / mass, &beta, err);
  if (st != LV_OK) return st;
  double w = 2.0 * M_PI * length * f / beta;
  double ea_rigid = mu * w * w; /* exact: f = beta / (2 pi l) sqrt(EA / mu) */
  if (!isfinite(k_term)) {
    *ea = ea_rigid;
    return LV_OK;
  }
  /* A compliant termination lowers the frequency, so the rope must be stiffer than the rigid
   * estimate; f_model grows with EA towards the limit of the termination alone. */
  ea_par p = {f, mu, length, mass, k_term, LV_OK};
  double lo = log(ea_rigid), hi = lo;
  double rlo = ea_resid(lo, &p), rhi = rlo;
  if (p.st != LV_OK) return lv_error_set(err, p.st, "rod: frequency not computed");
  if (rlo >= 0.0) {
    *ea = ea_rigid; /* only at rounding level */
    return LV_OK;
  }
  for (int i = 0; i < 40 && rhi < 0.0; i++) {
    hi += log(4.0);
    rhi = ea_resid(hi, &p);
    if (p.st != LV_OK) return lv_error_set(err, p.st, "rod: frequency not computed");
  }
  if (rhi < 0.0)
    return lv_error_set(err, LV_ERR_NUMERIC,
                        "rod: no EA gives %g Hz with a termination stiffness of %g N/m (mass "
                        "%g kg, length %g m): the termination alone is too soft", f, k_term,
                        mass, length);
  gsl_function F = {ea_resid, &p};
  gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!s) return lv_error_set(err, LV_ERR_NOMEM, "rod: out of memory");
  gsl_error_handler_t *old = gsl_set_error_handler_off();
  int rc = gsl_root_fsolver_set(s, &F, lo, hi);
  double u = (double)NAN;
  for (int it = 0; rc == GSL_SUCCESS && it < 200; it++) {
    rc = gsl_root_fsolver_iterate(s);
    u = gsl_root_fsolver_root(s);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 1e-13,
                               0.0) == GSL_SUCCESS)
      break;
  }
  gsl_set_error_handler(old);
  gsl_root_fsolver_free(s);
  if (rc != GSL_SUCCESS || p.st != LV_OK || !isfinite(u))
    return lv_error_set(err, LV_ERR_NUMERIC, "rod: EA not found for %g Hz", f);
  *ea = exp(u);
  return LV_OK;
}
