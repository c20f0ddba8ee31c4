/* The LPM/FE moving-rope model on any rope network (netmech.h,
 * docs/model-travel-network.md) as a model of the travel runner (runner.h):
 * its table of operations. The builder of the installation's reeving gives
 * the network at the start position; the model's coordinates are the
 * network's (rotations as rim displacements) followed by every span's
 * interior nodes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/network.h"
#include "network_model.h"
#include "runner.h"

void trv_network_free(trv_network *m) {
  if (!m) return;
  nm_free(&m->mech);
  free(m->qdd);
  free(m);
}

/* The network at car_rope, with the message's key when the position is bad. */
static lv_status network_at(const lv_installation *inst, double car_rope, const char *key,
                            lv_network *net, lv_position *pos, lv_error *err) {
  lv_status st = lv_position_from_car_rope(inst, car_rope, pos, err);
  if (st != LV_OK) {
    if (err && key) snprintf(err->key, sizeof err->key, "%s", key);
    return st;
  }
  return lv_network_build(inst, pos, net, err);
}

static lv_status masses_check(int masses, lv_error *err) {
  if (masses >= 0 && masses <= LV_TRAVEL_MAX_MASSES) return LV_OK;
  return lv_error_at(err, LV_ERR_INPUT, "", 0, "lpm-masses", "%d must be in 0..%d", masses,
                     LV_TRAVEL_MAX_MASSES);
}

/* J of the inextensible system referred to the shaft: the coordinates'
 * masses and every span's rope moving at the rigid speed of its end 0
 * (contact plus feed), per unit rim speed, times r^2. */
static double shaft_inertia(const nm_mech *m, const double *rate, double radius) {
  double j = 0.0;
  for (size_t c = 0; c < m->nc; c++) j += m->mass[c] * rate[c] * rate[c];
  for (size_t k = 0; k < m->ns; k++) {
    const nm_span *s = &m->span[k];
    double v = 0.0;
    const int ends[2] = {NM_X0, NM_F0};
    for (int e = 0; e < 2; e++)
      for (int t = 0; t < s->map[ends[e]].n; t++)
        v += s->map[ends[e]].coef[t] * rate[s->map[ends[e]].coord[t]];
    j += s->mu * s->l0 * v * v;
  }
  return j * radius * radius;
}

lv_status trv_network_create(const lv_installation *inst, int masses, bool modal_damping,
                             trv_network **out, lv_error *err) {
  *out = NULL;
  lv_status st = masses_check(masses, err);
  if (st != LV_OK) return st;
  trv_network *m = calloc(1, sizeof *m);
  if (!m) return lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory");
  m->inst = inst;
  m->masses = masses;
  lv_network net;
  lv_position pos;
  st = network_at(inst, inst->travel.to_car_rope, "travel.to_car_rope", &net, &pos, err);
  if (st == LV_OK)
    st = network_at(inst, inst->travel.from_car_rope, "travel.from_car_rope", &net, &pos, err);
  if (st == LV_OK) st = nm_init(&m->mech, &net, masses, inst->gravity, err);
  if (st == LV_OK) nm_set_guide_friction(&m->mech, inst);
  if (st == LV_OK) st = nm_rigid_mode(&m->mech, m->rate, err);
  if (st == LV_OK) {
    m->car_rope0 = pos.car_rope;
    m->cw_rope0 = pos.counterweight_rope;
    m->radius = m->mech.radius[m->mech.sheave];
  }
  if (st == LV_OK && modal_damping) {
    double r0, r1;
    trv_network_travel_range(m, &r0, &r1);
    st = nm_modal_build(&m->mech, inst, r0, r1, LV_TRAVEL_MODAL_TOL, &m->mech.modal, err);
  }
  if (st == LV_OK && !(m->qdd = malloc(m->mech.ndof * sizeof *m->qdd)))
    st = lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory");
  if (st != LV_OK) {
    trv_network_free(m);
    return st;
  }
  *out = m;
  return LV_OK;
}

/* The travel plus 5 % (at least 1 % of the position range) for overshoot,
 * kept inside the rope; car_rope = car_rope0 - rate_car * rho. */
void trv_network_travel_range(const trv_network *m, double *rho_min, double *rho_max) {
  const lv_installation *inst = m->inst;
  lv_position p0, p1;
  lv_error e;
  /* the valid range of car_rope: probe the position functions at the ends */
  const double sum = lv_installation_hoist_sum(inst), from = inst->travel.from_car_rope;
  const double a = fmin(from, inst->travel.to_car_rope), b = fmax(from, inst->travel.to_car_rope);
  const double mg = fmax(0.05 * (b - a), 0.01 * sum);
  double lo = fmax(a - mg, 0.5 * a), hi = fmin(b + mg, b + 0.5 * (sum - b));
  /* a position range narrower than (0, sum) (compensation): stay inside it */
  while (lv_position_from_car_rope(inst, lo, &p0, &e) != LV_OK && lo < a) lo = 0.5 * (lo + a);
  while (lv_position_from_car_rope(inst, hi, &p1, &e) != LV_OK && hi > b) hi = 0.5 * (hi + b);
  const double rc = m->rate[m->mech.car];
  const double r_a = (from - hi) / rc, r_b = (from - lo) / rc;
  *rho_min = fmin(r_a, r_b);
  *rho_max = fmax(r_a, r_b);
}

lv_status trv_network_mechanics_at(const lv_installation *inst, int masses, double car_rope,
                                   nm_mech *m, lv_error *err) {
  lv_network net;
  lv_position pos;
  memset(m, 0, sizeof *m);
  lv_status st = network_at(inst, car_rope, "car_rope", &net, &pos, err);
  if (st == LV_OK) st = masses_check(masses, err);
  if (st == LV_OK) st = nm_init(m, &net, masses, inst->gravity, err);
  return st;
}

lv_status trv_network_at_rest(const lv_installation *inst, int masses, double car_rope,
                              double *torque, double *freq_hz, size_t *ndof, lv_error *err) {
  nm_mech m;
  lv_status st = trv_network_mechanics_at(inst, masses, car_rope, &m, err);
  if (st != LV_OK) {
    nm_free(&m);
    return st;
  }
  double *q = calloc(m.ndof, sizeof *q), force = 0.0, qf[NM_MAXC] = {0};
  if (!q) st = lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory");
  if (st == LV_OK) st = nm_static(&m, q, &force, err);
  if (st == LV_OK && freq_hz) {
    qf[m.sheave] = force;
    st = nm_linear_frequencies(&m, q, qf, freq_hz, err);
  }
  if (st == LV_OK && torque) *torque = force * m.radius[m.sheave];
  if (ndof) *ndof = m.ndof;
  free(q);
  nm_free(&m);
  return st;
}

/* ---- the table of operations ---------------------------------------- */

static void net_free(void *mv) { trv_network_free(mv); }

static lv_status net_create(const lv_installation *inst, const lv_travel_options *opt,
                            void **out, trv_model_info *info, lv_travel_summary *sum,
                            lv_error *err) {
  trv_network *m = NULL;
  lv_status st = trv_network_create(inst, opt->masses, opt->modal_damping, &m, err);
  if (st != LV_OK) return st;
  if (m->mech.modal) {
    lv_travel_modal_info mi;
    trv_modal_table_info(m->mech.modal, &mi);
    sum->modal_nodes = mi.nodes;
    sum->modal_interp_error = mi.max_interp_error;
  }
  memset(info, 0, sizeof *info);
  info->nd = m->mech.ndof;
  info->sheave = (size_t)m->mech.sheave;
  info->radius = m->radius;
  info->shaft_inertia = shaft_inertia(&m->mech, m->rate, m->radius);
  info->large = opt->masses > LV_TRAVEL_ERK_MAX_MASSES;
  /* every rotation but the sheave: its angular speed as an extra column */
  for (size_t c = 0; c < m->mech.nc && m->n_extra < LV_TRAVEL_MAX_EXTRA; c++) {
    if (m->mech.translation[c] || (int)c == m->mech.sheave) continue;
    char *name = m->extra_name[m->n_extra];
    size_t j = (size_t)snprintf(name, sizeof m->extra_name[0], "omega_");
    for (const char *p = m->mech.names[c]; *p && j + 1 < sizeof m->extra_name[0]; p++)
      name[j++] = *p == ' ' ? '_' : *p;
    name[j] = 0;
    m->extra[m->n_extra] = (int)c;
    info->extra_name[m->n_extra++] = name;
  }
  info->n_extra = m->n_extra;
  *out = m;
  return LV_OK;
}

static lv_status net_equilibrium(void *mv, double *q0, double *torque, lv_error *err) {
  trv_network *m = mv;
  double force = 0.0;
  lv_status st = nm_static(&m->mech, q0, &force, err);
  if (st == LV_OK) *torque = force * m->radius;
  return st;
}

static int net_accel(void *mv, const double *q, const double *qd, double tau, double *qdd,
                     double *power) {
  trv_network *m = mv;
  const nm_mech *mm = &m->mech;
  double qf[NM_MAXC] = {0};
  qf[mm->sheave] = tau / m->radius;
  if (nm_accel(&m->mech, q, qd, qf, qdd, NULL) != 0) return -1;
  double p = mm->modal_power;
  for (size_t c = 0; c < mm->nc; c++)
    p += (mm->damper[c] * qd[c] + lv_guide_friction_force(mm->friction[c], qd[c])) * qd[c];
  *power = p;
  return isfinite(qdd[mm->sheave]) ? 0 : 1;
}

static void net_sample(void *mv, const double *q, const double *qd, const double *qdd, double tau,
                       trv_sample *s) {
  trv_network *m = mv;
  const nm_mech *mm = &m->mech;
  if (!qdd) {
    double qf[NM_MAXC] = {0};
    qf[mm->sheave] = tau / m->radius;
    nm_accel(&m->mech, q, qd, qf, m->qdd, NULL);
    qdd = m->qdd;
  }
  nm_energy en;
  nm_energy_at(&m->mech, q, qd, &en);
  const double rho = q[mm->sheave];
  s->car_rope = m->car_rope0 - m->rate[mm->car] * rho;
  s->counterweight_rope = m->cw_rope0 - m->rate[mm->cw] * rho; /* rate: its rise per rho */
  s->v_car = qd[mm->car];
  s->v_cw = qd[mm->cw];
  s->a_car = qdd[mm->car];
  s->a_cw = qdd[mm->cw];
  s->a_sheave = qdd[mm->sheave];
  s->kinetic = en.kinetic;
  s->gravity = en.gravity;
  s->strain = en.strain;
  for (size_t i = 0; i < m->n_extra; i++) s->extra[i] = qd[m->extra[i]] / mm->radius[m->extra[i]];
}

/* The fastest rope mode for the explicit method's step cap: the highest
 * linearised frequency at both ends of the travel. */
static lv_status net_max_frequency(void *mv, double *w_max, lv_error *err) {
  trv_network *m = mv;
  if (m->masses > LV_TRAVEL_ERK_MAX_MASSES)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "integrator",
                       "the explicit method is for N <= %d rope nodes (%d given): the rope modes "
                       "of finer models make it stability-limited; use bdf",
                       LV_TRAVEL_ERK_MAX_MASSES, m->masses);
  const double ends[2] = {m->inst->travel.from_car_rope, m->inst->travel.to_car_rope};
  double *f = malloc(m->mech.ndof * sizeof *f);
  if (!f) return lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory");
  lv_status st = LV_OK;
  *w_max = 0.0;
  for (int k = 0; k < 2 && st == LV_OK; k++) {
    size_t nd = 0;
    st = trv_network_at_rest(m->inst, m->masses, ends[k], NULL, f, &nd, err);
    if (st == LV_OK) *w_max = fmax(*w_max, 2.0 * M_PI * f[nd - 1]);
  }
  free(f);
  return st;
}

void *trv_network_prec_create(void *model, const trv_system *sys);
void trv_network_prec_free(void *prec);
int trv_network_prec_setup(double t, N_Vector y, N_Vector fy, sunbooleantype jok,
                           sunbooleantype *jcur, double gamma, void *prec);
int trv_network_prec_solve(double t, N_Vector y, N_Vector fy, N_Vector r, N_Vector z,
                           double gamma, double delta, int lr, void *prec);

const trv_model_ops trv_network_ops = {
    .name = "lpm",
    .create = net_create,
    .free = net_free,
    .equilibrium = net_equilibrium,
    .accel = net_accel,
    .sample = net_sample,
    .scales = NULL, /* the runner's static-stretch rule */
    .max_frequency = net_max_frequency,
    .prec_create = trv_network_prec_create,
    .prec_free = trv_network_prec_free,
    .prec_setup = trv_network_prec_setup,
    .prec_solve = trv_network_prec_solve,
};
