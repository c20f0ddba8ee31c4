/* Identification benchmark: a 2-minute recording at 16384 Hz (t, three phase currents, shaft
 * speed, two accelerations) written as CSV and read back through a column mapping, then the
 * torque pipeline (current angle, Park, constant-speed stage, harmonic table) on it, and a
 * free-decay analysis. Prints figures; asserts nothing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "bench.h"
#include "liftvib/csv.h"
#include "liftvib/drive.h"
#include "liftvib/identify.h"

void bench_identify(void) {
  enum { COLS = 7 };
  const double fs = 16384.0;
  const size_t n = (size_t)(120 * fs);
  double *c[COLS];
  for (int j = 0; j < COLS; j++)
    if (!(c[j] = malloc(n * sizeof(double)))) {
      printf("bench_identify: out of memory\n");
      return;
    }
  for (size_t i = 0; i < n; i++) {
    double t = (double)i / fs, w = 6.15, th = w * t;
    double iq = 12.0 + 0.3 * sin(12 * th) + 0.2 * sin(th);
    c[0][i] = t;
    lv_drive_dq_to_abc(6 * th, 0.0, iq, &c[1][i], &c[2][i], &c[3][i]);
    c[4][i] = w;
    c[5][i] = 0.05 * sin(2 * M_PI * 11.7 * t);
    c[6][i] = 0.03 * sin(2 * M_PI * 35.3 * t);
  }
  const char *names[COLS] = {"time", "Ia", "Ib", "Ic", "enc", "acc1", "acc2"};
  char path[256];
  snprintf(path, sizeof path, "/tmp/liftvib_bench_identify_%ld.csv", (long)getpid());
  lv_error err;
  if (lv_csv_write(path, names, (const double *const *)c, COLS, n, &err) != LV_OK) {
    printf("bench_identify: %s\n", err.message);
    goto out;
  }
  struct stat sb;
  stat(path, &sb);
  double t0 = bench_now();
  lv_table *raw = NULL, *tab = NULL;
  lv_identify_map m;
  lv_identify_map_init(&m);
  snprintf(m.time_column, sizeof m.time_column, "time");
  lv_identify_map_add_spec(&m, "i_a=Ia:A", &err);
  lv_identify_map_add_spec(&m, "i_b=Ib:A", &err);
  lv_identify_map_add_spec(&m, "i_c=Ic:A", &err);
  lv_identify_map_add_spec(&m, "omega_m=enc:rad/s", &err);
  if (lv_csv_read(path, NULL, &raw, &err) != LV_OK ||
      lv_identify_map_apply(&m, raw, path, &tab, &err) != LV_OK) {
    printf("bench_identify: %s\n", err.message);
    lv_table_free(raw);
    goto out;
  }
  double t1 = bench_now();
  printf("identify: read + map %zu rows x %d columns (%.1f MB CSV): %.3f s, %.0f MB/s\n", n, COLS,
         (double)sb.st_size / 1e6, t1 - t0, (double)sb.st_size / 1e6 / (t1 - t0));
  double *th = malloc(n * sizeof *th), *id = malloc(n * sizeof *id), *iq = malloc(n * sizeof *iq);
  if (th && id && iq) {
    t0 = bench_now();
    lv_identify_current_angle(lv_table_column(tab, "i_a"), lv_table_column(tab, "i_b"),
                              lv_table_column(tab, "i_c"), n, th, NULL);
    for (size_t i = 0; i < n; i++) th[i] -= M_PI / 2;
    lv_identify_park(lv_table_column(tab, "i_a"), lv_table_column(tab, "i_b"),
                     lv_table_column(tab, "i_c"), th, n, id, iq);
    size_t i0 = 0, i1 = n;
    lv_identify_constant_speed(lv_table_column(tab, "omega_m"), n, fs, 0.03, &i0, &i1, NULL);
    lv_identify_harmonic *h = NULL;
    size_t nh = 0;
    lv_identify_harmonics(iq + i0, i1 - i0, fs, NULL, 6 * 6.15 / (2 * M_PI), 6.15 / (2 * M_PI),
                          &h, &nh, NULL, NULL, NULL, NULL);
    t1 = bench_now();
    printf("identify: torque from currents + harmonic table of 120 s at 16384 Hz: %.3f s (%zu "
           "harmonics)\n", t1 - t0, nh);
    free(h);
  }
  free(th);
  free(id);
  free(iq);
  /* a 10 s free decay at 16384 Hz */
  {
    size_t nd = (size_t)(10 * fs);
    double *x = malloc(nd * sizeof *x);
    if (x) {
      for (size_t i = 0; i < nd; i++) {
        double t = (double)i / fs;
        x[i] = exp(-0.036 * 62.2 * t) * sin(62.2 * t);
      }
      lv_identify_decay_result r;
      t0 = bench_now();
      lv_status st = lv_identify_decay(x, nd, fs, NULL, &r, NULL);
      t1 = bench_now();
      printf("identify: free decay of 10 s at 16384 Hz: %.3f s (status %d, zeta %.4f)\n", t1 - t0,
             (int)st, r.damping_ratio);
      free(x);
    }
  }
  lv_table_free(raw);
  lv_table_free(tab);
out:
  unlink(path);
  for (int j = 0; j < COLS; j++) free(c[j]);
}
