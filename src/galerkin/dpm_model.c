/* The DPM Galerkin model (mech.c, table.c; docs/model-travel-dpm.md) as a
 * model of the travel runner (src/travel/runner.h: drive, the loop, BDF or
 * ERK, outputs and energy balance are the runner's): its table of
 * operations, and the static equilibrium on its own. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "galerkin_internal.h"
#include "travel/runner.h"

typedef struct {
  gk_mech mech;
  lv_galerkin_table *tab;
  double qdd[LV_GALERKIN_MAX_MODES + 1]; /* scratch of sample */
} dpm;

/* The table range: the travel plus a margin for overshoot and vibration. */
static void table_range(const lv_installation *inst, double *lo, double *hi) {
  const double lt = inst->rope.length;
  const double d = inst->has_travel ? inst->travel.from_car_rope - inst->travel.to_car_rope : 0.0;
  const double margin = fmax(0.05 * fabs(d), 0.01 * lt);
  *lo = fmin(0.0, d) - margin;
  *hi = fmax(0.0, d) + margin;
  const double l0 = inst->has_travel ? inst->travel.from_car_rope : 0.5 * lt;
  /* keep both sides at least 0.5 % of the rope long */
  *hi = fmin(*hi, l0 - 0.005 * lt);
  *lo = fmax(*lo, l0 - 0.995 * lt);
}

/* Fastest undamped mode for the ERK step cap (runner.h, max_frequency): the highest tracked modal
 * frequency at the table's nodes (the travel plus its margin). The Ritz
 * basis {rigid body, elastic modes} is spanned by exact eigenvectors of the
 * 1:1 system at the current lengths, so at rest the linearised Galerkin
 * system has exactly these frequencies (Rayleigh-Ritz on an invariant
 * subspace); the moving rope shifts them by terms of order v / c_wave
 * (below 1 % here) and the drive acts on the low rigid-body mode, both
 * well inside the factor 2 margin of the cap (src/travel/driver.c). Between nodes the
 * frequencies are smooth and monotone on the table's scale, so the node
 * maximum is the maximum to the table's tolerance. */
static double max_mode_omega(const lv_galerkin_table *tab) {
  const gk_layout *L = gk_table_layout(tab);
  const double *x;
  const size_t nodes = gk_table_nodes(tab, &x);
  double *val = malloc(2 * L->len * sizeof *val), w = 0.0;
  if (!val) return -1.0;
  for (size_t i = 0; i < nodes; i++) {
    if (gk_table_eval(tab, x[i], val, val + L->len) != 0) continue;
    for (size_t k = 0; k < L->m; k++) w = fmax(w, fabs(val[gk_w(L) + k]));
  }
  free(val);
  return w;
}

static void dpm_free(void *mv) {
  dpm *m = mv;
  if (!m) return;
  gk_mech_free(&m->mech);
  lv_galerkin_table_free(m->tab);
  free(m);
}

static lv_status dpm_create(const lv_installation *inst, const lv_travel_options *opt,
                            void **out, trv_model_info *info, lv_travel_summary *sum,
                            lv_error *err) {
  (void)sum;
  *out = NULL;
  const double lt = inst->rope.length, l0 = inst->travel.from_car_rope;
  if (!(l0 > 0.0 && l0 < lt) || !(inst->travel.to_car_rope > 0.0 && inst->travel.to_car_rope < lt))
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "travel",
                       "from_car_rope %g m and to_car_rope %g m must be in (0, %g) m", l0,
                       inst->travel.to_car_rope, lt);
  dpm *m = calloc(1, sizeof *m);
  if (!m) return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  double lo, hi;
  table_range(inst, &lo, &hi);
  lv_status st = lv_galerkin_table_build(inst, opt->modes, l0, lo, hi, opt->table_tol, &m->tab, err);
  if (st == LV_OK) st = gk_mech_init(&m->mech, inst, m->tab, l0, opt->modal_damping, err);
  if (st != LV_OK) {
    dpm_free(m);
    return st;
  }
  *info = (trv_model_info){.nd = m->mech.nd,
                           .sheave = 0,
                           .radius = m->mech.radius,
                           .shaft_inertia = trv_shaft_inertia_1to1(inst),
                           .large = false};
  *out = m;
  return LV_OK;
}

static lv_status dpm_equilibrium(void *mv, double *q0, double *torque, lv_error *err) {
  dpm *m = mv;
  if (gk_mech_static(&m->mech, 0.0, q0, torque) != 0)
    return lv_error_set(err, LV_ERR_NUMERIC, "galerkin: no static equilibrium");
  return LV_OK;
}

/* The energies are cheap here (the assembly computes the pieces anyway) and
 * the dissipation power is needed for the balance. */
static int dpm_accel(void *mv, const double *q, const double *qd, double tau, double *qdd,
                     double *power) {
  dpm *m = mv;
  gk_energy en;
  if (gk_mech_accel(&m->mech, q, qd, tau, qdd, &en) != 0) return -1;
  *power = en.dissipation;
  return 0;
}

/* The accelerations come from the mechanics at (q, qd, tau) (the sample
 * needs the assembly's end-body quantities anyway), so the dense output's
 * qdd is not used. */
static void dpm_sample(void *mv, const double *q, const double *qd, const double *qdd, double tau,
                       trv_sample *s) {
  (void)qdd;
  dpm *m = mv;
  gk_energy en;
  gk_mech_accel(&m->mech, q, qd, tau, m->qdd, &en);
  s->car_rope = m->mech.l0[0] - q[0];
  s->counterweight_rope = m->mech.l0[1] + q[0];
  s->v_car = en.v_car;
  s->v_cw = en.v_cw;
  s->a_car = en.a_car;
  s->a_cw = en.a_cw;
  s->a_sheave = m->qdd[0];
  s->kinetic = en.kinetic;
  s->gravity = en.gravity;
  s->strain = en.strain;
}

static lv_status dpm_max_frequency(void *mv, double *w_max, lv_error *err) {
  dpm *m = mv;
  *w_max = max_mode_omega(m->tab);
  if (*w_max < 0.0) return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  return LV_OK;
}

/* No structured preconditioner: bdf-gmres and bdf-structured are refused. */
const trv_model_ops gk_dpm_ops = {
    .name = "dpm",
    .create = dpm_create,
    .free = dpm_free,
    .equilibrium = dpm_equilibrium,
    .accel = dpm_accel,
    .sample = dpm_sample,
    .scales = NULL, /* the runner's static-stretch rule: rho's vibration and the modal
                       amplitudes (m sqrt(kg)) are of the size of the static stretch */
    .max_frequency = dpm_max_frequency,
};
