/* 2:1 modal analysis: the DPM sweep of the thesis's 2:1 rig (1000 positions x
 * 8 modes over the whole hoist, l1 = 0.05 .. 10.95 m), against a naive
 * sign-change scan of the characteristic function, and the same sweep by FE
 * with 40 elements per span. */
#include <math.h>
#include <stdio.h>

#include "bench.h"
#include "liftvib/liftvib.h"

/* Baseline: bench_sign_change_scan (bench_modal.c). It misses the close pairs at the
 * level position, 0.13 Hz apart near 337 Hz, whenever both fall into one cell. */

/* The thesis's 2:1 rig (examples/lab-2to1.yaml, section 7.2), built in code so
 * that the benchmark runs from any directory. */
static void lab_rig(lv_installation *in) {
  lv_installation_default(in);
  in->roping = LV_ROPING_2TO1;
  in->rope.length = 23.0;
  in->car.mass = in->counterweight.mass = 94.0;
  in->car.has_pulley = in->counterweight.has_pulley = true;
  in->car.pulley.radius = in->counterweight.pulley.radius = 0.08;
  in->car.pulley.inertia = in->counterweight.pulley.inertia = 0.0029;
  in->sheave.radius = 0.08;
  in->sheave.inertia = 0.3385;
  in->sheave.height_above_anchors = 0.5;
  in->has_travel = false;
}

void bench_modal_2to1(void) {
  lv_installation in;
  lab_rig(&in);
  lv_modal_options o = lv_modal_options_default();
  o.count = 8;
  lv_sweep s;
  lv_error e;
  double t0 = bench_cpu();
  lv_status st = lv_modal_sweep(&in, LV_SWEEP_BY_CAR_ROPE, 0.05, 10.95, 1000, &o, &s, &e);
  double t = bench_cpu() - t0;
  if (st != LV_OK) {
    printf("2:1 sweep failed: %s\n", e.message);
    return;
  }
  double ftop = 0;
  for (size_t p = 0; p < s.n_points; p++) ftop = ftop > s.frequency_hz[p * 8 + 7] ? ftop : s.frequency_hz[p * 8 + 7];
  printf("2:1 DPM sweep, 1000 positions x 8 modes (lab rig, 5 bodies, 4 spans): %.4f s "
         "(target < 0.2 s)\n", t);
  /* baseline on 50 positions, scaled to 1000 */
  t0 = bench_cpu();
  size_t found = 0, exact = 0;
  for (int p = 0; p < 50; p++) {
    lv_position pos;
    lv_network net;
    lv_position_from_car_rope(&in, 0.05 + 10.9 * p / 49.0, &pos, &e);
    lv_network_build(&in, &pos, &net, &e);
    found += bench_sign_change_scan(&net, ftop, 0.05);
  }
  double tb = (bench_cpu() - t0) * 1000.0 / 50.0;
  for (int p = 0; p < 50; p++) { /* the true number (Wittrick-Williams), not timed */
    lv_position pos;
    lv_network net;
    size_t c = 0;
    lv_position_from_car_rope(&in, 0.05 + 10.9 * p / 49.0, &pos, &e);
    lv_network_build(&in, &pos, &net, &e);
    lv_modal_dpm_count_below(&net, 2 * M_PI * ftop, &c, &e);
    exact += c - 1; /* minus the rigid-body mode */
  }
  printf("  baseline (sign-change scan, 0.05 Hz grid to %.0f Hz): %.3f s, %.0fx slower;\n"
         "  it found %zu of the %zu frequencies at 50 positions, none beyond the grid accuracy\n",
         ftop, tb, tb / t, found, exact);
  /* the same sweep by FE, 40 elements per span (165 DOFs) */
  o.model = LV_MODAL_FE;
  o.elements = 40;
  lv_sweep f;
  t0 = bench_cpu();
  st = lv_modal_sweep(&in, LV_SWEEP_BY_CAR_ROPE, 0.05, 10.95, 1000, &o, &f, &e);
  double tf = bench_cpu() - t0;
  if (st == LV_OK) {
    double dev = 0.0;
    for (size_t p = 0; p < f.n_points; p++)
      for (size_t i = 1; i < 8; i++) {
        double a = f.frequency_hz[p * 8 + i], b = s.frequency_hz[p * 8 + i];
        dev = fmax(dev, fabs(a - b) / b);
      }
    printf("  FE sweep, 40 elements per span (165 DOFs), same positions: %.3f s, %.0fx slower,\n"
           "  largest relative deviation from the DPM %.1e\n", tf, tf / t, dev);
    lv_modal_sweep_free(&f);
  }
  lv_modal_sweep_free(&s);
}
