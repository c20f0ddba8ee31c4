/* Non-stationary rope mechanics of 1:1 roping: mass matrix, gyroscopic and
 * transport terms, gravity, strain, dampers and the accelerations from
 * Lagrange's equations (docs/model-travel.md, sections 3-6), and the modal
 * damping of the lowest elastic modes (modal_damping.c, docs/model-damping.md).
 *
 * The mass matrix is [m_rr b^T; b T] with T block-diagonal tridiagonal (one
 * block per side): rho couples to every node, nodes only to neighbours. The
 * accelerations come from the Schur complement on rho in O(N). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/travel.h"
#include "travel_internal.h"

#define SIDE_ARRAYS 16

static void side_setup(trv_side *s, double *mem, size_t n) {
  double **arr[SIDE_ARRAYS] = {&s->ia, &s->ib, &s->gam, &s->b,   &s->td, &s->to,
                               &s->fw, &s->cw, &s->kw,  &s->dtw, &s->dv, &s->dtv,
                               &s->pv, &s->x,  &s->y,   &s->cp};
  for (size_t k = 0; k < SIDE_ARRAYS; k++) *arr[k] = mem + k * n;
  s->n = n;
  s->h = 1.0 / (double)n;
  const double h = s->h;
  for (size_t e = 0; e < n; e++) {
    double ya = 1.0 - h * (double)e, yb = 1.0 - h * (double)(e + 1);
    if (e + 1 == n) yb = 0.0;
    /* exact integrals of products of linear functions over the element */
    s->ia[e] = h / 6.0 * (2.0 * ya + yb);
    s->ib[e] = h / 6.0 * (ya + 2.0 * yb);
    s->gam[e] = (ya * ya * ya - yb * yb * yb) / 3.0;
  }
}

lv_status trv_mech_init(trv_mech *m, const lv_installation *inst, int masses, double car_rope0,
                        lv_error *err) {
  memset(m, 0, sizeof *m);
  if (inst->roping != LV_ROPING_1TO1)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "roping",
                       "the travel simulation supports 1:1 roping only (2:1 is planned)");
  if (masses < 0 || masses > LV_TRAVEL_MAX_MASSES)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "lpm-masses", "%d must be in 0..%d", masses,
                       LV_TRAVEL_MAX_MASSES);
  const double lt = inst->rope.length;
  if (!(car_rope0 > 0.0) || !(car_rope0 < lt))
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "car_rope",
                       "%g m must be in the open interval (0, %g) m", car_rope0, lt);
  const size_t n = (size_t)masses + 1;
  m->mem = calloc(2 * SIDE_ARRAYS * n + 2 * n, sizeof(double));
  if (!m->mem) return lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory");
  m->n = n;
  m->ndof = 1 + 2 * n;
  m->mu = inst->rope.linear_density;
  m->ea = inst->rope.axial_stiffness;
  m->g = inst->gravity;
  m->radius = inst->sheave.radius;
  m->m_sheave = inst->sheave.inertia / (m->radius * m->radius);
  m->c_sheave = inst->damping.sheave;
  trv_side *c = &m->side[0], *w = &m->side[1];
  side_setup(c, m->mem, n);
  side_setup(w, m->mem + SIDE_ARRAYS * n, n);
  m->fmodal = m->mem + 2 * SIDE_ARRAYS * n;
  c->kappa = 1.0;
  c->l0 = car_rope0;
  c->mass = inst->car.mass;
  c->damper = inst->damping.car_guides;
  c->friction = inst->damping.car_guide_friction;
  w->kappa = -1.0;
  w->l0 = lt - car_rope0;
  w->mass = inst->counterweight.mass;
  w->damper = inst->damping.counterweight_guides;
  w->friction = inst->damping.counterweight_guide_friction;
  return LV_OK;
}

void trv_mech_free(trv_mech *m) {
  if (!m) return;
  trv_modal_table_free(m->modal);
  m->modal = NULL;
  free(m->mem);
  m->mem = NULL;
}

lv_status trv_mech_modal_init(trv_mech *m, const lv_installation *inst, double rho_min,
                              double rho_max, lv_error *err) {
  trv_modal_table_free(m->modal);
  m->modal = NULL;
  return trv_modal_build(m, inst, rho_min, rho_max, LV_TRAVEL_MODAL_TOL, &m->modal, err);
}

/* One side: its share of m_rr and F_rho, its coupling column b, its
 * tridiagonal block (td, to) and its nodal forces fw. */
static void side_eval(const trv_mech *m, trv_side *s, double rho, double rhod, const double *w,
                      const double *v, double *mrr, double *frho, trv_energy *en) {
  const size_t n = s->n;
  const double h = s->h, kap = s->kappa, mu = m->mu, ea = m->ea, g = m->g, M = s->mass;
  const double l = s->l0 - kap * rho, ld = -kap * rhod;
  double *cw = s->cw, *kw = s->kw, *dtw = s->dtw, *dv = s->dv, *dtv = s->dtv, *pv = s->pv;
  memset(cw, 0, n * sizeof *cw);
  memset(kw, 0, n * sizeof *kw);
  memset(dtw, 0, n * sizeof *dtw);
  memset(dv, 0, n * sizeof *dv);
  memset(dtv, 0, n * sizeof *dtv);
  memset(pv, 0, n * sizeof *pv);
  double aw = 0, av = 0, wcw = 0, wcv = 0, wkw = 0, vdv = 0, vpv = 0;
  for (size_t e = 0; e < n; e++) {
    const double wa = e ? w[e - 1] : 0.0, wb = w[e];
    const double va = e ? v[e - 1] : 0.0, vb = v[e];
    const double dw = wb - wa, dvv = vb - va;
    const double gc = s->gam[e] / (h * h), ia = s->ia[e], ib = s->ib[e];
    const double sv = ia * va + ib * vb;
    /* node b (unknown index e) */
    cw[e] += gc * dw;
    kw[e] += dw / h;
    dtw[e] += dw / h * ib;
    dtv[e] += dvv / h * ib;
    dv[e] += sv / h;
    pv[e] += h / 6.0 * (va + 2.0 * vb);
    if (e) { /* node a (unknown index e - 1); node 0 is the fixed contact */
      cw[e - 1] -= gc * dw;
      kw[e - 1] -= dw / h;
      dtw[e - 1] += dw / h * ia;
      dtv[e - 1] += dvv / h * ia;
      dv[e - 1] -= sv / h;
      pv[e - 1] += h / 6.0 * (2.0 * va + vb);
    }
    wcw += gc * dw * dw;
    wcv += gc * dw * dvv;
    wkw += dw * dw / h;
    vdv += dvv * sv / h;
    vpv += h / 3.0 * (va * va + va * vb + vb * vb);
    const double aj = (e + 1 == n) ? 0.5 * h : h; /* int phi_j of node e+1 */
    aw += aj * wb;
    av += aj * vb;
  }
  /* mass matrix entries */
  const double m_rr = mu * (l + 2.0 * aw + wcw / l) + M;
  for (size_t j = 0; j < n; j++) {
    const double aj = (j + 1 == n) ? 0.5 * h : h;
    s->b[j] = -kap * mu * (l * aj + dtw[j]);
    s->td[j] = mu * l * ((j + 1 == n) ? h / 3.0 : 2.0 * h / 3.0);
    s->to[j] = mu * l * h / 6.0; /* (j, j+1); the last is unused */
  }
  s->b[n - 1] -= kap * M;
  s->td[n - 1] += M;
  /* rho equation: -dV/drho - (Mdot qd - dT/drho)_rho */
  const double mrr_dot = mu * (ld + 2.0 * av + 2.0 * wcv / l - wcw * ld / (l * l));
  const double mrw_dot_v = -kap * mu * (ld * av + vdv);
  const double dt_drho = -kap * 0.5 * mu * (rhod * rhod * (1.0 - wcw / (l * l)) -
                                            2.0 * kap * rhod * av + vpv);
  const double dv_dl = -mu * g * (l + aw) - M * g - ea * wkw / (2.0 * l * l);
  const double vend = kap * rhod - v[n - 1];
  /* guide damper and friction on the end body, along vend */
  const double fguide = s->damper * vend + lv_guide_friction_force(s->friction, vend);
  *mrr += m_rr;
  *frho += kap * dv_dl - (mrr_dot * rhod + mrw_dot_v - dt_drho) - kap * fguide;
  for (size_t j = 0; j < n; j++) {
    const double aj = (j + 1 == n) ? 0.5 * h : h;
    const double hw = -kap * mu * (ld * aj + dtv[j]) * rhod + mu * ld * pv[j] -
                      mu * (rhod * rhod * (aj + cw[j] / l) - kap * rhod * dv[j]);
    const double dvdw = -mu * g * l * aj + ea / l * kw[j];
    s->fw[j] = -dvdw - hw;
  }
  s->fw[n - 1] += M * g + fguide;
  if (en) {
    double tk = m_rr * rhod * rhod;
    for (size_t j = 0; j < n; j++) {
      tk += 2.0 * rhod * s->b[j] * v[j] + s->td[j] * v[j] * v[j];
      if (j + 1 < n) tk += 2.0 * s->to[j] * v[j] * v[j + 1];
    }
    en->kinetic += 0.5 * tk;
    en->gravity += -mu * g * (0.5 * l * l + l * aw) - M * g * (l + w[n - 1]);
    en->strain += ea * wkw / (2.0 * l);
    en->dissipation += fguide * vend;
  }
}

/* Solves the symmetric tridiagonal system (td, to) for the two right-hand
 * sides fw -> x and b -> y (Thomas algorithm; the block is positive definite). */
static void side_solve(trv_side *s) {
  const size_t n = s->n;
  double *cp = s->cp, *x = s->x, *y = s->y;
  double piv = s->td[0];
  cp[0] = (n > 1) ? s->to[0] / piv : 0.0;
  x[0] = s->fw[0] / piv;
  y[0] = s->b[0] / piv;
  for (size_t j = 1; j < n; j++) {
    piv = s->td[j] - s->to[j - 1] * cp[j - 1];
    cp[j] = (j + 1 < n) ? s->to[j] / piv : 0.0;
    x[j] = (s->fw[j] - s->to[j - 1] * x[j - 1]) / piv;
    y[j] = (s->b[j] - s->to[j - 1] * y[j - 1]) / piv;
  }
  for (size_t j = n - 1; j-- > 0;) {
    x[j] -= cp[j] * x[j + 1];
    y[j] -= cp[j] * y[j + 1];
  }
}

int trv_mech_accel(trv_mech *m, const double *q, const double *qd, double tau, double *qdd,
                   trv_energy *en) {
  const size_t n = m->n;
  const double rho = q[0], rhod = qd[0];
  if (!(m->side[0].l0 - rho > 0.0) || !(m->side[1].l0 + rho > 0.0)) return -1;
  if (en) memset(en, 0, sizeof *en);
  double mrr = m->m_sheave;
  double frho = tau / m->radius - m->c_sheave * rhod;
  for (int k = 0; k < 2; k++)
    side_eval(m, &m->side[k], rho, rhod, q + 1 + k * n, qd + 1 + k * n, &mrr, &frho, en);
  m->modal_power = 0.0;
  if (m->modal) { /* on the elongations only: (M0 phi_k)_rho = 0 */
    memset(m->fmodal, 0, 2 * n * sizeof *m->fmodal);
    m->modal_power = trv_modal_table_force(m->modal, rho, qd + 1, m->fmodal);
    for (int k = 0; k < 2; k++)
      for (size_t j = 0; j < n; j++) m->side[k].fw[j] += m->fmodal[k * n + j];
    if (en) en->dissipation += m->modal_power;
  }
  double schur = mrr, rhs = frho;
  for (int k = 0; k < 2; k++) {
    trv_side *s = &m->side[k];
    side_solve(s);
    for (size_t j = 0; j < n; j++) {
      schur -= s->b[j] * s->y[j];
      rhs -= s->b[j] * s->x[j];
    }
  }
  const double rhodd = rhs / schur;
  qdd[0] = rhodd;
  for (int k = 0; k < 2; k++) {
    trv_side *s = &m->side[k];
    for (size_t j = 0; j < n; j++) qdd[1 + k * n + j] = s->x[j] - s->y[j] * rhodd;
  }
  if (en) {
    en->dissipation += m->c_sheave * rhod * rhod;
    en->kinetic += 0.5 * m->m_sheave * rhod * rhod;
    en->car_height = -(m->side[0].l0 - rho) - q[n];
    en->cw_height = -(m->side[1].l0 + rho) - q[2 * n];
  }
  return 0;
}

void trv_mech_static(trv_mech *m, double rho, double *q, double *torque) {
  const size_t n = m->n;
  q[0] = rho;
  double tq = 0.0;
  for (int k = 0; k < 2; k++) {
    trv_side *s = &m->side[k];
    const double l = s->l0 - s->kappa * rho, h = s->h;
    double *w = q + 1 + k * n;
    /* (EA / l) K w = mu g l A + M g e_n; K = (1/h) tridiag(-1, 2, -1), last diagonal 1/h */
    for (size_t j = 0; j < n; j++) {
      const double aj = (j + 1 == n) ? 0.5 * h : h;
      s->td[j] = m->ea / l * ((j + 1 == n) ? 1.0 : 2.0) / h;
      s->to[j] = -m->ea / l / h;
      s->fw[j] = m->mu * m->g * l * aj;
      s->b[j] = 0.0;
    }
    s->fw[n - 1] += s->mass * m->g;
    side_solve(s);
    double aw = 0.0, wkw = 0.0;
    for (size_t j = 0; j < n; j++) {
      w[j] = s->x[j];
      aw += ((j + 1 == n) ? 0.5 * h : h) * w[j];
      const double dw = w[j] - (j ? w[j - 1] : 0.0);
      wkw += dw * dw / h;
    }
    const double dv_dl = -m->mu * m->g * (l + aw) - s->mass * m->g - m->ea * wkw / (2.0 * l * l);
    tq += -s->kappa * dv_dl; /* dV/drho */
  }
  *torque = tq * m->radius;
}

void trv_mech_force_at_rest(trv_mech *m, const double *q, double tau, double *f) {
  const size_t n = m->n;
  double mrr = 0.0, frho = tau / m->radius;
  double *zero = m->side[0].y; /* zero velocities: y is scratch and not read by side_eval */
  for (int k = 0; k < 2; k++) {
    memset(zero, 0, n * sizeof *zero);
    side_eval(m, &m->side[k], q[0], 0.0, q + 1 + k * n, zero, &mrr, &frho, NULL);
    memcpy(f + 1 + k * n, m->side[k].fw, n * sizeof *f);
  }
  f[0] = frho;
}

void trv_mech_mass_matrix(trv_mech *m, const double *q, double *mass) {
  const size_t n = m->n, nd = m->ndof;
  memset(mass, 0, nd * nd * sizeof *mass);
  double mrr = m->m_sheave, frho = 0.0;
  double *zero = m->side[0].y;
  for (int k = 0; k < 2; k++) {
    memset(zero, 0, n * sizeof *zero);
    trv_side *s = &m->side[k];
    side_eval(m, s, q[0], 0.0, q + 1 + k * n, zero, &mrr, &frho, NULL);
    for (size_t j = 0; j < n; j++) {
      const size_t i = 1 + k * n + j;
      mass[i] = mass[i * nd] = s->b[j];
      mass[i * nd + i] = s->td[j];
      if (j + 1 < n) mass[i * nd + i + 1] = mass[(i + 1) * nd + i] = s->to[j];
    }
  }
  mass[0] = mrr;
}

/* The energy terms of side_eval alone, in one pass over the elements: the
 * kinetic energy is q_dot' M q_dot / 2 with the element sums written out
 * (sum_j b_j v_j = -kappa [mu (l A.v + sum_e dw (I_a v_a + I_b v_b) / h) + m v_n],
 * v' M_ww v = mu l sum_e h/3 (v_a^2 + v_a v_b + v_b^2) + m v_n^2). */
void trv_mech_energy(const trv_mech *m, const double *q, const double *qd, trv_energy *en) {
  const size_t n = m->n;
  const double rho = q[0], rhod = qd[0], mu = m->mu, g = m->g;
  memset(en, 0, sizeof *en);
  for (int k = 0; k < 2; k++) {
    const trv_side *s = &m->side[k];
    const double *w = q + 1 + k * n, *v = qd + 1 + k * n;
    const double h = s->h, kap = s->kappa, M = s->mass, l = s->l0 - kap * rho;
    double aw = 0, av = 0, wcw = 0, wkw = 0, dsv = 0, vpv = 0;
    for (size_t e = 0; e < n; e++) {
      const double wa = e ? w[e - 1] : 0.0, wb = w[e];
      const double va = e ? v[e - 1] : 0.0, vb = v[e];
      const double dw = wb - wa;
      wcw += s->gam[e] / (h * h) * dw * dw;
      wkw += dw * dw / h;
      dsv += dw * (s->ia[e] * va + s->ib[e] * vb) / h;
      vpv += h / 3.0 * (va * va + va * vb + vb * vb);
      const double aj = (e + 1 == n) ? 0.5 * h : h;
      aw += aj * wb;
      av += aj * vb;
    }
    const double vn = v[n - 1], vend = kap * rhod - vn;
    const double m_rr = mu * (l + 2.0 * aw + wcw / l) + M;
    const double bv = -kap * (mu * (l * av + dsv) + M * vn);
    en->kinetic += 0.5 * (m_rr * rhod * rhod + 2.0 * rhod * bv + mu * l * vpv + M * vn * vn);
    en->gravity += -mu * g * (0.5 * l * l + l * aw) - M * g * (l + w[n - 1]);
    en->strain += m->ea * wkw / (2.0 * l);
    en->dissipation += (s->damper * vend + lv_guide_friction_force(s->friction, vend)) * vend;
  }
  en->kinetic += 0.5 * m->m_sheave * rhod * rhod;
  en->dissipation += m->c_sheave * rhod * rhod;
  if (m->modal) en->dissipation += trv_modal_table_force(m->modal, rho, qd + 1, NULL);
}

/* The mass matrix at q in its bands (the preconditioner, precond.c): m_rr,
 * the border b and the tridiagonal blocks (td diagonal, to super-diagonal),
 * side-major, 2 n values each. */
void trv_mech_mass_bands(trv_mech *m, const double *q, double *mrr, double *b, double *td,
                         double *to) {
  const size_t n = m->n;
  double rr = m->m_sheave, frho = 0.0;
  double *zero = m->side[0].y;
  for (int k = 0; k < 2; k++) {
    memset(zero, 0, n * sizeof *zero);
    trv_side *s = &m->side[k];
    side_eval(m, s, q[0], 0.0, q + 1 + k * n, zero, &rr, &frho, NULL);
    memcpy(b + k * n, s->b, n * sizeof *b);
    memcpy(td + k * n, s->td, n * sizeof *td);
    memcpy(to + k * n, s->to, n * sizeof *to);
  }
  *mrr = rr;
}
