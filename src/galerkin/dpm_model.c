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
  bool reduced; /* quasi-static fast modes: the runner's q is [rho, a_S] */
  double qdd[LV_GALERKIN_MAX_MODES + 1]; /* scratch of sample */
  double q[LV_GALERKIN_MAX_MODES + 1], qd[LV_GALERKIN_MAX_MODES + 1]; /* full, of sample */
} dpm;

void gk_dpm_table_range(const lv_installation *inst, double *lo, double *hi) {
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

/* Lowest and highest tracked frequency (rad/s) of every mode over the
 * table's nodes. */
static int mode_ranges(const lv_galerkin_table *tab, double *w_lo, double *w_hi) {
  const gk_layout *L = gk_table_layout(tab);
  const double *x;
  const size_t nodes = gk_table_nodes(tab, &x);
  double *val = malloc(2 * L->len * sizeof *val);
  if (!val) return -1;
  for (size_t k = 0; k < L->m; k++) w_lo[k] = INFINITY, w_hi[k] = 0.0;
  for (size_t i = 0; i < nodes; i++) {
    if (gk_table_eval(tab, x[i], val, val + L->len) != 0) continue;
    for (size_t k = 0; k < L->m; k++) {
      const double w = fabs(val[gk_w(L) + k]);
      w_lo[k] = fmin(w_lo[k], w);
      w_hi[k] = fmax(w_hi[k], w);
    }
  }
  free(val);
  return 0;
}

/* The highest frequency (Hz) the drive puts into the mechanics: every
 * ripple order at the rated speed (shaft rotation f_m = v / (2 pi r) on the
 * 1:1 rig, electrical orders times the pole pairs), the speed loop's
 * bandwidth and, with a discrete controller, its sample rate (the held
 * voltages step there). The profile itself is jerk-limited (content at
 * jerk / acceleration, ~2 Hz). The current loop only filters what the
 * speed loop asks for. */
static double drive_excitation_hz(const lv_installation *inst, bool ripple) {
  double f = inst->has_control ? inst->control.speed_bandwidth : LV_DRIVE_DEFAULT_SPEED_BANDWIDTH;
  const double fm = fabs(inst->travel.speed) / (2.0 * M_PI * inst->sheave.radius);
  for (size_t i = 0; ripple && i < inst->n_ripple; i++) {
    const lv_ripple_term *rt = &inst->ripple[i];
    const double per = rt->reference == LV_RIPPLE_ELECTRICAL ? (double)inst->motor.pole_pairs : 1.0;
    f = fmax(f, fabs(rt->order) * per * fm);
  }
  if (inst->has_control && inst->control.sample_rate > 0.0)
    f = fmax(f, inst->control.sample_rate);
  return f;
}

/* The quasi-static rule (docs/model-travel-dpm.md section 8): in the order
 * of their lowest frequency over the travel, a mode is fast when that
 * lowest frequency exceeds factor times the highest excitation, which is
 * the drive's (drive_excitation_hz) or the highest frequency any dynamic
 * mode reaches (the dynamic modes load the fast ones through the coupling
 * terms). What the reduction drops is a fast mode's dynamic response:
 * forced at omega_e by the modal force f_k (unit modal mass) its
 * acceleration is f_k r^2 / (1 - r^2), r = omega_e / omega_k, at most
 * f_k / (factor^2 - 1) (1/8 of f_k for the default 3) at the highest line
 * and less at the lower ones. Once one mode is fast, every mode above it
 * is. */
static int fast_modes(const lv_galerkin_table *tab, const lv_installation *inst, bool ripple,
                      double factor, bool *fast) {
  const size_t m = gk_table_layout(tab)->m;
  double lo[LV_GALERKIN_MAX_MODES], hi[LV_GALERKIN_MAX_MODES];
  for (size_t k = 0; k < m; k++) fast[k] = false;
  if (!(factor > 0.0)) return 0;
  if (mode_ranges(tab, lo, hi) != 0) return -1;
  double we = 2.0 * M_PI * drive_excitation_hz(inst, ripple);
  bool done[LV_GALERKIN_MAX_MODES] = {false};
  for (size_t c = 0; c < m; c++) {
    size_t k = m;
    for (size_t j = 0; j < m; j++)
      if (!done[j] && (k == m || lo[j] < lo[k])) k = j;
    done[k] = true;
    if (lo[k] > factor * we) {
      for (size_t j = 0; j < m; j++) fast[j] = fast[j] || !done[j] || j == k;
      return 0;
    }
    we = fmax(we, hi[k]);
  }
  return 0;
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
  *out = NULL;
  if (!(opt->quasi_static >= 0.0) || !isfinite(opt->quasi_static))
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "quasi_static", "%g must be >= 0 (0: exact)",
                       opt->quasi_static);
  const double lt = inst->rope.length, l0 = inst->travel.from_car_rope;
  if (!(l0 > 0.0 && l0 < lt) || !(inst->travel.to_car_rope > 0.0 && inst->travel.to_car_rope < lt))
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "travel",
                       "from_car_rope %g m and to_car_rope %g m must be in (0, %g) m", l0,
                       inst->travel.to_car_rope, lt);
  dpm *m = calloc(1, sizeof *m);
  if (!m) return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  double lo, hi;
  gk_dpm_table_range(inst, &lo, &hi);
  lv_status st = lv_galerkin_table_build(inst, opt->modes, l0, lo, hi, opt->table_tol, &m->tab, err);
  if (st == LV_OK) st = gk_mech_init(&m->mech, inst, m->tab, l0, opt->modal_damping, err);
  bool fast[LV_GALERKIN_MAX_MODES];
  if (st == LV_OK && fast_modes(m->tab, inst, opt->ripple, opt->quasi_static, fast) != 0)
    st = lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  if (st == LV_OK) st = gk_mech_set_fast(&m->mech, fast, err);
  if (st != LV_OK) {
    dpm_free(m);
    return st;
  }
  m->reduced = m->mech.nf > 0;
  sum->quasi_static_modes = m->mech.nf;
  *info = (trv_model_info){.nd = 1 + m->mech.ns,
                           .sheave = 0,
                           .radius = m->mech.radius,
                           .shaft_inertia = trv_shaft_inertia_1to1(inst),
                           .large = false};
  *out = m;
  return LV_OK;
}

static lv_status dpm_equilibrium(void *mv, double *q0, double *torque, lv_error *err) {
  dpm *m = mv;
  const int rc = m->reduced ? gk_mech_static_reduced(&m->mech, 0.0, q0, torque)
                            : gk_mech_static(&m->mech, 0.0, q0, torque);
  if (rc != 0) return lv_error_set(err, LV_ERR_NUMERIC, "galerkin: no static equilibrium");
  return LV_OK;
}

/* The energies are cheap here (the assembly computes the pieces anyway) and
 * the dissipation power is needed for the balance. */
static int dpm_accel(void *mv, const double *q, const double *qd, double tau, double *qdd,
                     double *power) {
  dpm *m = mv;
  gk_energy en;
  const int rc = m->reduced ? gk_mech_accel_reduced(&m->mech, q, qd, tau, qdd, NULL, NULL, NULL, &en)
                            : gk_mech_accel(&m->mech, q, qd, tau, qdd, &en);
  if (rc != 0) return -1;
  *power = en.dissipation;
  return 0;
}

/* The accelerations come from the mechanics at (q, qd, tau) (the sample
 * needs the assembly's end-body quantities anyway), so the dense output's
 * qdd is not used, except by the reduced system (below). */
static void dpm_sample(void *mv, const double *q, const double *qd, const double *qdd, double tau,
                       trv_sample *s) {
  dpm *m = mv;
  gk_energy en;
  if (m->reduced && qdd) {
    /* the reduced system's sample from the dense output's accelerations: one
     * assembly without dM/dq and no solve (12 % of the lab n = 5 integration's
     * instructions; lab n = 5: a_car, a_cw equal those from the right-hand
     * side to 1.0e-6 / 1.3e-6 of the vibration RMS, the BDF interpolant's
     * error, below the model's 2.4e-5 against the exact model) */
    gk_mech_sample_reduced(&m->mech, q, qd, qdd, tau, &en);
    m->qdd[0] = qdd[0];
  } else if (m->reduced) {
    double sdd[LV_GALERKIN_MAX_MODES + 1];
    gk_mech_accel_reduced(&m->mech, q, qd, tau, sdd, m->q, m->qd, m->qdd, &en);
  } else {
    gk_mech_accel(&m->mech, q, qd, tau, m->qdd, &en);
  }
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

/* Fastest undamped mode for the ERK step cap (runner.h, max_frequency): the highest tracked modal
 * frequency at the table's nodes (the travel plus its margin). The Ritz
 * basis {rigid body, elastic modes} is spanned by exact eigenvectors of the
 * 1:1 system at the current lengths, so at rest the linearised Galerkin
 * system has exactly these frequencies (Rayleigh-Ritz on an invariant
 * subspace); the moving rope shifts them by terms of order v / c_wave
 * (below 1 % here) and the drive acts on the low rigid-body mode, both
 * well inside the factor 2 margin of the cap (src/travel/driver.c). Between nodes the
 * frequencies are smooth and monotone on the table's scale, so the node
 * maximum is the maximum to the table's tolerance. With quasi-static fast
 * modes only the dynamic ones count: the fast ones are algebraic. */
static lv_status dpm_max_frequency(void *mv, double *w_max, lv_error *err) {
  dpm *m = mv;
  double lo[LV_GALERKIN_MAX_MODES], hi[LV_GALERKIN_MAX_MODES];
  if (mode_ranges(m->tab, lo, hi) != 0)
    return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  *w_max = 0.0;
  for (size_t j = 0; j < m->mech.L.m; j++) *w_max = fmax(*w_max, hi[j]);
  if (m->reduced) {
    *w_max = 0.0;
    for (size_t j = 0; j < m->mech.ns; j++) *w_max = fmax(*w_max, hi[m->mech.slow[j]]);
  }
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
