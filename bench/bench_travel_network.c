/* Travel on the rope-network model (every reeving): the 2:1 lab rig with 1
 * and 20 elements per span at 2048 Hz output, the high-rise compensated lift
 * with a converged mesh and its drive's discrete controllers at their sample
 * rate, each against the 1:1 lab travel of the same N (the same network
 * model; until issue 13 removed it, plain 1:1 ran on a 1:1-only form, which
 * this bench compared too: docs/benchmarks.md). Issue 13 targets (one core): 2:1
 * N = 1 >= 50x real time, the high-rise travel >= 5x. Best of 3 for the short
 * cases (the machine is shared); the CPU time beside the wall time, since
 * the machine is shared. */
#include <stdio.h>

#include "bench.h"
#include "liftvib/liftvib.h"
#include "travel/network_model.h"
#include "travel/runner.h"

/* Wall time (best of `repeats`) of one run; 0 on failure. */
static double one_with(const trv_model_ops *ops, const lv_installation *in, int masses,
                       double rate, lv_travel_integrator method, int repeats, const char *label,
                       lv_travel_result *keep) {
  lv_travel_options o = lv_travel_options_default();
  o.masses = masses;
  o.rate = rate;
  o.integrator = method;
  lv_travel_result r = {0};
  lv_error e = {0};
  double best = 1e300, cpu = 1e300;
  for (int k = 0; k < repeats; k++) {
    if (k) lv_travel_result_free(&r);
    const double w0 = bench_now(), c0 = bench_cpu();
    lv_status st = ops ? trv_runner_run(ops, in, &o, &r, &e) : lv_travel_simulate(in, &o, &r, &e);
    const double w = bench_now() - w0, c = bench_cpu() - c0;
    if (c < cpu) cpu = c;
    if (st != LV_OK) {
      printf("%s: failed: %s\n", label, e.message);
      lv_travel_result_free(&r);
      return 0.0;
    }
    if (w < best) best = w;
  }
  const double sim = r.t[r.n - 1];
  printf("%-40s N = %-2d %6.2f s: %7.3f s wall, %6.1fx real time (CPU %.3f s, %.1fx) (%s: %ld "
         "steps, %ld RHS, %ld Newton set-ups, %zu restarts; energy residual %.2g)\n",
         label, masses, sim, best, sim / best, cpu, sim / cpu,
         lv_travel_integrator_name(r.integrator), r.summary.steps, r.summary.rhs_evals,
         r.summary.jac_evals, r.restarts, r.summary.energy_residual_rel);
  if (keep) *keep = r;
  else lv_travel_result_free(&r);
  return sim / best;
}

static double one(const trv_model_ops *ops, const lv_installation *in, int masses, double rate,
                  int repeats, const char *label, lv_travel_result *keep) {
  return one_with(ops, in, masses, rate, LV_TRAVEL_INTEGRATOR_AUTO, repeats, label, keep);
}

static int load(const char *path, lv_installation *in) {
  lv_error e = {0};
  if (lv_installation_load(path, in, &e) == LV_OK) return 1;
  printf("%s: %s (run from the source directory)\n", path, e.message);
  return 0;
}

void bench_travel_network(void) {
  lv_installation lab21, lab11, hr;
  lv_installation_default(&lab11);
  if (!load("examples/lab-2to1.yaml", &lab21) || !load("examples/highrise-1to1-comp.yaml", &hr))
    return;
  const int ns[2] = {1, 20};
  for (int i = 0; i < 2; i++) {
    const double x21 = one(NULL, &lab21, ns[i], 2048.0, ns[i] > 1 ? 1 : 3, "2:1 lab travel", NULL);
    const double x11 = one(NULL, &lab11, ns[i], 2048.0, ns[i] > 1 ? 1 : 3, "1:1 lab travel", NULL);
    if (x11 > 0) printf("  ratio 2:1 / 1:1 (real-time factors): %.2f\n", x21 / x11);
  }
  /* high-rise: the mesh converged in the car's cruise vibration (docs/benchmarks.md) */
  one(NULL, &hr, 4, 2048.0, 1, "high-rise compensated, 8 kHz control", NULL);
  /* the restarting BDF, the default before the DIRK crossed the samples */
  one_with(NULL, &hr, 4, 2048.0, LV_TRAVEL_INTEGRATOR_BDF_STRUCT, 1,
           "high-rise compensated, 8 kHz, bdf-structured", NULL);
}
