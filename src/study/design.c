/* The cases of a study: the full grid of the lists and ranges (the first
 * variable varies slowest) crossed with n draws of the distributions,
 * independent (design random or grid) or Latin hypercube (design lhs: each
 * variable's range cut into n equally probable strata, one draw in each,
 * strata paired at random); every grid point gets the same draws (common
 * random numbers: differences between grid points are not sampling noise).
 * The generator is GSL's MT19937 seeded with `seed`, drawn in a fixed order,
 * so a study's cases are the same on every machine and for every number of
 * jobs. */
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>

#include "study/study_internal.h"

/* Lognormal with the given mean and sd of the variable: sigma^2 = ln(1 + sd^2 / mean^2),
 * mu = ln(mean) - sigma^2 / 2. */
static void lognormal_params(const lv_study_var *v, double *mu, double *sigma) {
  double s2 = log1p((v->b / v->a) * (v->b / v->a));
  *sigma = sqrt(s2);
  *mu = log(v->a) - 0.5 * s2;
}

static double draw(const lv_study_var *v, gsl_rng *rng) {
  double mu, sigma;
  switch (v->kind) {
  case LV_STUDY_UNIFORM: return v->a + (v->b - v->a) * gsl_rng_uniform(rng);
  case LV_STUDY_NORMAL: return v->a + gsl_ran_gaussian(rng, v->b);
  case LV_STUDY_LOGNORMAL:
    lognormal_params(v, &mu, &sigma);
    return gsl_ran_lognormal(rng, mu, sigma);
  default: return NAN;
  }
}

/* Inverse distribution function at u in (0, 1). */
static double quantile(const lv_study_var *v, double u) {
  double mu, sigma;
  switch (v->kind) {
  case LV_STUDY_UNIFORM: return v->a + (v->b - v->a) * u;
  case LV_STUDY_NORMAL: return v->a + gsl_cdf_gaussian_Pinv(u, v->b);
  case LV_STUDY_LOGNORMAL:
    lognormal_params(v, &mu, &sigma);
    return exp(mu + gsl_cdf_ugaussian_Pinv(u) * sigma);
  default: return NAN;
  }
}

static bool is_dist(const lv_study_var *v) { return v->kind >= LV_STUDY_UNIFORM; }

/* n draws of the distributed variables: d[k * nv + v] (other variables untouched). */
static lv_status draw_all(const lv_study *s, size_t n, double *d, lv_error *err) {
  size_t nv = s->n_vars;
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  size_t *perm = malloc((n + 1) * sizeof *perm);
  if (!rng || !perm) {
    if (rng) gsl_rng_free(rng);
    free(perm);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  gsl_rng_set(rng, s->seed);
  if (s->design != LV_STUDY_LHS) {
    for (size_t k = 0; k < n; k++)
      for (size_t v = 0; v < nv; v++)
        if (is_dist(&s->vars[v])) d[k * nv + v] = draw(&s->vars[v], rng);
  } else {
    for (size_t v = 0; v < nv; v++) {
      if (!is_dist(&s->vars[v])) continue;
      for (size_t k = 0; k < n; k++) perm[k] = k;
      gsl_ran_shuffle(rng, perm, n, sizeof *perm);
      for (size_t k = 0; k < n; k++) {
        double u = ((double)perm[k] + gsl_rng_uniform_pos(rng)) / (double)n;
        d[k * nv + v] = quantile(&s->vars[v], u);
      }
    }
  }
  free(perm);
  gsl_rng_free(rng);
  return LV_OK;
}

lv_status st_design_expand(lv_study *s, size_t max_cases, lv_error *err) {
  size_t nv = s->n_vars, n_grid = 1, n_draw = 1;
  for (size_t v = 0; v < nv; v++) {
    if (is_dist(&s->vars[v])) {
      n_draw = s->samples;
      continue;
    }
    if (s->vars[v].n_values > max_cases / n_grid)
      return lv_error_at(err, LV_ERR_INPUT, s->file, s->vars[v].line, s->vars[v].key,
                         "the grid has more than %zu cases", max_cases);
    n_grid *= s->vars[v].n_values;
  }
  if (n_draw > max_cases / n_grid)
    return lv_error_set(err, LV_ERR_INPUT, "%s: samples: %zu grid points x %zu draws: more than %zu cases",
                        s->file, n_grid, n_draw, max_cases);
  size_t n = n_grid * n_draw;
  double *d = malloc((n_draw * nv + 1) * sizeof *d);
  s->values = malloc((n * nv + 1) * sizeof(double));
  if (!s->values || !d) {
    free(d);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  s->n_cases = n;
  lv_status st = n_draw > 1 || s->samples ? draw_all(s, n_draw, d, err) : LV_OK;
  if (st != LV_OK) {
    free(d);
    return st;
  }
  for (size_t c = 0; c < n; c++) {
    size_t g = c / n_draw, k = c % n_draw;
    for (size_t v = nv; v-- > 0;) { /* grid: last variable fastest */
      if (is_dist(&s->vars[v])) {
        s->values[c * nv + v] = d[k * nv + v];
        continue;
      }
      size_t m = s->vars[v].n_values;
      s->values[c * nv + v] = s->vars[v].values[g % m];
      g /= m;
    }
  }
  free(d);
  return LV_OK;
}
