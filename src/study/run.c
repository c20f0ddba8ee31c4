/* The study runner: cases shared among threads (and MPI ranks), each finished
 * case written to OUT/cases/case-NNNNNN.json (beside, then renamed), so that a
 * killed study loses only the cases running at that moment and --resume
 * skips the rest. Rows are assembled in case order from those files at the
 * end, so their content cannot depend on which thread ran what.
 *
 * Thread safety of what the cases call (docs/study.md, "Threads"): no global
 * mutable state in liftvib; SUNDIALS contexts are per run; OpenBLAS runs on
 * the calling thread (the command line sets one OpenBLAS thread); no FFTW
 * plan is made by modes, resonance or simulate; PLplot is used only for the
 * figures, after the cases, on the calling thread. GSL's error handler is
 * process-wide: it is switched off before the threads start, so the
 * save-and-restore pairs inside the solvers all write the same value. */
#include <dirent.h>
#include <errno.h>
#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "liftvib/io.h"
#include "study/study_internal.h"

/* CPU seconds of the calling thread. */
static double thread_cpu(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static lv_status make_dir(const char *path, lv_error *err) {
  char buf[4096];
  snprintf(buf, sizeof buf, "%s", path);
  for (char *p = buf + 1; *p; p++) /* mkdir -p */
    if (*p == '/') {
      *p = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST)
        return lv_error_set(err, LV_ERR_IO, "%s: cannot create: %s", buf, strerror(errno));
      *p = '/';
    }
  if (mkdir(buf, 0777) != 0 && errno != EEXIST)
    return lv_error_set(err, LV_ERR_IO, "%s: cannot create: %s", buf, strerror(errno));
  return LV_OK;
}

void st_case_path(char *buf, size_t cap, const char *dir, size_t c) {
  snprintf(buf, cap, "%s/case-%06zu.json", dir, c);
}

lv_status st_case_write(const char *dir, size_t c, const char *line, lv_error *err) {
  char path[4200];
  st_case_path(path, sizeof path, dir, c);
  lv_outfile out;
  lv_status st = lv_outfile_open(&out, path, err);
  if (st != LV_OK) return st;
  fputs(line, out.fp);
  /* the journal of finished cases: on disk at once (--resume, --merge), not held back
   * by the command's output transaction */
  return lv_outfile_commit_now(&out, err);
}

lv_status st_case_read(const lv_study *s, const char *dir, size_t c, char **line, lv_error *err) {
  char path[4200];
  st_case_path(path, sizeof path, dir, c);
  if (access(path, F_OK) != 0) return lv_error_set(err, LV_ERR_IO, "%s: no such file", path);
  size_t len = 0;
  lv_status st = st_read_file(path, 1u << 26, line, &len, err);
  if (st != LV_OK) return st;
  char *prefix = NULL;
  size_t plen = 0;
  st = st_case_prefix(s, c, &prefix, &plen, err);
  if (st == LV_OK && (len < plen + 2 || memcmp(*line, prefix, plen) != 0 ||
                      (*line)[len - 1] != '\n' || memchr(*line, '\n', len - 1)))
    st = lv_error_at(err, LV_ERR_INPUT, path, 1, "",
                     "not case %zu of %s (its values differ): results of another study? "
                     "Use another output directory, or run without --resume",
                     c, s->file);
  free(prefix);
  if (st != LV_OK) {
    free(*line);
    *line = NULL;
  }
  return st;
}

lv_study_run_options lv_study_run_options_default(void) {
  lv_study_run_options o;
  memset(&o, 0, sizeof o);
  o.out_dir = "study-results";
  return o;
}

void st_pool_fail(st_pool *p, lv_status st, const lv_error *e) {
  pthread_mutex_lock(&p->lock);
  if (p->status == LV_OK) {
    p->status = st;
    p->err = *e;
    p->next = p->n_todo; /* stop handing out cases */
  }
  pthread_mutex_unlock(&p->lock);
}

bool st_pool_take(st_pool *p, size_t *c) {
  pthread_mutex_lock(&p->lock);
  bool any = p->next < p->n_todo;
  if (any) *c = p->todo[p->next++];
  pthread_mutex_unlock(&p->lock);
  return any;
}

void st_pool_finish(st_pool *p, size_t c, const char *line, bool ok, bool remote) {
  lv_error e = {0};
  lv_status st = st_case_write(p->cases_dir, c, line, &e);
  if (st != LV_OK) {
    st_pool_fail(p, st, &e);
    return;
  }
  pthread_mutex_lock(&p->lock);
  p->prog.done++;
  if (!ok) p->prog.failed++;
  if (remote) p->prog.remote++;
  p->prog.elapsed = now() - p->t0;
  if (p->opt->progress) p->opt->progress(p->opt->progress_ctx, &p->prog, false);
  pthread_mutex_unlock(&p->lock);
}

static void *worker(void *arg) {
  st_pool *p = arg;
  long prev = -1;
  char *line = NULL;
  bool ok = false;
  for (;;) {
    size_t c;
    bool more;
    if (p->remote) {
      more = st_mpi_exchange(p, prev, line, ok, &c);
    } else {
      if (prev >= 0) st_pool_finish(p, (size_t)prev, line, ok, false);
      more = st_pool_take(p, &c);
    }
    free(line);
    line = NULL;
    if (!more) break;
    lv_error e = {0};
    double w0 = now(), c0 = thread_cpu();
    lv_status st = lv_study_case_run(p->s, c, &line, &ok, &e);
    double dw = now() - w0, dc = thread_cpu() - c0;
    pthread_mutex_lock(&p->lock);
    p->prog.case_wall += dw;
    p->prog.case_cpu += dc;
    pthread_mutex_unlock(&p->lock);
    if (st != LV_OK) {
      st_pool_fail(p, st, &e);
      prev = -1;
      if (p->remote) continue; /* tell rank 0 nothing, ask again: it stops us */
      break;
    }
    prev = (long)c;
  }
  return NULL;
}

static size_t default_jobs(const lv_study_run_options *o) {
  if (o->jobs > 0) return o->jobs;
  if (st_mpi_size() > 1) return 1;
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? (size_t)n : 1;
}

/* Temporary files a killed run left of this shard's cases (".case-NNNNNN.json.tmp.PID.N",
 * src/io/outfile.c): removed, the case runs again. Other shards' are theirs. */
static void remove_leftovers(const char *dir, size_t i, size_t k) {
  DIR *d = opendir(dir);
  if (!d) return;
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    unsigned long c;
    int used = 0;
    if (sscanf(e->d_name, ".case-%6lu.json.tmp.%n", &c, &used) == 1 && used > 0 && c % k == i) {
      char path[4400];
      snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
      remove(path);
    }
  }
  closedir(d);
}

/* The cases of this run: the shard's, without those on disk when resuming. */
static lv_status plan(st_pool *p, lv_error *err) {
  const lv_study *s = p->s;
  const lv_study_run_options *o = p->opt;
  size_t k = o->shard_count > 1 ? o->shard_count : 1, i = o->shard_count > 1 ? o->shard_index : 0;
  remove_leftovers(p->cases_dir, i, k);
  p->todo = malloc((s->n_cases / k + 1) * sizeof *p->todo);
  if (!p->todo) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  for (size_t c = i; c < s->n_cases; c += k) {
    char path[4200];
    st_case_path(path, sizeof path, p->cases_dir, c);
    if (o->resume) {
      char *line = NULL;
      lv_error e;
      lv_status st = st_case_read(s, p->cases_dir, c, &line, &e);
      free(line);
      if (st == LV_OK) {
        p->prog.skipped++;
        continue;
      }
      if (st != LV_ERR_IO) return lv_error_set(err, st, "%s", e.message);
    } else if (unlink(path) != 0 && errno != ENOENT) {
      return lv_error_set(err, LV_ERR_IO, "%s: cannot remove: %s", path, strerror(errno));
    }
    p->todo[p->n_todo++] = c;
  }
  p->prog.total = p->n_todo;
  return LV_OK;
}

static lv_status collect(const lv_study *s, const char *const *dirs, size_t n, char ***lines,
                         lv_error *err) {
  char **L = calloc(s->n_cases + 1, sizeof *L);
  if (!L) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  size_t missing = 0, first = 0;
  for (size_t c = 0; c < s->n_cases; c++) {
    lv_status st = LV_ERR_IO;
    for (size_t d = 0; d < n && st == LV_ERR_IO; d++) {
      st = st_case_read(s, dirs[d], c, &L[c], err);
      if (st != LV_OK && st != LV_ERR_IO) {
        for (size_t q = 0; q < c; q++) free(L[q]);
        free(L);
        return st;
      }
    }
    if (st != LV_OK && missing++ == 0) first = c;
  }
  if (missing) {
    for (size_t c = 0; c < s->n_cases; c++) free(L[c]);
    free(L);
    return lv_error_set(err, LV_ERR_INPUT,
                        "%zu of %zu cases have no result yet (the first: case %zu); run the "
                        "missing shards, or resume the study",
                        missing, s->n_cases, first);
  }
  *lines = L;
  return LV_OK;
}

static lv_status write_all(const lv_study *s, const char *out_dir, const char *const *dirs,
                           size_t n, lv_error *err) {
  char **lines = NULL;
  lv_status st = collect(s, dirs, n, &lines, err);
  if (st != LV_OK) return st;
  st = lv_study_write_results(s, out_dir, lines, err);
  for (size_t c = 0; c < s->n_cases; c++) free(lines[c]);
  free(lines);
  return st;
}

lv_status lv_study_merge(const lv_study *s, const char *out_dir, const char *const *dirs,
                         size_t n, lv_error *err) {
  char own[4200];
  lv_status st = make_dir(out_dir, err);
  if (st != LV_OK) return st;
  snprintf(own, sizeof own, "%s/cases", out_dir);
  const char *d0[1] = {own};
  char (*paths)[4200] = calloc(n + 1, sizeof *paths);
  const char **dp = calloc(n + 1, sizeof *dp);
  if (!paths || !dp) {
    free(paths), free(dp);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  for (size_t i = 0; i < n; i++) {
    snprintf(paths[i], sizeof paths[i], "%s/cases", dirs[i]);
    dp[i] = paths[i];
  }
  st = write_all(s, out_dir, n ? dp : d0, n ? n : 1, err);
  free(paths), free(dp);
  return st;
}

lv_status lv_study_run(const lv_study *s, const lv_study_run_options *opt, size_t *failed,
                       lv_error *err) {
  if (opt->shard_count > 1 && opt->shard_index >= opt->shard_count)
    return lv_error_set(err, LV_ERR_INPUT, "shard %zu/%zu: the index runs from 0 to %zu",
                        opt->shard_index, opt->shard_count, opt->shard_count - 1);
  int rank = st_mpi_rank(), size = st_mpi_size();
  bool mpi = opt->mpi && size > 1;
  st_pool p;
  memset(&p, 0, sizeof p);
  p.s = s;
  p.opt = opt;
  p.remote = mpi && rank > 0;
  snprintf(p.cases_dir, sizeof p.cases_dir, "%s/cases", opt->out_dir);
  pthread_mutex_init(&p.lock, NULL);
  pthread_mutex_init(&p.mpi_lock, NULL);
  lv_status st = LV_OK;
  if (!p.remote) {
    st = make_dir(p.cases_dir, err);
    if (st == LV_OK) st = plan(&p, err);
    if (st != LV_OK) {
      free(p.todo);
      /* the other ranks wait for cases: serve them nothing */
      p.todo = NULL;
      if (mpi) {
        p.n_todo = 0;
        st_mpi_serve(&p, NULL);
      }
      pthread_mutex_destroy(&p.lock);
      pthread_mutex_destroy(&p.mpi_lock);
      return st;
    }
  }
  p.t0 = now();
  size_t jobs = default_jobs(opt);
  if (p.remote) st_mpi_announce(jobs);
  if (!p.remote && jobs > p.n_todo && !mpi) jobs = p.n_todo > 0 ? p.n_todo : 1;
  pthread_t *th = calloc(jobs, sizeof *th);
  if (!th) {
    free(p.todo);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  gsl_error_handler_t *old = gsl_set_error_handler_off();
  size_t started = 0;
  for (; started < jobs; started++)
    if (pthread_create(&th[started], NULL, worker, &p) != 0) break;
  if (started == 0) worker(&p); /* no thread could be made: run here */
  if (mpi && rank == 0) {
    lv_error e = {0};
    lv_status sst = st_mpi_serve(&p, &e);
    if (sst != LV_OK) st_pool_fail(&p, sst, &e);
  }
  for (size_t i = 0; i < started; i++) pthread_join(th[i], NULL);
  gsl_set_error_handler(old);
  free(th);
  pthread_mutex_destroy(&p.lock);
  pthread_mutex_destroy(&p.mpi_lock);
  free(p.todo);
  p.prog.elapsed = now() - p.t0;
  if (!p.remote && opt->progress) opt->progress(opt->progress_ctx, &p.prog, true);
  if (failed) *failed = p.prog.failed;
  if (p.status != LV_OK) return lv_error_set(err, p.status, "%s", p.err.message);
  if (p.remote || opt->shard_count > 1) return LV_OK;
  const char *d0[1] = {p.cases_dir};
  return write_all(s, opt->out_dir, d0, 1, err);
}
