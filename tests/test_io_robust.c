/* Robustness mechanisms (include/liftvib/limits.h, io.h): the memory budget, the finite-check
 * before writing, the output transaction (commit together or roll back) and interrupts.
 *
 * References: directory listings of the scratch directory (what is on disk), exact messages,
 * and raise() for a deterministic signal. */
#include <dirent.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "liftvib/csv.h"
#include "liftvib/io.h"
#include "liftvib/json.h"
#include "liftvib/limits.h"
#include "liftvib/drive.h"
#include "liftvib/model.h"
#include "liftvib/travel.h"
#include "test_support.h"

/* A fresh, empty directory in the scratch area. */
static const char *fresh_dir(const char *name) {
  static char dir[4096];
  snprintf(dir, sizeof dir, "%s", test_scratch_path(name));
  char cmd[4200];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  assert_int_equal(system(cmd), 0);
  assert_int_equal(mkdir(dir, 0777), 0);
  return dir;
}

static int count_entries(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) return -1;
  int n = 0;
  for (struct dirent *e; (e = readdir(d)) != NULL;)
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
  closedir(d);
  return n;
}

static int exists(const char *p) {
  struct stat sb;
  return stat(p, &sb) == 0;
}

static void test_mem_parse(void **state) {
  (void)state;
  size_t b = 0;
  lv_error err;
  assert_int_equal(lv_mem_parse("512M", &b, &err), LV_OK);
  assert_true(b == (size_t)512 << 20);
  assert_int_equal(lv_mem_parse("2GiB", &b, &err), LV_OK);
  assert_true(b == (size_t)2 << 30);
  assert_int_equal(lv_mem_parse("1.5k", &b, &err), LV_OK);
  assert_true(b == 1536);
  assert_int_equal(lv_mem_parse("1e9", &b, &err), LV_OK);
  assert_true(b == 1000000000u);
  const char *bad[] = {"", "x", "12Q", "-1G", "10", "nan", "1e30", "4G extra"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
    assert_int_equal(lv_mem_parse(bad[i], &b, &err), LV_ERR_INPUT);
}

static void test_mem_check(void **state) {
  (void)state;
  lv_error err;
  assert_int_equal(lv_mem_check(1e6, 0, "x", &err), LV_OK);
  assert_int_equal(lv_mem_check((double)LV_MAX_MEMORY_DEFAULT, 0, "x", &err), LV_OK);
  assert_int_equal(lv_mem_check(8e21, 0, "resampling (1e21 samples)", &err), LV_ERR_INPUT);
  assert_string_equal(err.message, "resampling (1e21 samples) needs about 8e+21 bytes, more than "
                                   "the memory budget of 2 GiB (raise it with --max-memory)");
  assert_int_equal(lv_mem_check(3.0 * 1024 * 1024, 1 << 20, "psd", &err), LV_ERR_INPUT);
  assert_string_equal(err.message, "psd needs about 3 MiB, more than the memory budget of 1 "
                                   "MiB (raise it with --max-memory)");
  assert_int_equal(lv_mem_check(INFINITY, 0, "x", &err), LV_ERR_INPUT);
  assert_int_equal(lv_mem_check(NAN, 0, "x", &err), LV_ERR_INPUT);
}

static void test_check_finite(void **state) {
  (void)state;
  double x[4] = {1, 2, 3, 4};
  lv_error err;
  assert_int_equal(lv_check_finite(x, 4, "psd", "psd", &err), LV_OK);
  x[2] = -INFINITY;
  assert_int_equal(lv_check_finite(x, 4, "psd", "psd", &err), LV_ERR_NUMERIC);
  assert_string_equal(err.message, "psd: value 3 of psd is -inf (numerical failure; nothing written)");
}

/* A NaN in any column: numerical failure, and no file (nor temporary) is left. */
static void test_csv_refuses_nonfinite(void **state) {
  (void)state;
  const char *dir = fresh_dir("robust_nan");
  char path[4200];
  snprintf(path, sizeof path, "%s/o.csv", dir);
  double a[3] = {1, 2, 3}, b[3] = {0, NAN, 1};
  const char *names[] = {"a", "b"};
  const double *cols[] = {a, b};
  lv_error err;
  assert_int_equal(lv_csv_write(path, names, cols, 2, 3, &err), LV_ERR_NUMERIC);
  assert_string_equal(err.message,
                      "CSV output: value 2 of b is nan (numerical failure; nothing written)");
  assert_int_equal(count_entries(dir), 0);
  assert_int_equal(lv_outtx_pending(), 0);
}

static void write_one(const char *path, double v) {
  const char *names[] = {"a"};
  const double *cols[] = {&v};
  lv_error err;
  assert_int_equal(lv_csv_write(path, names, cols, 1, 1, &err), LV_OK);
}

/* In a transaction nothing appears before the commit; a rollback leaves nothing behind,
 * not even the directories noted as created for the outputs. */
static void test_transaction(void **state) {
  (void)state;
  const char *dir = fresh_dir("robust_tx");
  char p1[4200], p2[4200], sub[4200], p3[4300];
  snprintf(p1, sizeof p1, "%s/one.csv", dir);
  snprintf(p2, sizeof p2, "%s/two.csv", dir);
  snprintf(sub, sizeof sub, "%s/sub", dir);
  snprintf(p3, sizeof p3, "%s/three.csv", sub);
  lv_error err;

  lv_outtx_begin();
  write_one(p1, 1.0);
  write_one(p2, 2.0);
  assert_false(exists(p1));
  assert_int_equal(lv_outtx_pending(), 2);
  assert_int_equal(lv_outtx_commit(&err), LV_OK);
  assert_true(exists(p1) && exists(p2));
  assert_int_equal(count_entries(dir), 2);
  assert_int_equal(lv_outtx_pending(), 0);

  /* a failing second output rolls the first back; the existing files stay as they were */
  remove(p1);
  lv_outtx_begin();
  assert_int_equal(mkdir(sub, 0777), 0);
  lv_outtx_note_dir(sub);
  write_one(p3, 3.0);
  write_one(p1, 1.0);
  const char *names[] = {"a"};
  double bad = INFINITY;
  const double *cols[] = {&bad};
  assert_int_equal(lv_csv_write(p2, names, cols, 1, 1, &err), LV_ERR_NUMERIC);
  lv_outtx_rollback();
  assert_false(exists(p1));
  assert_false(exists(sub));
  assert_true(exists(p2)); /* the earlier file is untouched */
  assert_int_equal(count_entries(dir), 1);
  assert_int_equal(lv_outtx_pending(), 0);

  /* outside a transaction a commit renames at once */
  write_one(p1, 1.0);
  assert_true(exists(p1));
}

/* A commit whose target is a directory fails before renaming anything. */
static void test_commit_refuses_directory_target(void **state) {
  (void)state;
  const char *dir = fresh_dir("robust_dirtarget");
  char p1[4200], p2[4200];
  snprintf(p1, sizeof p1, "%s/a.csv", dir);
  snprintf(p2, sizeof p2, "%s/b.csv", dir);
  assert_int_equal(mkdir(p2, 0777), 0);
  lv_error err;
  lv_outtx_begin();
  write_one(p1, 1.0);
  write_one(p2, 2.0);
  assert_int_equal(lv_outtx_commit(&err), LV_ERR_IO);
  assert_non_null(strstr(err.message, "is a directory"));
  assert_false(exists(p1));
  assert_int_equal(count_entries(dir), 1);
}

/* SIGINT while an output is open: the handler only records it (something is on disk), the
 * writer stops with "interrupted" and removes its temporary. */
static void test_interrupt_during_write(void **state) {
  (void)state;
  const char *dir = fresh_dir("robust_sigint");
  char path[4200];
  snprintf(path, sizeof path, "%s/big.csv", dir);
  lv_interrupt_install();
  lv_outfile out;
  lv_error err;
  assert_int_equal(lv_outfile_open(&out, path, &err), LV_OK);
  assert_int_equal(raise(SIGINT), 0); /* survives: a temporary is open */
  assert_int_equal(lv_interrupted(), SIGINT);
  enum { N = 10000 };
  double *x = malloc(N * sizeof *x);
  for (int i = 0; i < N; i++) x[i] = i;
  const char *names[] = {"x"};
  const double *cols[] = {x};
  assert_int_equal(lv_csv_write_fp(out.fp, names, cols, 1, N, 10, &err), LV_ERR_IO);
  assert_string_equal(err.message, "interrupted (SIGINT): CSV output not written");
  lv_outfile_abort(&out);
  assert_int_equal(count_entries(dir), 0);
  /* later outputs are refused too */
  assert_int_equal(lv_csv_write(path, names, cols, 1, N, &err), LV_ERR_IO);
  assert_int_equal(count_entries(dir), 0);
  lv_interrupt_clear();
  assert_int_equal(lv_csv_write(path, names, cols, 1, N, &err), LV_OK);
  assert_int_equal(count_entries(dir), 1);
  free(x);
  signal(SIGINT, SIG_DFL);
}

/* The simulation's result estimate: duration x rate + 1 samples of 19 columns; the whole
 * profile when no duration is given (its total time from lv_drive_profile). */
static void test_travel_result_bytes(void **state) {
  (void)state;
  lv_installation inst;
  lv_installation_default(&inst);
  lv_travel_options o = lv_travel_options_default();
  o.t_end = 1e4;
  o.rate = 2048;
  assert_true(lv_travel_result_samples(&inst, &o) == 1e4 * 2048 + 1);
  assert_true(lv_travel_result_bytes(&inst, &o) == (1e4 * 2048 + 1) * 19 * 8);
  o.t_end = 0;
  lv_drive_profile prof;
  assert_int_equal(lv_drive_profile_from_installation(&inst, &prof, NULL), LV_OK);
  assert_true(lv_travel_result_samples(&inst, &o) == floor(prof.total_time * 2048 + 1e-9) + 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mem_parse),
      cmocka_unit_test(test_mem_check),
      cmocka_unit_test(test_check_finite),
      cmocka_unit_test(test_csv_refuses_nonfinite),
      cmocka_unit_test(test_transaction),
      cmocka_unit_test(test_commit_refuses_directory_target),
      cmocka_unit_test(test_interrupt_during_write),
      cmocka_unit_test(test_travel_result_bytes),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
