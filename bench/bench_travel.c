/* Travel simulation: simulated seconds per wall second of the default 1:1
 * travel (LPM N = 1, ripple on, output at 16384 Hz, samples and summary in
 * memory) with the explicit method and with the original BDF method (the
 * baseline), a discrete-controller run, N = 50 and N = 8 runs with the
 * dense and the structured Newton solvers (bdf-structured is the default
 * with continuous controllers, for every N since issue 13), and separately the
 * time to write the 16384 Hz CSV. Issue 4 targets (one core): N = 1 >= 200x
 * real time, N = 50 >= 10x, CSV < 1 s. The machine is shared: each short
 * case is the best of 3 runs. */
#include <stdio.h>

#include "bench.h"
#include "liftvib/liftvib.h"

static void one(const lv_installation *in, lv_travel_integrator method, int masses, double rate,
                double duration, int repeats, const char *label, const char *csv) {
  lv_travel_options o = lv_travel_options_default();
  o.integrator = method;
  o.masses = masses;
  o.rate = rate;
  o.t_end = duration;
  lv_travel_result r = {0};
  lv_error e = {0};
  double best = 1e300;
  for (int k = 0; k < repeats; k++) {
    if (k) lv_travel_result_free(&r);
    const double w0 = bench_now();
    lv_status st = lv_travel_simulate(in, &o, &r, &e);
    const double w = bench_now() - w0;
    if (st != LV_OK) {
      printf("%s: failed: %s\n", label, e.message);
      lv_travel_result_free(&r);
      return;
    }
    if (w < best) best = w;
  }
  const double sim = r.t[r.n - 1];
  printf("%-36s N = %-2d %5.2f s at %5.0f Hz: %7.3f s wall, %6.1fx real time (%s: %ld steps, "
         "%ld RHS, %ld Jacobians, %zu restarts; energy residual %.2g)\n",
         label, masses, sim, rate, best, sim / best, lv_travel_integrator_name(r.integrator),
         r.summary.steps, r.summary.rhs_evals, r.summary.jac_evals, r.restarts,
         r.summary.energy_residual_rel);
  if (csv) {
    const double w0 = bench_now();
    lv_status st = lv_travel_write_csv(&r, csv, LV_CSV_DEFAULT_DIGITS, &e);
    const double w = bench_now() - w0;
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
  one(&in, LV_TRAVEL_INTEGRATOR_ERK, 1, 16384.0, 0.0, 3, "default travel, erk", "bench_travel.csv");
  one(&in, LV_TRAVEL_INTEGRATOR_BDF, 1, 16384.0, 0.0, 3, "default travel, bdf (baseline)", NULL);
  one(&in, LV_TRAVEL_INTEGRATOR_ERK, 1, 2048.0, 0.0, 3, "default travel at 2048 Hz, erk", NULL);
  one(&in, LV_TRAVEL_INTEGRATOR_BDF, 1, 2048.0, 0.0, 3, "default travel at 2048 Hz, bdf", NULL);
  one(&in, LV_TRAVEL_INTEGRATOR_AUTO, 1, 16384.0, 0.0, 3, "default travel, default method", NULL);
  one(&in, LV_TRAVEL_INTEGRATOR_AUTO, 1, 2048.0, 0.0, 3, "default travel at 2048 Hz, default method",
      NULL);
  /* discrete speed and current controllers at 8 kHz: a restart per sample */
  lv_installation dis = in;
  dis.control.sample_rate = 8000.0;
  one(&dis, LV_TRAVEL_INTEGRATOR_ERK, 1, 16384.0, 0.0, 1, "discrete control 8 kHz, erk", NULL);
  one(&dis, LV_TRAVEL_INTEGRATOR_BDF, 1, 16384.0, 0.0, 1, "discrete control 8 kHz, bdf", NULL);
  /* N = 50: the dense-Newton baseline only over the start (dwell,
   * acceleration, early cruise): its whole travel takes ~25 s */
  one(&in, LV_TRAVEL_INTEGRATOR_BDF, 50, 2048.0, 3.0, 1, "start of travel, bdf (baseline)", NULL);
  /* the structured O(N) Newton solvers (src/travel/network_precond.c); bdf-structured
   * is the default for N > 2 */
  one(&in, LV_TRAVEL_INTEGRATOR_BDF_GMRES, 50, 2048.0, 3.0, 3, "start of travel, bdf-gmres", NULL);
  one(&in, LV_TRAVEL_INTEGRATOR_BDF_STRUCT, 50, 2048.0, 3.0, 3, "start of travel, bdf-structured",
      NULL);
  one(&in, LV_TRAVEL_INTEGRATOR_AUTO, 50, 2048.0, 0.0, 3, "default travel, default method", NULL);
  one(&in, LV_TRAVEL_INTEGRATOR_BDF_GMRES, 50, 2048.0, 0.0, 1, "default travel, bdf-gmres", NULL);
  one(&in, LV_TRAVEL_INTEGRATOR_BDF, 8, 2048.0, 0.0, 1, "default travel, bdf", NULL);
  one(&in, LV_TRAVEL_INTEGRATOR_BDF_GMRES, 8, 2048.0, 0.0, 1, "default travel, bdf-gmres", NULL);
  one(&in, LV_TRAVEL_INTEGRATOR_BDF_STRUCT, 8, 2048.0, 0.0, 1, "default travel, bdf-structured",
      NULL);
}
