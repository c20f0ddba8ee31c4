/* Results of the api module (columns and JSON text), input tables, installations. */
#include <stdlib.h>
#include <string.h>

#include "api_internal.h"
#include "liftvib/recording.h"

lv_api_result *api_result_new(size_t n_cols, size_t n_rows, lv_error *err) {
  lv_api_result *r = calloc(1, sizeof *r);
  lv_table *t = calloc(1, sizeof *t);
  char **names = calloc(n_cols ? n_cols : 1, sizeof *names);
  double **cols = calloc(n_cols ? n_cols : 1, sizeof *cols);
  if (!r || !t || !names || !cols) {
    free(r), free(t), free(names), free(cols);
    lv_error_set(err, LV_ERR_NOMEM, "out of memory");
    return NULL;
  }
  t->n_rows = n_rows;
  t->names = names;
  t->cols = cols;
  r->table = t; /* n_cols grows as columns are set: lv_table_free frees only those */
  r->capacity = n_cols;
  return r;
}

lv_api_result *lv_api_result_create(size_t n_cols, size_t n_rows) {
  return api_result_new(n_cols, n_rows, NULL);
}

lv_status lv_api_result_set(lv_api_result *r, size_t j, const char *name, const double *values,
                            lv_error *err) {
  lv_table *t = r->table;
  if (j >= r->capacity) return lv_error_set(err, LV_ERR_INPUT, "column %zu of %zu", j, r->capacity);
  if (j != t->n_cols)
    return lv_error_set(err, LV_ERR_INPUT, "columns are set in order: column %zu expected, got %zu",
                        t->n_cols, j);
  if (!name || !name[0]) return lv_error_set(err, LV_ERR_INPUT, "column %zu has no name", j);
  for (size_t k = 0; k < t->n_cols; k++)
    if (strcmp(t->names[k], name) == 0)
      return lv_error_set(err, LV_ERR_INPUT, "column '%s' is given twice", name);
  char *nm = strdup(name);
  double *v = malloc((t->n_rows ? t->n_rows : 1) * sizeof *v);
  if (!nm || !v) {
    free(nm), free(v);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  if (t->n_rows) memcpy(v, values, t->n_rows * sizeof *v);
  t->names[j] = nm;
  t->cols[j] = v;
  t->n_cols++;
  return LV_OK;
}

lv_status api_result_columns(lv_api_result *r, const char *const names[],
                             const double *const cols[], size_t n_cols, lv_error *err) {
  lv_status st = LV_OK;
  for (size_t j = 0; st == LV_OK && j < n_cols; j++)
    st = lv_api_result_set(r, r->table->n_cols, names[j], cols[j], err);
  return st;
}

lv_status api_result_warn(lv_api_result *r, const char *msg, lv_error *err) {
  char **w = realloc(r->warnings, (r->n_warnings + 1) * sizeof *w);
  if (!w) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  r->warnings = w;
  w[r->n_warnings] = strdup(msg);
  if (!w[r->n_warnings]) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  r->n_warnings++;
  return LV_OK;
}

size_t lv_api_result_columns(const lv_api_result *r) { return r ? r->table->n_cols : 0; }
size_t lv_api_result_rows(const lv_api_result *r) { return r ? r->table->n_rows : 0; }
const char *lv_api_result_name(const lv_api_result *r, size_t j) {
  return r && j < r->table->n_cols ? r->table->names[j] : NULL;
}
const double *lv_api_result_column(const lv_api_result *r, size_t j) {
  return r && j < r->table->n_cols ? r->table->cols[j] : NULL;
}
const char *lv_api_result_json(const lv_api_result *r) { return r ? r->json : NULL; }
size_t lv_api_result_warnings(const lv_api_result *r) { return r ? r->n_warnings : 0; }
const char *lv_api_result_warning(const lv_api_result *r, size_t i) {
  return r && i < r->n_warnings ? r->warnings[i] : NULL;
}

void lv_api_result_free(lv_api_result *r) {
  if (!r) return;
  lv_table_free(r->table);
  free(r->json);
  for (size_t i = 0; i < r->n_warnings; i++) free(r->warnings[i]);
  free(r->warnings);
  free(r);
}

lv_status api_json_begin(api_json *a, lv_error *err) {
  a->text = NULL;
  a->len = 0;
  a->mem = open_memstream(&a->text, &a->len);
  if (!a->mem) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  lv_json_init(&a->j, a->mem, 2); /* the CLI's indentation: the same text */
  return LV_OK;
}

lv_status api_json_end(api_json *a, lv_api_result *r, lv_error *err) {
  lv_status st = lv_json_finish(&a->j, err);
  if (fclose(a->mem) != 0 && st == LV_OK) st = lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  if (st != LV_OK) {
    free(a->text);
    return st;
  }
  free(r->json);
  r->json = a->text;
  return LV_OK;
}

void api_json_abort(api_json *a) {
  fclose(a->mem);
  free(a->text);
}

lv_status lv_api_read(const char *path, const char *time_column, const char *time_unit,
                      lv_api_result **out, lv_error *err) {
  *out = NULL;
  lv_recording_options o = {0};
  o.time_column = api_or(time_column, "t");
  if (time_unit) {
    lv_status st = lv_recording_time_unit(time_unit, &o.time_scale, err);
    if (st != LV_OK) return st;
  }
  lv_recording rec;
  lv_status st = lv_recording_read(path, &o, &rec, err);
  lv_api_result *r = api_result_new(0, 0, err);
  if (!r) st = LV_ERR_NOMEM;
  for (size_t i = 0; r && i < rec.n_warnings && st == LV_OK; i++) st = api_result_warn(r, rec.warnings[i], err);
  lv_table *t = NULL;
  if (st == LV_OK) st = lv_recording_si(&rec, &t, err);
  lv_recording_free(&rec);
  if (st != LV_OK) {
    lv_api_result_free(r);
    return st == LV_ERR_IO ? LV_ERR_INPUT : st; /* an unreadable input is bad input */
  }
  lv_table_free(r->table);
  r->table = t;
  r->capacity = t->n_cols;
  *out = r;
  return LV_OK;
}

lv_status api_result_return(lv_api_result *r, lv_status st, lv_api_result **out) {
  if (st != LV_OK) {
    lv_api_result_free(r);
    return st;
  }
  *out = r;
  return LV_OK;
}

lv_status api_result_adopt(lv_table *t, lv_api_result **out, lv_error *err) {
  lv_api_result *r = api_result_new(0, 0, err);
  if (!r) {
    lv_table_free(t);
    return LV_ERR_NOMEM;
  }
  lv_table_free(r->table);
  r->table = t;
  r->capacity = t->n_cols;
  *out = r;
  return LV_OK;
}

/* ---- installations ---- */

lv_installation *lv_api_installation_default(void) {
  lv_installation *inst = malloc(sizeof *inst);
  if (inst) lv_installation_default(inst);
  return inst;
}

lv_installation *lv_api_installation_load(const char *path, lv_error *err) {
  lv_installation *inst = malloc(sizeof *inst);
  if (!inst) {
    lv_error_set(err, LV_ERR_NOMEM, "out of memory");
    return NULL;
  }
  lv_status st = lv_installation_load(path, inst, err);
  if (st == LV_OK) return inst;
  if (err && st == LV_ERR_IO) err->status = LV_ERR_INPUT; /* as the CLI: bad input */
  free(inst);
  return NULL;
}

lv_installation *lv_api_installation_parse(const char *text, const char *name, lv_error *err) {
  lv_installation *inst = malloc(sizeof *inst);
  if (!inst) {
    lv_error_set(err, LV_ERR_NOMEM, "out of memory");
    return NULL;
  }
  lv_status st = lv_installation_load_string(text, strlen(text), api_or(name, "<string>"), inst, err);
  if (st == LV_OK) return inst;
  free(inst);
  return NULL;
}

void lv_api_installation_free(lv_installation *inst) { free(inst); }
size_t lv_api_installation_warnings(const lv_installation *inst) { return inst ? inst->n_warnings : 0; }
const char *lv_api_installation_warning(const lv_installation *inst, size_t i) {
  return inst && i < inst->n_warnings ? inst->warnings[i] : NULL;
}

char *lv_api_installation_yaml(const lv_installation *inst, lv_error *err) {
  char *text = NULL;
  size_t len = 0;
  return lv_installation_write_yaml(inst, &text, &len, err) == LV_OK ? text : NULL;
}

void lv_api_free(void *p) { free(p); }
