/* EA from a table of suspended-mass tests: per-row inversion, fits of EA against the rope
 * tension, and the fits with a compliant rope termination (docs/measurements.md). */
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/identify.h"

static void line_fit(const double *x, const double *y, size_t n, lv_identify_line *out) {
  double c0, c1, cov00, cov01, cov11, sumsq;
  gsl_fit_linear(x, 1, y, 1, n, &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  out->a = c0;
  out->b = c1;
  /* gsl_fit_linear scales the covariance by the residual variance sumsq / (n - 2) */
  out->a_se = n > 2 ? sqrt(cov00) : (double)NAN;
  out->b_se = n > 2 ? sqrt(cov11) : (double)NAN;
  out->rms = sqrt(sumsq / (double)n);
}

typedef struct {
  const lv_identify_ea_row *rows;
  const double *tension;
  size_t n;
  double mu;
  int linear;   /* 0: p = [ln EA, ln k]; 1: p = [a / s, b T_ref / s, ln k] */
  double scale; /* s, N */
  double t_ref; /* N */
} term_data;

static double term_ea_of(const term_data *d, const gsl_vector *p, size_t i) {
  if (!d->linear) return exp(gsl_vector_get(p, 0));
  double ea = d->scale * (gsl_vector_get(p, 0) + gsl_vector_get(p, 1) * d->tension[i] / d->t_ref);
  return ea > 1e-6 * d->scale ? ea : 1e-6 * d->scale; /* keep iterates physical */
}

/* Relative frequency residuals f_model / f_measured - 1. */
static int term_f(const gsl_vector *p, void *vd, gsl_vector *r) {
  const term_data *d = vd;
  double k = exp(gsl_vector_get(p, d->linear ? 2 : 1));
  for (size_t i = 0; i < d->n; i++) {
    const lv_identify_ea_row *row = &d->rows[i];
    double fm;
    if (lv_identify_rod_frequency(term_ea_of(d, p, i), d->mu, row->length, row->mass, k, &fm,
                                  NULL) != LV_OK)
      return GSL_EDOM;
    gsl_vector_set(r, i, fm / row->frequency - 1.0);
  }
  return GSL_SUCCESS;
}

/* Trust-region least squares with a finite-difference Jacobian; p in/out, se the standard
 * errors of p (covariance scaled by the residual variance), *rms the rms residual. */
static lv_status term_solve(term_data *d, gsl_vector *p, double *se, double *rms, lv_error *err) {
  size_t np = p->size;
  gsl_multifit_nlinear_fdf fdf;
  memset(&fdf, 0, sizeof fdf);
  fdf.f = term_f;
  fdf.df = NULL;
  fdf.n = d->n;
  fdf.p = np;
  fdf.params = d;
  gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace *w =
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, d->n, np);
  gsl_matrix *cov = gsl_matrix_alloc(np, np);
  if (!w || !cov) {
    if (w) gsl_multifit_nlinear_free(w);
    if (cov) gsl_matrix_free(cov);
    return lv_error_set(err, LV_ERR_NOMEM, "identify ea: out of memory");
  }
  gsl_error_handler_t *old = gsl_set_error_handler_off();
  int info = 0;
  int rc = gsl_multifit_nlinear_init(p, &fdf, w);
  if (rc == GSL_SUCCESS) rc = gsl_multifit_nlinear_driver(200, 1e-12, 1e-12, 1e-12, NULL, NULL,
                                                           &info, w);
  lv_status st = LV_OK;
  if (rc != GSL_SUCCESS && rc != GSL_EMAXITER) {
    st = lv_error_set(err, LV_ERR_NUMERIC, "identify ea: termination fit failed (%s)",
                      gsl_strerror(rc));
  } else {
    gsl_vector_memcpy(p, gsl_multifit_nlinear_position(w));
    gsl_vector *r = gsl_multifit_nlinear_residual(w);
    double chi2;
    gsl_blas_ddot(r, r, &chi2);
    *rms = sqrt(chi2 / (double)d->n);
    gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, cov);
    double s2 = d->n > np ? chi2 / (double)(d->n - np) : (double)NAN;
    for (size_t j = 0; j < np; j++) se[j] = sqrt(gsl_matrix_get(cov, j, j) * s2);
  }
  gsl_set_error_handler(old);
  gsl_matrix_free(cov);
  gsl_multifit_nlinear_free(w);
  return st;
}

static lv_status termination_fits(const lv_identify_ea_row *rows, size_t n, double mu,
                                  lv_identify_ea_result *res, lv_error *err) {
  /* Starting values from the quasi-static limit, where the rope and the termination are two
   * springs in series: l / EA_rigid = l / EA + 1 / k_t, a straight line in l. */
  double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
  if (!x || !y) {
    free(x);
    free(y);
    return lv_error_set(err, LV_ERR_NOMEM, "identify ea: out of memory");
  }
  double ea_max_per_l = 0.0;
  for (size_t i = 0; i < n; i++) {
    x[i] = rows[i].length;
    y[i] = rows[i].length / res->axial_stiffness[i];
    if (res->axial_stiffness[i] / rows[i].length > ea_max_per_l)
      ea_max_per_l = res->axial_stiffness[i] / rows[i].length;
  }
  lv_identify_line q;
  line_fit(x, y, n, &q);
  free(x);
  free(y);
  double ea0 = q.b > 0.0 ? 1.0 / q.b : res->ea_mean;
  double k0 = q.a > 0.0 ? 1.0 / q.a : 100.0 * ea_max_per_l;

  term_data d = {rows, res->tension, n, mu, 0, res->ea_mean, 0.0};
  gsl_vector *p = gsl_vector_alloc(2);
  double se[3], rms;
  if (!p) return lv_error_set(err, LV_ERR_NOMEM, "identify ea: out of memory");
  gsl_vector_set(p, 0, log(ea0));
  gsl_vector_set(p, 1, log(k0));
  lv_status st = term_solve(&d, p, se, &rms, err);
  if (st == LV_OK) {
    res->term_ea = exp(gsl_vector_get(p, 0));
    res->term_ea_se = res->term_ea * se[0]; /* d EA = EA d ln EA */
    res->term_k = exp(gsl_vector_get(p, 1));
    res->term_k_se = res->term_k * se[1];
    res->term_rms_rel = rms;
  }
  gsl_vector_free(p);
  if (st != LV_OK) return st;

  double tmax = 0.0;
  for (size_t i = 0; i < n; i++) tmax = fmax(tmax, res->tension[i]);
  d.linear = 1;
  d.scale = res->term_ea;
  d.t_ref = tmax;
  p = gsl_vector_alloc(3);
  if (!p) return lv_error_set(err, LV_ERR_NOMEM, "identify ea: out of memory");
  gsl_vector_set(p, 0, 1.0);
  gsl_vector_set(p, 1, 0.0);
  gsl_vector_set(p, 2, log(res->term_k));
  st = term_solve(&d, p, se, &rms, err);
  if (st == LV_OK) {
    res->term_lin_a = d.scale * gsl_vector_get(p, 0);
    res->term_lin_a_se = d.scale * se[0];
    res->term_lin_b = d.scale / d.t_ref * gsl_vector_get(p, 1);
    res->term_lin_b_se = d.scale / d.t_ref * se[1];
    res->term_lin_k = exp(gsl_vector_get(p, 2));
    res->term_lin_k_se = res->term_lin_k * se[2];
    res->term_lin_rms_rel = rms;
  }
  gsl_vector_free(p);
  if (st != LV_OK) return st;

  res->ea_corrected = malloc(n * sizeof *res->ea_corrected);
  if (!res->ea_corrected) return lv_error_set(err, LV_ERR_NOMEM, "identify ea: out of memory");
  for (size_t i = 0; i < n; i++) {
    st = lv_identify_rod_ea(rows[i].frequency, mu, rows[i].length, rows[i].mass,
                            res->term_lin_k, &res->ea_corrected[i], err);
    if (st != LV_OK) return st;
  }
  res->has_termination = 1;
  return LV_OK;
}

lv_status lv_identify_ea(const lv_identify_ea_row *rows, size_t n, double mu, double gravity,
                         int with_termination, lv_identify_ea_result *res, lv_error *err) {
  memset(res, 0, sizeof *res);
  if (n < 1) return lv_error_set(err, LV_ERR_INPUT, "identify ea: the table has no rows");
  if (!(mu > 0.0) || !(gravity > 0.0))
    return lv_error_set(err, LV_ERR_INPUT,
                        "identify ea: linear density %g kg/m and gravity %g m/s^2 must be "
                        "positive", mu, gravity);
  res->n = n;
  res->axial_stiffness = malloc(n * sizeof *res->axial_stiffness);
  res->tension = malloc(n * sizeof *res->tension);
  double *lt = malloc(n * sizeof *lt), *le = malloc(n * sizeof *le);
  lv_status st = LV_OK;
  if (!res->axial_stiffness || !res->tension || !lt || !le)
    st = lv_error_set(err, LV_ERR_NOMEM, "identify ea: out of memory");
  double sum = 0.0;
  for (size_t i = 0; st == LV_OK && i < n; i++) {
    st = lv_identify_rod_ea(rows[i].frequency, mu, rows[i].length, rows[i].mass, INFINITY,
                            &res->axial_stiffness[i], err);
    /* the static tension grows from m g at the mass to (m + mu l) g at the top: its mean */
    res->tension[i] = (rows[i].mass + 0.5 * mu * rows[i].length) * gravity;
    sum += res->axial_stiffness[i];
  }
  if (st == LV_OK) {
    res->ea_mean = sum / (double)n;
    double ss = 0.0;
    for (size_t i = 0; i < n; i++) ss += pow(res->axial_stiffness[i] - res->ea_mean, 2);
    res->ea_std = n > 1 ? sqrt(ss / (double)(n - 1)) : (double)NAN;
    res->linear.a = res->ea_mean;
    res->linear.b = 0.0;
    res->linear.a_se = res->linear.b_se = res->power.a_se = res->power.b_se = (double)NAN;
    res->power.a = log(res->ea_mean);
    res->power.b = 0.0;
    int distinct_t = 0;
    for (size_t i = 1; i < n; i++)
      if (res->tension[i] != res->tension[0]) distinct_t = 1;
    if (n >= 2 && distinct_t) {
      line_fit(res->tension, res->axial_stiffness, n, &res->linear);
      for (size_t i = 0; i < n; i++) {
        lt[i] = log(res->tension[i]);
        le[i] = log(res->axial_stiffness[i]);
      }
      line_fit(lt, le, n, &res->power);
    }
    double s2 = 0.0;
    for (size_t i = 0; st == LV_OK && i < n; i++) {
      double ea = res->linear.a + res->linear.b * res->tension[i], fm = (double)NAN;
      if (ea > 0.0)
        st = lv_identify_rod_frequency(ea, mu, rows[i].length, rows[i].mass, INFINITY, &fm, err);
      s2 += pow(fm / rows[i].frequency - 1.0, 2);
    }
    res->rigid_rms_rel = sqrt(s2 / (double)n);
  }
  free(lt);
  free(le);
  if (st == LV_OK && with_termination) {
    int distinct_l = 0;
    for (size_t i = 1; i < n; i++)
      if (rows[i].length != rows[0].length) distinct_l = 1;
    if (n < 4 || !distinct_l)
      st = lv_error_set(err, LV_ERR_INPUT,
                        "identify ea: a termination stiffness needs at least 4 rows with at "
                        "least two different rope lengths (got %zu rows%s)", n,
                        distinct_l ? "" : ", all of one length");
    else
      st = termination_fits(rows, n, mu, res, err);
  }
  if (st != LV_OK) lv_identify_ea_result_free(res);
  return st;
}

void lv_identify_ea_result_free(lv_identify_ea_result *res) {
  if (!res) return;
  free(res->axial_stiffness);
  free(res->tension);
  free(res->ea_corrected);
  memset(res, 0, sizeof *res);
}

/* Physical bounds of a suspended-mass test row: they keep EA = f(mass, length, frequency^2)
 * finite for any accepted row (a typo such as 1e300 Hz is bad input, not an overflow). */
#define EA_MAX_MASS 1e6      /* kg */
#define EA_MAX_LENGTH 1e4    /* m */
#define EA_MAX_FREQUENCY 1e5 /* Hz */

lv_status lv_identify_ea_rows(const lv_table *t, const char *path, lv_identify_ea_row **rows,
                              size_t *n, lv_error *err) {
  *rows = NULL;
  *n = 0;
  const double *m = NULL, *l = NULL, *f = NULL;
  lv_status st = lv_table_require(t, "mass", path, &m, err);
  if (st == LV_OK) st = lv_table_require(t, "length", path, &l, err);
  if (st == LV_OK) st = lv_table_require(t, "frequency", path, &f, err);
  const double *z = lv_table_column(t, "damping_ratio");
  const double *zp = lv_table_column(t, "damping_percent");
  if (st == LV_OK && t->n_rows == 0)
    st = lv_error_at(err, LV_ERR_INPUT, path, 0, "", "the table has no data rows");
  lv_identify_ea_row *r = st == LV_OK ? calloc(t->n_rows, sizeof *r) : NULL;
  if (st == LV_OK && !r) st = lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  static const struct { const char *key, *unit; double max; } lim[3] = {
      {"mass", "kg", EA_MAX_MASS}, {"length", "m", EA_MAX_LENGTH},
      {"frequency", "Hz", EA_MAX_FREQUENCY}};
  for (size_t i = 0; st == LV_OK && i < t->n_rows; i++) {
    const double v[3] = {m[i], l[i], f[i]};
    for (int k = 0; k < 3 && st == LV_OK; k++)
      if (!(v[k] > 0.0 && v[k] <= lim[k].max))
        st = lv_error_at(err, LV_ERR_INPUT, path, 0, lim[k].key,
                         "data row %zu: %g is outside the valid range (0, %g] %s", i + 1, v[k],
                         lim[k].max, lim[k].unit);
    if (st != LV_OK) break;
    r[i].mass = m[i];
    r[i].length = l[i];
    r[i].frequency = f[i];
    r[i].damping_ratio = z ? z[i] : zp ? 0.01 * zp[i] : (double)NAN;
  }
  if (st == LV_OK) {
    *rows = r;
    *n = t->n_rows;
  } else {
    free(r);
  }
  return st;
}

lv_status lv_identify_ea_read(const char *path, lv_identify_ea_row **rows, size_t *n,
                              lv_error *err) {
  *rows = NULL;
  *n = 0;
  lv_table *t = NULL;
  lv_csv_read_options o = {.allow_nonfinite = 1, .separator = 0};
  lv_status st = lv_csv_read(path, &o, &t, err);
  if (st != LV_OK) return st;
  st = lv_identify_ea_rows(t, path, rows, n, err);
  lv_table_free(t);
  return st;
}
