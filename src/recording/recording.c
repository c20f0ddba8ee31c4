/* One reading path for recordings: CSV, UFF 58 and MAT into a table with per-column units
 * (include/liftvib/recording.h). */
#include "liftvib/recording.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "liftvib/mat.h"
#include "liftvib/uff.h"

void lv_recording_free(lv_recording *rec) {
  if (!rec) return;
  for (size_t j = 0; rec->table && j < rec->table->n_cols; j++) {
    if (rec->header) free(rec->header[j]);
    if (rec->unit) free(rec->unit[j]);
  }
  lv_table_free(rec->table);
  free(rec->header);
  free(rec->unit);
  free(rec->factor);
  free(rec->items);
  for (size_t i = 0; i < rec->n_warnings; i++) free(rec->warnings[i]);
  free(rec->warnings);
  memset(rec, 0, sizeof *rec);
}

lv_status lv_recording_time_unit(const char *unit, double *factor, lv_error *err) {
  static const struct {
    const char *name;
    double f;
  } T[] = {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"min", 60.0}};
  for (size_t k = 0; unit && k < sizeof T / sizeof T[0]; k++)
    if (strcmp(unit, T[k].name) == 0) {
      *factor = T[k].f;
      return LV_OK;
    }
  return lv_error_set(err, LV_ERR_INPUT, "time unit: expected s, ms, us or min, got '%s'",
                      unit ? unit : "");
}

static lv_status nomem(lv_error *err) { return lv_error_set(err, LV_ERR_NOMEM, "out of memory"); }

static lv_status warn(lv_recording *rec, lv_error *err, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static lv_status warn(lv_recording *rec, lv_error *err, const char *fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  char **w = realloc(rec->warnings, (rec->n_warnings + 1) * sizeof *w);
  if (!w) return nomem(err);
  rec->warnings = w;
  if (!(w[rec->n_warnings] = strdup(buf))) return nomem(err);
  rec->n_warnings++;
  return LV_OK;
}

static lv_recording_item *add_item(lv_recording *rec, lv_error *err) {
  lv_recording_item *it = realloc(rec->items, (rec->n_items + 1) * sizeof *it);
  if (!it) {
    nomem(err);
    return NULL;
  }
  rec->items = it;
  memset(&it[rec->n_items], 0, sizeof *it);
  return &it[rec->n_items++];
}

/* Allocates the per-column arrays for rec->table (header and unit empty, factor 1). */
static lv_status alloc_meta(lv_recording *rec, lv_error *err) {
  size_t n = rec->table->n_cols;
  rec->header = calloc(n ? n : 1, sizeof *rec->header);
  rec->unit = calloc(n ? n : 1, sizeof *rec->unit);
  rec->factor = malloc((n ? n : 1) * sizeof *rec->factor);
  if (!rec->header || !rec->unit || !rec->factor) return nomem(err);
  for (size_t j = 0; j < n; j++) {
    rec->factor[j] = 1.0;
    rec->header[j] = strdup(rec->table->names[j]);
    rec->unit[j] = strdup("");
    if (!rec->header[j] || !rec->unit[j]) return nomem(err);
  }
  return LV_OK;
}

/* Sets column j's unit label and its factor to SI; an unknown label is a warning. */
static lv_status set_unit(lv_recording *rec, size_t j, const char *unit, int time, lv_error *err) {
  if (!unit || !unit[0] || strcasecmp(unit, "NONE") == 0) return LV_OK;
  char *u = strdup(unit);
  if (!u) return nomem(err);
  free(rec->unit[j]);
  rec->unit[j] = u;
  double f;
  lv_status st = time ? lv_recording_time_unit(unit, &f, NULL) : lv_identify_unit_factor(unit, &f, NULL);
  if (st == LV_OK) {
    rec->factor[j] = f;
    return LV_OK;
  }
  return warn(rec, err, "%s '%s': unknown unit '%s'; its values are kept as they are",
              time ? "time column" : "column", rec->table->names[j], unit);
}

/* Gives names[k] a unique name: "a", "a_2", "a_3", ... among the first k. */
static lv_status unique_name(char **names, size_t k, const char *base, lv_error *err) {
  char buf[160];
  snprintf(buf, sizeof buf, "%s", base[0] ? base : "x");
  for (int r = 2;; r++) {
    int taken = 0;
    for (size_t i = 0; i < k && !taken; i++) taken = strcmp(names[i], buf) == 0;
    if (!taken) break;
    snprintf(buf, sizeof buf, "%.140s_%d", base[0] ? base : "x", r);
  }
  names[k] = strdup(buf);
  return names[k] ? LV_OK : nomem(err);
}

static lv_table *table_new(size_t nc, size_t nr) {
  lv_table *t = calloc(1, sizeof *t);
  if (!t) return NULL;
  t->names = calloc(nc ? nc : 1, sizeof *t->names);
  t->cols = calloc(nc ? nc : 1, sizeof *t->cols);
  t->n_rows = nr;
  if (!t->names || !t->cols) {
    lv_table_free(t);
    return NULL;
  }
  return t;
}

/* ---------------------------------------------------------------------- CSV */

/* "Accel Z (g)" or "Accel Z [g]": the name and the unit; 0 when there is no unit part. */
static int split_header_unit(const char *h, char *name, size_t nsize, char *unit, size_t usize) {
  size_t n = strlen(h);
  if (n < 3 || (h[n - 1] != ')' && h[n - 1] != ']')) return 0;
  const char *open = strrchr(h, h[n - 1] == ')' ? '(' : '[');
  if (!open || open == h) return 0;
  const char *ue = h + n - 1, *us = open + 1;
  while (us < ue && *us == ' ') us++;
  while (ue > us && ue[-1] == ' ') ue--;
  const char *ne = open;
  while (ne > h && ne[-1] == ' ') ne--;
  if (ue == us || ne == h || (size_t)(ue - us) >= usize || (size_t)(ne - h) >= nsize) return 0;
  snprintf(unit, usize, "%.*s", (int)(ue - us), us);
  snprintf(name, nsize, "%.*s", (int)(ne - h), h);
  return 1;
}

static lv_status read_csv(const char *path, const lv_recording_options *opt, lv_recording *rec,
                          lv_error *err) {
  lv_status st = lv_csv_read(path, opt ? &opt->csv : NULL, &rec->table, err);
  if (st == LV_OK) st = alloc_meta(rec, err);
  lv_table *t = rec->table;
  const char *tname = opt && opt->time_column ? opt->time_column : "t";
  for (size_t j = 0; st == LV_OK && j < t->n_cols; j++) {
    char name[256], unit[64];
    lv_recording_item *it = add_item(rec, err);
    if (!it) return LV_ERR_NOMEM;
    snprintf(it->source, sizeof it->source, "column %zu", j + 1);
    it->n = t->n_rows;
    if (split_header_unit(t->names[j], name, sizeof name, unit, sizeof unit) &&
        lv_table_column_index(t, name) < 0) {
      int time = strcmp(name, tname) == 0 || strcmp(t->names[j], tname) == 0;
      double f;
      if ((time ? lv_recording_time_unit(unit, &f, NULL) : lv_identify_unit_factor(unit, &f, NULL)) ==
          LV_OK) {
        char *nn = strdup(name);
        if (!nn) return nomem(err);
        free(t->names[j]);
        t->names[j] = nn;
        st = set_unit(rec, j, unit, time, err);
      }
      /* an unknown part in brackets may be part of the name: the column keeps it whole */
    }
    snprintf(it->name, sizeof it->name, "%s", t->names[j]);
    snprintf(it->unit, sizeof it->unit, "%s", rec->unit[j]);
  }
  return st;
}

/* ---------------------------------------------------------------------- UFF */

static int same_abscissa(const lv_uff58 *a, const lv_uff58 *b) {
  if (a->n != b->n) return 0;
  double tol = 1e-9 * (a->n > 1 ? fabs(a->x[1] - a->x[0]) : 1.0);
  for (size_t i = 0; i < a->n; i++)
    if (fabs(a->x[i] - b->x[i]) > tol) return 0;
  return 1;
}

static lv_status read_uff(const char *path, const lv_recording_options *opt, lv_recording *rec,
                          lv_error *err) {
  (void)opt;
  lv_uff58 *ds = NULL;
  size_t nd = 0, other = 0;
  lv_status st = lv_uff58_read(path, &ds, &nd, &other, err);
  if (st != LV_OK) return st;
  const lv_uff58 *first = NULL;
  size_t nuse = 0;
  int *use = calloc(nd, sizeof *use);
  if (!use) st = nomem(err);
  for (size_t i = 0; st == LV_OK && i < nd; i++) {
    const lv_uff58 *d = &ds[i];
    lv_recording_item *it = add_item(rec, err);
    if (!it) {
      st = LV_ERR_NOMEM;
      break;
    }
    snprintf(it->name, sizeof it->name, "%s", d->id[0]);
    snprintf(it->source, sizeof it->source, "dataset %zu (line %d)", i + 1, d->line);
    snprintf(it->unit, sizeof it->unit, "%s", strcasecmp(d->axis[1].unit, "NONE") ? d->axis[1].unit : "");
    it->n = d->n;
    if (d->func_type != LV_UFF_TIME)
      snprintf(it->note, sizeof it->note, "function type %d, not a time response (1)", d->func_type);
    else if (d->im)
      snprintf(it->note, sizeof it->note, "complex values");
    else if (first && !same_abscissa(first, d))
      snprintf(it->note, sizeof it->note, "abscissa differs from dataset %d's", first->line);
    else {
      if (!first) first = d;
      use[i] = 1;
      nuse++;
    }
    if (it->note[0]) st = warn(rec, err, "%s: dataset %zu ('%s', line %d) left out: %s", path, i + 1,
                               d->id[0], d->line, it->note);
  }
  if (st == LV_OK && !first)
    st = lv_error_at(err, LV_ERR_INPUT, path, 0, NULL,
                     "no real time response (function type 1) among its %zu datasets 58", nd);
  if (st == LV_OK && !(rec->table = table_new(nuse + 1, first->n))) st = nomem(err);
  if (st == LV_OK) {
    lv_table *t = rec->table;
    size_t c = 0;
    t->names[c] = strdup("t");
    t->cols[c] = malloc(first->n * sizeof(double));
    t->n_cols = ++c;
    if (!t->names[0] || !t->cols[0]) st = nomem(err);
    else memcpy(t->cols[0], first->x, first->n * sizeof(double));
    for (size_t i = 0; st == LV_OK && i < nd; i++) {
      if (!use[i]) continue;
      st = unique_name(t->names, c, ds[i].id[0], err);
      t->cols[c] = ds[i].re; /* take the values over */
      ds[i].re = NULL;
      t->n_cols = ++c;
    }
    if (st == LV_OK) st = alloc_meta(rec, err);
    if (st == LV_OK) st = set_unit(rec, 0, first->axis[0].unit, 1, err);
    c = 1;
    for (size_t i = 0; st == LV_OK && i < nd; i++)
      if (use[i]) st = set_unit(rec, c++, ds[i].axis[1].unit, 0, err);
  }
  if (st == LV_OK && other) st = warn(rec, err, "%s: %zu datasets other than 58 skipped", path, other);
  free(use);
  lv_uff58_free(ds, nd);
  return st;
}

/* ---------------------------------------------------------------------- MAT */

static lv_status read_mat(const char *path, const lv_recording_options *opt, lv_recording *rec,
                          lv_error *err) {
  (void)opt;
  lv_mat_column *mc = NULL;
  size_t nm = 0;
  lv_status st = lv_mat_read(path, &mc, &nm, err);
  if (st != LV_OK) return st;
  /* the length of the columns: the most common length above 1 among the vectors */
  size_t len = 0, best = 0;
  for (size_t i = 0; i < nm; i++) {
    if (!mc[i].data || mc[i].n < 2) continue;
    size_t cnt = 0;
    for (size_t k = 0; k < nm; k++) cnt += mc[k].data && mc[k].n == mc[i].n;
    if (cnt > best) {
      best = cnt;
      len = mc[i].n;
    }
  }
  for (size_t i = 0; i < nm; i++)
    if (mc[i].data && mc[i].n != len) {
      snprintf(mc[i].note, sizeof mc[i].note, "%zu values, the columns have %zu", mc[i].n, len);
      free(mc[i].data);
      mc[i].data = NULL;
    }
  if (!len)
    st = lv_error_at(err, LV_ERR_INPUT, path, 0, NULL, "no numeric vector of 2 or more values");
  if (st == LV_OK && !(rec->table = table_new(best, len))) st = nomem(err);
  size_t c = 0;
  for (size_t i = 0; st == LV_OK && i < nm; i++) {
    lv_recording_item *it = add_item(rec, err);
    if (!it) {
      st = LV_ERR_NOMEM;
      break;
    }
    snprintf(it->source, sizeof it->source, "%s", mc[i].source);
    snprintf(it->unit, sizeof it->unit, "%s", mc[i].unit);
    snprintf(it->note, sizeof it->note, "%s", mc[i].note);
    it->n = mc[i].n;
    if (!mc[i].data) {
      snprintf(it->name, sizeof it->name, "%s", mc[i].name);
      continue;
    }
    st = unique_name(rec->table->names, c, mc[i].name, err);
    if (st != LV_OK) break;
    snprintf(it->name, sizeof it->name, "%s", rec->table->names[c]);
    rec->table->cols[c] = mc[i].data;
    mc[i].data = NULL;
    rec->table->n_cols = ++c;
  }
  if (st == LV_OK) st = alloc_meta(rec, err);
  const char *tname = opt && opt->time_column ? opt->time_column : "t";
  c = 0;
  for (size_t i = 0; st == LV_OK && i < rec->n_items; i++) {
    if (rec->items[i].note[0]) continue;
    st = set_unit(rec, c, rec->items[i].unit, strcmp(rec->table->names[c], tname) == 0, err);
    c++;
  }
  lv_mat_columns_free(mc, nm);
  return st;
}

/* ------------------------------------------------------------------ public */

static int has_ext(const char *path, const char *ext) {
  size_t n = strlen(path), e = strlen(ext);
  return n > e && strcasecmp(path + n - e, ext) == 0;
}

lv_status lv_recording_read(const char *path, const lv_recording_options *opt, lv_recording *rec,
                            lv_error *err) {
  memset(rec, 0, sizeof *rec);
  lv_recording_format f = opt ? opt->format : LV_RECORDING_AUTO;
  if (f == LV_RECORDING_AUTO)
    f = has_ext(path, ".uff") || has_ext(path, ".unv") ? LV_RECORDING_UFF
        : has_ext(path, ".mat")                        ? LV_RECORDING_MAT
                                                       : LV_RECORDING_CSV;
  rec->format = f;
  lv_status st = f == LV_RECORDING_UFF   ? read_uff(path, opt, rec, err)
                 : f == LV_RECORDING_MAT ? read_mat(path, opt, rec, err)
                                         : read_csv(path, opt, rec, err);
  if (st == LV_OK && opt && opt->time_scale > 0) {
    int j = lv_table_column_index(rec->table, opt->time_column ? opt->time_column : "t");
    if (j >= 0) rec->factor[j] = opt->time_scale;
  }
  return st;
}

lv_status lv_recording_si(const lv_recording *rec, lv_table **out, lv_error *err) {
  *out = NULL;
  const lv_table *in = rec->table;
  lv_table *t = table_new(in->n_cols, in->n_rows);
  if (!t) return nomem(err);
  for (size_t j = 0; j < in->n_cols; j++) {
    t->names[j] = strdup(in->names[j]);
    t->cols[j] = malloc((in->n_rows ? in->n_rows : 1) * sizeof(double));
    t->n_cols = j + 1;
    if (!t->names[j] || !t->cols[j]) {
      lv_table_free(t);
      return nomem(err);
    }
    for (size_t i = 0; i < in->n_rows; i++)
      t->cols[j][i] = rec->factor[j] == 1.0 ? in->cols[j][i] : rec->factor[j] * in->cols[j][i];
  }
  *out = t;
  return LV_OK;
}

lv_status lv_recording_map(const lv_identify_map *m, const lv_recording *rec, const char *file,
                           lv_table **out, lv_error *err) {
  return lv_identify_map_apply_units(m, rec->table, (const char *const *)rec->header, rec->factor,
                                     file, out, err);
}
