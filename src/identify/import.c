/* Measurement import: a column mapping with units from the command line or a small YAML
 * description, applied to a CSV table to give canonical SI columns (docs/measurements.md,
 * "Measurement import"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "model/yaml_read.h"

#include "liftvib/identify.h"
#include "liftvib/signal.h"

void lv_identify_map_init(lv_identify_map *m) {
  memset(m, 0, sizeof *m);
  m->time_scale = 1.0;
}

typedef struct {
  const char *name;
  double factor;
} unit_def;

static const unit_def UNITS[] = {
    {"1", 1.0},          {"m/s2", 1.0},         {"m/s^2", 1.0},    {"mm/s2", 1e-3},
    {"mm/s^2", 1e-3},    {"g", 9.80665},        {"rad/s", 1.0},    {"rpm", 2.0 * M_PI / 60.0},
    {"rps", 2.0 * M_PI}, {"hz", 2.0 * M_PI},    {"rad", 1.0},      {"deg", M_PI / 180.0},
    {"rev", 2.0 * M_PI}, {"a", 1.0},            {"ma", 1e-3},      {"ka", 1e3},
    {"n m", 1.0},        {"nm", 1.0},           {"n*m", 1.0},      {"kn m", 1e3},
    {"knm", 1e3},        {"m", 1.0},            {"mm", 1e-3},      {"m/s", 1.0},
    {"mm/s", 1e-3},      {"s", 1.0},            {"ms", 1e-3},      {"v", 1.0},         {"j", 1.0},
    {"us", 1e-6},        {"min", 60.0},         {"n", 1.0},        {"kn", 1e3},
};

lv_status lv_identify_unit_factor(const char *unit, double *factor, lv_error *err) {
  char low[32];
  size_t n = strlen(unit), k = 0;
  if (n == 0 || n >= sizeof low) goto bad;
  /* spellings of analysers' unit labels: case, "m/s²" (UTF-8), "m/s**2", "m/s^2" */
  for (size_t i = 0; i < n; i++) {
    unsigned char ch = (unsigned char)unit[i];
    if (ch == 0xC2 && (unsigned char)unit[i + 1] == 0xB2) {
      low[k++] = '2';
      i++;
    } else if (ch == '*' && unit[i + 1] == '*') {
      low[k++] = '^';
      i++;
    } else {
      low[k++] = (char)((ch >= 'A' && ch <= 'Z') ? ch - 'A' + 'a' : ch);
    }
  }
  low[k] = '\0';
  for (size_t u = 0; u < sizeof UNITS / sizeof UNITS[0]; u++)
    if (strcmp(low, UNITS[u].name) == 0) {
      *factor = UNITS[u].factor;
      return LV_OK;
    }
bad:
  return lv_error_set(err, LV_ERR_INPUT,
                      "unknown unit '%s' (known: m/s2, mm/s2, g, rad/s, rpm, rps, Hz, rad, deg, "
                      "rev, A, mA, kA, N m, kN m, N, kN, m, mm, m/s, mm/s, s, ms, us, min, V, 1)", unit);
}

static lv_status add_entry(lv_identify_map *m, const char *name, const char *column,
                           const char *unit, double scale, double offset, const char *where,
                           lv_error *err) {
  if (m->n >= LV_IDENTIFY_MAP_MAX)
    return lv_error_set(err, LV_ERR_INPUT, "%s: more than %d mapped columns", where,
                        LV_IDENTIFY_MAP_MAX);
  if (!name[0] || !column[0] || strlen(name) >= 64 || strlen(column) >= 128)
    return lv_error_set(err, LV_ERR_INPUT, "%s: empty or too long name/column", where);
  for (size_t i = 0; i < m->n; i++)
    if (strcmp(m->entry[i].name, name) == 0)
      return lv_error_set(err, LV_ERR_INPUT, "%s: '%s' is mapped twice", where, name);
  if (strcmp(name, "t") == 0)
    return lv_error_set(err, LV_ERR_INPUT,
                        "%s: 't' is the output's time column; give the time with time_column "
                        "(or --time-column) instead",
                        where);
  double f = 1.0;
  if (unit && unit[0]) {
    lv_status st = lv_identify_unit_factor(unit, &f, err);
    if (st != LV_OK) {
      char msg[LV_ERROR_MSG_MAX];
      snprintf(msg, sizeof msg, "%s", err ? err->message : "");
      return lv_error_set(err, LV_ERR_INPUT, "%s: %s: %s", where, name, msg);
    }
  }
  if (!isfinite(scale) || scale == 0.0 || !isfinite(offset))
    return lv_error_set(err, LV_ERR_INPUT, "%s: %s: scale must be finite and non-zero", where,
                        name);
  lv_identify_map_entry *e = &m->entry[m->n++];
  snprintf(e->name, sizeof e->name, "%s", name);
  snprintf(e->column, sizeof e->column, "%s", column);
  e->scale = f * scale;
  e->offset = offset;
  e->unit_given = unit && unit[0];
  return LV_OK;
}

lv_status lv_identify_map_add_spec(lv_identify_map *m, const char *spec, lv_error *err) {
  char buf[512], *unit = NULL, *scale_s = NULL;
  if (strlen(spec) >= sizeof buf)
    return lv_error_set(err, LV_ERR_INPUT, "mapping '%.40s...' is too long", spec);
  snprintf(buf, sizeof buf, "%s", spec);
  char *eq = strchr(buf, '=');
  if (!eq)
    return lv_error_set(err, LV_ERR_INPUT,
                        "mapping '%s': expected NAME=COLUMN[:UNIT][*SCALE], e.g. a_car=Acc1:g",
                        spec);
  *eq = '\0';
  char *col = eq + 1;
  char *star = strrchr(col, '*');
  if (star) {
    *star = '\0';
    scale_s = star + 1;
  }
  char *colon = strrchr(col, ':');
  if (colon) {
    *colon = '\0';
    unit = colon + 1;
  }
  double scale = 1.0;
  if (scale_s) {
    char *end;
    scale = strtod(scale_s, &end);
    if (end == scale_s || *end)
      return lv_error_set(err, LV_ERR_INPUT, "mapping '%s': scale '%s' is not a number", spec,
                          scale_s);
  }
  char where[600];
  snprintf(where, sizeof where, "mapping '%s'", spec);
  return add_entry(m, buf, col, unit, scale, 0.0, where, err);
}

/* Units of time only: "g" (9.80665) or "mm" are units, but not of time. */
static lv_status time_unit_factor(const char *u, double *f) {
  static const struct {
    const char *name;
    double f;
  } t[] = {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"min", 60.0}, {"h", 3600.0}};
  for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
    if (strcmp(u, t[i].name) == 0) {
      *f = t[i].f;
      return LV_OK;
    }
  return LV_ERR_INPUT;
}

/* A quantity named twice under columns: the second would silently replace the first. */
static lv_status check_unique_names(yaml_document_t *d, yaml_node_t *cols, const char *path,
                                    lv_error *err) {
  for (yaml_node_pair_t *a = cols->data.mapping.pairs.start; a < cols->data.mapping.pairs.top; a++)
    for (yaml_node_pair_t *b = a + 1; b < cols->data.mapping.pairs.top; b++) {
      yaml_node_t *ka = yaml_document_get_node(d, a->key), *kb = yaml_document_get_node(d, b->key);
      if (ka && kb && ka->type == YAML_SCALAR_NODE && kb->type == YAML_SCALAR_NODE &&
          strcmp((const char *)ka->data.scalar.value, (const char *)kb->data.scalar.value) == 0)
        return lv_error_at(err, LV_ERR_INPUT, path, (int)kb->start_mark.line + 1,
                           (const char *)kb->data.scalar.value,
                           "named twice under columns (first at line %d)",
                           (int)ka->start_mark.line + 1);
    }
  return LV_OK;
}

static const char *scalar(yaml_document_t *d, yaml_node_t *n) {
  (void)d;
  return n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value : NULL;
}

static lv_status num(const char *path, yaml_node_t *n, const char *key, double *v, lv_error *err) {
  const char *s = n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value : NULL;
  char *end = NULL;
  double x = s ? strtod(s, &end) : (double)NAN;
  if (!s || end == s || *end || !isfinite(x))
    return lv_error_at(err, LV_ERR_INPUT, path, n ? (int)n->start_mark.line + 1 : 0, key,
                       "expected a number");
  *v = x;
  return LV_OK;
}

lv_status lv_identify_map_load(const char *path, lv_identify_map *m, lv_error *err) {
  lv_identify_map_init(m);
  /* the same bounds as installation files: size, nesting, one document, no repeated key */
  char *text;
  size_t len;
  lv_status st = lv_yr_read_file(path, "mapping file", &text, &len, err);
  if (st != LV_OK) return st;
  yaml_document_t d;
  st = lv_yr_load_single(text, len, path, "a mapping file", &d, err);
  if (st != LV_OK) {
    free(text);
    return st;
  }
  static const char *const top_keys[] = {"file", "time_column", "time_unit", "sampling_rate",
                                         "columns", NULL};
  lv_yr r = {&d, path, err};
  yaml_node_t *root0 = yaml_document_get_root_node(&d);
  if (st == LV_OK && root0 && root0->type == YAML_MAPPING_NODE)
    st = lv_yr_check_keys(&r, root0, "", top_keys);
  yaml_node_t *cols0 = st == LV_OK && root0 ? lv_yr_get(&r, root0, "columns", NULL) : NULL;
  if (cols0 && cols0->type == YAML_MAPPING_NODE)
    st = check_unique_names(&d, cols0, path, err);
  yaml_node_t *root = yaml_document_get_root_node(&d);
  if (!root || root->type != YAML_MAPPING_NODE)
    st = lv_error_at(err, LV_ERR_INPUT, path, 1, "", "expected a mapping (time_column, columns)");
  for (yaml_node_pair_t *pr = st == LV_OK ? root->data.mapping.pairs.start : NULL;
       pr && pr < root->data.mapping.pairs.top && st == LV_OK; pr++) {
    const char *k = scalar(&d, yaml_document_get_node(&d, pr->key));
    yaml_node_t *v = yaml_document_get_node(&d, pr->value);
    int line = (int)v->start_mark.line + 1;
    if (!k) {
      st = lv_error_at(err, LV_ERR_INPUT, path, line, "", "keys must be plain strings");
    } else if (strcmp(k, "time_column") == 0 && scalar(&d, v)) {
      snprintf(m->time_column, sizeof m->time_column, "%s", scalar(&d, v));
    } else if (strcmp(k, "time_unit") == 0 && scalar(&d, v)) {
      st = time_unit_factor(scalar(&d, v), &m->time_scale);
      m->time_unit_given = 1;
      if (st != LV_OK)
        st = lv_error_at(err, st, path, line, k, "unknown time unit '%s' (s, ms, us, min, h)",
                         scalar(&d, v));
    } else if (strcmp(k, "sampling_rate") == 0) {
      st = num(path, v, k, &m->fs, err);
      if (st == LV_OK && !(m->fs > 0))
        st = lv_error_at(err, LV_ERR_INPUT, path, line, k, "must be > 0 Hz");
    } else if (strcmp(k, "file") == 0 && scalar(&d, v)) {
      const char *f = scalar(&d, v), *slash = strrchr(path, '/');
      if (f[0] != '/' && slash)
        snprintf(m->file, sizeof m->file, "%.*s/%s", (int)(slash - path), path, f);
      else
        snprintf(m->file, sizeof m->file, "%s", f);
    } else if (strcmp(k, "columns") == 0 && v->type == YAML_MAPPING_NODE) {
      for (yaml_node_pair_t *c = v->data.mapping.pairs.start; c < v->data.mapping.pairs.top && st == LV_OK; c++) {
        const char *name = scalar(&d, yaml_document_get_node(&d, c->key));
        yaml_node_t *cv = yaml_document_get_node(&d, c->value);
        char where[1400];
        snprintf(where, sizeof where, "%s:%d", path, (int)cv->start_mark.line + 1);
        const char *col = scalar(&d, cv), *unit = NULL;
        double scale = 1.0, offset = 0.0;
        if (!col && cv->type == YAML_MAPPING_NODE) {
          for (yaml_node_pair_t *q = cv->data.mapping.pairs.start; q < cv->data.mapping.pairs.top && st == LV_OK; q++) {
            const char *qk = scalar(&d, yaml_document_get_node(&d, q->key));
            yaml_node_t *qv = yaml_document_get_node(&d, q->value);
            if (qk && strcmp(qk, "column") == 0) col = scalar(&d, qv);
            else if (qk && strcmp(qk, "unit") == 0) unit = scalar(&d, qv);
            else if (qk && strcmp(qk, "scale") == 0) st = num(path, qv, "scale", &scale, err);
            else if (qk && strcmp(qk, "offset") == 0) st = num(path, qv, "offset", &offset, err);
            else st = lv_error_at(err, LV_ERR_INPUT, path, (int)qv->start_mark.line + 1, qk ? qk : "",
                                  "unknown key (column, unit, scale, offset)");
          }
        }
        if (st == LV_OK && (!name || !col))
          st = lv_error_at(err, LV_ERR_INPUT, path, (int)cv->start_mark.line + 1, name ? name : "",
                           "expected NAME: COLUMN or NAME: {column: COLUMN, unit: UNIT}");
        if (st == LV_OK) st = add_entry(m, name, col, unit, scale, offset, where, err);
      }
    } else {
      st = lv_error_at(err, LV_ERR_INPUT, path, line, k,
                       "unknown key or wrong type (file, time_column, time_unit, sampling_rate, "
                       "columns)");
    }
  }
  if (st == LV_OK && !m->time_column[0] && !(m->fs > 0))
    st = lv_error_at(err, LV_ERR_INPUT, path, 0, "", "give time_column or sampling_rate");
  if (st == LV_OK && m->time_column[0] && m->fs > 0)
    st = lv_error_at(err, LV_ERR_INPUT, path, 0, "", "give time_column or sampling_rate, not both");
  yaml_document_delete(&d);
  free(text);
  return st;
}

/* Column j of `in` called `name`, or whose header as in the file is `name`. */
static int find_column(const lv_table *in, const char *const *headers, const char *name) {
  int j = lv_table_column_index(in, name);
  for (size_t k = 0; j < 0 && headers && k < in->n_cols; k++)
    if (headers[k] && strcmp(headers[k], name) == 0) j = (int)k;
  return j;
}

lv_status lv_identify_map_apply(const lv_identify_map *m, const lv_table *in, const char *file,
                                lv_table **out, lv_error *err) {
  return lv_identify_map_apply_units(m, in, NULL, NULL, file, out, err);
}

lv_status lv_identify_map_apply_units(const lv_identify_map *m, const lv_table *in,
                                      const char *const *headers, const double *factor,
                                      const char *file, lv_table **out, lv_error *err) {
  *out = NULL;
  const double *tcol = NULL, *src[LV_IDENTIFY_MAP_MAX];
  double tscale = m->time_scale, fac[LV_IDENTIFY_MAP_MAX];
  if (!(m->fs > 0.0)) {
    const char *tn = m->time_column[0] ? m->time_column : "t";
    int j = find_column(in, headers, tn);
    if (j < 0) return lv_table_require(in, tn, file, &tcol, err);
    tcol = in->cols[j];
    if (!m->time_unit_given && factor) tscale = factor[j];
  }
  for (size_t k = 0; k < m->n; k++) {
    int j = find_column(in, headers, m->entry[k].column);
    if (j < 0) return lv_table_require(in, m->entry[k].column, file, &src[k], err);
    src[k] = in->cols[j];
    fac[k] = m->entry[k].scale * (m->entry[k].unit_given || !factor ? 1.0 : factor[j]);
  }
  size_t nc = 1 + m->n + in->n_cols, nr = in->n_rows;
  if (tcol) {
    lv_status ts = lv_signal_time_check(tcol, nr, 2, 0.0, file, m->time_column[0] ? m->time_column : "t",
                                        err);
    if (ts != LV_OK) return ts;
  } else if (nr < 2) {
    return lv_error_set(err, LV_ERR_INPUT, "%s: %zu data rows (%s); a time series needs at least 2",
                        file ? file : "input", nr, nr ? "a single row" : "no data");
  }
  lv_table *t = calloc(1, sizeof *t);
  if (!t) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  t->names = calloc(nc, sizeof *t->names);
  t->cols = calloc(nc, sizeof *t->cols);
  t->n_rows = nr;
  if (!t->names || !t->cols) {
    lv_table_free(t);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  size_t c = 0;
  lv_status st = LV_OK;
#define NEWCOL(nm)                                                                               \
  do {                                                                                           \
    t->names[c] = strdup(nm);                                                                    \
    t->cols[c] = malloc((nr ? nr : 1) * sizeof(double));                                         \
    if (!t->names[c] || !t->cols[c]) st = LV_ERR_NOMEM;                                          \
    c++;                                                                                         \
    t->n_cols = c;                                                                               \
  } while (0)
  NEWCOL("t");
  for (size_t i = 0; st == LV_OK && i < nr; i++)
    t->cols[0][i] = tcol ? tscale * tcol[i] : (double)i / m->fs;
  for (size_t k = 0; st == LV_OK && k < m->n; k++) {
    NEWCOL(m->entry[k].name);
    for (size_t i = 0; st == LV_OK && i < nr; i++) {
      double v = fac[k] * (src[k][i] - m->entry[k].offset);
      if (!isfinite(v)) { /* a scale of 1e308 on a value of 2 */
        lv_table_free(t);
        return lv_error_set(err, LV_ERR_INPUT,
                            "%s: %s = %g * (%g - %g) overflows at data row %zu (check the "
                            "scale and unit)",
                            file ? file : "input", m->entry[k].name, fac[k], src[k][i],
                            m->entry[k].offset, i + 1);
      }
      t->cols[c - 1][i] = v;
    }
  }
  /* unmapped columns pass through under their own names (in SI) unless one is already taken */
  for (size_t j = 0; st == LV_OK && j < in->n_cols; j++) {
    int taken = 0;
    for (size_t q = 0; q < c; q++)
      if (strcmp(t->names[q], in->names[j]) == 0) taken = 1;
    if (taken) continue;
    NEWCOL(in->names[j]);
    double f = factor ? factor[j] : 1.0;
    if (st == LV_OK && f == 1.0) memcpy(t->cols[c - 1], in->cols[j], nr * sizeof(double));
    else
      for (size_t i = 0; st == LV_OK && i < nr; i++) t->cols[c - 1][i] = f * in->cols[j][i];
  }
#undef NEWCOL
  if (st != LV_OK) {
    lv_table_free(t);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  *out = t;
  return LV_OK;
}
