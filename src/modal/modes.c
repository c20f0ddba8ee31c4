/* lv_modes bookkeeping shared by all modal models: allocation, options,
 * names, and the dispatch of lv_modal_solve. */
#include <stdlib.h>
#include <string.h>

#include "liftvib/modal.h"
#include "modal_internal.h"

const char *lv_modal_model_name(lv_modal_model model) {
  switch (model) {
  case LV_MODAL_DPM: return "dpm";
  case LV_MODAL_LPM: return "lpm";
  case LV_MODAL_FE: return "fe";
  }
  return "?";
}

bool lv_modal_model_parse(const char *text, lv_modal_model *model) {
  if (strcmp(text, "dpm") == 0) *model = LV_MODAL_DPM;
  else if (strcmp(text, "lpm") == 0) *model = LV_MODAL_LPM;
  else if (strcmp(text, "fe") == 0) *model = LV_MODAL_FE;
  else return false;
  return true;
}

lv_modal_options lv_modal_options_default(void) {
  lv_modal_options o;
  memset(&o, 0, sizeof o);
  o.model = LV_MODAL_DPM;
  o.elements = 1;
  o.count = 8;
  o.fmax_hz = 0.0;
  o.shapes = true;
  o.shape_points = 101;
  return o;
}

void lv_modal_modes_free(lv_modes *m) {
  if (!m) return;
  free(m->frequency_hz);
  free(m->coord_shape);
  free(m->modal_mass);
  free(m->dpm_coef);
  if (m->spans) {
    for (size_t k = 0; k < m->n_spans; k++) {
      free(m->spans[k].x);
      free(m->spans[k].u);
    }
    free(m->spans);
  }
  memset(m, 0, sizeof *m);
}

lv_status lv_modes_alloc(lv_modes *m, const lv_network *net, size_t n_modes, bool dpm,
                         const size_t *points_per_span, lv_error *err) {
  memset(m, 0, sizeof *m);
  m->n_modes = n_modes;
  m->n_coords = net->n_coords;
  m->n_spans = net->n_spans;
  size_t nm = n_modes ? n_modes : 1;
  m->frequency_hz = calloc(nm, sizeof(double));
  m->coord_shape = calloc(nm * net->n_coords, sizeof(double));
  m->modal_mass = calloc(nm, sizeof(double));
  bool ok = m->frequency_hz && m->coord_shape && m->modal_mass;
  if (dpm) {
    m->dpm_coef = calloc(nm * 2 * net->n_spans, sizeof(double));
    ok = ok && m->dpm_coef;
  }
  if (points_per_span && ok) {
    m->spans = calloc(net->n_spans, sizeof *m->spans);
    ok = m->spans != NULL;
    for (size_t k = 0; ok && k < net->n_spans; k++) {
      m->spans[k].n_points = points_per_span[k];
      m->spans[k].x = calloc(points_per_span[k], sizeof(double));
      m->spans[k].u = calloc(points_per_span[k] * nm, sizeof(double));
      ok = m->spans[k].x && m->spans[k].u;
    }
  }
  if (!ok) {
    lv_modal_modes_free(m);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory for %zu mode shapes", n_modes);
  }
  return LV_OK;
}

static lv_status check_options(const lv_modal_options *opt, lv_error *err) {
  if (opt->count == 0 && !(opt->fmax_hz > 0.0))
    return lv_error_set(err, LV_ERR_INPUT, "ask for a number of modes (>= 1) or a frequency limit > 0 Hz");
  if (opt->count > 100000)
    return lv_error_set(err, LV_ERR_INPUT, "number of modes %zu is out of range [1, 100000]",
                        opt->count);
  if (opt->model == LV_MODAL_FE && opt->elements < 1)
    return lv_error_set(err, LV_ERR_INPUT, "FE needs >= 1 element per span (got %d)",
                        opt->elements);
  if (opt->model == LV_MODAL_LPM && opt->elements < 0)
    return lv_error_set(err, LV_ERR_INPUT, "LPM needs >= 0 lumped masses per span (got %d)",
                        opt->elements);
  if (opt->shapes && opt->model == LV_MODAL_DPM && opt->shape_points < 2)
    return lv_error_set(err, LV_ERR_INPUT, "shape points must be >= 2 (got %d)",
                        opt->shape_points);
  return LV_OK;
}

lv_status lv_modal_solve(const lv_network *net, const lv_modal_options *opt, lv_modes *out,
                         lv_error *err) {
  memset(out, 0, sizeof *out);
  lv_status st = lv_network_check(net, err);
  if (st == LV_OK) st = check_options(opt, err);
  if (st != LV_OK) return st;
  if (opt->model == LV_MODAL_DPM) st = lv_dpm_solve(net, opt, out, err);
  else st = lv_discrete_solve(net, opt, out, err);
  if (st == LV_OK) {
    out->model = opt->model;
    out->elements = opt->model == LV_MODAL_DPM ? 0 : opt->elements;
  }
  return st;
}
