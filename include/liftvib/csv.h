/* CSV time series: a fast reader into column-major tables and a fast, atomic writer.
 *
 * Reading (see docs/file-formats.md for the full conventions):
 *
 *   lv_table *t = NULL;
 *   if (lv_csv_read("rec.csv", NULL, &t, err) != LV_OK) return err->status;
 *   const double *a = lv_table_column(t, "a_car");   // NULL when there is no such column
 *   for (size_t i = 0; i < t->n_rows; i++) ... a[i] ...
 *   lv_table_free(t);
 *
 * - The first line that is neither blank nor a comment ('#' as first non-blank character) is the
 *   header of column names; names are trimmed of blanks and of surrounding double quotes, must be
 *   non-empty and distinct.
 * - The separator is detected from the header: ',' unless the header holds no comma, then ';',
 *   then tab (a one-column file has none). Every data row must have exactly as many fields.
 * - Numbers are parsed independently of the C locale ('.' is the decimal point, or ',' as
 *   spreadsheets in many languages export with ';' separators: see `decimal`); blanks around
 *   fields and double quotes around a number are ignored. Lines may end in "\n" or "\r\n".
 * - Empty fields and non-finite values ("nan", "inf", "-inf") are errors unless
 *   lv_csv_read_options.allow_nonfinite is set; then they are read as NaN (empty, "nan") or +-Inf.
 * - Errors: a missing or unreadable file is LV_ERR_IO; anything wrong in the content is
 *   LV_ERR_INPUT with the message "FILE:LINE: column 'NAME': not a number 'abc'" (LINE is the
 *   1-based physical line; err->key holds the column name).
 *
 * Writing: lv_csv_write writes a header and one row per sample with `digits` significant digits
 * in the shortest "%.<digits>g" form (identical to printf's output, only faster), atomically. */
#ifndef LIFTVIB_CSV_H
#define LIFTVIB_CSV_H

#include <stddef.h>
#include <stdio.h>

#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A table of named double columns, column-major: cols[j][i] is row i of column j. */
typedef struct {
  size_t n_rows;
  size_t n_cols;
  char **names;   /* n_cols NUL-terminated names */
  double **cols;  /* n_cols arrays of n_rows values */
} lv_table;

/* Reader options; NULL or a zero-initialised struct gives the defaults. */
typedef struct {
  int allow_nonfinite; /* nonzero: empty fields / nan -> NaN, inf -> Inf instead of an error */
  char separator;      /* 0: detect from the header (default); else ',', ';' or '\t' */
  char decimal;        /* 0: detect (default): ',' when the separator is not ',' and the first
                          data row holds a ','; else '.' or ',' */
} lv_csv_read_options;

/* Reads a CSV file into *out (set to NULL on failure). */
lv_status lv_csv_read(const char *path, const lv_csv_read_options *opt, lv_table **out,
                      lv_error *err);

/* Parses CSV text held in memory (len bytes, need not be NUL-terminated); `name` is used in
 * error messages in place of the file name (e.g. "<stdin>"). */
lv_status lv_csv_parse(const char *text, size_t len, const char *name,
                       const lv_csv_read_options *opt, lv_table **out, lv_error *err);

/* The column called `name` (exact match), or NULL. */
const double *lv_table_column(const lv_table *t, const char *name);
/* Index of the column called `name`, or -1. */
int lv_table_column_index(const lv_table *t, const char *name);
/* As lv_table_column, but an absent column is an LV_ERR_INPUT error naming the file and the
 * columns that exist ("rec.csv: no column 'a_car' (columns: t, v_car)"); `file` may be NULL. */
lv_status lv_table_require(const lv_table *t, const char *name, const char *file,
                           const double **col, lv_error *err);
/* The name of an input in messages: "<stdin>" for "-", "input" for NULL, else the path. */
const char *lv_csv_display_name(const char *path);
/* Frees a table and its columns; NULL is allowed. */
void lv_table_free(lv_table *t);

/* Default significant digits of lv_csv_write: enough for measured and simulated signals
 * (relative rounding error <= 5e-10). Use 17 for an exact binary round trip. */
#define LV_CSV_DEFAULT_DIGITS 10

/* Writes a header of `names` and n_rows rows of the n_cols columns cols[j][i] to `path`
 * atomically ("-" is standard output), with LV_CSV_DEFAULT_DIGITS significant digits.
 * A NaN or infinite value is a numerical failure (LV_ERR_NUMERIC naming the column and row),
 * checked before anything is written; a received SIGINT/SIGTERM (lv_interrupted) stops the
 * write (LV_ERR_IO "interrupted") and removes the temporary. */
lv_status lv_csv_write(const char *path, const char *const names[], const double *const cols[],
                       size_t n_cols, size_t n_rows, lv_error *err);
/* As lv_csv_write with a chosen number of significant digits (1..17). */
lv_status lv_csv_write_digits(const char *path, const char *const names[],
                              const double *const cols[], size_t n_cols, size_t n_rows,
                              int digits, lv_error *err);
/* As lv_csv_write_digits onto an open stream (not closed; write errors are reported). */
lv_status lv_csv_write_fp(FILE *fp, const char *const names[], const double *const cols[],
                          size_t n_cols, size_t n_rows, int digits, lv_error *err);

/* Formats x exactly as snprintf(buf, .., "%.<digits>g", x) would (digits 1..17) into buf, which
 * must hold at least 32 bytes; returns the length. Several times faster than snprintf. */
int lv_csv_format_double(char *buf, double x, int digits);

#ifdef __cplusplus
}
#endif
#endif
