/* The cases of a study: a full grid of lists and ranges (the first variable
 * varies slowest), or n samples of distributions, independent (random) or
 * Latin hypercube (each variable's range cut into n equally probable strata,
 * one sample in each, strata paired at random). The generator is GSL's
 * MT19937 seeded with `seed`, drawn in a fixed order, so a study's cases are
 * the same on every machine and for every number of jobs. */
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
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

lv_status st_design_expand(lv_study *s, lv_error *err) {
  size_t nv = s->n_vars, n = 1;
  if (s->design == LV_STUDY_GRID) {
    for (size_t v = 0; v < nv; v++) {
      if (s->vars[v].n_values > LV_STUDY_MAX_CASES / n)
        return lv_error_at(err, LV_ERR_INPUT, s->file, s->vars[v].line, s->vars[v].key,
                           "the grid has more than %d cases", LV_STUDY_MAX_CASES);
      n *= s->vars[v].n_values;
    }
  } else {
    n = s->samples;
  }
  s->values = malloc(n * nv * sizeof(double));
  if (!s->values) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  s->n_cases = n;
  if (s->design == LV_STUDY_GRID) {
    for (size_t c = 0; c < n; c++) {
      size_t rest = c;
      for (size_t v = nv; v-- > 0;) { /* last variable fastest */
        size_t k = s->vars[v].n_values;
        s->values[c * nv + v] = s->vars[v].values[rest % k];
        rest /= k;
      }
    }
    return LV_OK;
  }
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  size_t *perm = malloc(n * sizeof *perm);
  if (!rng || !perm) {
    if (rng) gsl_rng_free(rng);
    free(perm);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  gsl_rng_set(rng, s->seed);
  if (s->design == LV_STUDY_RANDOM) {
    for (size_t c = 0; c < n; c++)
      for (size_t v = 0; v < nv; v++) s->values[c * nv + v] = draw(&s->vars[v], rng);
  } else {
    for (size_t v = 0; v < nv; v++) {
      for (size_t c = 0; c < n; c++) perm[c] = c;
      gsl_ran_shuffle(rng, perm, n, sizeof *perm);
      for (size_t c = 0; c < n; c++) {
        double u = ((double)perm[c] + gsl_rng_uniform_pos(rng)) / (double)n;
        s->values[c * nv + v] = quantile(&s->vars[v], u);
      }
    }
  }
  free(perm);
  gsl_rng_free(rng);
  return LV_OK;
}
