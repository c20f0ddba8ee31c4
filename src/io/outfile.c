/* Atomic output files: write to "<dir>/.<name>.tmp.<pid>.<n>", rename when done. */
#include "liftvib/io.h"

#include <errno.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

static atomic_uint tmp_counter;

lv_status lv_tmp_path_for(const char *path, char *tmp, size_t tmp_size, lv_error *err) {
  const char *slash = strrchr(path, '/');
  int dir_len = slash ? (int)(slash - path + 1) : 0;
  const char *base = slash ? slash + 1 : path;
  unsigned n = atomic_fetch_add(&tmp_counter, 1u);
  int w = snprintf(tmp, tmp_size, "%.*s.%s.tmp.%ld.%u", dir_len, path, base, (long)getpid(), n);
  if (w < 0 || (size_t)w >= tmp_size)
    return lv_error_set(err, LV_ERR_IO, "output path too long: %s", path);
  return LV_OK;
}

lv_status lv_file_commit_tmp(const char *tmp, const char *path, lv_error *err) {
  if (rename(tmp, path) != 0) {
    int e = errno;
    remove(tmp);
    return lv_error_set(err, LV_ERR_IO, "cannot write %s: %s", path, strerror(e));
  }
  return LV_OK;
}

lv_status lv_outfile_open(lv_outfile *out, const char *path, lv_error *err) {
  memset(out, 0, sizeof *out);
  snprintf(out->path, sizeof out->path, "%s", path);
  if (strcmp(path, "-") == 0) {
    out->fp = stdout;
    return LV_OK;
  }
  lv_status st = lv_tmp_path_for(path, out->tmp_path, sizeof out->tmp_path, err);
  if (st != LV_OK) return st;
  out->fp = fopen(out->tmp_path, "w");
  if (!out->fp) {
    int e = errno;
    out->tmp_path[0] = '\0';
    return lv_error_set(err, LV_ERR_IO, "cannot write %s: %s", path, strerror(e));
  }
  return LV_OK;
}

lv_status lv_outfile_commit(lv_outfile *out, lv_error *err) {
  if (!out->fp) return lv_error_set(err, LV_ERR_IO, "output %s is not open", out->path);
  if (out->fp == stdout) {
    out->fp = NULL;
    return fflush(stdout) == 0 ? LV_OK
                               : lv_error_set(err, LV_ERR_IO, "cannot write to standard output");
  }
  int bad = ferror(out->fp);
  if (fclose(out->fp) != 0) bad = 1;
  out->fp = NULL;
  if (bad) {
    remove(out->tmp_path);
    out->tmp_path[0] = '\0';
    return lv_error_set(err, LV_ERR_IO, "cannot write %s (disk full?)", out->path);
  }
  lv_status st = lv_file_commit_tmp(out->tmp_path, out->path, err);
  out->tmp_path[0] = '\0';
  return st;
}

void lv_outfile_abort(lv_outfile *out) {
  if (out->fp && out->fp != stdout) fclose(out->fp);
  out->fp = NULL;
  if (out->tmp_path[0]) remove(out->tmp_path);
  out->tmp_path[0] = '\0';
}
