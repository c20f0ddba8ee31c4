/* Drive layer: cost of one right-hand-side evaluation of the drive (the
 * travel simulation's hot path) and of a whole lab-rig travel on a rigid
 * load, continuous controllers against a 10 kHz discrete controller (whose
 * integrator restarts at every sample are the price of the zero-order hold). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench.h"
#include "liftvib/liftvib.h"

void bench_drive(void); /* called by bench/main.c */

typedef struct {
  const lv_drive_profile *prof;
  double per_car;
} bref;

static double bref_fn(double t, void *user) {
  const bref *r = user;
  lv_drive_car_motion m;
  lv_drive_profile_car(r->prof, t, &m);
  return m.speed * r->per_car;
}

static void bench_rhs(const lv_drive_params *par) {
  lv_drive_state st, d;
  lv_drive_state_steady(par, 24.0, 6.0, &st);
  lv_drive_output o;
  const long n = 5000000;
  double sink = 0, t0 = bench_cpu();
  for (long i = 0; i < n; i++) {
    lv_drive_input in = {.t = 1e-6 * (double)i, .theta_m = 1e-3 * (double)i,
                         .omega_m = 6.0 + 1e-9 * (double)i, .omega_ref = 6.0};
    lv_drive_derivatives(par, &st, &in, &d, &o);
    sink += o.torque + d.i_q;
  }
  double t = bench_cpu() - t0;
  printf("lv_drive_derivatives (%zu ripple terms): %.1f ns/call (checksum %.3g)\n", par->n_ripple,
         1e9 * t / (double)n, sink);
}

static void bench_travel(const lv_drive_params *par, const lv_installation *in, const char *what) {
  lv_drive_profile prof;
  lv_error e;
  if (lv_drive_profile_from_installation(in, &prof, &e) != LV_OK) {
    printf("profile failed: %s\n", e.message);
    return;
  }
  const double r = in->sheave.radius;
  const double tau = r * in->gravity * (in->car.mass - in->counterweight.mass);
  lv_drive_state st0;
  lv_drive_state_steady(par, tau, 0.0, &st0);
  lv_drive_rigid_load load = {par->inertia, tau, 0.0};
  bref ref = {&prof, lv_drive_shaft_per_car(par)};
  const double dt = 1e-3;
  const size_t n = (size_t)(prof.total_time / dt) + 1;
  lv_drive_rigid_sample *out = malloc(n * sizeof *out);
  if (!out) return;
  double t0 = bench_cpu();
  lv_status s = lv_drive_rigid_run(par, &load, bref_fn, &ref, &st0, 0.0, dt, n, 1e-8, 1e-10, out, &e);
  double t = bench_cpu() - t0;
  if (s != LV_OK) {
    printf("%s: failed: %s\n", what, e.message);
  } else {
    double emax = 0, theta_ref = prof.distance * prof.direction * ref.per_car;
    for (size_t k = 0; k < n; k++) emax = fmax(emax, fabs(out[k].omega_ref - out[k].omega_m));
    printf("%s: %.1f s travel in %.3f s CPU; max speed error %.3g rad/s (%.3g mm/s car), "
           "final position error %.3g mm\n",
           what, prof.total_time, t, emax, 1e3 * emax / ref.per_car,
           1e3 * (out[n - 1].theta_m - theta_ref) / ref.per_car);
  }
  free(out);
}

void bench_drive(void) {
  lv_installation in;
  lv_installation_default(&in);
  double r = in.sheave.radius;
  double J = in.sheave.inertia +
             r * r * (in.car.mass + in.counterweight.mass + in.rope.linear_density * in.rope.length);
  lv_drive_params par;
  lv_error e;
  if (lv_drive_params_from_installation(&in, J, &par, &e) != LV_OK) {
    printf("drive params failed: %s\n", e.message);
    return;
  }
  bench_rhs(&par);
  bench_travel(&par, &in, "rigid lab trip, continuous control");
  lv_drive_params pd = par;
  pd.sample_period = 1e-4;
  bench_travel(&pd, &in, "rigid lab trip, discrete control at 10 kHz");
}
