/* The results of a study from its case lines (in case order): results.jsonl
 * (the lines as they are), results.csv (the lines flattened; the columns are
 * every key in order of first appearance, so a failed case, which has no
 * metrics, does not reorder them), worst.csv and the figures. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/io.h"
#include "study/study_internal.h"

static void csv_field(FILE *fp, const char *v) {
  if (!strpbrk(v, ",\"\n\r")) {
    fputs(v, fp);
    return;
  }
  fputc('"', fp);
  for (const char *c = v; *c; c++) {
    if (*c == '"') fputc('"', fp);
    fputc(*c, fp);
  }
  fputc('"', fp);
}

/* Index of key among the n columns; `hint` is tried first (rows mostly share
 * their layout). */
static long find(char *const *cols, size_t n, const char *key, size_t hint) {
  if (hint < n && strcmp(cols[hint], key) == 0) return (long)hint;
  for (size_t i = 0; i < n; i++)
    if (strcmp(cols[i], key) == 0) return (long)i;
  return -1;
}

static lv_status write_jsonl(const char *path, char *const *lines, size_t n, lv_error *err) {
  lv_outfile out;
  lv_status st = lv_outfile_open(&out, path, err);
  if (st != LV_OK) return st;
  for (size_t c = 0; c < n; c++) fputs(lines[c], out.fp);
  return lv_outfile_commit(&out, err);
}

/* The column names over all rows. */
static lv_status columns(const lv_study_flat *rows, size_t n, char ***cols, size_t *ncols,
                         lv_error *err) {
  size_t cap = 64, nc = 0;
  char **C = calloc(cap, sizeof *C);
  if (!C) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  for (size_t r = 0; r < n; r++)
    for (size_t k = 0; k < rows[r].n; k++) {
      if (find(C, nc, rows[r].keys[k], k) >= 0) continue;
      if (nc == cap) {
        char **q = realloc(C, 2 * cap * sizeof *q);
        if (!q) {
          free(C);
          return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
        }
        C = q;
        cap *= 2;
      }
      C[nc++] = rows[r].keys[k]; /* borrowed from the rows */
    }
  *cols = C;
  *ncols = nc;
  return LV_OK;
}

static lv_status write_csv(const char *path, const lv_study_flat *rows, size_t n,
                           char *const *cols, size_t nc, const size_t *order, size_t n_order,
                           lv_error *err) {
  lv_outfile out;
  lv_status st = lv_outfile_open(&out, path, err);
  if (st != LV_OK) return st;
  for (size_t i = 0; i < nc; i++) {
    if (i) fputc(',', out.fp);
    csv_field(out.fp, cols[i]);
  }
  fputc('\n', out.fp);
  for (size_t q = 0; q < (order ? n_order : n); q++) {
    const lv_study_flat *r = &rows[order ? order[q] : q];
    for (size_t i = 0; i < nc; i++) {
      if (i) fputc(',', out.fp);
      long k = find(r->keys, r->n, cols[i], i);
      if (k >= 0) csv_field(out.fp, r->vals[k]);
    }
    fputc('\n', out.fp);
  }
  return lv_outfile_commit(&out, err);
}

double st_row_value(const lv_study_flat *r, const char *key) {
  long k = find(r->keys, r->n, key, 0);
  if (k < 0 || !r->vals[k][0]) return NAN;
  char *end;
  double v = strtod(r->vals[k], &end);
  return *end ? (double)NAN : v;
}

typedef struct {
  size_t row;
  double v;
} ranked;

static int by_value(const void *a, const void *b) {
  const ranked *x = a, *y = b;
  if (x->v != y->v) return x->v < y->v ? -1 : 1;
  return x->row < y->row ? -1 : x->row > y->row; /* ties in case order */
}

static lv_status write_worst(const lv_study *s, const char *path, const lv_study_flat *rows,
                             size_t n, lv_error *err) {
  ranked *R = malloc((n + 1) * sizeof *R);
  size_t *order = malloc((n + 1) * sizeof *order);
  if (!R || !order) {
    free(R), free(order);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  size_t m = 0;
  for (size_t r = 0; r < n; r++) {
    double v = st_row_value(&rows[r], s->worst_metric);
    if (isfinite(v)) R[m++] = (ranked){r, s->worst_smallest ? v : -v};
  }
  qsort(R, m, sizeof *R, by_value);
  size_t k = m < s->worst_count ? m : s->worst_count;
  for (size_t i = 0; i < k; i++) order[i] = R[i].row;
  /* columns: the case, the varied values, the status and the metric */
  char *cols[LV_STUDY_MAX_VARS + 3];
  size_t nc = 0;
  cols[nc++] = "case";
  for (size_t v = 0; v < s->n_vars; v++) cols[nc++] = (char *)s->vars[v].key;
  cols[nc++] = "status";
  cols[nc++] = (char *)s->worst_metric;
  lv_status st = write_csv(path, rows, n, cols, nc, order, k, err);
  free(R), free(order);
  return st;
}

lv_status lv_study_write_results(const lv_study *s, const char *out_dir, char *const *lines,
                                 lv_error *err) {
  size_t n = s->n_cases;
  char path[4200];
  snprintf(path, sizeof path, "%s/results.jsonl", out_dir);
  lv_status st = write_jsonl(path, lines, n, err);
  if (st != LV_OK) return st;
  lv_study_flat *rows = calloc(n + 1, sizeof *rows);
  if (!rows) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  for (size_t c = 0; c < n && st == LV_OK; c++)
    st = lv_study_flatten(lines[c], strlen(lines[c]), &rows[c], err);
  char **cols = NULL;
  size_t nc = 0;
  if (st == LV_OK) st = columns(rows, n, &cols, &nc, err);
  if (st == LV_OK) {
    snprintf(path, sizeof path, "%s/results.csv", out_dir);
    st = write_csv(path, rows, n, cols, nc, NULL, 0, err);
  }
  if (st == LV_OK && s->worst_metric[0]) {
    snprintf(path, sizeof path, "%s/worst.csv", out_dir);
    st = write_worst(s, path, rows, n, err);
  }
  if (st == LV_OK && s->n_figures) st = st_figures(s, out_dir, rows, err);
  free(cols);
  for (size_t c = 0; c < n; c++) lv_study_flat_free(&rows[c]);
  free(rows);
  return st;
}
