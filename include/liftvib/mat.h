/* MATLAB MAT files through matio: liftvib results out as one struct of named column vectors,
 * and recordings in (every numeric vector variable or struct field becomes a column).
 *
 * Written layout (docs/file-formats.md, "MAT files"): one struct variable named after the
 * command (`simulate`, `psd`, ...) with
 *   - one field per column: an n x 1 double vector, named as the CSV column (characters that
 *     are not allowed in a MATLAB name become '_', a leading digit gets an 'x' in front,
 *     names are cut to 63 characters, repeats get _2, _3);
 *   - `units`: a struct of char row vectors with the same field names ("1" when unitless);
 *   - `summary` (when given): the command's JSON summary as a char row vector
 *     (MATLAB/Octave 7: jsondecode(s.summary)).
 * Version 5 (zlib-compressed) unless the columns hold more than LV_MAT_V73_THRESHOLD bytes;
 * then version 7.3 (HDF5), since a version 5 variable cannot exceed 2^31 bytes. */
#ifndef LIFTVIB_MAT_H
#define LIFTVIB_MAT_H

#include <stddef.h>

#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Column data above this many bytes (8 n_rows n_cols) is written as MAT 7.3: 1 GiB, half
 * the 2 GiB a version 5 variable can hold, leaving room for the compression's worst case. */
#define LV_MAT_V73_THRESHOLD ((size_t)1 << 30)

typedef enum { LV_MAT_AUTO = 0, LV_MAT_V5, LV_MAT_V73 } lv_mat_version;

typedef struct {
  const char *name;          /* struct variable name (a MATLAB identifier), e.g. "simulate" */
  const char *const *names;  /* n_cols column names */
  const double *const *cols; /* n_cols columns of n_rows values */
  const char *const *units;  /* n_cols unit strings (NULL entries: "1"), or NULL: no units */
  size_t n_cols, n_rows;
  const char *summary_json;  /* JSON text, or NULL: no summary field */
  lv_mat_version version;    /* LV_MAT_AUTO: by LV_MAT_V73_THRESHOLD */
} lv_mat_struct;

/* Writes the struct to `path` atomically (temporary file renamed into place). "-" (standard
 * output) is not supported: MAT files are binary. */
lv_status lv_mat_write(const char *path, const lv_mat_struct *s, lv_error *err);

/* The field name lv_mat_write uses for a column name (buf of at least 64 bytes). */
void lv_mat_field_name(const char *name, char *buf, size_t size);

/* One vector read from a MAT file. */
typedef struct {
  char name[128];   /* the variable's name, or the struct field's name */
  char source[192]; /* "variable acc" or "field simulate.a_car" */
  char unit[64];    /* from a `units` struct of strings beside the fields, "" when none */
  size_t n;         /* elements */
  double *data;     /* n values converted to double; NULL when skipped */
  char note[96];    /* why it was skipped ("" when read) */
} lv_mat_column;

/* Reads every variable of a MAT file (version 4, 5 or 7.3): real numeric vectors (any class,
 * converted to double) become columns, and so do the real numeric vector fields of 1 x 1
 * structs; anything else is listed with a note and no data. *cols is malloc'd. */
lv_status lv_mat_read(const char *path, lv_mat_column **cols, size_t *n, lv_error *err);
void lv_mat_columns_free(lv_mat_column *cols, size_t n);

#ifdef __cplusplus
}
#endif
#endif
