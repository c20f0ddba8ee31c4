/* Atomic output files: write to "<dir>/.<name>.tmp.<pid>.<n>", rename when done; an optional
 * transaction defers every rename to one commit (see include/liftvib/io.h). */
#include "liftvib/io.h"

#include <errno.h>
#include <pthread.h>
#include <stdbool.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static atomic_uint tmp_counter;
/* Temporaries on disk and directories created in the transaction: what an interrupt must
 * clean up. Read by the signal handler (lock-free atomic: async-signal-safe). */
static atomic_int open_tmps;

typedef struct {
  char *tmp, *path; /* path NULL while the temporary is still being written */
} entry;

/* The registry: every temporary not yet renamed or removed, and the transaction state. */
static struct {
  pthread_mutex_t lock;
  entry *e;
  size_t n, cap;
  int active;
  char **dirs;
  size_t ndirs;
} reg = {PTHREAD_MUTEX_INITIALIZER, NULL, 0, 0, 0, NULL, 0};

static void reg_add(const char *tmp) {
  atomic_fetch_add(&open_tmps, 1);
  pthread_mutex_lock(&reg.lock);
  if (reg.n == reg.cap) {
    size_t cap = reg.cap ? 2 * reg.cap : 16;
    entry *e = realloc(reg.e, cap * sizeof *e);
    if (e) {
      reg.e = e;
      reg.cap = cap;
    }
  }
  if (reg.n < reg.cap) {
    reg.e[reg.n].tmp = strdup(tmp);
    reg.e[reg.n].path = NULL;
    if (reg.e[reg.n].tmp) reg.n++;
  }
  pthread_mutex_unlock(&reg.lock);
}

static void entry_free(entry *e) {
  free(e->tmp);
  free(e->path);
}

/* Forgets tmp (renamed or removed); returns whether it was registered. */
static void reg_drop(const char *tmp) {
  atomic_fetch_sub(&open_tmps, 1);
  pthread_mutex_lock(&reg.lock);
  for (size_t i = 0; i < reg.n; i++)
    if (strcmp(reg.e[i].tmp, tmp) == 0) {
      entry_free(&reg.e[i]);
      reg.e[i] = reg.e[--reg.n];
      break;
    }
  pthread_mutex_unlock(&reg.lock);
}

/* In a transaction: records the final name and returns 1 (the rename is deferred). */
static int reg_defer(const char *tmp, const char *path) {
  int deferred = 0;
  pthread_mutex_lock(&reg.lock);
  if (reg.active)
    for (size_t i = 0; i < reg.n; i++)
      if (strcmp(reg.e[i].tmp, tmp) == 0 && !reg.e[i].path) {
        reg.e[i].path = strdup(path);
        deferred = reg.e[i].path != NULL;
        break;
      }
  pthread_mutex_unlock(&reg.lock);
  return deferred;
}

lv_status lv_make_parent_dirs(const char *path, lv_error *err) {
  const char *slash = strrchr(path, '/');
  if (!slash || slash == path) return LV_OK;
  char dir[4096];
  int n = snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
  if (n <= 0 || (size_t)n >= sizeof dir)
    return lv_error_set(err, LV_ERR_IO, "output path too long: %s", path);
  struct stat sb;
  if (stat(dir, &sb) == 0) {
    if (S_ISDIR(sb.st_mode)) return LV_OK;
    return lv_error_set(err, LV_ERR_IO, "cannot write %s: %s is not a directory", path, dir);
  }
  /* Create each missing level in turn, from the top (mkdir -p). */
  for (char *p = dir + 1;; p++) {
    if (*p != '/' && *p != '\0') continue;
    char c = *p;
    *p = '\0';
    if (lv_outtx_mkdir(dir) != 0 && errno != EEXIST) {
      int e = errno;
      return lv_error_set(err, LV_ERR_IO, "cannot write %s: cannot create the folder %s: %s",
                          path, dir, strerror(e));
    }
    *p = c;
    if (!c) break;
  }
  if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
    return lv_error_set(err, LV_ERR_IO, "cannot write %s: %s is not a directory", path, dir);
  return LV_OK;
}

lv_status lv_tmp_path_for(const char *path, char *tmp, size_t tmp_size, lv_error *err) {
  lv_status st = lv_interrupt_check(path, err);
  if (st != LV_OK) return st;
  /* Every output option (--csv, --json, --plot, --mat, --uff ...) writes through here: a
   * missing output folder is created rather than refused. */
  st = lv_make_parent_dirs(path, err);
  if (st != LV_OK) return st;
  const char *slash = strrchr(path, '/');
  int dir_len = slash ? (int)(slash - path + 1) : 0;
  const char *base = slash ? slash + 1 : path;
  unsigned n = atomic_fetch_add(&tmp_counter, 1u);
  int w = snprintf(tmp, tmp_size, "%.*s.%s.tmp.%ld.%u", dir_len, path, base, (long)getpid(), n);
  if (w < 0 || (size_t)w >= tmp_size)
    return lv_error_set(err, LV_ERR_IO, "output path too long: %s", path);
  /* Registered before the file exists, so that an interrupt never misses it. */
  reg_add(tmp);
  return LV_OK;
}

void lv_file_abort_tmp(const char *tmp) {
  remove(tmp);
  reg_drop(tmp);
}

/* Renames tmp to path, or defers it to the transaction's commit when one is
 * open and may_defer. */
static lv_status commit_tmp(const char *tmp, const char *path, bool may_defer, lv_error *err) {
  lv_status st = lv_interrupt_check(path, err);
  if (st != LV_OK) {
    lv_file_abort_tmp(tmp);
    return st;
  }
  if (may_defer && reg_defer(tmp, path)) return LV_OK;
  if (rename(tmp, path) != 0) {
    int e = errno;
    lv_file_abort_tmp(tmp);
    return lv_error_set(err, LV_ERR_IO, "cannot write %s: %s", path, strerror(e));
  }
  reg_drop(tmp);
  return LV_OK;
}

lv_status lv_file_commit_tmp(const char *tmp, const char *path, lv_error *err) {
  return commit_tmp(tmp, path, true, err);
}

void lv_outtx_begin(void) {
  pthread_mutex_lock(&reg.lock);
  reg.active = 1;
  pthread_mutex_unlock(&reg.lock);
}

static void tx_end(void) {
  for (size_t i = 0; i < reg.n; i++) entry_free(&reg.e[i]);
  for (size_t i = 0; i < reg.ndirs; i++) free(reg.dirs[i]);
  free(reg.e);
  free(reg.dirs);
  reg.e = NULL;
  reg.dirs = NULL;
  reg.n = reg.cap = reg.ndirs = 0;
  reg.active = 0;
}

void lv_outtx_rollback(void) {
  pthread_mutex_lock(&reg.lock);
  for (size_t i = 0; i < reg.n; i++) {
    remove(reg.e[i].tmp);
    atomic_fetch_sub(&open_tmps, 1);
  }
  for (size_t i = reg.ndirs; i-- > 0;) rmdir(reg.dirs[i]); /* only when empty */
  atomic_fetch_sub(&open_tmps, (int)reg.ndirs);
  tx_end();
  pthread_mutex_unlock(&reg.lock);
}

lv_status lv_outtx_commit(lv_error *err) {
  lv_status st = LV_OK;
  pthread_mutex_lock(&reg.lock);
  /* A target that is a directory would fail half-way through the renames: refuse first. */
  for (size_t i = 0; i < reg.n && st == LV_OK; i++) {
    struct stat sb;
    if (!reg.e[i].path)
      st = lv_error_set(err, LV_ERR_IO, "internal: output %s was never completed", reg.e[i].tmp);
    else if (stat(reg.e[i].path, &sb) == 0 && S_ISDIR(sb.st_mode))
      st = lv_error_set(err, LV_ERR_IO, "cannot write %s: it is a directory", reg.e[i].path);
  }
  for (size_t i = 0; i < reg.n && st == LV_OK; i++) {
    if (rename(reg.e[i].tmp, reg.e[i].path) != 0)
      st = lv_error_set(err, LV_ERR_IO, "cannot write %s: %s", reg.e[i].path, strerror(errno));
    else
      reg.e[i].tmp[0] = '\0';
  }
  for (size_t i = 0; i < reg.n; i++) {
    if (reg.e[i].tmp[0]) remove(reg.e[i].tmp);
    atomic_fetch_sub(&open_tmps, 1);
  }
  if (st != LV_OK)
    for (size_t i = reg.ndirs; i-- > 0;) rmdir(reg.dirs[i]);
  atomic_fetch_sub(&open_tmps, (int)reg.ndirs);
  tx_end();
  pthread_mutex_unlock(&reg.lock);
  return st;
}

void lv_outtx_note_dir(const char *path) {
  pthread_mutex_lock(&reg.lock);
  if (reg.active) {
    char **d = realloc(reg.dirs, (reg.ndirs + 1) * sizeof *d);
    if (d) {
      reg.dirs = d;
      /* counted as pending: an interrupt must roll back, not kill, to remove it */
      if ((d[reg.ndirs] = strdup(path)) != NULL) {
        reg.ndirs++;
        atomic_fetch_add(&open_tmps, 1);
      }
    }
  }
  pthread_mutex_unlock(&reg.lock);
}

int lv_outtx_pending(void) { return atomic_load(&open_tmps); }

int lv_outtx_mkdir(const char *path) {
  /* counted before the directory exists: an interrupt in between finds something pending */
  atomic_fetch_add(&open_tmps, 1);
  int r = mkdir(path, 0777);
  int e = errno;
  int noted = 0;
  if (r == 0) {
    pthread_mutex_lock(&reg.lock);
    char **d = reg.active ? realloc(reg.dirs, (reg.ndirs + 1) * sizeof *d) : NULL;
    if (d) {
      reg.dirs = d;
      if ((d[reg.ndirs] = strdup(path)) != NULL) {
        reg.ndirs++;
        noted = 1;
      }
    }
    pthread_mutex_unlock(&reg.lock);
  }
  if (!noted) atomic_fetch_sub(&open_tmps, 1);
  errno = e;
  return r;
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
    lv_file_abort_tmp(out->tmp_path);
    out->tmp_path[0] = '\0';
    return lv_error_set(err, LV_ERR_IO, "cannot write %s: %s", path, strerror(e));
  }
  return LV_OK;
}

static lv_status outfile_close(lv_outfile *out, bool may_defer, lv_error *err) {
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
    lv_file_abort_tmp(out->tmp_path);
    out->tmp_path[0] = '\0';
    return lv_error_set(err, LV_ERR_IO, "cannot write %s (disk full?)", out->path);
  }
  lv_status st = commit_tmp(out->tmp_path, out->path, may_defer, err);
  out->tmp_path[0] = '\0';
  return st;
}

lv_status lv_outfile_commit(lv_outfile *out, lv_error *err) { return outfile_close(out, true, err); }

lv_status lv_outfile_commit_now(lv_outfile *out, lv_error *err) {
  return outfile_close(out, false, err);
}

void lv_outfile_abort(lv_outfile *out) {
  if (out->fp && out->fp != stdout) fclose(out->fp);
  out->fp = NULL;
  if (out->tmp_path[0]) lv_file_abort_tmp(out->tmp_path);
  out->tmp_path[0] = '\0';
}
