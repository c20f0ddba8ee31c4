/* The LPM/FE moving-rope model (mechanics.c, docs/model-travel.md) as a
 * model of the travel runner (runner.h): its table of operations. */
#include <math.h>
#include <stdlib.h>

#include "travel_internal.h"

typedef struct {
  trv_mech mech;
  const lv_installation *inst; /* the runner's, alive for the run */
  int masses;
  double *qdd; /* nd scratch of sample */
} lpm;

static void lpm_free(void *mv) {
  lpm *m = mv;
  if (!m) return;
  trv_mech_free(&m->mech);
  free(m->qdd);
  free(m);
}

static lv_status lpm_create(const lv_installation *inst, const lv_travel_options *opt,
                            void **out, trv_model_info *info, lv_travel_summary *sum,
                            lv_error *err) {
  *out = NULL;
  lpm *m = calloc(1, sizeof *m);
  if (!m) return lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory");
  m->inst = inst;
  m->masses = opt->masses;
  lv_status st = trv_mech_init(&m->mech, inst, opt->masses, inst->travel.from_car_rope, err);
  if (st == LV_OK &&
      (!(inst->travel.to_car_rope > 0.0) || !(inst->travel.to_car_rope < inst->rope.length)))
    st = lv_error_at(err, LV_ERR_INPUT, "", 0, "travel.to_car_rope",
                     "%g m must be in the open interval (0, %g) m", inst->travel.to_car_rope,
                     inst->rope.length);
  if (st == LV_OK && opt->modal_damping) {
    double r0, r1;
    trv_modal_travel_range(inst, &r0, &r1);
    if ((st = trv_mech_modal_init(&m->mech, inst, r0, r1, err)) == LV_OK) {
      lv_travel_modal_info mi;
      trv_modal_table_info(m->mech.modal, &mi);
      sum->modal_nodes = mi.nodes;
      sum->modal_interp_error = mi.max_interp_error;
    }
  }
  if (st == LV_OK && !(m->qdd = malloc(m->mech.ndof * sizeof *m->qdd)))
    st = lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory");
  if (st != LV_OK) {
    lpm_free(m);
    return st;
  }
  *info = (trv_model_info){.nd = m->mech.ndof,
                           .sheave = 0,
                           .radius = m->mech.radius,
                           .shaft_inertia = trv_shaft_inertia_1to1(inst),
                           .large = opt->masses > LV_TRAVEL_ERK_MAX_MASSES};
  *out = m;
  return LV_OK;
}

static lv_status lpm_equilibrium(void *mv, double *q0, double *torque, lv_error *err) {
  (void)err;
  lpm *m = mv;
  trv_mech_static(&m->mech, 0.0, q0, torque);
  return LV_OK;
}

/* Point dampers at qd, and the modal damping's power of the trv_mech_accel
 * call just made at the same state. */
static double dissipation_power(const trv_mech *m, const double *qd) {
  const size_t n = m->n;
  const double vc = qd[0] - qd[n], vw = -qd[0] - qd[2 * n];
  return m->c_sheave * qd[0] * qd[0] +
         (m->side[0].damper * vc + lv_guide_friction_force(m->side[0].friction, vc)) * vc +
         (m->side[1].damper * vw + lv_guide_friction_force(m->side[1].friction, vw)) * vw +
         m->modal_power;
}

static int lpm_accel(void *mv, const double *q, const double *qd, double tau, double *qdd,
                     double *power) {
  lpm *m = mv;
  if (trv_mech_accel(&m->mech, q, qd, tau, qdd, NULL) != 0) return -1;
  *power = dissipation_power(&m->mech, qd);
  return 0;
}

/* The accelerations are the dense output's when given, else from the
 * mechanics at (q, qd, tau); the energies in one pass over the elements. */
static void lpm_sample(void *mv, const double *q, const double *qd, const double *qdd, double tau,
                       trv_sample *s) {
  lpm *m = mv;
  const size_t n = m->mech.n;
  if (!qdd) {
    trv_mech_accel(&m->mech, q, qd, tau, m->qdd, NULL);
    qdd = m->qdd;
  }
  trv_energy en;
  trv_mech_energy(&m->mech, q, qd, &en);
  s->car_rope = m->mech.side[0].l0 - q[0];
  s->counterweight_rope = m->mech.side[1].l0 + q[0];
  s->v_car = qd[0] - qd[n];
  s->v_cw = -qd[0] - qd[2 * n];
  s->a_car = qdd[0] - qdd[n];
  s->a_cw = -qdd[0] - qdd[2 * n];
  s->a_sheave = qdd[0];
  s->kinetic = en.kinetic;
  s->gravity = en.gravity;
  s->strain = en.strain;
}

/* The fastest rope mode for the explicit method's step cap: the highest
 * linearised frequency at both ends of the travel. */
static lv_status lpm_max_frequency(void *mv, double *w_max, lv_error *err) {
  lpm *m = mv;
  const lv_installation *inst = m->inst;
  double f[2 * (LV_TRAVEL_ERK_MAX_MASSES + 1) + 1];
  if (m->masses > LV_TRAVEL_ERK_MAX_MASSES)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "integrator",
                       "the explicit method is for N <= %d rope nodes (%d given): the rope modes "
                       "of finer models make it stability-limited; use bdf",
                       LV_TRAVEL_ERK_MAX_MASSES, m->masses);
  const double pos[2] = {inst->travel.from_car_rope, inst->travel.to_car_rope};
  *w_max = 0.0;
  for (int k = 0; k < 2; k++) {
    lv_status st = lv_travel_linear_frequencies(inst, m->masses, pos[k], f, err);
    if (st != LV_OK) return st;
    *w_max = fmax(*w_max, 2.0 * M_PI * f[2 * (m->masses + 1)]);
  }
  return LV_OK;
}

/* The structured preconditioner of bdf-gmres and bdf-structured (precond.c). */
static void *lpm_prec_create(void *mv, const trv_system *sys) {
  lpm *m = mv;
  return trv_prec_create(&m->mech, sys);
}
static void lpm_prec_free(void *p) { trv_prec_free(p); }

const trv_model_ops trv_lpm_ops = {
    .name = "lpm",
    .create = lpm_create,
    .free = lpm_free,
    .equilibrium = lpm_equilibrium,
    .accel = lpm_accel,
    .sample = lpm_sample,
    .scales = NULL, /* the runner's static-stretch rule */
    .max_frequency = lpm_max_frequency,
    .prec_create = lpm_prec_create,
    .prec_free = lpm_prec_free,
    .prec_setup = trv_prec_setup,
    .prec_solve = trv_prec_solve,
};
