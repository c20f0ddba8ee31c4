/* CSV writer: header row and numeric rows, formatted with lv_csv_format_double into a large
 * buffer (one fwrite per 256 KiB), written atomically through lv_outfile. */
#include "liftvib/csv.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/io.h"
#include "liftvib/limits.h"

#define WRITE_BUF (256 * 1024)

static lv_status write_header(FILE *fp, const char *const names[], size_t n_cols) {
  for (size_t j = 0; j < n_cols; j++) {
    const char *nm = names[j] ? names[j] : "";
    if (j) fputc(',', fp);
    /* Quote names the reader would otherwise split or trim. */
    size_t len = strlen(nm);
    int quote = len == 0 || strpbrk(nm, ",;\t\"\r\n#") != NULL || nm[0] == ' ' ||
                nm[len - 1] == ' ';
    if (!quote) {
      fputs(nm, fp);
      continue;
    }
    fputc('"', fp);
    for (const char *p = nm; *p; p++) {
      if (*p == '"') fputc('"', fp);
      fputc(*p, fp);
    }
    fputc('"', fp);
  }
  fputc('\n', fp);
  return LV_OK;
}

lv_status lv_csv_write_fp(FILE *fp, const char *const names[], const double *const cols[],
                          size_t n_cols, size_t n_rows, int digits, lv_error *err) {
  if (n_cols == 0) return lv_error_set(err, LV_ERR_INPUT, "CSV output needs at least one column");
  if (digits < 1 || digits > 17)
    return lv_error_set(err, LV_ERR_INPUT, "CSV digits must be 1..17, got %d", digits);
  for (size_t j = 0; j < n_cols; j++)
    if (!names || !names[j] || (n_rows > 0 && !cols[j]))
      return lv_error_set(err, LV_ERR_INPUT, "CSV output column %zu has no name or no data", j);
  /* Every value is checked before anything is written: NaN or inf is a numerical failure. */
  for (size_t j = 0; j < n_cols; j++) {
    lv_status st = lv_check_finite(cols[j], n_rows, "CSV output", names[j], err);
    if (st != LV_OK) return st;
  }
  write_header(fp, names, n_cols);
  char *buf = malloc(WRITE_BUF);
  if (!buf) return lv_error_set(err, LV_ERR_NOMEM, "out of memory writing CSV");
  /* A row needs at most n_cols * 32 bytes; flush before the buffer could overflow. */
  size_t row_max = n_cols * 32 + 1;
  size_t used = 0;
  int bad = 0;
  lv_status st = LV_OK;
  for (size_t i = 0; i < n_rows && !bad; i++) {
    if ((i & 4095) == 0 && (st = lv_interrupt_check("CSV output", err)) != LV_OK) break;
    if (used + row_max > WRITE_BUF) {
      if (used && fwrite(buf, 1, used, fp) != used) bad = 1;
      used = 0;
      if (row_max > WRITE_BUF) { /* very wide rows: write field by field */
        for (size_t j = 0; j < n_cols && !bad; j++) {
          char num[32];
          int w = lv_csv_format_double(num, cols[j][i], digits);
          if (j) fputc(',', fp);
          if (fwrite(num, 1, (size_t)w, fp) != (size_t)w) bad = 1;
        }
        fputc('\n', fp);
        continue;
      }
    }
    for (size_t j = 0; j < n_cols; j++) {
      used += (size_t)lv_csv_format_double(buf + used, cols[j][i], digits);
      buf[used++] = j + 1 < n_cols ? ',' : '\n';
    }
  }
  if (st != LV_OK) {
    free(buf);
    return st;
  }
  if (!bad && used && fwrite(buf, 1, used, fp) != used) bad = 1;
  free(buf);
  if (bad || ferror(fp)) return lv_error_set(err, LV_ERR_IO, "cannot write CSV: %s", strerror(errno));
  return LV_OK;
}

lv_status lv_csv_write_digits(const char *path, const char *const names[],
                              const double *const cols[], size_t n_cols, size_t n_rows,
                              int digits, lv_error *err) {
  lv_outfile out;
  lv_status st = lv_outfile_open(&out, path, err);
  if (st != LV_OK) return st;
  FILE *fp = out.fp ? out.fp : stdout;
  st = lv_csv_write_fp(fp, names, cols, n_cols, n_rows, digits, err);
  if (st != LV_OK) {
    lv_outfile_abort(&out);
    if (st == LV_ERR_IO && !lv_interrupted())
      return lv_error_set(err, LV_ERR_IO, "cannot write %s", path);
    return st;
  }
  return lv_outfile_commit(&out, err);
}

lv_status lv_csv_write(const char *path, const char *const names[], const double *const cols[],
                       size_t n_cols, size_t n_rows, lv_error *err) {
  return lv_csv_write_digits(path, names, cols, n_cols, n_rows, LV_CSV_DEFAULT_DIGITS, err);
}
