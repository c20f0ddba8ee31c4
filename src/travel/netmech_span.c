/* The span terms of the network mechanics' Lagrange equations (netmech.h;
 * derivation: docs/model-travel-network.md, sections 3-4): one span's mass
 * blocks and generalised forces at its kinematic state.
 *
 * Per span, with local dofs p = [X0, X1, F0, F1 | W_1..W_{n-1}], the velocity
 * of the rope along the span's axis is
 *     v(xi) = X0' + F0' + sum_j W_j' phi_j + g c,
 *     g = E' / l (strain, constant per element), c = (1 - xi) F0' + xi F1',
 * i.e. v = sum_b Phi_b p_b' with Phi_b = A_b + g C_b. T = (mu l / 2) int v^2,
 * and Lagrange's equations give M p'' + h = -dV/dp with M = mu l int Phi Phi and
 *     h_b = mu l' int v Phi_b + mu l g' int (c Phi_b + v C_b)
 *           - (mu / 2) dl/dp_b int v^2 - mu l G_b int v c,     G_b = dg/dp_b.
 * On an element v, c, Phi_b and the shape functions are all linear in xi, so
 * every integrand is a product of two linear functions, integrated exactly
 * from the nodal values: int f g = h/6 (2 fa ga + fa gb + fb ga + 2 fb gb).
 * On the elements before the last, phi_n = 0 and Phi_X0 = 1, Phi_X1 = 0,
 * Phi_F0 = 1 + g (1 - xi), Phi_F1 = g xi: their loop is written out for
 * those (the hot path); the last element, where phi_n = dW_n/dp_b enters,
 * takes the general form. tests/test_travel_network.c checks the result
 * against the 1:1 model to 1e-10 at random states. */
#include "netmech.h"

#include <string.h>

/* What the element loop accumulates besides the span's arrays. */
typedef struct {
  double h, l, ld, mu, mul, ea, base; /* per span */
  double mbb[NM_NB][NM_NB], fb[NM_NB];
  double aw, ekin, estrain;
} span_sums;

/* int f g of two linear functions by their nodal values, over an element of
 * length h. */
static inline double pint(double h6, double fa, double fb, double ga, double gb) {
  return h6 * (2.0 * fa * ga + fa * gb + fb * ga + 2.0 * fb * gb);
}

/* Elements 0..ne-2 in closed form (see the file comment). The sums stay in
 * locals and the arrays are restrict: stores to the span's columns cannot
 * alias the accumulators, which keeps them in registers. */
static void interior_elements(nm_span *s, const nm_kin *k, double g, bool forces, span_sums *u) {
  const size_t ne = s->ne;
  const double h = u->h, h2 = 0.5 * h, h6 = h / 6.0, l = u->l, mul = u->mul;
  const double mu = u->mu, ld = u->ld, ea = u->ea, base = u->base, g_hl = 1.0 / (h * l);
  const double dc = k->f1d - k->f0d, f0d = k->f0d;
  const double weight = mu * g * s->up * l * h; /* gravity on an interior node */
  const double *restrict W = s->W, *restrict Wd = s->Wd;
  double *restrict td = s->td, *restrict to = s->to, *restrict fi = s->fi;
  double *restrict m0 = s->mb[NM_X0], *restrict m1 = s->mb[NM_X1];
  double *restrict m2 = s->mb[NM_F0], *restrict m3 = s->mb[NM_F1];
  double b00 = 0.0, b02 = 0.0, b03 = 0.0, b22 = 0.0, b23 = 0.0, b33 = 0.0;
  double f0 = 0.0, f2 = 0.0, f3 = 0.0, aw = 0.0, ekin = 0.0, estrain = 0.0;
  for (size_t a = 0; a + 1 < ne; a++) {
    const size_t b = a + 1;
    const double xa = h * (double)a, xb = xa + h;
    const double gs = (W[b] - W[a]) * g_hl;
    const double ca = f0d + xa * dc, cb = f0d + xb * dc;
    const double va = base + Wd[a] + gs * ca, vb = base + Wd[b] + gs * cb;
    /* geometry: s1 = xi, s0 = 1 - xi */
    const double is1 = h2 * (xa + xb), ias1 = h6 * (2.0 * xa + xb), ibs1 = h6 * (xa + 2.0 * xb);
    const double p11 = pint(h6, xa, xb, xa, xb), p01 = is1 - p11, p00 = h - 2.0 * is1 + p11;
    const double is0 = h - is1;
    /* the interior-interior mass mu l h/6 [2 1; 1 2], and the border columns:
     * Phi_X0 = 1, Phi_X1 = 0, Phi_F0 = 1 + gs s0, Phi_F1 = gs s1 */
    if (a >= 1) {
      td[a] += mul * h / 3.0;
      to[a] = mul * h6;
      m0[a] += mul * h2;
      m2[a] += mul * (h2 + gs * (h2 - ias1));
      m3[a] += mul * gs * ias1;
    }
    td[b] = mul * h / 3.0;
    m0[b] = mul * h2;
    m1[b] = 0.0;
    m2[b] = mul * (h2 + gs * (h2 - ibs1));
    m3[b] = mul * gs * ibs1;
    b00 += h;
    b02 += h + gs * is0;
    b03 += gs * is1;
    b22 += h + 2.0 * gs * is0 + gs * gs * p00;
    b23 += gs * is1 + gs * gs * p01;
    b33 += gs * gs * p11;
    const double i3 = pint(h6, va, vb, va, vb), tension = ea * gs;
    ekin += 0.5 * mul * i3;
    estrain += 0.5 * ea * gs * gs * h * l;
    aw += h * W[b];
    if (!forces) continue;
    const double gd = (Wd[b] - Wd[a]) * g_hl - gs * ld / l;
    /* c = f0d + dc s1, so int v c and int c s1 follow from int v, int v s1 */
    const double iv = h2 * (va + vb), ic = h2 * (ca + cb);
    const double pvs1 = pint(h6, va, vb, xa, xb), pcs1 = f0d * is1 + dc * p11;
    const double i4 = f0d * iv + dc * pvs1;
    const double pvs0 = iv - pvs1, pcs0 = ic - pcs1;
    /* interior nodes: Phi = phi, C = 0, G = -+1/(h l), dDeltaW = -+1 */
    const double i1a = h6 * (2.0 * va + vb), i1b = h6 * (va + 2.0 * vb);
    const double i2a = h6 * (2.0 * ca + cb), i2b = h6 * (ca + 2.0 * cb);
    if (a >= 1) fi[a] -= mu * ld * i1a + mul * gd * i2a + mul * g_hl * i4 - tension;
    fi[b] -= mu * ld * i1b + mul * gd * i2b - mul * g_hl * i4 + tension + weight;
    /* border: dW_n/dp = 0 here, dl/dp = +1 (F0), -1 (F1), G = -dl gs / l */
    const double i1f0 = iv + gs * pvs0, i1f1 = gs * pvs1;
    const double i2f0 = ic + gs * pcs0 + pvs0, i2f1 = gs * pcs1 + pvs1;
    const double lterm = -0.5 * mu * i3 + mu * gs * i4 - 0.5 * ea * gs * gs * h;
    f0 -= mu * ld * iv + mul * gd * ic;
    f2 -= mu * ld * i1f0 + mul * gd * i2f0 + lterm;
    f3 -= mu * ld * i1f1 + mul * gd * i2f1 - lterm;
  }
  u->mbb[NM_X0][NM_X0] += b00;
  u->mbb[NM_X0][NM_F0] += b02;
  u->mbb[NM_X0][NM_F1] += b03;
  u->mbb[NM_F0][NM_F0] += b22;
  u->mbb[NM_F0][NM_F1] += b23;
  u->mbb[NM_F1][NM_F1] += b33;
  u->fb[NM_X0] += f0;
  u->fb[NM_F0] += f2;
  u->fb[NM_F1] += f3;
  u->aw += aw;
  u->ekin += ekin;
  u->estrain += estrain;
}

/* The last element (node b = ne carries W_n, phi_n = pb), in closed form from
 * the nodal values of Phi_B and C_B, for the span's active border dofs only
 * (a 1:1 span has two of the four: at N = 1 this element is most of the
 * span's cost, and nothing reads an inactive dof's entries). */
static void last_element(nm_span *s, const nm_kin *k, bool forces, span_sums *u) {
  const size_t ne = s->ne, a = ne - 1, b = ne;
  const double h = u->h, h6 = h / 6.0, l = u->l, ld = u->ld, mu = u->mu, mul = u->mul;
  const double ea = u->ea, xa = h * (double)a;
  const double dl[NM_NB] = {0.0, 0.0, 1.0, -1.0};    /* dl / dp_B */
  const double gs = (s->W[b] - s->W[a]) / (h * l);
  const double gd = (s->Wd[b] - s->Wd[a]) / (h * l) - gs * ld / l;
  const double ca = (1.0 - xa) * k->f0d + xa * k->f1d, cb = k->f1d;
  const double va = u->base + s->Wd[a] + gs * ca, vb = u->base + s->Wd[b] + gs * cb;
  /* nodal values at a and b: Phi_X0 = pa, Phi_X1 = pb, Phi_F0 = pa + gs s0,
   * Phi_F1 = pb + gs s1; C_F0 = s0, C_F1 = s1 (s1 = xi, s0 = 1 - xi) */
  const double pha[NM_NB] = {1.0, 0.0, 1.0 + gs * (1.0 - xa), gs * xa};
  const double phb[NM_NB] = {0.0, 1.0, 0.0, 1.0 + gs};
  const double cca[NM_NB] = {0.0, 0.0, 1.0 - xa, xa}, ccb[NM_NB] = {0.0, 0.0, 0.0, 1.0};
  const int nb = s->nb, *act = s->act;
  if (a >= 1) {
    s->td[a] += mul * h / 3.0;
    s->to[a] = 0.0;
    for (int i = 0; i < nb; i++) s->mb[act[i]][a] += mul * h6 * (2.0 * pha[act[i]] + phb[act[i]]);
  }
  for (int i = 0; i < nb; i++)
    for (int j = i; j < nb; j++) {
      const int B = act[i], C = act[j]; /* act is ascending: C >= B */
      u->mbb[B][C] += pint(h6, pha[B], phb[B], pha[C], phb[C]);
    }
  const double i3 = pint(h6, va, vb, va, vb), tension = ea * gs;
  u->ekin += 0.5 * mul * i3;
  u->estrain += 0.5 * ea * gs * gs * h * l;
  u->aw += 0.5 * h * s->W[b];
  if (!forces) return;
  const double i4 = pint(h6, va, vb, ca, cb), g_hl = 1.0 / (h * l);
  if (a >= 1)
    s->fi[a] -= mu * ld * h6 * (2.0 * va + vb) + mul * gd * h6 * (2.0 * ca + cb) +
                mul * g_hl * i4 - tension;
  for (int i = 0; i < nb; i++) {
    const int B = act[i];
    const double i1 = pint(h6, va, vb, pha[B], phb[B]);
    const double i2 = pint(h6, ca, cb, pha[B], phb[B]) + pint(h6, va, vb, cca[B], ccb[B]);
    const double G = nm_wn_sign[B] * g_hl - dl[B] * gs / l;
    const double hb = mu * ld * i1 + mul * gd * i2 - 0.5 * mu * dl[B] * i3 - mul * G * i4;
    /* strain: N dDeltaW/dp, and through l: -(EA/2) g^2 h dl/dp */
    u->fb[B] -= hb + tension * nm_wn_sign[B] - 0.5 * ea * gs * gs * h * dl[B];
  }
}

/* Gravity on the border: V_g = mu g l [z0 + up (X0 + l/2 + sum_j A_j W_j)]. */
static void span_gravity(nm_span *s, const nm_kin *k, double g, const span_sums *u) {
  const double l = u->l, h = u->h, mg = u->mu * g, an = 0.5 * h;
  const double zbar = s->z0 + s->up * (k->x0 + l + u->aw);
  /* (the interior nodes' share, mu g up l h each, is in interior_elements) */
  for (int i = 0; i < s->nb; i++) {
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

void nm_span_terms(nm_span *s, const nm_kin *k, double g, bool forces, nm_energy *en) {
  const size_t ne = s->ne;
  /* the accumulators zero (an initialiser, not a memset call: 2 per RHS) */
  span_sums u = {.h = s->h,
                 .l = k->l,
                 .ld = k->ld,
                 .mu = s->mu,
                 .mul = s->mu * k->l,
                 .ea = s->ea,
                 .base = k->x0d + k->f0d};
  s->mul = u.mul;
  memset(s->fi, 0, (ne + 1) * sizeof *s->fi);
  interior_elements(s, k, g, forces, &u);
  last_element(s, k, forces, &u);
  for (int ii = 0; ii < s->nb; ii++) {
    const int B = s->act[ii];
    s->fb[B] = u.fb[B];
    for (int jj = ii; jj < s->nb; jj++) {
      const int C = s->act[jj];
      s->mbb[B][C] = s->mbb[C][B] = u.mul * u.mbb[B][C];
    }
  }
  if (forces) span_gravity(s, k, g, &u);
  if (en) {
    en->kinetic += u.ekin;
    en->strain += u.estrain;
    en->gravity += u.mu * g * u.l * (s->z0 + s->up * (k->x0 + 0.5 * u.l + u.aw));
  }
}
