/* Cases shared among MPI ranks (docs/study.md, "Across machines"): rank 0
 * hands out case indices one at a time to whichever thread of whichever rank
 * asks (dynamic assignment: a slow case does not hold up the others) and
 * writes the results it gets back; its own threads take cases from the same
 * list. Only rank 0 touches the output directory.
 *
 * Messages (tag WORK, to rank 0): a long long case index (-1: none yet) and
 * the case's result line. Reply (tag CASE): the next case index, -1 to stop.
 * Threads of a rank > 0 take turns at the MPI calls (MPI_THREAD_SERIALIZED);
 * on rank 0 only the main thread calls MPI. Built only with MPI
 * (LIFTVIB_HAVE_MPI); otherwise one rank and these are stubs. */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "study/study_internal.h"

#ifdef LIFTVIB_HAVE_MPI
#include <mpi.h>

enum { TAG_WORK = 11, TAG_CASE = 12 };

bool lv_study_mpi_built(void) { return true; }

static bool active(void) {
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  return init && !fin;
}

int st_mpi_rank(void) {
  int r = 0;
  if (active()) MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int st_mpi_size(void) {
  int n = 1;
  if (active()) MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

lv_status lv_study_mpi_init(int *argc, char ***argv, int *rank, int *size, lv_error *err) {
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
    return lv_error_set(err, LV_ERR_IO, "MPI_Init_thread failed");
  if (provided < MPI_THREAD_SERIALIZED) {
    MPI_Finalize();
    return lv_error_set(err, LV_ERR_IO, "this MPI cannot serve threads (MPI_THREAD_SERIALIZED)");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
  return LV_OK;
}

void lv_study_mpi_finalize(void) {
  if (active()) MPI_Finalize();
}

/* Number of worker threads of all ranks but 0 (each asks until told to stop). */
static long remote_threads(const st_pool *p, size_t local) {
  (void)p;
  long mine = (long)local, total = 0;
  MPI_Reduce(&mine, &total, 1, MPI_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
  return total;
}

lv_status st_mpi_serve(st_pool *p, lv_error *err) {
  long waiting = remote_threads(p, 0), stopped = 0;
  char *buf = NULL;
  int cap = 0;
  lv_status st = LV_OK;
  while (stopped < waiting) {
    MPI_Status ms;
    int n = 0;
    /* a blocking probe spins on a core in Open MPI; this thread has little to do */
    int flag = 0;
    MPI_Iprobe(MPI_ANY_SOURCE, TAG_WORK, MPI_COMM_WORLD, &flag, &ms);
    if (!flag) {
      nanosleep(&(struct timespec){0, 1000000}, NULL);
      continue;
    }
    MPI_Get_count(&ms, MPI_CHAR, &n);
    if (n + 1 > cap) {
      char *q = realloc(buf, (size_t)n + 1);
      if (!q) MPI_Abort(MPI_COMM_WORLD, 1);
      buf = q;
      cap = n + 1;
    }
    MPI_Recv(buf, n, MPI_CHAR, ms.MPI_SOURCE, TAG_WORK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    buf[n] = '\0';
    long long prev;
    memcpy(&prev, buf, sizeof prev);
    if (prev >= 0) st_pool_finish(p, (size_t)prev, buf + 1 + sizeof prev, buf[sizeof prev] == 1, true);
    size_t c;
    long long next = st_pool_take(p, &c) ? (long long)c : -1;
    if (next < 0) stopped++;
    MPI_Send(&next, 1, MPI_LONG_LONG, ms.MPI_SOURCE, TAG_CASE, MPI_COMM_WORLD);
  }
  free(buf);
  (void)err;
  return st;
}

bool st_mpi_exchange(st_pool *p, long prev, const char *line, bool ok, size_t *next) {
  size_t len = line && prev >= 0 ? strlen(line) : 0;
  char *msg = malloc(sizeof(long long) + 1 + len);
  if (!msg) MPI_Abort(MPI_COMM_WORLD, 1);
  long long pv = line ? prev : -1;
  memcpy(msg, &pv, sizeof pv);
  msg[sizeof pv] = ok ? 1 : 0;
  if (len) memcpy(msg + sizeof pv + 1, line, len);
  long long nx = -1;
  pthread_mutex_lock(&p->mpi_lock);
  MPI_Send(msg, (int)(sizeof pv + 1 + len), MPI_CHAR, 0, TAG_WORK, MPI_COMM_WORLD);
  MPI_Recv(&nx, 1, MPI_LONG_LONG, 0, TAG_CASE, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  pthread_mutex_unlock(&p->mpi_lock);
  free(msg);
  if (nx < 0) return false;
  *next = (size_t)nx;
  return true;
}

/* Matches the reduce in st_mpi_serve. */
void st_mpi_announce(size_t threads) { remote_threads(NULL, threads); }

#else

bool lv_study_mpi_built(void) { return false; }
int st_mpi_rank(void) { return 0; }
int st_mpi_size(void) { return 1; }
lv_status lv_study_mpi_init(int *argc, char ***argv, int *rank, int *size, lv_error *err) {
  (void)argc, (void)argv, (void)err;
  *rank = 0;
  *size = 1;
  return LV_OK;
}
void lv_study_mpi_finalize(void) {}
lv_status st_mpi_serve(st_pool *p, lv_error *err) {
  (void)p, (void)err;
  return LV_OK;
}
bool st_mpi_exchange(st_pool *p, long prev, const char *line, bool ok, size_t *next) {
  (void)p, (void)prev, (void)line, (void)ok, (void)next;
  return false;
}
void st_mpi_announce(size_t threads) { (void)threads; }
#endif
