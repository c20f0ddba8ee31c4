/* Non-stationary rope-network mechanics: the span terms of Lagrange's
 * equations and the bordered solve (netmech.h; derivation:
 * docs/model-travel-network.md, sections 2-5).
 *
 * Per span, with local dofs p = [X0, X1, F0, F1 | W_1..W_{n-1}], the velocity
 * of the rope along the span's axis is
 *     v(xi) = X0' + F0' + sum_j W_j' phi_j + g c,
 *     g = E' / l (strain, constant per element), c = (1 - xi) F0' + xi F1',
 * i.e. v = sum_b Phi_b p_b' with Phi_b = A_b + g C_b. T = (mu l / 2) int v^2,
 * and Lagrange's equations give M p'' + h = -dV/dp with M = mu l int Phi Phi and
 *     h_b = mu l' int v Phi_b + mu l g' int (c Phi_b + v C_b)
 *           - (mu / 2) dl/dp_b int v^2 - mu l G_b int v c,     G_b = dg/dp_b.
 * Every integrand is a product of at most three functions linear on the
 * element: the integrals below are exact. */
#include "netmech.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SPAN_ARRAYS (7 + 2 * NM_NB)

static void wn_force(const nm_span *s, double fw, double *f);

static double map_value(const nm_map *mp, const double *q) {
  double s = 0.0;
  for (int t = 0; t < mp->n; t++) s += mp->coef[t] * q[mp->coord[t]];
  return s;
}

/* The rim radius of rotation coordinate c: |coef| of its attachments, which
 * must agree (one rigid pulley). 0 when unattached or inconsistent. */
static double rotation_radius(const lv_network *net, int c) {
  double r = 0.0;
  for (size_t k = 0; k < net->n_spans; k++)
    for (int e = 0; e < 2; e++)
      for (int t = 0; t < net->spans[k].end[e].n_terms; t++) {
        if (net->spans[k].end[e].coord[t] != c) continue;
        double a = fabs(net->spans[k].end[e].coef[t]);
        if (r == 0.0) r = a;
        else if (fabs(a - r) > 1e-12 * r) return 0.0;
      }
  return r;
}

/* Splits an end's attachment into its translation (contact) and rotation
 * (material flow) parts on the scaled coordinates. */
static void split_end(const nm_mech *m, const lv_span_end *end, nm_map *x, nm_map *f) {
  memset(x, 0, sizeof *x);
  memset(f, 0, sizeof *f);
  for (int t = 0; t < end->n_terms; t++) {
    const int c = end->coord[t];
    nm_map *dst = m->translation[c] ? x : f;
    const double coef = m->translation[c] ? end->coef[t] : end->coef[t] / m->radius[c];
    dst->coord[dst->n] = c;
    dst->coef[dst->n] = coef;
    dst->n++;
  }
}

static lv_status init_coords(nm_mech *m, const lv_network *net, lv_error *err) {
  for (size_t c = 0; c < net->n_coords; c++) {
    const lv_network_coord *nc = &net->coords[c];
    snprintf(m->names[c], sizeof m->names[c], "%s", nc->name);
    m->translation[c] = nc->kind == LV_COORD_TRANSLATION;
    if (m->translation[c]) {
      m->mass[c] = nc->mass;
      m->damper[c] = nc->damper;
      continue;
    }
    const double r = rotation_radius(net, (int)c);
    if (!(r > 0.0))
      return lv_error_set(err, LV_ERR_INPUT,
                          "travel: rotation '%s' must carry rope at one radius", nc->name);
    m->radius[c] = r;
    m->mass[c] = nc->mass / (r * r);
    m->damper[c] = nc->damper / (r * r);
  }
  m->sheave = lv_network_find_coord(net, "sheave");
  m->car = lv_network_find_coord(net, "car");
  m->cw = lv_network_find_coord(net, "counterweight");
  if (m->sheave < 0 || m->car < 0 || m->cw < 0 || m->translation[m->sheave])
    return lv_error_set(err, LV_ERR_INPUT,
                        "travel: the network needs a 'sheave' rotation, a 'car' and a "
                        "'counterweight'");
  return LV_OK;
}

void nm_set_guide_friction(nm_mech *m, const lv_installation *inst) {
  m->friction[m->car] = inst->damping.car_guide_friction;
  m->friction[m->cw] = inst->damping.counterweight_guide_friction;
}

lv_status nm_init(nm_mech *m, const lv_network *net, int masses, double gravity, lv_error *err) {
  memset(m, 0, sizeof *m);
  lv_status st = lv_network_check(net, err);
  if (st != LV_OK) return st;
  if (masses < 0)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "lpm-masses", "%d must be >= 0", masses);
  m->nc = net->n_coords;
  m->ns = net->n_spans;
  m->g = gravity;
  st = init_coords(m, net, err);
  if (st != LV_OK) return st;
  const size_t ne = (size_t)masses + 1;
  m->nz = m->ns * ne;
  m->mem = calloc(m->ns * SPAN_ARRAYS * (ne + 1) + 2 * m->nz, sizeof(double));
  if (!m->mem) return lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory");
  size_t off = m->nc;
  for (size_t k = 0; k < m->ns; k++) {
    const lv_network_span *ns = &net->spans[k];
    nm_span *s = &m->span[k];
    split_end(m, &ns->end[0], &s->map[NM_X0], &s->map[NM_F0]);
    split_end(m, &ns->end[1], &s->map[NM_X1], &s->map[NM_F1]);
    for (int b = 0; b < NM_NB; b++)
      if (s->map[b].n > 0) s->act[s->nb++] = b;
    s->l0 = ns->length;
    s->mu = ns->linear_density;
    s->ea = ns->axial_stiffness;
    s->up = ns->up;
    s->z0 = ns->height0;
    s->ne = ne;
    s->h = 1.0 / (double)ne;
    s->off = off;
    off += ne - 1;
    double *p = m->mem + k * SPAN_ARRAYS * (ne + 1);
    double **arr[7] = {&s->W, &s->Wd, &s->td, &s->to, &s->fi, &s->cp, &s->x};
    for (int a = 0; a < 7; a++) *arr[a] = p + (size_t)a * (ne + 1);
    for (int b = 0; b < NM_NB; b++) {
      s->mb[b] = p + (size_t)(7 + b) * (ne + 1);
      s->y[b] = p + (size_t)(7 + NM_NB + b) * (ne + 1);
    }
  }
  m->ndof = off;
  m->zd = m->mem + m->ns * SPAN_ARRAYS * (ne + 1);
  m->fz = m->zd + m->nz;
  return LV_OK;
}

void nm_free(nm_mech *m) {
  if (!m) return;
  trv_modal_table_free(m->modal);
  m->modal = NULL;
  free(m->mem);
  m->mem = NULL;
}

double nm_span_length(const nm_mech *m, size_t k, const double *q) {
  const nm_span *s = &m->span[k];
  return s->l0 + map_value(&s->map[NM_F0], q) - map_value(&s->map[NM_F1], q);
}

/* The span's kinematic state at (q, qd): nodal values W, Wd (0..ne), and the
 * border rates. Returns the length l. */
typedef struct {
  double x0, x1, f0, f1;     /* X0, X1, F0, F1 */
  double x0d, x1d, f0d, f1d; /* their rates */
  double l, ld;
} span_kin;

static void span_state(nm_span *s, const double *q, const double *qd, span_kin *k) {
  k->x0 = map_value(&s->map[NM_X0], q);
  k->x1 = map_value(&s->map[NM_X1], q);
  k->f0 = map_value(&s->map[NM_F0], q);
  k->f1 = map_value(&s->map[NM_F1], q);
  k->x0d = qd ? map_value(&s->map[NM_X0], qd) : 0.0;
  k->x1d = qd ? map_value(&s->map[NM_X1], qd) : 0.0;
  k->f0d = qd ? map_value(&s->map[NM_F0], qd) : 0.0;
  k->f1d = qd ? map_value(&s->map[NM_F1], qd) : 0.0;
  k->l = s->l0 + k->f0 - k->f1;
  k->ld = k->f0d - k->f1d;
  const size_t ne = s->ne;
  s->W[0] = 0.0;
  s->Wd[0] = 0.0;
  for (size_t j = 1; j < ne; j++) {
    s->W[j] = q[s->off + j - 1];
    s->Wd[j] = qd ? qd[s->off + j - 1] : 0.0;
  }
  s->W[ne] = k->x1 - k->x0 - k->f0 + k->f1;
  s->Wd[ne] = k->x1d - k->x0d - k->f0d + k->f1d;
}

/* Two-point Gauss rule on an element: exact for the cubic integrands of
 * the kinetic terms (products of at most three linear functions). */
static const double GAUSS_T[2] = {0.21132486540518711775, 0.78867513459481288225};

/* The span's mass blocks (td, to interior tridiagonal; mb border columns;
 * mbb), and, when `forces`, its generalised forces -dV/dp - h (fi interior,
 * fb border) at the state left by span_state. en accumulates energies. */
static void span_terms(nm_span *s, const span_kin *k, double g, bool forces, nm_energy *en) {
  const size_t ne = s->ne;
  const int nb = s->nb;
  const double h = s->h, l = k->l, ld = k->ld, mu = s->mu, ea = s->ea;
  const double mul = mu * l, base = k->x0d + k->f0d, w = 0.5 * h;
  const double sign[NM_NB] = {-1.0, 1.0, -1.0, 1.0}; /* dW_n / dp_B */
  memset(s->fi, 0, (ne + 1) * sizeof *s->fi);
  double mbb[NM_NB][NM_NB] = {{0}}, fb[NM_NB] = {0};
  double aw = 0.0, ekin = 0.0, estrain = 0.0;
  for (size_t e = 0; e < ne; e++) {
    const size_t a = e, b = e + 1;
    const int last = b == ne;
    const double xa = h * (double)a;
    const double gs = (s->W[b] - s->W[a]) / (h * l);
    const double gd = (s->Wd[b] - s->Wd[a]) / (h * l) - gs * ld / l;
    const double en_b = last ? 1.0 : 0.0; /* phi_n at the element's node b */
    /* the interior-interior mass: mu l h/6 [2 1; 1 2] */
    if (a >= 1) s->td[a] += mul * h / 3.0;
    if (!last) s->td[b] = mul * h / 3.0;
    if (a >= 1) s->to[a] = last ? 0.0 : mul * h / 6.0;
    double mba[NM_NB] = {0}, mbbv[NM_NB] = {0};          /* mb at nodes a and b */
    double i1[NM_NB] = {0}, i2[NM_NB] = {0};              /* border h-term integrals */
    double i1a = 0.0, i1b = 0.0, i2a = 0.0, i2b = 0.0, i3 = 0.0, i4 = 0.0;
    for (int gp = 0; gp < 2; gp++) {
      const double t = GAUSS_T[gp], pa = 1.0 - t, pb = t, xi = xa + h * t;
      const double c = (1.0 - xi) * k->f0d + xi * k->f1d;
      const double v = base + s->Wd[a] * pa + s->Wd[b] * pb + gs * c;
      const double phin = en_b * pb;
      /* Phi_B and C_B at the point */
      const double phi[NM_NB] = {1.0 - phin, phin, 1.0 - phin + gs * (1.0 - xi), phin + gs * xi};
      const double cc[NM_NB] = {0.0, 0.0, 1.0 - xi, xi};
      i3 += w * v * v;
      i4 += w * v * c;
      i1a += w * v * pa;
      i1b += w * v * pb;
      i2a += w * c * pa;
      i2b += w * c * pb;
      for (int ii = 0; ii < nb; ii++) {
        const int B = s->act[ii];
        mba[B] += w * phi[B] * pa;
        mbbv[B] += w * phi[B] * pb;
        i1[B] += w * v * phi[B];
        i2[B] += w * (c * phi[B] + v * cc[B]);
        for (int jj = ii; jj < nb; jj++) mbb[B][s->act[jj]] += w * phi[B] * phi[s->act[jj]];
      }
    }
    const double tension = ea * gs;
    ekin += 0.5 * mul * i3;
    estrain += 0.5 * ea * gs * gs * h * l;
    aw += (last ? 0.5 * h : h) * s->W[b];
    for (int ii = 0; ii < nb; ii++) {
      const int B = s->act[ii];
      if (a >= 1) s->mb[B][a] += mul * mba[B];
      if (!last) s->mb[B][b] = mul * mbbv[B];
    }
    if (!forces) continue;
    /* interior nodes: Phi = phi, C = 0, G = -+1/(h l), dDeltaW = -+1; the
     * term -mu l G int v c is +- mu l i4 / (h l) */
    const double g_hl = 1.0 / (h * l);
    if (a >= 1) s->fi[a] -= mu * ld * i1a + mul * gd * i2a + mul * g_hl * i4 - tension;
    if (!last) s->fi[b] -= mu * ld * i1b + mul * gd * i2b - mul * g_hl * i4 + tension;
    for (int ii = 0; ii < nb; ii++) {
      const int B = s->act[ii];
      const double dw = last ? sign[B] : 0.0;
      const double dl = B == NM_F0 ? 1.0 : (B == NM_F1 ? -1.0 : 0.0);
      const double G = dw / (h * l) - dl * gs / l;
      const double hb = mu * ld * i1[B] + mul * gd * i2[B] - 0.5 * mu * dl * i3 - mul * G * i4;
      /* strain: N dDeltaW/dp, and through l: -(EA/2) g^2 h dl/dp */
      fb[B] -= hb + tension * dw - 0.5 * ea * gs * gs * h * dl;
    }
  }
  for (int ii = 0; ii < nb; ii++) {
    const int B = s->act[ii];
    s->fb[B] = fb[B];
    for (int jj = ii; jj < nb; jj++) {
      const int C = s->act[jj];
      s->mbb[B][C] = s->mbb[C][B] = mul * mbb[B][C];
    }
  }
  /* gravity: V_g = mu g l [z0 + up (X0 + l/2 + sum_j A_j W_j)] */
  const double mg = mu * g, an = 0.5 * h;
  const double zbar = s->z0 + s->up * (k->x0 + l + aw);
  if (forces) {
    for (size_t j = 1; j < ne; j++) s->fi[j] -= mg * s->up * l * h;
    for (int i = 0; i < nb; i++) {
      const int B = s->act[i];
      double dv = 0.0;
      switch (B) {
      case NM_X0: dv = mg * s->up * l * (1.0 - an); break;
      case NM_X1: dv = mg * s->up * l * an; break;
      case NM_F0: dv = mg * zbar - mg * s->up * l * an; break;
      default: dv = -mg * zbar + mg * s->up * l * an; break;
      }
      s->fb[B] -= dv;
    }
  }
  if (en) {
    en->kinetic += ekin;
    en->strain += estrain;
    en->gravity += mg * l * (s->z0 + s->up * (k->x0 + 0.5 * l + aw));
  }
}

/* Thomas for the symmetric tridiagonal system (d diagonal, o off-diagonal,
 * n unknowns) with right-hand side x, overwritten with the solution; cp is
 * scratch (n values). */
void nm_thomas(const double *d, const double *o, double *cp, size_t n, double *x) {
  if (n == 0) return;
  double piv = d[0];
  cp[0] = n > 1 ? o[0] / piv : 0.0;
  x[0] /= piv;
  for (size_t j = 1; j < n; j++) {
    piv = d[j] - o[j - 1] * cp[j - 1];
    cp[j] = j + 1 < n ? o[j] / piv : 0.0;
    x[j] = (x[j] - o[j - 1] * x[j - 1]) / piv;
  }
  for (size_t j = n - 1; j-- > 0;) x[j] -= cp[j] * x[j + 1];
}

/* Thomas on the interior block (nodes 1..ne-1) for the right-hand side r
 * (overwritten with the solution). */
void nm_span_solve(nm_span *s, double *r) {
  nm_thomas(s->td + 1, s->to + 1, s->cp + 1, s->ne - 1, r + 1);
}

static double dot_interior(const nm_span *s, const double *a, const double *b) {
  double d = 0.0;
  for (size_t j = 1; j < s->ne; j++) d += a[j] * b[j];
  return d;
}


/* Adds span s's condensed border block and right-hand side (after
 * span_terms) to the coordinates' system S, r: x = T^-1 fi, y_B = T^-1 mb_B,
 * S += A' (mbb - mb' y) A, r += A' (fb - mb' x). */
static void span_condense(nm_span *s, size_t nc, double *S, double *r) {
  const size_t nn = s->ne + 1, n = s->ne - 1;
  const int nb = s->nb;
  /* one Thomas factorisation for the right-hand side and the border columns */
  double *rhs[1 + NM_NB];
  rhs[0] = s->x;
  memcpy(s->x, s->fi, nn * sizeof *s->x);
  for (int i = 0; i < nb; i++) {
    rhs[1 + i] = s->y[s->act[i]];
    memcpy(rhs[1 + i], s->mb[s->act[i]], nn * sizeof *s->x);
  }
  if (n > 0) {
    double *cp = s->cp + 1;
    const double *d = s->td + 1, *o = s->to + 1;
    double piv = d[0];
    cp[0] = n > 1 ? o[0] / piv : 0.0;
    for (int v = 0; v <= nb; v++) rhs[v][1] /= piv;
    for (size_t j = 1; j < n; j++) {
      piv = d[j] - o[j - 1] * cp[j - 1];
      cp[j] = j + 1 < n ? o[j] / piv : 0.0;
      const double ip = 1.0 / piv;
      for (int v = 0; v <= nb; v++) rhs[v][j + 1] = (rhs[v][j + 1] - o[j - 1] * rhs[v][j]) * ip;
    }
    for (size_t j = n - 1; j-- > 0;)
      for (int v = 0; v <= nb; v++) rhs[v][j + 1] -= cp[j] * rhs[v][j + 2];
  }
  for (int i = 0; i < s->nb; i++) {
    const int B = s->act[i];
    const nm_map *mB = &s->map[B];
    const double rb = s->fb[B] - dot_interior(s, s->mb[B], s->x);
    for (int t = 0; t < mB->n; t++) r[mB->coord[t]] += mB->coef[t] * rb;
    for (int j = 0; j < s->nb; j++) {
      const int C = s->act[j];
      const nm_map *mC = &s->map[C];
      const double sbc = s->mbb[B][C] - dot_interior(s, s->mb[B], s->y[C]);
      for (int t = 0; t < mB->n; t++)
        for (int u = 0; u < mC->n; u++)
          S[(size_t)mB->coord[t] * nc + (size_t)mC->coord[u]] += mB->coef[t] * mC->coef[u] * sbc;
    }
  }
}

/* Interior accelerations of span s from the coordinates' accelerations:
 * a = x - sum_B y_B pdd_B. */
static void span_recover(const nm_span *s, const double *qdd_c, double *qdd) {
  double pdd[NM_NB] = {0};
  for (int i = 0; i < s->nb; i++) pdd[s->act[i]] = map_value(&s->map[s->act[i]], qdd_c);
  for (size_t j = 1; j < s->ne; j++) {
    double a = s->x[j];
    for (int i = 0; i < s->nb; i++) a -= s->y[s->act[i]][j] * pdd[s->act[i]];
    qdd[s->off + j - 1] = a;
  }
}

/* The coordinates' own terms: masses, dampers, gravity, applied forces. */
static void coord_terms(const nm_mech *m, const double *q, const double *qd, const double *qf,
                        double *S, double *r, nm_energy *en) {
  const size_t nc = m->nc;
  memset(S, 0, nc * nc * sizeof *S);
  for (size_t c = 0; c < nc; c++) {
    const double v = qd ? qd[c] : 0.0, wg = m->translation[c] ? m->mass[c] * m->g : 0.0;
    S[c * nc + c] = m->mass[c];
    const double fd = m->damper[c] * v + lv_guide_friction_force(m->friction[c], v);
    r[c] = (qf ? qf[c] : 0.0) - fd - wg;
    if (en) {
      en->kinetic += 0.5 * m->mass[c] * v * v;
      en->dissipation += fd * v;
      en->gravity += wg * q[c];
    }
  }
}

int nm_accel(nm_mech *m, const double *q, const double *qd, const double *qf, double *qdd,
             nm_energy *en) {
  const size_t nc = m->nc;
  double S[NM_MAXC * NM_MAXC], r[NM_MAXC];
  if (en) memset(en, 0, sizeof *en);
  coord_terms(m, q, qd, qf, S, r, en);
  m->modal_power = 0.0;
  if (m->modal) { /* on the deformation only; its W_n part acts on the coordinates */
    nm_deformation_rates(m, qd, m->zd);
    memset(m->fz, 0, m->nz * sizeof *m->fz);
    m->modal_power = trv_modal_table_force(m->modal, q[m->sheave], m->zd, m->fz);
    for (size_t k = 0; k < m->ns; k++) {
      const nm_span *s = &m->span[k];
      wn_force(s, m->fz[k * s->ne + s->ne - 1], r);
    }
    if (en) en->dissipation += m->modal_power;
  }
  for (size_t k = 0; k < m->ns; k++) {
    nm_span *s = &m->span[k];
    span_kin kin;
    span_state(s, q, qd, &kin);
    if (!(kin.l > 0.0)) return -1;
    span_terms(s, &kin, m->g, true, en);
    if (m->modal)
      for (size_t j = 1; j < s->ne; j++) s->fi[j] += m->fz[k * s->ne + j - 1];
    span_condense(s, nc, S, r);
  }
  if (trv_chol_solve(S, nc, r) != 0) return -1;
  memcpy(qdd, r, nc * sizeof *qdd);
  for (size_t k = 0; k < m->ns; k++) span_recover(&m->span[k], r, qdd);
  return 0;
}

/* The span's energies alone, one pass over the elements: T = (mu l / 2)
 * int v^2 with v linear on an element (exact: h/3 (va^2 + va vb + vb^2)). */
static void span_energy(const nm_span *s, const span_kin *k, double g, nm_energy *en) {
  const size_t ne = s->ne;
  const double h = s->h, l = k->l, base = k->x0d + k->f0d;
  double i3 = 0.0, s2 = 0.0, aw = 0.0;
  for (size_t e = 0; e < ne; e++) {
    const double dw = s->W[e + 1] - s->W[e], gs = dw / (h * l);
    const double xa = h * (double)e, xb = e + 1 == ne ? 1.0 : h * (double)(e + 1);
    const double va = base + s->Wd[e] + gs * ((1.0 - xa) * k->f0d + xa * k->f1d);
    const double vb = base + s->Wd[e + 1] + gs * ((1.0 - xb) * k->f0d + xb * k->f1d);
    i3 += va * va + va * vb + vb * vb;
    s2 += dw * dw;
    aw += (e + 1 == ne ? 0.5 * h : h) * s->W[e + 1];
  }
  en->kinetic += 0.5 * s->mu * l * h / 3.0 * i3;
  en->strain += 0.5 * s->ea * s2 / (h * l);
  en->gravity += s->mu * g * l * (s->z0 + s->up * (k->x0 + 0.5 * l + aw));
}

void nm_energy_at(nm_mech *m, const double *q, const double *qd, nm_energy *en) {
  double S[NM_MAXC * NM_MAXC], r[NM_MAXC];
  memset(en, 0, sizeof *en);
  coord_terms(m, q, qd, NULL, S, r, en);
  for (size_t k = 0; k < m->ns; k++) {
    nm_span *s = &m->span[k];
    span_kin kin;
    span_state(s, q, qd, &kin);
    span_energy(s, &kin, m->g, en);
  }
  if (m->modal) {
    nm_deformation_rates(m, qd, m->zd);
    en->dissipation += trv_modal_table_force(m->modal, q[m->sheave], m->zd, NULL);
  }
}

/* A force on span s's elongation W_n = X1 - X0 - F0 + F1 onto the coordinates. */
static void wn_force(const nm_span *s, double fw, double *f) {
  const double sign[NM_NB] = {-1.0, 1.0, -1.0, 1.0};
  for (int B = 0; B < NM_NB; B++)
    for (int t = 0; t < s->map[B].n; t++) f[s->map[B].coord[t]] += sign[B] * s->map[B].coef[t] * fw;
}

void nm_deformation_rates(const nm_mech *m, const double *qd, double *zd) {
  for (size_t k = 0; k < m->ns; k++) {
    const nm_span *s = &m->span[k];
    double *z = zd + k * s->ne;
    for (size_t j = 1; j < s->ne; j++) z[j - 1] = qd[s->off + j - 1];
    z[s->ne - 1] = map_value(&s->map[NM_X1], qd) - map_value(&s->map[NM_X0], qd) -
                   map_value(&s->map[NM_F0], qd) + map_value(&s->map[NM_F1], qd);
  }
}

void nm_deformation_force(const nm_mech *m, const double *fz, double *f) {
  for (size_t k = 0; k < m->ns; k++) {
    const nm_span *s = &m->span[k];
    for (size_t j = 1; j < s->ne; j++) f[s->off + j - 1] += fz[k * s->ne + j - 1];
    wn_force(s, fz[k * s->ne + s->ne - 1], f);
  }
}

void nm_mass_at(nm_mech *m, const double *q) {
  for (size_t k = 0; k < m->ns; k++) {
    nm_span *s = &m->span[k];
    span_kin kin;
    span_state(s, q, NULL, &kin);
    span_terms(s, &kin, m->g, false, NULL);
  }
}

void nm_mass_apply(const nm_mech *m, const double *x, double *y) {
  for (size_t c = 0; c < m->nc; c++) y[c] = m->mass[c] * x[c];
  for (size_t k = 0; k < m->ns; k++) {
    const nm_span *s = &m->span[k];
    const size_t o = s->off - 1; /* interior node j at q[o + j] */
    double p[NM_NB] = {0};
    for (int i = 0; i < s->nb; i++) p[s->act[i]] = map_value(&s->map[s->act[i]], x);
    for (size_t j = 1; j < s->ne; j++) {
      double v = s->td[j] * x[o + j];
      if (j > 1) v += s->to[j - 1] * x[o + j - 1];
      if (j + 1 < s->ne) v += s->to[j] * x[o + j + 1];
      for (int i = 0; i < s->nb; i++) v += s->mb[s->act[i]][j] * p[s->act[i]];
      y[o + j] = v;
    }
    for (int i = 0; i < s->nb; i++) {
      const int B = s->act[i];
      double v = 0.0;
      for (int j = 0; j < s->nb; j++) v += s->mbb[B][s->act[j]] * p[s->act[j]];
      for (size_t j = 1; j < s->ne; j++) v += s->mb[B][j] * x[o + j];
      for (int t = 0; t < s->map[B].n; t++) y[s->map[B].coord[t]] += s->map[B].coef[t] * v;
    }
  }
}

void nm_force_at_rest(nm_mech *m, const double *q, const double *qf, double *f) {
  const size_t nc = m->nc;
  double S[NM_MAXC * NM_MAXC];
  coord_terms(m, q, NULL, qf, S, f, NULL);
  for (size_t k = 0; k < m->ns; k++) {
    nm_span *s = &m->span[k];
    span_kin kin;
    span_state(s, q, NULL, &kin);
    span_terms(s, &kin, m->g, true, NULL);
    for (int i = 0; i < s->nb; i++) {
      const nm_map *mB = &s->map[s->act[i]];
      for (int t = 0; t < mB->n; t++) f[mB->coord[t]] += mB->coef[t] * s->fb[s->act[i]];
    }
    for (size_t j = 1; j < s->ne; j++) f[s->off + j - 1] = s->fi[j];
  }
  (void)nc;
}

void nm_mass_matrix(nm_mech *m, const double *q, double *mass) {
  const size_t nc = m->nc, nd = m->ndof;
  double S[NM_MAXC * NM_MAXC], r[NM_MAXC];
  memset(mass, 0, nd * nd * sizeof *mass);
  coord_terms(m, q, NULL, NULL, S, r, NULL);
  for (size_t i = 0; i < nc; i++) mass[i * nd + i] = S[i * nc + i];
  for (size_t k = 0; k < m->ns; k++) {
    nm_span *s = &m->span[k];
    span_kin kin;
    span_state(s, q, NULL, &kin);
    span_terms(s, &kin, m->g, false, NULL);
    for (size_t j = 1; j < s->ne; j++) {
      const size_t i = s->off + j - 1;
      mass[i * nd + i] = s->td[j];
      if (j + 1 < s->ne) mass[i * nd + i + 1] = mass[(i + 1) * nd + i] = s->to[j];
    }
    for (int a = 0; a < s->nb; a++) {
      const int B = s->act[a];
      const nm_map *mB = &s->map[B];
      for (int t = 0; t < mB->n; t++) {
        const size_t c = (size_t)mB->coord[t];
        for (size_t j = 1; j < s->ne; j++) {
          const size_t i = s->off + j - 1;
          mass[c * nd + i] += mB->coef[t] * s->mb[B][j];
          mass[i * nd + c] += mB->coef[t] * s->mb[B][j];
        }
        for (int b = 0; b < s->nb; b++) {
          const nm_map *mC = &s->map[s->act[b]];
          for (int u = 0; u < mC->n; u++)
            mass[c * nd + (size_t)mC->coord[u]] += mB->coef[t] * mC->coef[u] * s->mbb[B][s->act[b]];
        }
      }
    }
  }
}
