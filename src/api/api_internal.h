/* Pieces the api module's files share (not public). */
#ifndef LIFTVIB_API_INTERNAL_H
#define LIFTVIB_API_INTERNAL_H

#include <stdio.h>

#include "liftvib/api.h"
#include "liftvib/csv.h"

struct lv_api_result {
  lv_table *table;      /* columns; never NULL in a result */
  size_t capacity;      /* columns table->names and ->cols have room for */
  char *json;           /* summary text, NULL when none */
  size_t n_warnings;
  char **warnings;
};

/* An empty result (no columns) or NULL with err set. */
lv_api_result *api_result_new(size_t n_cols, size_t n_rows, lv_error *err);
/* Sets column j from names/cols of n_rows values, copied. */
lv_status api_result_columns(lv_api_result *r, const char *const names[],
                             const double *const cols[], size_t n_cols, lv_error *err);
/* A result holding the table t (taken over, freed on failure). */
lv_status api_result_adopt(lv_table *t, lv_api_result **out, lv_error *err);
/* The end of every command: *out = r on success, else r freed and st returned. */
lv_status api_result_return(lv_api_result *r, lv_status st, lv_api_result **out);
lv_status api_result_warn(lv_api_result *r, const char *msg, lv_error *err);

/* JSON written into memory with the CLI's indentation: api_json_begin opens the writer on a
 * memory stream, api_json_end finishes it and stores the text in r->json. */
typedef struct {
  FILE *mem;
  char *text;
  size_t len;
  lv_json j;
} api_json;
lv_status api_json_begin(api_json *a, lv_error *err);
lv_status api_json_end(api_json *a, lv_api_result *r, lv_error *err);
void api_json_abort(api_json *a); /* drops the text (after a failure that err reports) */

/* The column and the sampling rate of a table as the analysis commands take them: the
 * column, and fs from a uniformly sampled time column (or the given fs > 0); t0 the first
 * time stamp (0 with fs); fmax (0: none) must not be above fs/2. */
lv_status api_series(const lv_api_result *in, const char *file, const char *column,
                     const char *time_column, double fs_given, double fmax, const double **x,
                     size_t *n, double *fs, double *t0, lv_error *err);

/* A required string option: NULL gives dflt. */
static inline const char *api_or(const char *s, const char *dflt) { return s ? s : dflt; }

#endif
