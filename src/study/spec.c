/* Study files (docs/study.md): the schema, read with the installation loader's
 * typed YAML helpers so that messages look the same ("FILE:LINE: key: text"). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "liftvib/galerkin.h"
#include "liftvib/travel.h"
#include "model/yaml_read.h"
#include "study/study_internal.h"

#define TRY(x)                                                                                   \
  do {                                                                                          \
    lv_status st_ = (x);                                                                        \
    if (st_ != LV_OK) return st_;                                                               \
  } while (0)

#define STUDY_MAX_BYTES (16u * 1024u * 1024u) /* both the study and its installation */

int st_buf_add(st_buf *b, const char *s, size_t n) {
  if (b->n + n + 1 > b->cap) {
    size_t nc = b->cap ? 2 * b->cap : 4096;
    while (nc < b->n + n + 1) nc *= 2;
    char *p = realloc(b->p, nc);
    if (!p) return -1;
    b->p = p;
    b->cap = nc;
  }
  memcpy(b->p + b->n, s, n);
  b->n += n;
  b->p[b->n] = '\0';
  return 0;
}

lv_status st_read_file(const char *path, size_t max, char **text, size_t *len, lv_error *err) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return lv_error_at(err, LV_ERR_IO, path, 0, "", "cannot open: %s", strerror(errno));
  st_buf b = {0};
  char chunk[65536];
  size_t n;
  while ((n = fread(chunk, 1, sizeof chunk, fp)) > 0) {
    if (b.n + n > max || st_buf_add(&b, chunk, n)) {
      fclose(fp);
      free(b.p);
      return lv_error_at(err, LV_ERR_IO, path, 0, "", "larger than %zu bytes or out of memory",
                         max);
    }
  }
  int bad = ferror(fp);
  fclose(fp);
  if (bad) {
    free(b.p);
    return lv_error_at(err, LV_ERR_IO, path, 0, "", "read error");
  }
  if (!b.p && st_buf_add(&b, "", 0)) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  *text = b.p;
  *len = b.n;
  return LV_OK;
}

static lv_status get_bool(lv_yr *r, const yaml_node_t *map, const char *parent, const char *key,
                          bool *out) {
  int line = 0;
  yaml_node_t *v = lv_yr_get(r, map, key, &line);
  if (!v) return LV_OK;
  char path[256], text[16] = "";
  lv_yr_path(path, sizeof path, parent, key);
  if (v->type == YAML_SCALAR_NODE && v->data.scalar.length < sizeof text)
    memcpy(text, v->data.scalar.value, v->data.scalar.length);
  if (strcmp(text, "true") == 0) *out = true;
  else if (strcmp(text, "false") == 0) *out = false;
  else
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(v), path,
                       "expected true or false, got %s", lv_yr_describe(v));
  return LV_OK;
}

/* A sequence of numbers; labels (may be NULL) get the texts as written. */
static lv_status number_list(lv_yr *r, const yaml_node_t *v, const char *path, size_t max,
                             double *out, char (*labels)[32], size_t *n) {
  if (v->type != YAML_SEQUENCE_NODE)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(v), path,
                       "expected a list of numbers, got %s", lv_yr_describe(v));
  size_t k = 0;
  for (yaml_node_item_t *it = v->data.sequence.items.start; it < v->data.sequence.items.top; it++) {
    yaml_node_t *e = yaml_document_get_node(r->doc, *it);
    if (k >= max)
      return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(e), path,
                         "more than %zu values", max);
    TRY(lv_yr_number(r, e, path, LV_YR_ANY, "", &out[k]));
    if (labels) {
      size_t len = e->data.scalar.length < 31 ? e->data.scalar.length : 31;
      memcpy(labels[k], e->data.scalar.value, len);
      labels[k][len] = '\0';
    }
    k++;
  }
  if (k == 0)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(v), path, "empty list");
  *n = k;
  return LV_OK;
}

static lv_status load_var(lv_yr *r, const char *key, int line, const yaml_node_t *v,
                          lv_study_var *var) {
  char path[256];
  lv_yr_path(path, sizeof path, "vary", key);
  snprintf(var->key, sizeof var->key, "%s", key);
  var->line = line;
  if (v->type == YAML_SEQUENCE_NODE) {
    var->kind = LV_STUDY_LIST;
    size_t n = (size_t)(v->data.sequence.items.top - v->data.sequence.items.start);
    var->values = malloc((n + 1) * sizeof(double));
    if (!var->values) return lv_error_set(r->err, LV_ERR_NOMEM, "out of memory");
    return number_list(r, v, path, n, var->values, NULL, &var->n_values);
  }
  TRY(lv_yr_expect_map(r, v, path));
  static const char *const kinds[] = {"from", "to", "steps", "uniform", "normal", "lognormal",
                                      NULL};
  TRY(lv_yr_check_keys(r, v, path, kinds));
  static const struct {
    const char *name, *a, *b;
    lv_study_var_kind kind;
  } dists[] = {{"uniform", "low", "high", LV_STUDY_UNIFORM},
               {"normal", "mean", "sd", LV_STUDY_NORMAL},
               {"lognormal", "mean", "sd", LV_STUDY_LOGNORMAL}};
  for (size_t d = 0; d < 3; d++) {
    int dl = 0;
    yaml_node_t *m = lv_yr_get(r, v, dists[d].name, &dl);
    if (!m) continue;
    if (v->data.mapping.pairs.top - v->data.mapping.pairs.start != 1)
      return lv_error_at(r->err, LV_ERR_INPUT, r->file, line, path,
                         "give one of a list, {from, to, steps} or one distribution");
    char dpath[256];
    lv_yr_path(dpath, sizeof dpath, path, dists[d].name);
    TRY(lv_yr_expect_map(r, m, dpath));
    const char *const keys[] = {dists[d].a, dists[d].b, NULL};
    TRY(lv_yr_check_keys(r, m, dpath, keys));
    var->kind = dists[d].kind;
    TRY(lv_yr_field_number(r, m, dpath, dists[d].a, true,
                           d == 2 ? LV_YR_POSITIVE : LV_YR_ANY, "", &var->a, NULL, NULL));
    TRY(lv_yr_field_number(r, m, dpath, dists[d].b, true,
                           d == 0 ? LV_YR_ANY : LV_YR_NONNEG, "", &var->b, NULL, NULL));
    if (d == 0 && !(var->b > var->a))
      return lv_error_at(r->err, LV_ERR_INPUT, r->file, dl, dpath,
                         "high (%g) must be above low (%g)", var->b, var->a);
    return LV_OK;
  }
  var->kind = LV_STUDY_RANGE;
  double from, to;
  long steps;
  TRY(lv_yr_field_number(r, v, path, "from", true, LV_YR_ANY, "", &from, NULL, NULL));
  TRY(lv_yr_field_number(r, v, path, "to", true, LV_YR_ANY, "", &to, NULL, NULL));
  TRY(lv_yr_field_integer(r, v, path, "steps", true, 1, LV_STUDY_MAX_CASES, &steps, NULL, NULL));
  if (steps == 1 && from != to)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, line, path,
                       "steps: 1 step needs from = to (ends are included); use 2 or more");
  var->values = malloc((size_t)steps * sizeof(double));
  if (!var->values) return lv_error_set(r->err, LV_ERR_NOMEM, "out of memory");
  var->n_values = (size_t)steps;
  for (long i = 0; i < steps; i++) { /* ends exact, the rest to 15 digits: 0.07, not 0.06999... */
    double x = steps == 1 ? from
               : i == steps - 1 ? to
                                : from + (to - from) * (double)i / (double)(steps - 1);
    char t[40];
    snprintf(t, sizeof t, "%.15g", x);
    var->values[i] = strtod(t, NULL);
  }
  return LV_OK;
}

static lv_status load_vary(lv_yr *r, const yaml_node_t *root, lv_study *s) {
  int line = 0;
  yaml_node_t *v = lv_yr_get(r, root, "vary", &line);
  if (!v) return lv_yr_missing(r, root, "vary", "(a map of installation keys to values)");
  TRY(lv_yr_expect_map(r, v, "vary"));
  for (yaml_node_pair_t *p = v->data.mapping.pairs.start; p < v->data.mapping.pairs.top; p++) {
    yaml_node_t *k = yaml_document_get_node(r->doc, p->key);
    yaml_node_t *val = yaml_document_get_node(r->doc, p->value);
    char key[128];
    if (k->type != YAML_SCALAR_NODE || k->data.scalar.length == 0 ||
        k->data.scalar.length >= sizeof key)
      return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(k), "vary",
                         "keys are dotted installation keys such as car.mass");
    memcpy(key, k->data.scalar.value, k->data.scalar.length);
    key[k->data.scalar.length] = '\0';
    if (s->n_vars == LV_STUDY_MAX_VARS)
      return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(k), "vary",
                         "more than %d variables", LV_STUDY_MAX_VARS);
    for (size_t i = 0; i < s->n_vars; i++)
      if (strcmp(s->vars[i].key, key) == 0)
        return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(k), "vary",
                           "%s given twice", key);
    TRY(load_var(r, key, lv_yr_line(k), val, &s->vars[s->n_vars]));
    s->n_vars++;
  }
  if (s->n_vars == 0)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, line, "vary", "no variable given");
  return LV_OK;
}

static lv_status load_compute(lv_yr *r, const yaml_node_t *root, lv_study *s) {
  int line = 0;
  yaml_node_t *v = lv_yr_get(r, root, "compute", &line);
  if (!v) return lv_yr_missing(r, root, "compute", "(a list of modes, resonance, simulate)");
  if (v->type != YAML_SEQUENCE_NODE || v->data.sequence.items.top == v->data.sequence.items.start)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(v), "compute",
                       "expected a list of modes, resonance, simulate");
  for (yaml_node_item_t *it = v->data.sequence.items.start; it < v->data.sequence.items.top; it++) {
    char name[32];
    yaml_node_t *e = yaml_document_get_node(r->doc, *it);
    TRY(lv_yr_string(r, e, "compute", name, sizeof name));
    if (strcmp(name, "modes") == 0) s->do_modes = true;
    else if (strcmp(name, "resonance") == 0) s->do_resonance = true;
    else if (strcmp(name, "simulate") == 0) s->do_simulate = true;
    else
      return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(e), "compute",
                         "unknown '%s' (modes, resonance, simulate)", name);
  }
  return LV_OK;
}

static lv_status load_modes(lv_yr *r, const yaml_node_t *root, lv_study *s) {
  yaml_node_t *m = lv_yr_get(r, root, "modes", NULL);
  if (!s->do_modes) {
    if (m)
      return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(m), "modes",
                         "given but not in compute");
    return LV_OK;
  }
  if (!m) return lv_yr_missing(r, root, "modes", "(a map with car_rope: [positions])");
  TRY(lv_yr_expect_map(r, m, "modes"));
  static const char *const keys[] = {"car_rope", "count", "model", "lpm_masses", NULL};
  TRY(lv_yr_check_keys(r, m, "modes", keys));
  yaml_node_t *cr = lv_yr_get(r, m, "car_rope", NULL);
  if (!cr) return lv_yr_missing(r, m, "modes.car_rope", "(a list of car-side rope lengths, m)");
  TRY(number_list(r, cr, "modes.car_rope", LV_STUDY_MAX_POSITIONS, s->modes.car_rope,
                  s->modes.label, &s->modes.n_positions));
  long count = 4, elements = -1;
  TRY(lv_yr_field_integer(r, m, "modes", "count", false, 1, 1000, &count, NULL, NULL));
  s->modes.count = (size_t)count;
  yaml_node_t *mod = lv_yr_get(r, m, "model", NULL);
  s->modes.model = LV_MODAL_DPM;
  if (mod) {
    char name[16];
    TRY(lv_yr_string(r, mod, "modes.model", name, sizeof name));
    if (!lv_modal_model_parse(name, &s->modes.model))
      return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(mod), "modes.model",
                         "expected dpm, lpm or fe, got '%s'", name);
  }
  TRY(lv_yr_field_integer(r, m, "modes", "lpm_masses", false, 0, 100000, &elements, NULL, NULL));
  s->modes.elements = (int)(elements >= 0 ? elements : s->modes.model == LV_MODAL_FE ? 20 : 1);
  return LV_OK;
}

static lv_status load_resonance(lv_yr *r, const yaml_node_t *root, lv_study *s) {
  s->resonance.points = 400;
  s->resonance.margin = 0.1;
  s->resonance.closest_modes = 2;
  yaml_node_t *m = lv_yr_get(r, root, "resonance", NULL);
  if (!m) return LV_OK;
  if (!s->do_resonance)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(m), "resonance",
                       "given but not in compute");
  TRY(lv_yr_expect_map(r, m, "resonance"));
  static const char *const keys[] = {"points", "margin", "fmax", "closest_modes", NULL};
  TRY(lv_yr_check_keys(r, m, "resonance", keys));
  long points = 400, closest = 2;
  TRY(lv_yr_field_integer(r, m, "resonance", "points", false, 3, 1000000, &points, NULL, NULL));
  TRY(lv_yr_field_integer(r, m, "resonance", "closest_modes", false, 1, 1000, &closest, NULL,
                          NULL));
  TRY(lv_yr_field_number(r, m, "resonance", "margin", false, LV_YR_UNIT, "", &s->resonance.margin,
                         NULL, NULL));
  TRY(lv_yr_field_number(r, m, "resonance", "fmax", false, LV_YR_POSITIVE, "Hz",
                         &s->resonance.fmax_hz, NULL, NULL));
  s->resonance.points = (size_t)points;
  s->resonance.closest_modes = (size_t)closest;
  return LV_OK;
}

static lv_status load_simulate(lv_yr *r, const yaml_node_t *root, lv_study *s) {
  s->simulate.lpm_masses = 1;
  s->simulate.dpm_modes = 2;
  s->simulate.rate = 2048.0;
  s->simulate.ripple = true;
  s->simulate.modal_damping = true;
  yaml_node_t *m = lv_yr_get(r, root, "simulate", NULL);
  if (!m) return LV_OK;
  if (!s->do_simulate)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(m), "simulate",
                       "given but not in compute");
  TRY(lv_yr_expect_map(r, m, "simulate"));
  static const char *const keys[] = {"model", "lpm_masses", "modes", "rate", "ripple",
                                     "modal_damping", NULL};
  TRY(lv_yr_check_keys(r, m, "simulate", keys));
  yaml_node_t *mod = lv_yr_get(r, m, "model", NULL);
  if (mod) {
    char name[16];
    TRY(lv_yr_string(r, mod, "simulate.model", name, sizeof name));
    if (strcmp(name, "dpm") == 0) s->simulate.dpm = true;
    else if (strcmp(name, "lpm") != 0)
      return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(mod), "simulate.model",
                         "expected lpm or dpm, got '%s'", name);
  }
  long masses = 1, modes = 2;
  TRY(lv_yr_field_integer(r, m, "simulate", "lpm_masses", false, 0, LV_TRAVEL_MAX_MASSES, &masses,
                          NULL, NULL));
  TRY(lv_yr_field_integer(r, m, "simulate", "modes", false, 1, LV_GALERKIN_MAX_MODES, &modes, NULL,
                          NULL));
  TRY(lv_yr_field_number(r, m, "simulate", "rate", false, LV_YR_POSITIVE, "Hz",
                         &s->simulate.rate, NULL, NULL));
  if (s->simulate.rate < 1.0 || s->simulate.rate > 1e6)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(m), "simulate.rate",
                       "%g Hz out of range [1, 1e6]", s->simulate.rate);
  TRY(get_bool(r, m, "simulate", "ripple", &s->simulate.ripple));
  TRY(get_bool(r, m, "simulate", "modal_damping", &s->simulate.modal_damping));
  s->simulate.lpm_masses = (int)masses;
  s->simulate.dpm_modes = (int)modes;
  return LV_OK;
}

static lv_status column_name(lv_yr *r, const yaml_node_t *map, const char *path, const char *key,
                             char *buf, size_t cap) {
  yaml_node_t *v = lv_yr_get(r, map, key, NULL);
  if (!v) return LV_OK;
  char p[256];
  lv_yr_path(p, sizeof p, path, key);
  return lv_yr_string(r, v, p, buf, cap);
}

/* figures: [{x, y}, {x, y, z}, {histogram}], each with an optional file. */
static lv_status load_results(lv_yr *r, const yaml_node_t *root, lv_study *s) {
  yaml_node_t *f = lv_yr_get(r, root, "figures", NULL);
  if (f) {
    if (f->type != YAML_SEQUENCE_NODE)
      return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(f), "figures",
                         "expected a list of {x, y}, {x, y, z} or {histogram}");
    for (yaml_node_item_t *it = f->data.sequence.items.start; it < f->data.sequence.items.top;
         it++) {
      yaml_node_t *e = yaml_document_get_node(r->doc, *it);
      if (s->n_figures == LV_STUDY_MAX_FIGURES)
        return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(e), "figures",
                           "more than %d figures", LV_STUDY_MAX_FIGURES);
      lv_study_figure *g = &s->figures[s->n_figures];
      TRY(lv_yr_expect_map(r, e, "figures"));
      static const char *const keys[] = {"x", "y", "z", "histogram", "file", NULL};
      TRY(lv_yr_check_keys(r, e, "figures", keys));
      TRY(column_name(r, e, "figures", "x", g->x, sizeof g->x));
      TRY(column_name(r, e, "figures", "y", g->y, sizeof g->y));
      TRY(column_name(r, e, "figures", "z", g->z, sizeof g->z));
      char hist[128] = "";
      TRY(column_name(r, e, "figures", "histogram", hist, sizeof hist));
      TRY(column_name(r, e, "figures", "file", g->file, sizeof g->file));
      if (hist[0] && !g->x[0] && !g->y[0] && !g->z[0]) {
        g->kind = LV_STUDY_FIG_HISTOGRAM;
        snprintf(g->z, sizeof g->z, "%s", hist);
      } else if (!hist[0] && g->x[0] && g->y[0]) {
        g->kind = g->z[0] ? LV_STUDY_FIG_MAP : LV_STUDY_FIG_LINE;
      } else {
        return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(e), "figures",
                           "give {x, y} (a metric against a variable), {x, y, z} (a heat map) "
                           "or {histogram: metric}");
      }
      if (!g->file[0])
        snprintf(g->file, sizeof g->file, "figure-%zu.png", s->n_figures + 1);
      s->n_figures++;
    }
  }
  yaml_node_t *w = lv_yr_get(r, root, "worst", NULL);
  s->worst_count = 10;
  if (w) {
    TRY(lv_yr_expect_map(r, w, "worst"));
    static const char *const keys[] = {"metric", "count", "smallest", NULL};
    TRY(lv_yr_check_keys(r, w, "worst", keys));
    TRY(column_name(r, w, "worst", "metric", s->worst_metric, sizeof s->worst_metric));
    if (!s->worst_metric[0]) return lv_yr_missing(r, w, "worst.metric", "(a results.csv column)");
    long count = 10;
    TRY(lv_yr_field_integer(r, w, "worst", "count", false, 1, 100000, &count, NULL, NULL));
    s->worst_count = (size_t)count;
    TRY(get_bool(r, w, "worst", "smallest", &s->worst_smallest));
  }
  return LV_OK;
}

static lv_status load_design(lv_yr *r, const yaml_node_t *root, lv_study *s) {
  yaml_node_t *d = lv_yr_get(r, root, "design", NULL);
  s->design = LV_STUDY_GRID;
  if (d) {
    char name[16];
    TRY(lv_yr_string(r, d, "design", name, sizeof name));
    if (strcmp(name, "random") == 0) s->design = LV_STUDY_RANDOM;
    else if (strcmp(name, "lhs") == 0) s->design = LV_STUDY_LHS;
    else if (strcmp(name, "grid") != 0)
      return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(d), "design",
                         "expected grid, random or lhs, got '%s'", name);
  }
  long samples = 0, seed = 1;
  bool has_samples = false;
  int line = 0;
  TRY(lv_yr_field_integer(r, root, "", "samples", false, 1, LV_STUDY_MAX_CASES, &samples,
                          &has_samples, &line));
  TRY(lv_yr_field_integer(r, root, "", "seed", false, 0, 4294967295L, &seed, NULL, NULL));
  s->samples = (size_t)samples;
  s->seed = (unsigned long)seed;
  /* lists and ranges form a grid; the distributions are drawn `samples` times and every
   * grid point gets the same draws */
  size_t n_dist = 0;
  for (size_t i = 0; i < s->n_vars; i++) n_dist += s->vars[i].kind >= LV_STUDY_UNIFORM;
  if (n_dist && !has_samples)
    return lv_yr_missing(r, root, "samples", "(how many draws of the distributions)");
  if (!n_dist && s->design != LV_STUDY_GRID)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, d ? lv_yr_line(d) : 0, "design",
                       "design %s needs a distribution (uniform, normal, lognormal) to sample",
                       s->design == LV_STUDY_LHS ? "lhs" : "random");
  if (!n_dist && has_samples)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, line, "samples",
                       "only with a distribution in vary (lists and ranges form a grid)");
  return LV_OK;
}

static lv_status load_base(lv_yr *r, const yaml_node_t *root, lv_study *s) {
  int line = 0;
  yaml_node_t *v = lv_yr_get(r, root, "installation", &line);
  if (!v) return lv_installation_default_yaml(&s->base_yaml, &s->base_len, r->err);
  char rel[4096];
  TRY(lv_yr_string(r, v, "installation", rel, sizeof rel));
  /* relative to the study file's directory */
  const char *slash = strrchr(s->file, '/');
  size_t dlen = rel[0] == '/' || !slash ? 0 : (size_t)(slash - s->file) + 1;
  if (dlen + strlen(rel) + 1 > sizeof s->base_name)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(v), "installation",
                       "path too long");
  memcpy(s->base_name, s->file, dlen);
  memcpy(s->base_name + dlen, rel, strlen(rel) + 1);
  lv_error e;
  lv_status st = st_read_file(s->base_name, STUDY_MAX_BYTES, &s->base_yaml,
                              &s->base_len, &e);
  if (st != LV_OK)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(v), "installation", "%s",
                       e.message);
  return LV_OK;
}

static lv_status parse(lv_yr *r, const yaml_node_t *root, lv_study *s) {
  if (!root) return lv_error_at(r->err, LV_ERR_INPUT, r->file, 1, "", "empty study file");
  TRY(lv_yr_expect_map(r, root, ""));
  static const char *const keys[] = {"name", "installation", "vary", "design", "samples",
                                     "seed", "compute", "modes", "resonance", "simulate",
                                     "figures", "worst", NULL};
  TRY(lv_yr_check_keys(r, root, "", keys));
  yaml_node_t *nm = lv_yr_get(r, root, "name", NULL);
  if (nm) TRY(lv_yr_string(r, nm, "name", s->name, sizeof s->name));
  TRY(load_vary(r, root, s));
  TRY(load_design(r, root, s));
  TRY(load_compute(r, root, s));
  TRY(load_modes(r, root, s));
  TRY(load_resonance(r, root, s));
  TRY(load_simulate(r, root, s));
  TRY(load_results(r, root, s));
  TRY(load_base(r, root, s));
  return LV_OK;
}

lv_status lv_study_load_string(const char *yaml, size_t len, const char *name, lv_study *s,
                               lv_error *err) {
  return st_load_string(yaml, len, name, LV_STUDY_MAX_CASES, s, err);
}

lv_status st_load_string(const char *yaml, size_t len, const char *name, size_t max_cases,
                         lv_study *s, lv_error *err) {
  memset(s, 0, sizeof *s);
  snprintf(s->file, sizeof s->file, "%s", name);
  yaml_parser_t parser;
  yaml_document_t doc;
  if (!yaml_parser_initialize(&parser)) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  yaml_parser_set_input_string(&parser, (const unsigned char *)yaml, len);
  if (!yaml_parser_load(&parser, &doc)) {
    lv_status st = lv_error_at(err, LV_ERR_INPUT, name, (int)parser.problem_mark.line + 1, "",
                               "YAML: %s", parser.problem ? parser.problem : "syntax error");
    yaml_parser_delete(&parser);
    return st;
  }
  lv_yr r = {&doc, name, err};
  lv_status st = parse(&r, yaml_document_get_root_node(&doc), s);
  yaml_document_delete(&doc);
  yaml_parser_delete(&parser);
  if (st == LV_OK) st = st_design_expand(s, max_cases, err);
  if (st == LV_OK) st = st_validate_cases(s, err);
  if (st != LV_OK) lv_study_free(s);
  return st;
}

lv_status lv_study_load(const char *path, lv_study *s, lv_error *err) {
  char *text = NULL;
  size_t len = 0;
  lv_status st = st_read_file(path, STUDY_MAX_BYTES, &text, &len, err);
  if (st != LV_OK) {
    memset(s, 0, sizeof *s);
    return st;
  }
  st = lv_study_load_string(text, len, path, s, err);
  free(text);
  return st;
}

void lv_study_free(lv_study *s) {
  if (!s) return;
  /* every slot: a variable whose values were allocated before its error is not counted in
   * n_vars (the rest are NULL from the memset on loading) */
  for (size_t i = 0; i < LV_STUDY_MAX_VARS; i++) free(s->vars[i].values);
  free(s->base_yaml);
  free(s->values);
  memset(s, 0, sizeof *s);
}
