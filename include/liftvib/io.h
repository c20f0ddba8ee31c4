/* Output files written safely: to a temporary name beside the target, renamed
 * into place only when complete, so that no half-written output is ever left.
 *
 *   lv_outfile out;
 *   if (lv_outfile_open(&out, "res.csv", err) != LV_OK) return ...;
 *   fprintf(out.fp, ...);
 *   return lv_outfile_commit(&out, err);   // or lv_outfile_abort(&out)
 */
#ifndef LIFTVIB_IO_H
#define LIFTVIB_IO_H

#include <stdio.h>

#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  FILE *fp;            /* NULL for "-" until commit: stdout is used directly */
  char path[4096];     /* final name ("-" means standard output) */
  char tmp_path[4096]; /* temporary name being written */
} lv_outfile;

/* Opens a temporary file beside path ("-" writes to standard output). */
lv_status lv_outfile_open(lv_outfile *out, const char *path, lv_error *err);
/* Flushes, closes and renames into place; reports write errors. */
lv_status lv_outfile_commit(lv_outfile *out, lv_error *err);
/* Closes and removes the temporary file. Safe on an unopened or committed file. */
void lv_outfile_abort(lv_outfile *out);

/* A temporary path beside `path` for writers that need a name rather than a
 * FILE* (PLplot, for instance); rename it with lv_file_commit_tmp. */
lv_status lv_tmp_path_for(const char *path, char *tmp, size_t tmp_size, lv_error *err);
lv_status lv_file_commit_tmp(const char *tmp, const char *path, lv_error *err);

#ifdef __cplusplus
}
#endif
#endif
