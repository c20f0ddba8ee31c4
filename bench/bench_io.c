/* I/O benchmark: CSV write and read speed on a simulator-sized table (15 s at 16384 Hz,
 * 15 columns), and the number formatter against snprintf. Prints figures; asserts nothing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "liftvib/csv.h"

void bench_io(void);

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void bench_io(void) {
  enum { COLS = 15 };
  const size_t rows = 15 * 16384;
  double *cols[COLS];
  char names_buf[COLS][16];
  const char *names[COLS];
  for (int j = 0; j < COLS; j++) {
    cols[j] = malloc(rows * sizeof(double));
    if (!cols[j]) {
      printf("bench_io: out of memory\n");
      return;
    }
    snprintf(names_buf[j], sizeof names_buf[j], "c%d", j);
    names[j] = names_buf[j];
    for (size_t i = 0; i < rows; i++)
      cols[j][i] = j == 0 ? (double)i / 16384.0 : sin(0.001 * (double)i * (j + 1)) * pow(10, j - 7);
  }
  char path[256];
  snprintf(path, sizeof path, "/tmp/liftvib_bench_io_%ld.csv", (long)getpid());
  lv_error err;

  double t0 = now_s();
  lv_status st = lv_csv_write(path, names, (const double *const *)cols, COLS, rows, &err);
  double tw = now_s() - t0;
  struct stat sb;
  double mb = (st == LV_OK && stat(path, &sb) == 0) ? (double)sb.st_size / 1e6 : 0;
  if (st != LV_OK) printf("bench_io: write failed: %s\n", err.message);
  printf("csv write  %zu x %d, %d digits: %.3f s, %.1f MB, %.1f MB/s\n", rows, COLS,
         LV_CSV_DEFAULT_DIGITS, tw, mb, mb / tw);

  lv_table *t = NULL;
  t0 = now_s();
  st = lv_csv_read(path, NULL, &t, &err);
  double tr = now_s() - t0;
  if (st != LV_OK) printf("bench_io: read failed: %s\n", err.message);
  printf("csv read   %zu x %d: %.3f s, %.1f MB/s\n", t ? t->n_rows : 0, COLS, tr, mb / tr);
  lv_table_free(t);

  st = lv_csv_write_digits(path, names, (const double *const *)cols, COLS, rows, 17, &err);
  t = NULL;
  stat(path, &sb);
  t0 = now_s();
  st = lv_csv_read(path, NULL, &t, &err);
  tr = now_s() - t0;
  printf("csv read   17 digits (strtod path): %.3f s, %.1f MB/s\n", tr,
         (double)sb.st_size / 1e6 / tr);
  lv_table_free(t);
  remove(path);

  /* Formatter alone, 10 digits, against snprintf. */
  char buf[64];
  size_t n = rows * 4, total = 0;
  t0 = now_s();
  for (size_t i = 0; i < n; i++) total += (size_t)lv_csv_format_double(buf, cols[1 + i % 14][i % rows], 10);
  double tf = now_s() - t0;
  t0 = now_s();
  for (size_t i = 0; i < n; i++) total += (size_t)snprintf(buf, sizeof buf, "%.10g", cols[1 + i % 14][i % rows]);
  double ts = now_s() - t0;
  printf("format %%.10g: lv_csv_format_double %.1f M/s, snprintf %.1f M/s (%zu chars)\n",
         (double)n / tf / 1e6, (double)n / ts / 1e6, total);
  for (int j = 0; j < COLS; j++) free(cols[j]);
}
