/* The travel runner with a model that is not one of the library's: a model
 * plugs in by its table of operations alone (src/travel/runner.h). The toy
 * model is a rigid shaft, J rho_ddot / r^2 = tau / r - F_load - c rho_dot
 * on the coordinate q[1] (the sheave, so that the drive link must follow
 * the index), and an uncoupled damped oscillator at rest on q[0]. Checked:
 * against the drive layer's own drive + rigid-load integration
 * (lv_drive_rigid_run, an independent CVODE loop), the energy balance of
 * the runner's accounting, the model's extra columns in the result and the
 * CSV, and the refusals (structured kinds without a preconditioner, erk
 * without a highest frequency, too many extra columns). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/liftvib.h"
#include "test_support.h"
#include "travel/runner.h"

typedef struct {
  double j;      /* kg m^2, shaft inertia */
  double r;      /* m, sheave radius */
  double load;   /* N m, load torque (> 0 resists lifting) */
  double visc;   /* N m s/rad */
  double l0;     /* m, car rope at the start */
  size_t n_extra;
} toy;

static toy toy_spec;

static lv_status toy_create(const lv_installation *inst, const lv_travel_options *opt, void **out,
                            trv_model_info *info, lv_travel_summary *sum, lv_error *err) {
  (void)opt;
  (void)sum;
  (void)err;
  toy *m = malloc(sizeof *m);
  if (!m) return LV_ERR_NOMEM;
  *m = toy_spec;
  m->r = inst->sheave.radius;
  m->l0 = inst->travel.from_car_rope;
  static const char *names[LV_TRAVEL_MAX_EXTRA + 1] = {"rho", "load_power"};
  *info = (trv_model_info){.nd = 2, .sheave = 1, .radius = m->r, .shaft_inertia = m->j,
                           .large = false, .n_extra = m->n_extra};
  for (size_t k = 0; k < m->n_extra && k < LV_TRAVEL_MAX_EXTRA; k++)
    info->extra_name[k] = names[k] ? names[k] : "x";
  *out = m;
  return LV_OK;
}

static void toy_free(void *m) { free(m); }

static lv_status toy_equilibrium(void *mv, double *q0, double *torque, lv_error *err) {
  (void)err;
  const toy *m = mv;
  q0[0] = q0[1] = 0.0;
  *torque = m->load;
  return LV_OK;
}

#define OSC_W 40.0 /* rad/s */
#define OSC_C 3.0  /* 1/s */

static int toy_accel(void *mv, const double *q, const double *qd, double tau, double *qdd,
                     double *power) {
  const toy *m = mv;
  const double mass = m->j / (m->r * m->r), c = m->visc / (m->r * m->r);
  qdd[0] = -OSC_W * OSC_W * q[0] - OSC_C * qd[0];
  qdd[1] = (tau / m->r - m->load / m->r - c * qd[1]) / mass;
  *power = c * qd[1] * qd[1] + OSC_C * qd[0] * qd[0];
  return 0;
}

static void toy_sample(void *mv, const double *q, const double *qd, const double *qdd,
                       double tau, trv_sample *s) {
  const toy *m = mv;
  double a[2];
  if (!qdd) {
    double p;
    toy_accel(mv, q, qd, tau, a, &p);
    qdd = a;
  }
  const double mass = m->j / (m->r * m->r);
  s->car_rope = m->l0 - q[1];
  s->counterweight_rope = q[1];
  s->v_car = qd[1];
  s->v_cw = -qd[1];
  s->a_car = qdd[1];
  s->a_cw = -qdd[1];
  s->a_sheave = qdd[1];
  s->kinetic = 0.5 * mass * qd[1] * qd[1] + 0.5 * qd[0] * qd[0];
  s->gravity = m->load / m->r * q[1]; /* the load as a potential */
  s->strain = 0.5 * OSC_W * OSC_W * q[0] * q[0];
  s->extra[0] = q[1];
  s->extra[1] = m->load / m->r * qd[1];
}

static lv_status toy_max_frequency(void *mv, double *w, lv_error *err) {
  (void)mv;
  (void)err;
  *w = OSC_W;
  return LV_OK;
}

static const trv_model_ops toy_ops = {.name = "toy",
                                      .create = toy_create,
                                      .free = toy_free,
                                      .equilibrium = toy_equilibrium,
                                      .accel = toy_accel,
                                      .sample = toy_sample,
                                      .max_frequency = toy_max_frequency};

typedef struct {
  lv_drive_profile prof;
  double spc;
} ref_ctx;

static double reference(double t, void *p) {
  const ref_ctx *c = p;
  lv_drive_car_motion mo;
  lv_drive_profile_car(&c->prof, t, &mo);
  return mo.speed * c->spc;
}

static void setup(lv_installation *in) {
  lv_installation_default(in);
  assert_true(in->control.sample_rate == 0.0); /* continuous control: both loops alike */
  toy_spec = (toy){.j = 40.0, .load = 120.0, .visc = 0.8, .n_extra = 2};
}

/* The runner with the toy against lv_drive_rigid_run with the same drive
 * (gains designed for the same J), reference and start (steady state
 * holding the load), both at rtol 1e-10: the shaft speed and the torque
 * agree to 1e-6 of their ranges over the whole travel. */
static void test_toy_vs_rigid_drive(void **state) {
  (void)state;
  lv_installation in;
  setup(&in);
  lv_travel_options o = lv_travel_options_default();
  o.rtol = 1e-10;
  o.rate = 512.0;
  o.integrator = LV_TRAVEL_INTEGRATOR_BDF;
  lv_travel_result r;
  lv_error e = {0};
  if (trv_runner_run(&toy_ops, &in, &o, &r, &e) != LV_OK) fail_msg("runner: %s", e.message);
  lv_drive_params par;
  ref_ctx rc;
  assert_int_equal(lv_drive_params_from_installation(&in, toy_spec.j, &par, &e), LV_OK);
  assert_int_equal(lv_drive_profile_from_installation(&in, &rc.prof, &e), LV_OK);
  rc.spc = lv_drive_shaft_per_car(&par);
  const lv_drive_rigid_load load = {toy_spec.j, toy_spec.load, toy_spec.visc};
  lv_drive_state st0;
  lv_drive_state_steady(&par, toy_spec.load, 0.0, &st0);
  lv_drive_rigid_sample *ref = calloc(r.n, sizeof *ref);
  assert_non_null(ref);
  if (lv_drive_rigid_run(&par, &load, reference, &rc, &st0, 0.0, 1.0 / o.rate, r.n, 1e-10, 1e-12,
                         ref, &e) != LV_OK)
    fail_msg("rigid run: %s", e.message);
  double dw = 0.0, dt = 0.0, wmax = 0.0, tmin = INFINITY, tmax = -INFINITY;
  for (size_t k = 0; k + 1 < r.n; k++) { /* the runner's last sample is at t_end exactly */
    assert_close(r.t[k], ref[k].t, 1e-12, 1e-12);
    dw = fmax(dw, fabs(r.omega_m[k] - ref[k].omega_m));
    dt = fmax(dt, fabs(r.torque[k] - ref[k].out.torque));
    wmax = fmax(wmax, fabs(ref[k].omega_m));
    tmin = fmin(tmin, ref[k].out.torque);
    tmax = fmax(tmax, ref[k].out.torque);
  }
  print_message("toy vs rigid drive: omega %.3g of %.3g rad/s, torque %.3g of %.3g N m\n", dw,
                wmax, dt, tmax - tmin);
  /* a drive reading q[0] (the oscillator at rest) would see no rotation */
  assert_true(wmax > 1.0 && tmax - tmin > 10.0);
  assert_true(dw < 1e-6 * wmax);
  assert_true(dt < 1e-6 * (tmax - tmin));
  assert_true(r.summary.energy_residual_rel < 1e-8);
  free(ref);
  lv_travel_result_free(&r);
}

/* The extra columns: named after the model's info, filled per sample, in
 * lv_travel_columns after the library's and in the CSV header; the energy
 * balance closes with ERK too (the model's max_frequency sets its cap). */
static void test_toy_extra_columns(void **state) {
  (void)state;
  lv_installation in;
  setup(&in);
  lv_travel_options o = lv_travel_options_default();
  o.integrator = LV_TRAVEL_INTEGRATOR_ERK;
  o.t_end = 4.0;
  lv_travel_result r;
  lv_error e = {0};
  if (trv_runner_run(&toy_ops, &in, &o, &r, &e) != LV_OK) fail_msg("runner: %s", e.message);
  assert_int_equal(r.n_extra, 2);
  const char *names[LV_TRAVEL_MAX_COLUMNS];
  const double *cols[LV_TRAVEL_MAX_COLUMNS];
  const size_t nc = lv_travel_columns(&r, names, cols);
  assert_int_equal(nc, 21);
  assert_string_equal(names[18], "energy_residual");
  assert_string_equal(names[19], "rho");
  assert_string_equal(names[20], "load_power");
  for (size_t k = 0; k < r.n; k++) {
    /* rho = l0 - (l0 - rho): rounding of l0 */
    assert_close(cols[19][k], in.travel.from_car_rope - r.car_rope[k], 1e-12, in.travel.from_car_rope);
    assert_close(cols[20][k], toy_spec.load / in.sheave.radius * r.v_car[k], 1e-12, 1e-12);
  }
  assert_true(r.summary.energy_residual_rel < 1e-8);
  const char *path = test_scratch_path("runner_toy.csv");
  assert_int_equal(lv_travel_write_csv(&r, path, 10, &e), LV_OK);
  FILE *fp = fopen(path, "r");
  assert_non_null(fp);
  char line[1024];
  assert_non_null(fgets(line, sizeof line, fp));
  fclose(fp);
  assert_non_null(strstr(line, ",energy_residual,rho,load_power"));
  lv_travel_result_free(&r);
}

/* The progress callback: called, non-decreasing, ending at 1 (every sample written). */
typedef struct {
  size_t calls;
  double last;
  int decreasing;
} progress_log;

static void log_progress(void *ctx, double f) {
  progress_log *p = ctx;
  if (f < p->last) p->decreasing = 1;
  p->last = f;
  p->calls++;
}

static void test_toy_progress(void **state) {
  (void)state;
  lv_installation in;
  setup(&in);
  lv_travel_options o = lv_travel_options_default();
  o.integrator = LV_TRAVEL_INTEGRATOR_ERK;
  o.t_end = 4.0;
  progress_log pl = {0};
  o.progress = log_progress;
  o.progress_ctx = &pl;
  lv_travel_result r;
  lv_error e = {0};
  if (trv_runner_run(&toy_ops, &in, &o, &r, &e) != LV_OK) fail_msg("runner: %s", e.message);
  assert_true(pl.calls > 10);
  assert_false(pl.decreasing);
  assert_true(pl.last == 1.0);
  lv_travel_result_free(&r);
}

/* The runner refuses what the model cannot do: a structured kind without a
 * preconditioner, erk without a highest frequency, more extra columns than
 * the result holds. */
static void test_toy_refusals(void **state) {
  (void)state;
  lv_installation in;
  setup(&in);
  lv_travel_options o = lv_travel_options_default();
  o.t_end = 0.1;
  lv_travel_result r;
  lv_error e = {0};
  o.integrator = LV_TRAVEL_INTEGRATOR_BDF_STRUCT;
  assert_int_equal(trv_runner_run(&toy_ops, &in, &o, &r, &e), LV_ERR_INPUT);
  assert_string_equal(e.key, "integrator");
  lv_travel_result_free(&r);
  trv_model_ops no_freq = toy_ops;
  no_freq.max_frequency = NULL;
  o.integrator = LV_TRAVEL_INTEGRATOR_ERK;
  e = (lv_error){0};
  assert_int_equal(trv_runner_run(&no_freq, &in, &o, &r, &e), LV_ERR_INPUT);
  assert_string_equal(e.key, "integrator");
  lv_travel_result_free(&r);
  o.integrator = LV_TRAVEL_INTEGRATOR_AUTO;
  toy_spec.n_extra = LV_TRAVEL_MAX_EXTRA + 1;
  e = (lv_error){0};
  assert_int_equal(trv_runner_run(&toy_ops, &in, &o, &r, &e), LV_ERR_INPUT);
  lv_travel_result_free(&r);
}

/* The border systems' small SPD solve: A = B B' + n I from random B, the
 * residual of the solution against the untouched copy; an indefinite matrix
 * is refused. */
static void test_small_spd_solve(void **state) {
  (void)state;
  unsigned seed = 7;
  for (size_t n = 1; n <= 13; n++) {
    double B[13 * 13], A[13 * 13], A0[13 * 13], x[13], b[13];
    for (size_t i = 0; i < n * n; i++) B[i] = 2.0 * rand_r(&seed) / RAND_MAX - 1.0;
    for (size_t i = 0; i < n; i++)
      for (size_t j = 0; j < n; j++) {
        double v = i == j ? (double)n : 0.0;
        for (size_t k = 0; k < n; k++) v += B[i * n + k] * B[j * n + k];
        A[i * n + j] = A0[i * n + j] = v;
      }
    for (size_t i = 0; i < n; i++) x[i] = b[i] = 2.0 * rand_r(&seed) / RAND_MAX - 1.0;
    assert_int_equal(trv_chol_solve(A, n, x), 0);
    for (size_t i = 0; i < n; i++) {
      double r = -b[i];
      for (size_t j = 0; j < n; j++) r += A0[i * n + j] * x[j];
      assert_true(fabs(r) <= 1e-13 * (double)n * n);
    }
  }
  double I[4] = {1.0, 2.0, 2.0, 1.0}, y[2] = {1.0, 1.0}; /* eigenvalues 3, -1 */
  assert_int_equal(trv_chol_solve(I, 2, y), -1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_toy_vs_rigid_drive),
      cmocka_unit_test(test_toy_extra_columns),
      cmocka_unit_test(test_toy_progress),
      cmocka_unit_test(test_toy_refusals),
      cmocka_unit_test(test_small_spd_solve),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
