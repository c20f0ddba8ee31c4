/* Travel simulation: simulated seconds per wall second of the default 1:1
 * travel (LPM N = 1, ripple on, output at 16384 Hz, samples and summary in
 * memory) and of an N = 50 run, and separately the time to write the
 * 16384 Hz CSV. Issue 4 targets (one core): N = 1 >= 200x real time,
 * N = 50 >= 10x, CSV < 1 s. */
#include <stdio.h>

#include "bench.h"
#include "liftvib/liftvib.h"

static void one(const lv_installation *in, int masses, double rate, double duration,
                const char *csv) {
  lv_travel_options o = lv_travel_options_default();
  o.masses = masses;
  o.rate = rate;
  o.t_end = duration;
  lv_travel_result r;
  lv_error e = {0};
  double w0 = bench_now();
  lv_status st = lv_travel_simulate(in, &o, &r, &e);
  double w = bench_now() - w0;
  if (st != LV_OK) {
    printf("N = %d: failed: %s\n", masses, e.message);
    lv_travel_result_free(&r);
    return;
  }
  const double sim = r.t[r.n - 1];
  printf("travel N = %-3d %6.2f s simulated at %6.0f Hz in %7.3f s wall: %7.1fx real time "
         "(%ld steps, %ld RHS, %ld Jacobians, energy residual %.2g)\n",
         masses, sim, rate, w, sim / w, r.summary.steps, r.summary.rhs_evals, r.summary.jac_evals,
         r.summary.energy_residual_rel);
  if (csv) {
    w0 = bench_now();
    st = lv_travel_write_csv(&r, csv, LV_CSV_DEFAULT_DIGITS, &e);
    w = bench_now() - w0;
    if (st != LV_OK)
      printf("CSV write failed: %s\n", e.message);
    else
      printf("CSV of %zu rows x 19 columns written in %.3f s\n", r.n, w);
    remove(csv);
  }
  lv_travel_result_free(&r);
}

void bench_travel_lpm(void) {
  lv_installation in;
  lv_installation_default(&in);
  one(&in, 1, 16384.0, 0.0, "bench_travel.csv");
  /* N = 50 only over the start (dwell, acceleration, early cruise): the
   * whole travel takes minutes with the present integrator */
  one(&in, 50, 2048.0, 3.0, NULL);
}
