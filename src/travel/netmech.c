/* Non-stationary rope-network mechanics: the coordinates' terms, the
 * bordered solve of the accelerations and the energies (netmech.h;
 * derivation: docs/model-travel-network.md, sections 2-5). The span terms of
 * Lagrange's equations are in netmech_span.c. */
#include "netmech.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SPAN_ARRAYS (11 + 2 * NM_NB)

static void wn_force(const nm_span *s, double fw, double *f);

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

/* The scatter lists of span s (netmech.h) from its maps: a coordinate
 * system of nc unknowns. */
static void compile_border(nm_span *s, size_t nc) {
  s->n_sc = s->n_sr = 0;
  for (int i = 0; i < s->nb; i++) {
    const nm_map *mB = &s->map[s->act[i]];
    for (int t = 0; t < mB->n; t++) {
      s->sr[s->n_sr].coord = mB->coord[t];
      s->sr[s->n_sr].i = i;
      s->sr[s->n_sr].B = s->act[i];
      s->sr[s->n_sr].ws = nm_wn_sign[s->act[i]] * mB->coef[t];
      s->sr[s->n_sr++].w = mB->coef[t];
      for (int j = 0; j < s->nb; j++) {
        const nm_map *mC = &s->map[s->act[j]];
        for (int u = 0; u < mC->n; u++) {
          s->sc[s->n_sc].idx = (int)((size_t)mB->coord[t] * nc + (size_t)mC->coord[u]);
          s->sc[s->n_sc].i = i;
          s->sc[s->n_sc].j = j;
          s->sc[s->n_sc++].w = mB->coef[t] * mC->coef[u];
        }
      }
    }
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

/* The interior mass block is T = mu l T1 with T1 = tridiag(h/6, 2h/3, h/6)
 * whatever the state (netmech_span.c): its Thomas factors are computed once. */
static void factor_unit_mass(nm_span *s) {
  const size_t n = s->ne - 1;
  for (size_t j = 1; j <= n; j++) {
    s->td[j] = 2.0 * s->h / 3.0;
    s->to1[j] = s->h / 6.0;
  }
  nm_thomas_factor(s->td + 1, s->to1 + 1, s->tcp + 1, s->tip + 1, n);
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
    compile_border(s, m->nc);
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
    double **arr[11] = {&s->W, &s->Wd,  &s->td,  &s->to,  &s->fi, &s->cp,
                        &s->ip, &s->x, &s->to1, &s->tcp, &s->tip};
    for (int a = 0; a < 11; a++) *arr[a] = p + (size_t)a * (ne + 1);
    for (int b = 0; b < NM_NB; b++) {
      s->mb[b] = p + (size_t)(11 + b) * (ne + 1);
      s->y[b] = p + (size_t)(11 + NM_NB + b) * (ne + 1);
    }
    factor_unit_mass(s);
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
  return s->l0 + nm_map_value(&s->map[NM_F0], q) - nm_map_value(&s->map[NM_F1], q);
}

/* The span's kinematic state at (q, qd): nodal values W, Wd (0..ne) in the
 * span's scratch, the border values and rates in k. */
static void span_state(nm_span *s, const double *q, const double *qd, nm_kin *k) {
  double p[NM_NB] = {0}, pd[NM_NB] = {0};
  for (int e = 0; e < s->n_sr; e++) {
    p[s->sr[e].B] += s->sr[e].w * q[s->sr[e].coord];
    if (qd) pd[s->sr[e].B] += s->sr[e].w * qd[s->sr[e].coord];
  }
  k->x0 = p[NM_X0];
  k->x1 = p[NM_X1];
  k->f0 = p[NM_F0];
  k->f1 = p[NM_F1];
  k->x0d = pd[NM_X0];
  k->x1d = pd[NM_X1];
  k->f0d = pd[NM_F0];
  k->f1d = pd[NM_F1];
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

/* Thomas for the symmetric tridiagonal system (d diagonal, o off-diagonal,
 * n unknowns), in two parts: the factors (cp, ip: the eliminated
 * off-diagonal and the inverse pivots, n values each), then solves for any
 * right-hand side x, overwritten with the solution. A singular pivot gives
 * inf or NaN, which the integrator's error test rejects. */
void nm_thomas_factor(const double *d, const double *o, double *cp, double *ip, size_t n) {
  if (n == 0) return;
  ip[0] = 1.0 / d[0];
  cp[0] = n > 1 ? o[0] * ip[0] : 0.0;
  for (size_t j = 1; j < n; j++) {
    ip[j] = 1.0 / (d[j] - o[j - 1] * cp[j - 1]);
    cp[j] = j + 1 < n ? o[j] * ip[j] : 0.0;
  }
}

void nm_thomas_solve(const double *o, const double *cp, const double *ip, size_t n, double *x) {
  if (n == 0) return;
  x[0] *= ip[0];
  for (size_t j = 1; j < n; j++) x[j] = (x[j] - o[j - 1] * x[j - 1]) * ip[j];
  for (size_t j = n - 1; j-- > 0;) x[j] -= cp[j] * x[j + 1];
}

/* Thomas on the interior block (nodes 1..ne-1) for the right-hand side r
 * (overwritten with the solution). */
void nm_span_solve(nm_span *s, double *r) {
  nm_thomas_factor(s->td + 1, s->to + 1, s->cp + 1, s->ip + 1, s->ne - 1);
  nm_thomas_solve(s->to + 1, s->cp + 1, s->ip + 1, s->ne - 1, r + 1);
}

/* dst_r = T1^-1 src_r on the interior nodes 1..ne-1 for nr right-hand sides
 * in one sweep (the forces and the active border columns share T1's
 * factors; nm_thomas_solve's recurrences, run side by side). */
static void unit_mass_solve(const nm_span *s, const double *const *src, double *const *dst, int nr) {
  const size_t n = s->ne - 1;
  const double *o = s->to1 + 1, *cp = s->tcp + 1, *ip = s->tip + 1;
  if (n == 0) return;
  for (int r = 0; r < nr; r++) dst[r][1] = src[r][1] * ip[0];
  for (size_t j = 1; j < n; j++)
    for (int r = 0; r < nr; r++) dst[r][j + 1] = (src[r][j + 1] - o[j - 1] * dst[r][j]) * ip[j];
  for (size_t j = n - 1; j-- > 0;)
    for (int r = 0; r < nr; r++) dst[r][j + 1] -= cp[j] * dst[r][j + 2];
}

/* Adds span s's condensed border block and right-hand side (after
 * nm_span_terms) to the coordinates' system S, r: x = T^-1 fi,
 * y_B = T^-1 mb_B, S += A' (mbb - mb' y) A, r += A' (fb - mb' x). With
 * T = mu l T1 (factor_unit_mass), x and y are kept as mu l times these. */
static void span_condense(nm_span *s, double *S, double *r) {
  const int nb = s->nb;
  const double inv = 1.0 / s->mul;
  const double *src[1 + NM_NB] = {s->fi};
  double *dst[1 + NM_NB] = {s->x};
  for (int i = 0; i < nb; i++) {
    src[1 + i] = s->mb[s->act[i]];
    dst[1 + i] = s->y[s->act[i]];
  }
  unit_mass_solve(s, src, dst, 1 + nb);
  /* the products mb_B . x and mb_B . y_C (C >= B: the block is symmetric) in
   * one pass per column */
  double sbc[NM_NB][NM_NB], rb[NM_NB];
  for (int i = 0; i < nb; i++) {
    const int B = s->act[i];
    const double *mb = s->mb[B];
    double dx = 0.0, dy[NM_NB] = {0};
    for (size_t j = 1; j < s->ne; j++) dx += mb[j] * s->x[j];
    for (int jj = i; jj < nb; jj++) {
      const double *y = s->y[s->act[jj]];
      for (size_t j = 1; j < s->ne; j++) dy[jj] += mb[j] * y[j];
    }
    rb[i] = s->fb[B] - inv * dx;
    for (int jj = i; jj < nb; jj++)
      sbc[i][jj] = sbc[jj][i] = s->mbb[B][s->act[jj]] - inv * dy[jj];
  }
  for (int e = 0; e < s->n_sr; e++) r[s->sr[e].coord] += s->sr[e].w * rb[s->sr[e].i];
  for (int e = 0; e < s->n_sc; e++) S[s->sc[e].idx] += s->sc[e].w * sbc[s->sc[e].i][s->sc[e].j];
}

/* Interior accelerations of span s from the coordinates' accelerations:
 * a = (x - sum_B y_B pdd_B) / (mu l). */
static void span_recover(const nm_span *s, const double *qdd_c, double *qdd) {
  const double inv = 1.0 / s->mul;
  double *a = qdd + s->off - 1; /* interior node j at a[j] */
  for (size_t j = 1; j < s->ne; j++) a[j] = s->x[j];
  for (int i = 0; i < s->nb; i++) {
    const int B = s->act[i];
    const double p = nm_map_value(&s->map[B], qdd_c), *y = s->y[B];
    for (size_t j = 1; j < s->ne; j++) a[j] -= y[j] * p;
  }
  for (size_t j = 1; j < s->ne; j++) a[j] *= inv;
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
    m->modal_power = trv_modal_table_force(m->modal, q[m->sheave], m->zd, m->fz, &m->modal_hint);
    for (size_t k = 0; k < m->ns; k++) {
      const nm_span *s = &m->span[k];
      wn_force(s, m->fz[k * s->ne + s->ne - 1], r);
    }
    if (en) en->dissipation += m->modal_power;
  }
  for (size_t k = 0; k < m->ns; k++) {
    nm_span *s = &m->span[k];
    nm_kin kin;
    span_state(s, q, qd, &kin);
    if (!(kin.l > 0.0)) return -1;
    nm_span_terms(s, &kin, m->g, true, en);
    if (m->modal)
      for (size_t j = 1; j < s->ne; j++) s->fi[j] += m->fz[k * s->ne + j - 1];
    span_condense(s, S, r);
  }
  if (trv_chol_solve(S, nc, r) != 0) return -1;
  memcpy(qdd, r, nc * sizeof *qdd);
  for (size_t k = 0; k < m->ns; k++) span_recover(&m->span[k], r, qdd);
  return 0;
}

/* The span's energies alone, one pass over the elements: T = (mu l / 2)
 * int v^2 with v linear on an element (exact: h/3 (va^2 + va vb + vb^2)). */
static void span_energy(const nm_span *s, const nm_kin *k, double g, nm_energy *en) {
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
  memset(en, 0, sizeof *en);
  for (size_t c = 0; c < m->nc; c++) {
    en->kinetic += 0.5 * m->mass[c] * qd[c] * qd[c];
    if (m->translation[c]) en->gravity += m->mass[c] * m->g * q[c];
  }
  for (size_t k = 0; k < m->ns; k++) {
    nm_span *s = &m->span[k];
    nm_kin kin;
    span_state(s, q, qd, &kin);
    span_energy(s, &kin, m->g, en);
  }
}

/* A force on span s's elongation W_n = X1 - X0 - F0 + F1 onto the coordinates. */
static void wn_force(const nm_span *s, double fw, double *f) {
  for (int e = 0; e < s->n_sr; e++) f[s->sr[e].coord] += s->sr[e].ws * fw;
}

void nm_deformation_rates(const nm_mech *m, const double *qd, double *zd) {
  for (size_t k = 0; k < m->ns; k++) {
    const nm_span *s = &m->span[k];
    double *z = zd + k * s->ne;
    for (size_t j = 1; j < s->ne; j++) z[j - 1] = qd[s->off + j - 1];
    double wn = 0.0; /* W_n = X1 - X0 - F0 + F1 */
    for (int e = 0; e < s->n_sr; e++) wn += s->sr[e].ws * qd[s->sr[e].coord];
    z[s->ne - 1] = wn;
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
    nm_kin kin;
    span_state(s, q, NULL, &kin);
    nm_span_terms(s, &kin, m->g, false, NULL);
  }
}

/* y = T x on span s's interior nodes (xs, ys indexed 1..ne-1). */
static void tridiag_apply(const nm_span *s, const double *xs, double *ys) {
  const size_t n = s->ne - 1;
  if (n == 0) return;
  if (n == 1) {
    ys[1] = s->td[1] * xs[1];
    return;
  }
  ys[1] = s->td[1] * xs[1] + s->to[1] * xs[2];
  for (size_t j = 2; j < n; j++) ys[j] = s->to[j - 1] * xs[j - 1] + s->td[j] * xs[j] + s->to[j] * xs[j + 1];
  ys[n] = s->to[n - 1] * xs[n - 1] + s->td[n] * xs[n];
}

void nm_mass_apply(const nm_mech *m, const double *x, double *y) {
  for (size_t c = 0; c < m->nc; c++) y[c] = m->mass[c] * x[c];
  for (size_t k = 0; k < m->ns; k++) {
    const nm_span *s = &m->span[k];
    const double *xs = x + s->off - 1; /* interior node j at xs[j] */
    double *ys = y + s->off - 1;
    const size_t ne = s->ne;
    double p[NM_NB] = {0};
    for (int i = 0; i < s->nb; i++) p[s->act[i]] = nm_map_value(&s->map[s->act[i]], x);
    tridiag_apply(s, xs, ys);
    for (int i = 0; i < s->nb; i++) {
      const int B = s->act[i];
      const double *mb = s->mb[B], pb = p[B];
      double v = 0.0;
      for (size_t j = 1; j < ne; j++) {
        ys[j] += mb[j] * pb;
        v += mb[j] * xs[j];
      }
      for (int jj = 0; jj < s->nb; jj++) v += s->mbb[B][s->act[jj]] * p[s->act[jj]];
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
    nm_kin kin;
    span_state(s, q, NULL, &kin);
    nm_span_terms(s, &kin, m->g, true, NULL);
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
    nm_kin kin;
    span_state(s, q, NULL, &kin);
    nm_span_terms(s, &kin, m->g, false, NULL);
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
