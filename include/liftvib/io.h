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
/* As lv_outfile_commit, but renamed into place at once even inside an output
 * transaction: for a durable journal such as a study's per-case files, which
 * must survive a kill and are read back by the same command. */
lv_status lv_outfile_commit_now(lv_outfile *out, lv_error *err);

/* A temporary path beside `path` for writers that need a name rather than a
 * FILE* (PLplot, for instance); rename it with lv_file_commit_tmp. */
lv_status lv_tmp_path_for(const char *path, char *tmp, size_t tmp_size, lv_error *err);
/* Creates the missing folders above `path` (like mkdir -p; noted in an open output
 * transaction, so a rollback removes them again when empty). lv_tmp_path_for calls it, so
 * every writer built on it creates its output folder. LV_ERR_IO when that is impossible. */
lv_status lv_make_parent_dirs(const char *path, lv_error *err);
lv_status lv_file_commit_tmp(const char *tmp, const char *path, lv_error *err);
/* Removes a temporary from lv_tmp_path_for that is not to be committed. */
void lv_file_abort_tmp(const char *tmp);

/* Output transaction: all outputs of one command are committed together or not at all.
 * Between lv_outtx_begin and lv_outtx_commit / lv_outtx_rollback, committing an output
 * (lv_outfile_commit, lv_file_commit_tmp, and so every writer built on them) only closes its
 * temporary; lv_outtx_commit renames all of them into place, lv_outtx_rollback removes them
 * (and the directories noted with lv_outtx_note_dir, when empty). Without a transaction,
 * commits rename at once. Standard output ("-") is written directly and cannot be rolled back.
 *
 * The registry of open temporaries is process-wide on purpose: an interrupt concerns the
 * whole process, and it is what the interrupt handler consults (see lv_interrupt_install). */
void lv_outtx_begin(void);
lv_status lv_outtx_commit(lv_error *err);
void lv_outtx_rollback(void);
/* A directory created for this command's outputs (report --out DIR). */
void lv_outtx_note_dir(const char *path);
/* mkdir(path, 0777) and, when it created the directory, lv_outtx_note_dir, counted as
 * pending from before the mkdir, so that an interrupt in between is rolled back, not left;
 * returns mkdir's result (errno set). */
int lv_outtx_mkdir(const char *path);
/* Number of temporaries on disk (opened, not yet renamed or removed) plus directories noted
 * in the current transaction: what a rollback would clean up. */
int lv_outtx_pending(void);

/* Interrupts. lv_interrupt_install sets handlers for SIGINT and SIGTERM that only record the
 * signal, except that when no temporary output is open there is nothing to clean up and the
 * handler restores the default action and re-raises it (so Ctrl-C stops a long computation
 * at once). Writers check lv_interrupted() and fail with "interrupted"; the command line then
 * rolls its transaction back and exits with 128 + the signal number. */
void lv_interrupt_install(void);
/* The signal received (SIGINT, SIGTERM), 0 when none. */
int lv_interrupted(void);
/* Forgets a recorded signal and ends a hold (tests). */
void lv_interrupt_clear(void);
/* The command is done: signals from now on are ignored (its outputs are committed or rolled
 * back as the command ended). Returns the signal received before, 0 when none. */
int lv_interrupt_hold(void);
/* LV_ERR_IO "interrupted (SIGINT): WHAT not written" when a signal has been received. */
lv_status lv_interrupt_check(const char *what, lv_error *err);

#ifdef __cplusplus
}
#endif
#endif
