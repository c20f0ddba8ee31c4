/* DPM Galerkin travel: the default 1:1 travel (lab rig, ripple on) with
 * n = 2 and n = 5 modes (n = 3 when the lab rig's n = 5 table fails, see
 * docs/model-travel-dpm.md), output at 2048 Hz and the CSV written, all
 * timed together; and the passenger lift. Target: >= 100x real time. */
#include <stdio.h>

#include "bench.h"
#include "liftvib/liftvib.h"

static void one(const lv_installation *in, const char *name, int modes) {
  lv_galerkin_options o = lv_galerkin_options_default();
  o.modes = modes;
  lv_travel_result r;
  lv_error e = {0};
  const char *csv = "bench_galerkin_tmp.csv";
  double w0 = bench_now();
  lv_status st = lv_galerkin_simulate(in, &o, &r, &e);
  if (st == LV_OK) st = lv_travel_write_csv(&r, csv, LV_CSV_DEFAULT_DIGITS, &e);
  double w = bench_now() - w0;
  remove(csv);
  if (st != LV_OK) {
    printf("galerkin %s n = %d: failed: %s\n", name, modes, e.message);
  } else {
    const double sim = r.t[r.n - 1];
    printf("galerkin %-9s n = %d: %6.2f s at 2048 Hz with CSV in %6.3f s wall: %6.1fx real "
           "time (%ld steps, energy residual %.2g)\n",
           name, modes, sim, w, sim / w, r.summary.steps, r.summary.energy_residual_rel);
  }
  lv_travel_result_free(&r);
}

void bench_galerkin(void) {
  lv_installation in;
  lv_installation_default(&in);
  one(&in, "lab", 2);
  one(&in, "lab", 3);
  one(&in, "lab", 5);
  lv_error e = {0};
  if (lv_installation_load("examples/passenger-1to1.yaml", &in, &e) == LV_OK) {
    one(&in, "passenger", 2);
    one(&in, "passenger", 5);
  }
}
