/* The whole report of the default installation (issue 9: target under 10 s), with the
 * time of each of its parts as a baseline of where the time goes. */
#include <stdio.h>
#include <stdlib.h>

#include "bench.h"
#include "liftvib/liftvib.h"

static void no_progress(int step, int total, const char *what, void *ctx) {
  double *marks = ctx;
  marks[step] = bench_now();
  (void)total, (void)what;
}

void bench_report(void) {
  lv_installation in;
  lv_installation_default(&in);
  lv_report_options opt;
  lv_report_options_default(&opt);
  double marks[8] = {0};
  opt.progress = no_progress;
  opt.progress_ctx = marks;
  char dir[] = "/tmp/liftvib_bench_report_XXXXXX";
  if (!mkdtemp(dir)) {
    printf("report: cannot create a temporary directory\n");
    return;
  }
  lv_error err;
  double t0 = bench_now();
  lv_status st = lv_report_write(&in, dir, &opt, &err);
  double t1 = bench_now();
  if (st != LV_OK) {
    printf("report failed: %s\n", err.message);
    return;
  }
  printf("report of the default installation: %.2f s wall (target < 10 s)\n", t1 - t0);
  static const char *const steps[] = {"", "sweep", "mode shapes", "resonance map",
                                      "travel, spectrograms, ride", "summary.json", "index.html"};
  for (int k = 1; k <= 6; k++) {
    double end = k < 6 ? marks[k + 1] : t1;
    printf("  %-28s %.3f s\n", steps[k], end - marks[k]);
  }
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd) != 0) printf("  (could not remove %s)\n", dir);
}
