/* Internal to src/study: the pieces of the study module that talk to each other. */
#ifndef LIFTVIB_STUDY_INTERNAL_H
#define LIFTVIB_STUDY_INTERNAL_H

#include <stddef.h>
#include <stdio.h>

#include "liftvib/study.h"

/* A growing text buffer (open_memstream would do, but this one is also the
 * libyaml emitter's sink). */
typedef struct {
  char *p;
  size_t n, cap;
} st_buf;
int st_buf_add(st_buf *b, const char *s, size_t n);

/* Reads a whole file (at most max bytes) into a NUL-terminated buffer. */
lv_status st_read_file(const char *path, size_t max, char **text, size_t *len, lv_error *err);

/* Expands the design into s->n_cases and s->values (design.c); more than max_cases cases
 * is bad input. */
lv_status st_design_expand(lv_study *s, size_t max_cases, lv_error *err);

/* lv_study_load_string with a smaller bound on the cases than LV_STUDY_MAX_CASES: every case
 * is validated on loading (about 0.15 ms each), so the fuzz harness keeps each input's
 * work bounded with it (spec.c). */
lv_status st_load_string(const char *yaml, size_t len, const char *name, size_t max_cases,
                         lv_study *s, lv_error *err);

/* Loads every case's installation; the first bad one is the error (case.c). */
lv_status st_validate_cases(const lv_study *s, lv_error *err);

/* Path of case c's file under dir ("DIR/case-000017.json"). */
void st_case_path(char *buf, size_t cap, const char *dir, size_t c);
/* Reads case c's line from dir; LV_ERR_IO when absent. The line must hold
 * this study's values for the case, else LV_ERR_INPUT. */
lv_status st_case_read(const lv_study *s, const char *dir, size_t c, char **line, lv_error *err);
/* Writes case c's line atomically. */
lv_status st_case_write(const char *dir, size_t c, const char *line, lv_error *err);

/* Numeric value of column key in a flattened row; NaN when absent, empty or text. */
double st_row_value(const lv_study_flat *r, const char *key);

/* Figures and the table of worst cases from the flattened rows (results.c). */
lv_status st_figures(const lv_study *s, const char *out_dir, const lv_study_flat *rows,
                     lv_error *err);

/* The expected start of case c's line, up to and including "\"status\":"
 * (case.c), to recognise a case file of this study. */
lv_status st_case_prefix(const lv_study *s, size_t c, char **prefix, size_t *len, lv_error *err);

/* ---- the runner's work pool (run.c), shared with mpi.c ------------------ */

#include <pthread.h>

typedef struct st_pool st_pool;
struct st_pool {
  const lv_study *s;
  const lv_study_run_options *opt;
  char cases_dir[4096];
  pthread_mutex_t lock;   /* everything below */
  size_t *todo, n_todo, next;
  lv_study_progress prog;
  double t0;
  lv_status status;       /* first fatal error (out of memory, a file not written) */
  lv_error err;
  /* MPI on ranks > 0: cases come from rank 0, results go back to it */
  bool remote;
  pthread_mutex_t mpi_lock; /* one MPI call sequence at a time (MPI_THREAD_SERIALIZED) */
};

/* Records a finished case: written to its file, counted, progress reported. */
void st_pool_finish(st_pool *p, size_t c, const char *line, bool ok, bool remote);
/* The next case to run from this process's list; false when none is left. */
bool st_pool_take(st_pool *p, size_t *c);
void st_pool_fail(st_pool *p, lv_status st, const lv_error *e);

/* MPI (mpi.c; stubs without MPI). st_mpi_size: ranks, 1 without MPI or when
 * MPI was not initialised. */
int st_mpi_rank(void);
int st_mpi_size(void);
/* Rank 0's main thread: serves cases from the pool to the other ranks' threads
 * and records their results until every one of them has been told to stop. */
lv_status st_mpi_serve(st_pool *p, lv_error *err);
/* A thread of rank > 0: sends the result of case prev (prev < 0: none) and gets
 * the next case; false when there is none. */
bool st_mpi_exchange(st_pool *p, long prev, const char *line, bool ok, size_t *next);
/* Ranks > 0, before their threads start: how many threads will ask rank 0. */
void st_mpi_announce(size_t threads);

#endif
