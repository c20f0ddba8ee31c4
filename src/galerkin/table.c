/* Table of the modal quantities of the DPM Galerkin travel model over the
 * travel. The basis (docs/model-travel-dpm.md section 5, "Basis"): the two
 * body modes, at each grid position the stationary 1:1 modes (exact DPM, in
 * closed form for the plain 1:1 system: chain.c), tracked by their
 * mass-weighted overlap with the neighbouring position; and for n >= 3 the
 * rope modes as side modes with the sheave rim held (closed form, smooth in
 * rho: no tracking, no near-crossings). Their rho-derivatives by central
 * differences of the shapes, the shape integrals by Gauss-Legendre quadrature.
 * Between grid points every quantity is a quintic Hermite polynomial with
 * sixth-order node derivatives (sextic through seven neighbouring nodes);
 * the error is measured at every interval midpoint against a direct
 * computation and only the intervals above the tolerance are bisected
 * (locally adaptive, non-uniform grid; docs/model-travel-dpm.md, section 5). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "liftvib/modal.h"
#include "liftvib/network.h"
#include "liftvib/travel.h"
#include "galerkin_internal.h"

#define GQ 64          /* Gauss points per side */
#define BAND 0.15     /* candidates: every mode within +-15 % of a tracked frequency
                          (widened where a partner window reaches beyond it) */
#define MAX_NODES 8193
#define CROSS_CACHE 256

/* One mode sampled in the elongation representation of docs/model-travel-dpm.md. */
typedef struct {
  double psi[2][GQ], dpsi[2][GQ], psi1[2];
  double delta; /* sheave rim displacement r theta */
  double omega; /* rad/s */
  size_t rank;  /* elastic mode k of the 1:1 system (of the followed eigenvector) */
} shape;

struct lv_galerkin_table {
  gk_layout L;
  size_t nodes;
  double *x;               /* [nodes] ascending, non-uniform */
  double *val, *der, *dd;  /* [node * len]: values, first, second rho-derivatives */
  shape *tr;               /* [node * m] tracked shapes at the nodes */
  double hmin, hmax;       /* finest and coarsest interval, m */
  double agree;            /* least overlap of a node's two trackings (node_eval) */
  /* basis: modes 0..me-1 the tracked eigenvectors, me..m-1 the side modes
   * with the rim held, side cside[j] (0 car, 1 counterweight), rank cp[j] */
  size_t me;
  int cside[LV_GALERKIN_MAX_MODES];
  size_t cp[LV_GALERKIN_MAX_MODES];
  lv_galerkin_table_info info;
  /* what the direct computation needs */
  lv_installation inst;
  double car_rope0;
  double xq[GQ], wq[GQ];
};

typedef struct {
  const lv_installation *inst;
  double car_rope0, lt;
  size_t m, ncand;          /* tracked modes (the eigenvectors); candidates in the pool */
  size_t mt;                /* all modes: m tracked, then the side modes */
  const int *cside;         /* side modes' side and rank (lv_galerkin_table.cside, cp) */
  const size_t *cp;
  shape *pool;              /* [cap] candidate shapes, ascending frequency */
  size_t *rank;             /* [cap] their ranks (elastic mode k of the chain at pool_rho) */
  double *pool_o, *pool_be; /* [cap] track()'s overlaps and partner weights */
  size_t cap;
  size_t iv_lo[2 * LV_GALERKIN_MAX_MODES], iv_hi[2 * LV_GALERKIN_MAX_MODES], niv; /* rank intervals */
  gk_chain chain;           /* the 1:1 system at pool_rho */
  double pool_rho;
  const double *xq, *wq;
  double hfd;
  size_t solves;
  size_t swaps;
  double min_overlap;
  double agree_rho;         /* where the two trackings of an inserted point agreed least */
  double last_min;          /* least overlap of a tracked mode with its reference, last track */
  bool soft;                /* a lost mode is not an error (follow() bisects the step) */
  size_t k1[LV_GALERKIN_MAX_MODES]; /* candidate each tracked mode followed, last track */
  /* closest approaches found (pair_diabatic): ranks, position, coupling */
  struct { size_t r1, r2; double rho, cpl; } cross[CROSS_CACHE];
  size_t ncross;
} builder;

static void chain_at(builder *b, double rho) {
  const double lc = b->car_rope0 - rho;
  gk_chain_init(&b->chain, b->inst, lc, b->lt - lc);
  b->pool_rho = rho;
}

/* Whether the pool holds every mode of ranks lo..hi. */
static bool pool_has(const builder *b, size_t lo, size_t hi) {
  for (size_t i = 0; i < b->niv; i++)
    if (lo >= b->iv_lo[i] && hi <= b->iv_hi[i]) return true;
  return lo > hi;
}

/* Ranks lo..hi of the modes with frequencies in [wlo, whi] (lo > hi: none). */
static void band_ranks(const builder *b, double wlo, double whi, size_t *lo, size_t *hi) {
  *lo = gk_chain_count_below(&b->chain, wlo) + 1;
  *hi = gk_chain_count_below(&b->chain, whi);
}

/* The candidate pool at rho: every stationary mode within the relative band
 * around the frequencies w[0..nw-1] (closed form, chain.c), as shapes at the
 * Gauss points. The count follows from the frequency range the tracking
 * needs: a tracked car-side rope mode that climbs to several kHz brings the
 * counterweight-side harmonics around it, not all the modes below it. */
static lv_status candidates_band(builder *b, double rho, const double *w, size_t nw, double band,
                                 lv_error *err) {
  const double lc = b->car_rope0 - rho, lw = b->lt - lc;
  if (!(lc > 0.0) || !(lw > 0.0))
    return lv_error_set(err, LV_ERR_INPUT, "galerkin: rho = %g m outside the rope", rho);
  chain_at(b, rho);
  /* merged rank intervals */
  size_t lo[2 * LV_GALERKIN_MAX_MODES], hi[2 * LV_GALERKIN_MAX_MODES];
  for (size_t j = 0; j < nw; j++) {
    band_ranks(b, w[j] / (1.0 + band), w[j] * (1.0 + band), &lo[j], &hi[j]);
    /* at least the modes nearest below and above w (a reference frequency
     * in a wide gap of the spectrum) */
    const size_t below = gk_chain_count_below(&b->chain, w[j]);
    if (below >= 1 && lo[j] > below) lo[j] = below;
    if (hi[j] < below + 1) hi[j] = below + 1;
  }
  for (size_t j = 1; j < nw; j++) /* insertion sort by lo */
    for (size_t i = j; i > 0 && lo[i] < lo[i - 1]; i--) {
      size_t t = lo[i]; lo[i] = lo[i - 1]; lo[i - 1] = t;
      t = hi[i]; hi[i] = hi[i - 1]; hi[i - 1] = t;
    }
  b->niv = 0;
  size_t total = 0;
  for (size_t j = 0; j < nw; j++) {
    if (b->niv && lo[j] <= b->iv_hi[b->niv - 1] + 1) {
      if (hi[j] > b->iv_hi[b->niv - 1]) b->iv_hi[b->niv - 1] = hi[j];
    } else {
      b->iv_lo[b->niv] = lo[j];
      b->iv_hi[b->niv] = hi[j];
      b->niv++;
    }
  }
  for (size_t i = 0; i < b->niv; i++) total += b->iv_hi[i] - b->iv_lo[i] + 1;
  if (total > b->cap) {
    size_t cap = b->cap ? b->cap : 64;
    while (cap < total) cap *= 2;
    shape *p = realloc(b->pool, cap * sizeof *p);
    if (p) b->pool = p;
    size_t *r = realloc(b->rank, cap * sizeof *r);
    if (r) b->rank = r;
    double *o = realloc(b->pool_o, cap * sizeof *o);
    if (o) b->pool_o = o;
    double *be = realloc(b->pool_be, cap * sizeof *be);
    if (be) b->pool_be = be;
    if (!p || !r || !o || !be) return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
    b->cap = cap;
  }
  b->solves++;
  const double mu = b->inst->rope.linear_density, ea = b->inst->rope.axial_stiffness;
  size_t n = 0;
  for (size_t i = 0; i < b->niv; i++) {
    double prev = 0.0;
    for (size_t k = b->iv_lo[i]; k <= b->iv_hi[i]; k++, n++) {
      shape *s = &b->pool[n];
      const double om = gk_chain_root(&b->chain, k, prev);
      prev = om;
      b->rank[n] = k;
      s->rank = k;
      const double g = om * sqrt(mu / ea);
      double cf[4];
      gk_chain_shape(&b->chain, om, cf, &s->delta);
      /* span 0: counterweight side, x from the counterweight (0) to the sheave (l_w);
       * span 1: car side, x from the sheave (0) to the car (l_c); u along the path */
      const double aw = cf[0], bw = cf[1], ac = cf[2], bc = cf[3];
      s->omega = om;
      const double uw_top = aw * cos(g * lw) + bw * sin(g * lw);
      for (int q = 0; q < GQ; q++) {
        const double xi = b->xq[q];
        const double xc = xi * lc, xw = lw * (1.0 - xi);
        s->psi[0][q] = ac * cos(g * xc) + bc * sin(g * xc) - ac;
        s->dpsi[0][q] = lc * g * (-ac * sin(g * xc) + bc * cos(g * xc));
        s->psi[1][q] = uw_top - (aw * cos(g * xw) + bw * sin(g * xw));
        s->dpsi[1][q] = lw * g * (-aw * sin(g * xw) + bw * cos(g * xw));
      }
      s->psi1[0] = ac * cos(g * lc) + bc * sin(g * lc) - ac;
      s->psi1[1] = uw_top - aw;
    }
  }
  b->ncand = n;
  return LV_OK;
}

/* Mass-weighted overlap of two shapes (lengths lc, lw). */
static double overlap(const builder *b, const shape *x, const shape *y, double lc, double lw) {
  const lv_installation *in = b->inst;
  const double msh = in->sheave.inertia / (in->sheave.radius * in->sheave.radius);
  double o = msh * x->delta * y->delta;
  o += in->car.mass * (x->delta - x->psi1[0]) * (y->delta - y->psi1[0]);
  o += in->counterweight.mass * (-x->delta - x->psi1[1]) * (-y->delta - y->psi1[1]);
  const double kap[2] = {1.0, -1.0}, l[2] = {lc, lw};
  for (int s = 0; s < 2; s++) {
    double acc = 0.0;
    for (int q = 0; q < GQ; q++)
      acc += b->wq[q] * (kap[s] * x->delta - x->psi[s][q]) * (kap[s] * y->delta - y->psi[s][q]);
    o += in->rope.linear_density * l[s] * acc;
  }
  return o;
}

static void scale_shape(shape *s, double f) {
  for (int k = 0; k < 2; k++) {
    for (int q = 0; q < GQ; q++) {
      s->psi[k][q] *= f;
      s->dpsi[k][q] *= f;
    }
    s->psi1[k] *= f;
  }
  s->delta *= f;
}

/* Smooth step, 0 for x <= 0, 1 for x >= 1, C4 (degree-9 smoothstep): the
 * table's interpolant needs bounded high derivatives (a C1 ramp leaves kinks
 * in the shape derivatives chi). chi, which carries the step's derivative,
 * is only C3 at the window's ends, where the sixth-order interpolant
 * converges at h^4: slower there, but it converges. Measured against the
 * step smooth to all orders, e(x) / (e(x) + e(1 - x)) with e(x) =
 * exp(-1/x): that one needs 20 % more nodes at the default tolerance (lab
 * rig n = 4: 1030 against 854, n = 5: 1618 against 1315), its higher
 * derivatives in the middle being the larger (docs/model-travel-dpm.md,
 * section 5). */
static double smooth_step(double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double x5 = x * x * x * x * x;
  return x5 * (126.0 + x * (-420.0 + x * (540.0 + x * (-315.0 + x * 70.0))));
}

/* Relative frequency window of a near-crossing partner: a candidate within
 * GAP_FULL_SHARE of the window of the followed one is fully mixed in, none
 * beyond the window (smooth in between). The window is GAP_NONE (5 %), or
 * less where the rope harmonics crowd: GAP_SPACING of the relative spacing
 * c / (2 l) of the harmonics of the longer side (c the axial wave speed),
 * a smooth function of rho. So at a crossing's centre, where the followed
 * eigenvector k1 changes, no third candidate is in the window (it is a whole
 * spacing away), and the tracked state does not depend on which of the pair
 * is k1. Wide veerings (the lab rig's modes 1-2, 5.4 Hz at 14 Hz = 38 %)
 * stay outside: there the eigenvector itself is followed (it changes
 * smoothly with rho and the grid resolves it). */
#define GAP_NONE 0.05
#define GAP_SPACING 0.4
#define GAP_FULL_SHARE 0.3
/* Relative coupling (closest-approach gap) below which a near-crossing of a
 * tracked eigenvector is passed diabatically, above which the eigenvector is
 * followed. Observed with the rope modes tracked as eigenvectors (before the
 * side modes): lab rig 2.6e-4 to 1.2e-3, passenger lift 2.0e-3 to 3.9e-2;
 * the threshold sits between the two. A decision, not a blend: with a partial weight
 * (the former smooth step from 2e-3 to 4e-3) the tracked state through a
 * crossing is a mixture of the eigenvector and the side state nearest the
 * reference, and where the eigenvector passes 45 degrees that choice flips
 * (passenger n = 9, a pair at 244/249 Hz with coupling 3.0e-3: the two
 * neighbours of a node tracked the mode to states with overlap 0.73). The
 * coupling is nearly constant through a crossing (that pair: 3.02e-3 all
 * through its window); but a pair ON the threshold had its decision flip
 * inside the window (the passenger lift's pair at 308/314 Hz, coupling
 * 2.0e-3), a jump no refinement resolves: hence the decision once per
 * crossing (pair_diabatic). */
#define CPL_CRIT 2e-3

/* Kinetic share of the car-side rope of two shapes (the side-localisation
 * operator of a near-crossing pair). */
static double car_side(const builder *b, const shape *x, const shape *y, double lc) {
  double acc = 0.0;
  for (int q = 0; q < GQ; q++) acc += b->wq[q] * (x->delta - x->psi[0][q]) * (y->delta - y->psi[0][q]);
  return b->inst->rope.linear_density * lc * acc;
}

/* Coupling of the pair's two side states (those diagonalising the car-side
 * kinetic share S; *ph0 their angle in the pair's eigenvector frame), V =
 * (w1^2 - w2^2) sin(2 phi) / 2, relative to w1 w2: the relative gap at the
 * closest approach, nearly constant through it. Only weak couplings are
 * passed diabatically (as the travel passes them); a strong one (a wide
 * veering) is followed by the eigenvector. */
static double pair_coupling(const builder *b, const shape *c1, const shape *c2, double lc,
                            double *ph0) {
  const double s11 = car_side(b, c1, c1, lc), s22 = car_side(b, c2, c2, lc);
  const double s12 = car_side(b, c1, c2, lc);
  *ph0 = 0.5 * atan2(2.0 * s12, s11 - s22);
  return fabs(0.5 * (c1->omega * c1->omega - c2->omega * c2->omega) * sin(2.0 * *ph0)) /
         (c1->omega * c2->omega);
}

/* Whether the near-crossing pair (c1, c2) at rho is passed diabatically:
 * its coupling at the crossing point below CPL_CRIT. ONE decision per
 * crossing, the same at every point of the window: the coupling at a point
 * (pair_coupling) varies by a few per cent through a window, and a pair
 * whose coupling is near the threshold (passenger lift: 308/314 Hz, office
 * lift: 301/306 Hz, both 2.0e-3) had its decision flip inside the window, a
 * jump no grid resolves. Far from the threshold (outside CPL_NEAR of it)
 * the point's value decides (it cannot cross the threshold within a
 * window); near it, the coupling at the closest approach of the pair's two
 * eigenvalue curves (gk_chain_closest_approach: ranks are invariant along
 * the travel, the chain's spectrum being simple), searched around the
 * crossing point estimated from the pair's 2 x 2 model (the side states'
 * detuning and its slope, the car-side rope harmonics rising as 1 / l_c and
 * the counterweight-side ones falling as 1 / l_w). That value is a property
 * of the crossing, not of the point (to the minimiser's tolerance). */
#define CPL_NEAR 2.0
static bool pair_diabatic(builder *b, const shape *c1, const shape *c2, double rho, double *ph0) {
  const double lc = b->car_rope0 - rho, lw = b->lt - lc;
  const double cpl = pair_coupling(b, c1, c2, lc, ph0);
  if (cpl < CPL_CRIT / CPL_NEAR) return true;
  if (!(cpl < CPL_CRIT * CPL_NEAR)) return false;
  const size_t r1 = c1->rank < c2->rank ? c1->rank : c2->rank;
  const size_t r2 = c1->rank < c2->rank ? c2->rank : c1->rank;
  if (r1 == 0 || r1 == r2) return cpl < CPL_CRIT;
  const double w1 = c1->omega, w2 = c2->omega;
  /* detuning of the car-side state against the counterweight-side one
   * (relative; phi0 is the car-side state's angle) and its slope in rho */
  const double det = (w1 * w1 - w2 * w2) * cos(2.0 * *ph0) / (w1 * w2);
  const double slope = 2.0 * (1.0 / lc + 1.0 / lw);
  const double est = rho - det / slope, reach = 0.5 * fabs(rho - est) + 5.0 * cpl / slope;
  const double margin = 1e-3 * b->lt;
  const double lo = fmax(est - reach, b->car_rope0 - b->lt + margin);
  const double hi = fmin(est + reach, b->car_rope0 - margin);
  for (size_t i = 0; i < b->ncross; i++)
    if (b->cross[i].r1 == r1 && b->cross[i].r2 == r2 && b->cross[i].rho >= lo &&
        b->cross[i].rho <= hi)
      return b->cross[i].cpl < CPL_CRIT;
  if (!(hi > lo)) return cpl < CPL_CRIT;
  double rs;
  const double cs = gk_chain_closest_approach(b->inst, b->car_rope0, r1, r2, lo,
                                              fmin(fmax(est, lo), hi), hi, &rs);
  if (!(cs > 0.0)) return cpl < CPL_CRIT; /* no crossing within reach */
  if (b->ncross < CROSS_CACHE) {
    b->cross[b->ncross].r1 = r1;
    b->cross[b->ncross].r2 = r2;
    b->cross[b->ncross].rho = rs;
    b->cross[b->ncross].cpl = cs;
    b->ncross++;
  }
  return cs < CPL_CRIT;
}

/* Weight and diabatic state of the pair (k1, k2) for the reference of
 * overlaps o: *w = 0 outside the window gnone (relative gap); else (*dc, *ds) is the rotated
 * (side-localised) state nearest to the reference in the sign-fixed frame
 * (sg1 phi_k1, phi_k2). */
static void pair_state(builder *b, const shape *c1, const shape *c2, double o1, double o2,
                       double rho, double gnone, double *w, double *dc, double *ds) {
  const double gap = fabs(c2->omega - c1->omega) / c1->omega;
  *w = smooth_step((gnone - gap) / ((1.0 - GAP_FULL_SHARE) * gnone));
  *dc = 1.0;
  *ds = 0.0;
  if (*w == 0.0) return;
  double ph0;
  if (!pair_diabatic(b, c1, c2, rho, &ph0)) *w = 0.0;
  if (*w == 0.0) return;
  const double sg1 = o1 < 0.0 ? -1.0 : 1.0;
  /* reference direction in the plane of (sg1 phi_k1, phi_k2) */
  const double pr = atan2(o2, fabs(o1));
  double best = -2.0, ph = 0.0;
  for (int r = -2; r <= 2; r++) {
    const double cand_ph = ph0 + 0.5 * M_PI * r;
    /* state (cos, sin) in the (phi_k1, phi_k2) frame; in the sign-fixed frame
     * (sg1 phi_k1, phi_k2) its direction is (sg1 cos, sin) */
    const double c = cos(cand_ph - (sg1 > 0 ? pr : M_PI - pr));
    if (c > best) {
      best = c;
      ph = cand_ph;
    }
  }
  *dc = sg1 * cos(ph);
  *ds = sin(ph);
  if (*dc < 0.0) {
    *dc = -*dc;
    *ds = -*ds;
  }
}

/* Tracks the reference modes ref[0..m-1] among the candidates at rho. Each
 * reference follows its candidate k1 of largest |overlap| (sign: positive
 * overlap). Near-crossings of a car-side and a counterweight-side rope mode
 * (lab rig: pairs 0.2-0.4 Hz apart at 250-1500 Hz) are passed diabatically,
 * as the travel passes them: for every candidate k2 within the frequency
 * window, the pair is rotated within its span to the states that
 * diagonalise the car-side kinetic share (one car-side, one
 * counterweight-side state: smooth in rho, whereas the eigenvectors turn by
 * 90 degrees within millimetres); the rotation towards the state nearest to
 * the reference is blended in smoothly by the gap, and the contributions of
 * all partners add, so that no switch of the nearest partner (a mode midway
 * between two harmonics of the other side) makes a jump. The tracked shape
 * is a smooth function of rho that does not depend on the grid (the
 * reference only chooses between orthogonal states and the sign). Its
 * frequency is the Rayleigh quotient. */
static lv_status track(builder *b, const shape *ref, shape *cand, double rho, shape *out,
                       bool count_swaps, lv_error *err) {
  const double lc = b->car_rope0 - rho, lw = b->lt - lc;
  double *o = b->pool_o, *be = b->pool_be;
  /* spacing (rad/s) of the harmonics of the longer side */
  const double spacing = M_PI * sqrt(b->inst->rope.axial_stiffness / b->inst->rope.linear_density) /
                         fmax(lc, lw);
  for (size_t j = 0; j < b->m; j++) {
    size_t k1 = 0;
    for (size_t k = 0; k < b->ncand; k++) {
      o[k] = overlap(b, &ref[j], &cand[k], lc, lw);
      if (fabs(o[k]) > fabs(o[k1])) k1 = k;
    }
    /* A followed mode changes rank only by crossing other modes, which it
     * may do diabatically (weak coupling); an eigenvector followed through
     * a strongly coupled veering keeps its rank. A rank change across a
     * strongly coupled partner means the step jumped over a veering
     * narrower than itself (passenger lift, 154.6/156.8 Hz, coupling 8e-3
     * at rho = 7.05 m: the coarse step of 0.58 m took the mode diabatically,
     * the bisected steps to the midpoint adiabatically): such a step is
     * bisected like one with a low overlap. */
    if (ref[j].rank && cand[k1].rank != ref[j].rank) {
      const size_t rlo = ref[j].rank < cand[k1].rank ? ref[j].rank : cand[k1].rank;
      const size_t rhi = ref[j].rank < cand[k1].rank ? cand[k1].rank : ref[j].rank;
      for (size_t k = 0; k < b->ncand; k++) {
        if (k == k1 || cand[k].rank < rlo || cand[k].rank > rhi) continue;
        double ph;
        if (pair_diabatic(b, &cand[k1], &cand[k], rho, &ph)) continue;
        b->last_min = 0.0;
        if (b->soft) return LV_ERR_NUMERIC;
        return lv_error_set(err, LV_ERR_NUMERIC,
                            "galerkin: mode %zu crosses a strongly coupled mode within %g m at "
                            "rho = %g m (a veering narrower than the finest tracking step)",
                            j + 1, 1e-5 * b->lt, rho);
      }
    }
    const double sg1 = o[k1] < 0.0 ? -1.0 : 1.0;
    const double gnone = fmin(GAP_NONE, GAP_SPACING * spacing / cand[k1].omega);
    double al = 1.0, nrm2 = 0.0, proj = 0.0; /* s = al (sg1 phi_k1) + sum be_k phi_k */
    b->k1[j] = k1;
    for (size_t k = 0; k < b->ncand; k++) {
      be[k] = 0.0;
      if (k == k1) continue;
      double w, dc, ds;
      pair_state(b, &cand[k1], &cand[k], o[k1], o[k], rho, gnone, &w, &dc, &ds);
      if (w == 0.0) continue;
      al += w * (dc - 1.0);
      be[k] = w * ds;
    }
    nrm2 = al * al;
    proj = al * fabs(o[k1]);
    for (size_t k = 0; k < b->ncand; k++) {
      nrm2 += be[k] * be[k];
      proj += be[k] * o[k];
    }
    const double n = sqrt(nrm2);
    al /= n;
    for (size_t k = 0; k < b->ncand; k++) be[k] /= n;
    proj /= n;
    const double ov = fmax(fabs(o[k1]), fabs(proj));
    if (j == 0 || ov < b->last_min) b->last_min = ov;
    if (!(ov >= 0.5) && b->soft) return LV_ERR_NUMERIC;
    if (!(ov >= 0.5))
      return lv_error_set(err, LV_ERR_NUMERIC,
                          "galerkin: mode %zu lost at rho = %g m (overlap %.3f)", j + 1, rho,
                          fabs(o[k1]));
    if (fabs(o[k1]) < b->min_overlap) b->min_overlap = fabs(o[k1]);
    if (count_swaps && b->rank[k1] != j + 1) b->swaps++;
    shape *s = &out[j];
    *s = cand[k1];
    scale_shape(s, sg1 * al);
    double w2 = al * al * cand[k1].omega * cand[k1].omega;
    for (size_t k = 0; k < b->ncand; k++) {
      if (be[k] == 0.0) continue;
      const shape *p = &cand[k];
      for (int side = 0; side < 2; side++) {
        for (int q = 0; q < GQ; q++) {
          s->psi[side][q] += be[k] * p->psi[side][q];
          s->dpsi[side][q] += be[k] * p->dpsi[side][q];
        }
        s->psi1[side] += be[k] * p->psi1[side];
      }
      s->delta += be[k] * p->delta;
      w2 += be[k] * be[k] * p->omega * p->omega;
    }
    s->omega = sqrt(w2);
  }
  return LV_OK;
}

/* All tabulated quantities at rho, given the tracked shapes there (cen) and
 * at rho -+ hfd (lo, hi). */
static void integrals(const builder *b, const gk_layout *L, double rho, const shape *cen,
                      const shape *lo, const shape *hi, double *v) {
  const size_t m = L->m;
  const lv_installation *in = b->inst;
  (void)rho;
  memset(v, 0, L->len * sizeof *v);
  static const double kap[2] = {1.0, -1.0};
  double chi[LV_GALERKIN_MAX_MODES][GQ], chi1[LV_GALERKIN_MAX_MODES];
  for (int s = 0; s < 2; s++) {
    for (size_t j = 0; j < m; j++) {
      for (int q = 0; q < GQ; q++) chi[j][q] = (hi[j].psi[s][q] - lo[j].psi[s][q]) / (2.0 * b->hfd);
      chi1[j] = (hi[j].psi1[s] - lo[j].psi1[s]) / (2.0 * b->hfd);
    }
    double *A = v + gk_vec(L, s, GK_A), *AX = v + gk_vec(L, s, GK_AX);
    double *E = v + gk_vec(L, s, GK_E), *EX = v + gk_vec(L, s, GK_EX);
    double *P = v + gk_mat(L, s, GK_P), *C = v + gk_mat(L, s, GK_C), *D = v + gk_mat(L, s, GK_D);
    double *DX = v + gk_mat(L, s, GK_DX), *PX = v + gk_mat(L, s, GK_PX);
    double *XX = v + gk_mat(L, s, GK_XX), *K = v + gk_mat(L, s, GK_K);
    for (size_t j = 0; j < m; j++) {
      E[j] = cen[j].psi1[s];
      EX[j] = chi1[j];
      for (int q = 0; q < GQ; q++) {
        const double w = b->wq[q], y = 1.0 - b->xq[q];
        const double pj = cen[j].psi[s][q], dj = cen[j].dpsi[s][q], xj = chi[j][q];
        A[j] += w * pj;
        AX[j] += w * xj;
        for (size_t k = 0; k < m; k++) {
          const double pk = cen[k].psi[s][q], dk = cen[k].dpsi[s][q], xk = chi[k][q];
          P[j * m + k] += w * pj * pk;
          C[j * m + k] += w * y * y * dj * dk;
          D[j * m + k] += w * y * dj * pk;
          DX[j * m + k] += w * y * dj * xk;
          PX[j * m + k] += w * xj * pk;
          XX[j * m + k] += w * xj * xk;
          K[j * m + k] += w * dj * dk;
        }
      }
    }
    (void)kap;
  }
  /* modal damping: the excess of 2 zeta omega over the point dampers' modal
   * share, by the rule both travel models use (tabulated for diagnostics
   * and the error measure; mech.c applies the rule to the interpolated
   * frequency and body values itself) */
  double *CM = v + gk_cm(L), *W = v + gk_w(L);
  for (size_t j = 0; j < m; j++) {
    const shape *s = &cen[j];
    const double vc = s->delta - s->psi1[0], vw = -s->delta - s->psi1[1];
    CM[j] = lv_travel_modal_excess(in, s->omega, s->delta, vc, vw);
    W[j] = s->omega;
  }
}

/* The pool at rho for the references ref (and ref2, may be NULL), tracked
 * from ref into out: the band around the references' frequencies, widened
 * (doubled) until every tracked mode's partner window (GAP_NONE of its
 * frequency) lies inside the pool, so that the tracked state does not depend
 * on the band. reuse: the pool is already at rho (kept if it covers ref's
 * band). */
static lv_status pool_track(builder *b, const shape *ref, const shape *ref2, double rho,
                            shape *out, bool count_swaps, bool reuse, lv_error *err) {
  double band = BAND;
  for (int it = 0;; it++) {
    bool have = reuse && b->pool_rho == rho;
    for (size_t j = 0; have && j < b->m; j++) {
      size_t lo, hi;
      band_ranks(b, ref[j].omega / (1.0 + band), ref[j].omega * (1.0 + band), &lo, &hi);
      have = pool_has(b, lo, hi);
    }
    if (!have) {
      double w[2 * LV_GALERKIN_MAX_MODES];
      size_t nw = 0;
      for (size_t j = 0; j < b->m; j++) w[nw++] = ref[j].omega;
      for (size_t j = 0; ref2 && j < b->m; j++) w[nw++] = ref2[j].omega;
      lv_status st = candidates_band(b, rho, w, nw, band, err);
      if (st != LV_OK) return st;
    }
    lv_status st = track(b, ref, b->pool, rho, out, count_swaps, err);
    if (st != LV_OK) return st;
    bool ok = true;
    for (size_t j = 0; ok && j < b->m; j++) {
      const double w1 = b->pool[b->k1[j]].omega;
      size_t lo, hi;
      band_ranks(b, w1 * (1.0 - GAP_NONE), w1 * (1.0 + GAP_NONE), &lo, &hi);
      ok = pool_has(b, lo, hi);
    }
    if (ok) return LV_OK;
    if (it >= 6)
      return lv_error_set(err, LV_ERR_NUMERIC, "galerkin: candidate band not closing at rho = %g m", rho);
    band *= 2.0;
    reuse = false;
  }
}

/* The reference ref at x0 followed to x: the candidates at x tracked from
 * it, and where some tracked mode's overlap with its reference is below
 * FOLLOW_MIN (it turned by more than ~18 degrees: a strongly coupled veering
 * narrower than the step, whose eigenvectors the step would confuse), the
 * step bisected, up to FOLLOW_DEPTH times (the coarse grid's 1 % of the rope
 * down to 1e-5 of it). Leaves the candidates at x in b->pool. ref2: the other
 * reference whose band the pool at x also covers (NULL: none). */
#define FOLLOW_MIN 0.95
#define FOLLOW_DEPTH 10
static lv_status follow(builder *b, const shape *ref, const shape *ref2, double x0, double x,
                        shape *out, bool count_swaps, int depth, bool have_pool, lv_error *err) {
  b->soft = depth < FOLLOW_DEPTH;
  lv_status st = pool_track(b, ref, ref2, x, out, count_swaps, have_pool, err);
  b->soft = false;
  if (depth >= FOLLOW_DEPTH || (st == LV_OK && b->last_min >= FOLLOW_MIN)) return st;
  if (st != LV_OK && st != LV_ERR_NUMERIC) return st;
  shape *mid = malloc(b->m * sizeof *mid);
  if (!mid) return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  const double xm = 0.5 * (x0 + x);
  st = follow(b, ref, NULL, x0, xm, mid, false, depth + 1, false, err);
  if (st == LV_OK) st = follow(b, mid, ref2, xm, x, out, count_swaps, depth + 1, false, err);
  free(mid);
  return st;
}

/* Side mode j (j >= b->m) at rho: side cside[j], rank cp[j], the sheave rim
 * held (chain.c, gk_chain_side_root): u = N sin(g s) on its side (s from
 * the sheave), zero on the other side and at the rim, unit modal mass
 * (its rope's mass and its end mass; the Galerkin mass integrals P, E of
 * docs/model-travel-dpm.md section 2). A closed form, smooth in rho: no
 * tracking, no crossing (section 5, "Basis"). */
static void side_mode(builder *b, size_t j, double rho, shape *out) {
  const int sd = b->cside[j];
  chain_at(b, rho);
  const gk_chain *ch = &b->chain;
  const double om = gk_chain_side_root(ch, sd, b->cp[j]);
  const double l = sd == 0 ? ch->l[1] : ch->l[0], mass = sd == 0 ? ch->m[2] : ch->m[0];
  const double g = om / ch->c, gl = g * l;
  const double mm = mass * sin(gl) * sin(gl) + ch->mu * (0.5 * l - 0.25 * sin(2.0 * gl) / g);
  const double nrm = 1.0 / sqrt(mm);
  memset(out, 0, sizeof *out);
  for (int q = 0; q < GQ; q++) {
    const double x = g * l * b->xq[q];
    out->psi[sd][q] = nrm * sin(x);
    out->dpsi[sd][q] = nrm * gl * cos(x);
  }
  out->psi1[sd] = nrm * sin(gl);
  out->delta = 0.0;
  out->omega = om;
  out->rank = 0;
  b->pool_rho = NAN; /* the chain no longer matches the pool */
}

/* Tracked shapes at rho, followed from the reference ref at ref_x (NULL at
 * the first node: the lowest modes), and the integrals there. When ref2
 * is given (the node on the other side of an inserted node, at ref2_x), the
 * mode is also followed from it and *agree receives the least overlap of the
 * two tracked sets (1 when both neighbours give the same identity, sign and
 * diabatic state; a disagreement is an identity ambiguity, not an
 * interpolation error, and no refinement would cure it). */
static lv_status node_eval(builder *b, const gk_layout *L, double rho, const shape *ref,
                           double ref_x, const shape *ref2, double ref2_x, shape *tracked,
                           double *v, double *agree, lv_error *err) {
  shape lo[LV_GALERKIN_MAX_MODES], hi[LV_GALERKIN_MAX_MODES];
  lv_status st = LV_OK;
  if (ref2) {
    /* lo as scratch: the mode followed from the other neighbour */
    st = follow(b, ref2, ref, ref2_x, rho, lo, false, 0, false, err);
  }
  if (st == LV_OK && ref) {
    /* the candidates at rho are in the pool unless the first follow bisected */
    st = follow(b, ref, ref2, ref_x, rho, tracked, true, 0, ref2 != NULL, err);
  } else if (st == LV_OK) {
    /* the first node: the lowest modes, tracked from themselves, so
     * that a near-crossing's diabatic state applies there as at every other
     * point (the raw eigenvectors at a range end inside a window were a jump
     * the refinement could not resolve: lab rig n = 8) */
    chain_at(b, rho);
    double w[LV_GALERKIN_MAX_MODES], prev = 0.0;
    for (size_t j = 0; j < b->m; j++) w[j] = prev = gk_chain_root(&b->chain, j + 1, prev);
    st = candidates_band(b, rho, w, b->m, BAND, err);
    if (st == LV_OK) {
      /* the lowest m candidates as their own references */
      shape *self = malloc(b->m * sizeof *self);
      if (!self) return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
      for (size_t j = 0; j < b->m; j++) self[j] = b->pool[j];
      st = pool_track(b, self, NULL, rho, tracked, false, true, err);
      free(self);
    }
  }
  if (st == LV_OK && ref2) {
    const double lc = b->car_rope0 - rho, lw = b->lt - lc;
    for (size_t j = 0; j < b->m; j++) {
      const double o = overlap(b, &tracked[j], &lo[j], lc, lw);
      if (o < *agree) {
        *agree = o;
        b->agree_rho = rho;
      }
    }
  }
  /* the shapes at rho -+ hfd, tracked from those at rho: over 1e-5 of the
   * rope a mode is followed to itself or its near-crossing partner */
  if (st == LV_OK) st = pool_track(b, tracked, NULL, rho - b->hfd, lo, false, false, err);
  if (st == LV_OK) st = pool_track(b, tracked, NULL, rho + b->hfd, hi, false, false, err);
  for (size_t j = b->m; st == LV_OK && j < b->mt; j++) {
    side_mode(b, j, rho, &tracked[j]);
    side_mode(b, j, rho - b->hfd, &lo[j]);
    side_mode(b, j, rho + b->hfd, &hi[j]);
  }
  if (st == LV_OK) integrals(b, L, rho, tracked, lo, hi, v);
  return st;
}

/* Finite-difference weights c[k][j] (k = 0..2: value, first and second
 * derivative) at z from the values at the nodes x[0..np-1], arbitrary
 * spacing (Fornberg's recursion, Math. Comp. 51, 1988). */
#define STENCIL 7
static void fd_weights(double z, const double *x, size_t np, double c[3][STENCIL]) {
  memset(c, 0, 3 * sizeof c[0]);
  double c1 = 1.0, c4 = x[0] - z;
  c[0][0] = 1.0;
  for (size_t i = 1; i < np; i++) {
    const size_t mn = i < 2 ? i : 2;
    double c2 = 1.0;
    const double c5 = c4;
    c4 = x[i] - z;
    for (size_t j = 0; j < i; j++) {
      const double c3 = x[i] - x[j];
      c2 *= c3;
      if (j == i - 1) {
        for (size_t k = mn; k >= 1; k--)
          c[k][i] = c1 * ((double)k * c[k - 1][i - 1] - c5 * c[k][i - 1]) / c2;
        c[0][i] = -c1 * c5 * c[0][i - 1] / c2;
      }
      for (size_t k = mn; k >= 1; k--) c[k][j] = (c4 * c[k][j] - (double)k * c[k - 1][j]) / c3;
      c[0][j] = c4 * c[0][j] / c3;
    }
    c1 = c2;
  }
}

/* First and second node derivatives of every quantity: those of the sextic
 * through the seven nodes around the node (i-3..i+3, shifted inwards at the
 * ends), accurate to O(h^6) and O(h^5), so that the quintic Hermite
 * interpolant between the nodes is sixth-order accurate on the non-uniform
 * grid. Sixth order rather than the cubic's fourth because the tabulated
 * quantities change over a few centimetres where a near-crossing's
 * diabatic blend switches on (a degree-9 smoothstep in the frequency gap,
 * section 5 of the doc): the cubic needed 0.7 mm intervals there. The grid
 * may jump in spacing between neighbouring intervals; the stencil's error
 * there is governed by the product of the distances, small on the fine
 * side, and every interval's error is measured anyway. Needs n >= 7. */
static void node_derivs(size_t n, const double *x, const double *val, size_t len, double *der,
                        double *dd) {
  for (size_t i = 0; i < n; i++) {
    const size_t h = STENCIL / 2;
    const size_t s = i < h ? 0 : (i + h >= n ? n - STENCIL : i - h);
    double c[3][STENCIL];
    fd_weights(x[i], x + s, STENCIL, c);
    double *d1 = der + i * len, *d2 = dd + i * len;
    for (size_t k = 0; k < len; k++) d1[k] = d2[k] = 0.0;
    for (size_t j = 0; j < STENCIL; j++) {
      const double *f = val + (s + j) * len;
      for (size_t k = 0; k < len; k++) {
        d1[k] += c[1][j] * f[k];
        d2[k] += c[2][j] * f[k];
      }
    }
  }
}

/* The quintic Hermite interpolant of the node data (spline5.c): values,
 * first and second derivatives at both nodes of each interval, so it is
 * C2 and its rho-derivative is exact. */
static gk_spline5 spline(const lv_galerkin_table *t) {
  return (gk_spline5){.n = t->nodes, .len = t->L.len, .stride = t->L.len, .x = t->x,
                      .val = t->val, .der = t->der, .dd = t->dd};
}

/* Interval i with x_i <= rho <= x_{i+1}, or -1 outside the table (with a
 * rounding margin at the ends). */
static long find_interval(const lv_galerkin_table *t, double rho) {
  const gk_spline5 sp = spline(t);
  gk_spline5_point p;
  return gk_spline5_locate(&sp, rho, NULL, &p) == 0 ? (long)p.i : -1;
}

int gk_table_eval(const lv_galerkin_table *t, double rho, double *val, double *der) {
  const gk_spline5 sp = spline(t);
  gk_spline5_point p;
  if (gk_spline5_locate(&sp, rho, NULL, &p) != 0) return -1;
  gk_spline5_apply(&sp, &p, 0, 0, t->L.len, val);
  if (der) gk_spline5_apply(&sp, &p, 1, 0, t->L.len, der);
  return 0;
}

const gk_layout *gk_table_layout(const lv_galerkin_table *t) { return &t->L; }

/* Largest magnitude over the nodes of every group of quantities (one vector
 * or matrix of one side, the modal damping, the frequencies): the scale of
 * the relative error. */
#define N_GROUPS (2 * (GK_NVEC + GK_NMAT) + 2)
static void group_span(const gk_layout *L, int grp, size_t *off, size_t *cnt) {
  if (grp < 2 * (GK_NVEC + GK_NMAT)) {
    const int s = grp / (GK_NVEC + GK_NMAT), w = grp % (GK_NVEC + GK_NMAT);
    *off = w < GK_NVEC ? gk_vec(L, s, w) : gk_mat(L, s, w - GK_NVEC);
    *cnt = w < GK_NVEC ? L->m : L->m * L->m;
  } else {
    *off = grp == 2 * (GK_NVEC + GK_NMAT) ? gk_cm(L) : gk_w(L);
    *cnt = L->m;
  }
}

static void group_scales(const lv_galerkin_table *t, double *scale) {
  const size_t len = t->L.len;
  for (int grp = 0; grp < N_GROUPS; grp++) {
    size_t off, cnt;
    group_span(&t->L, grp, &off, &cnt);
    scale[grp] = 0.0;
    for (size_t i = 0; i < t->nodes; i++)
      for (size_t c = 0; c < cnt; c++) scale[grp] = fmax(scale[grp], fabs(t->val[i * len + off + c]));
  }
}

/* Relative error of the interpolated values v against the exact ones ex:
 * the largest over the groups of max |v - ex| / group scale. */
static double rel_error(const gk_layout *L, const double *scale, const double *v, const double *ex) {
  double worst = 0.0;
  for (int grp = 0; grp < N_GROUPS; grp++) {
    if (scale[grp] == 0.0) continue;
    size_t off, cnt;
    group_span(L, grp, &off, &cnt);
    for (size_t c = 0; c < cnt; c++) worst = fmax(worst, fabs(v[off + c] - ex[off + c]) / scale[grp]);
  }
  return worst;
}

/* The grid under construction. Every direct computation is a point of an
 * append-only pool (position, values, tracked shapes); the grid is the
 * ascending list of its node points and, per interval, the point at its
 * midpoint with the measured interpolation error there. Bisecting an
 * interval turns its midpoint into a node and appends the two new
 * midpoints: nothing computed is moved or recomputed. */
typedef struct {
  size_t len, m;
  size_t np, cap;            /* points */
  double *px, *pval;         /* [cap], [cap * len] */
  shape *ptr;                /* [cap * m] */
  size_t n;                  /* nodes */
  size_t *node, *mid;        /* [n], [n - 1]: point indices */
  double *merr;              /* [n - 1] */
  double *x, *val, *der, *dd; /* the nodes gathered for interpolation */
} grid;

static void grid_free(grid *g) {
  free(g->px);
  free(g->pval);
  free(g->ptr);
  free(g->node);
  free(g->mid);
  free(g->merr);
  free(g->x);
  free(g->val);
  free(g->der);
  free(g->dd);
  memset(g, 0, sizeof *g);
}

/* Room for `more` further points; returns false when out of memory. */
static bool grid_reserve(grid *g, size_t more) {
  if (g->np + more <= g->cap) return true;
  size_t cap = g->cap ? 2 * g->cap : 64;
  while (cap < g->np + more) cap *= 2;
  double *px = realloc(g->px, cap * sizeof *px);
  if (px) g->px = px;
  double *pv = realloc(g->pval, cap * g->len * sizeof *pv);
  if (pv) g->pval = pv;
  shape *pt = realloc(g->ptr, cap * g->m * sizeof *pt);
  if (pt) g->ptr = pt;
  if (!px || !pv || !pt) return false;
  g->cap = cap;
  return true;
}

/* New point at rho: the direct computation tracked from the point ref
 * (SIZE_MAX: none, the first node) and checked against ref2 (SIZE_MAX: no
 * check). Its index is *idx. */
static lv_status grid_point(builder *b, const gk_layout *L, grid *g, double rho, size_t ref,
                            size_t ref2, double *agree, size_t *idx, lv_error *err) {
  if (!grid_reserve(g, 1)) return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  const size_t k = g->np, m = g->m;
  g->px[k] = rho;
  lv_status st = node_eval(b, L, rho, ref == SIZE_MAX ? NULL : g->ptr + ref * m,
                           ref == SIZE_MAX ? rho : g->px[ref],
                           ref2 == SIZE_MAX ? NULL : g->ptr + ref2 * m,
                           ref2 == SIZE_MAX ? rho : g->px[ref2], g->ptr + k * m,
                           g->pval + k * g->len, agree, err);
  if (st == LV_OK) {
    g->np++;
    *idx = k;
  }
  return st;
}

/* The nodes gathered into contiguous arrays with their derivatives. */
static lv_status grid_gather(grid *g, lv_error *err) {
  const size_t n = g->n, len = g->len;
  free(g->x);
  free(g->val);
  free(g->der);
  free(g->dd);
  g->x = malloc(n * sizeof *g->x);
  g->val = malloc(n * len * sizeof *g->val);
  g->der = malloc(n * len * sizeof *g->der);
  g->dd = malloc(n * len * sizeof *g->dd);
  if (!g->x || !g->val || !g->der || !g->dd)
    return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  for (size_t i = 0; i < n; i++) {
    g->x[i] = g->px[g->node[i]];
    memcpy(g->val + i * len, g->pval + g->node[i] * len, len * sizeof *g->val);
  }
  node_derivs(n, g->x, g->val, len, g->der, g->dd);
  return LV_OK;
}

/* Every interval whose error exceeds tol bisected: its midpoint becomes a
 * node (already computed, tracked between its neighbours) and the two
 * halves get their midpoints computed (tracked from their left node,
 * checked against their right one). */
static lv_status refine(builder *b, const gk_layout *L, grid *g, double tol, size_t nsplit,
                        double *agree, lv_error *err) {
  const size_t n = g->n + nsplit;
  size_t *node = malloc(n * sizeof *node), *mid = malloc((n - 1) * sizeof *mid);
  double *merr = malloc((n - 1) * sizeof *merr);
  lv_status st = LV_OK;
  if (!node || !mid || !merr) st = lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  size_t k = 0;
  for (size_t i = 0; st == LV_OK && i < g->n; i++) {
    node[k] = g->node[i];
    if (i + 1 == g->n) break;
    if (g->merr[i] > tol) {
      node[k + 1] = g->mid[i];
      const size_t a = g->node[i], c = g->mid[i], e = g->node[i + 1];
      st = grid_point(b, L, g, 0.5 * (g->px[a] + g->px[c]), a, c, agree, &mid[k], err);
      if (st == LV_OK)
        st = grid_point(b, L, g, 0.5 * (g->px[c] + g->px[e]), c, e, agree, &mid[k + 1], err);
      k += 2;
    } else {
      mid[k] = g->mid[i];
      k++;
    }
  }
  if (st != LV_OK) {
    free(node);
    free(mid);
    free(merr);
    return st;
  }
  free(g->node);
  free(g->mid);
  free(g->merr);
  g->node = node;
  g->mid = mid;
  g->merr = merr;
  g->n = n;
  return LV_OK;
}

/* The builder state of a finished table (for the direct computations). */
static void builder_init(builder *b, const lv_galerkin_table *t, const lv_installation *inst) {
  memset(b, 0, sizeof *b);
  b->inst = inst;
  b->car_rope0 = t->car_rope0;
  b->lt = inst->rope.length;
  b->m = t->me;
  b->mt = t->L.m;
  b->cside = t->cside;
  b->cp = t->cp;
  b->xq = t->xq;
  b->wq = t->wq;
  b->hfd = 1e-5 * b->lt;
  b->min_overlap = 1.0;
  b->pool_rho = NAN;
}

static void builder_free(builder *b) {
  free(b->pool);
  free(b->rank);
  free(b->pool_o);
  free(b->pool_be);
}

/* The basis (docs/model-travel-dpm.md section 5, "Basis"): the lowest
 * GK_BODY_MODES stationary modes (the two body modes: car and counterweight
 * on their ropes), followed as eigenvectors; the other n - 2 the lowest side
 * modes with the rim held at rho0 (the table's first position), rank >= 2
 * on each side (rank 1 is a body mode with the rim held, which the
 * eigenvectors cover), car and counterweight side merged by frequency. */
#define GK_BODY_MODES 2
static void choose_basis(lv_galerkin_table *t, const lv_installation *inst, double rho0) {
  const size_t m = t->L.m;
  t->me = m < GK_BODY_MODES ? m : GK_BODY_MODES;
  gk_chain ch;
  const double lc = t->car_rope0 - rho0;
  gk_chain_init(&ch, inst, lc, inst->rope.length - lc);
  size_t p[2] = {2, 2};
  double w[2] = {gk_chain_side_root(&ch, 0, 2), gk_chain_side_root(&ch, 1, 2)};
  for (size_t j = t->me; j < m; j++) {
    const int sd = w[1] < w[0] ? 1 : 0;
    t->cside[j] = sd;
    t->cp[j] = p[sd];
    p[sd]++;
    w[sd] = gk_chain_side_root(&ch, sd, p[sd]);
  }
}

lv_status lv_galerkin_table_build(const lv_installation *inst, int modes, double car_rope0,
                                  double rho_min, double rho_max, double tol,
                                  lv_galerkin_table **table, lv_error *err) {
  *table = NULL;
  if (!lv_galerkin_supports(inst))
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "roping",
                       "the DPM travel simulation supports plain 1:1 roping only (the LPM "
                       "covers every reeving: --model lpm)");
  if (modes < 1 || modes > LV_GALERKIN_MAX_MODES)
    return lv_error_at(err, LV_ERR_INPUT, "", 0, "modes",
                       "%d must be in 1..%d (elastic modes; the rigid-body coordinate is always "
                       "in)", modes, LV_GALERKIN_MAX_MODES);
  const double lt = inst->rope.length;
  if (!(rho_max > rho_min) || !(car_rope0 - rho_max > 0.0) || !(car_rope0 - rho_min < lt))
    return lv_error_set(err, LV_ERR_INPUT, "galerkin: table range [%g, %g] m outside the rope",
                        rho_min, rho_max);
  if (!(tol > 0.0)) tol = 1e-6;
  gsl_set_error_handler_off();
  lv_galerkin_table *t = calloc(1, sizeof *t);
  if (!t) return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  t->inst = *inst;
  t->car_rope0 = car_rope0;
  gk_layout *L = &t->L;
  L->m = (size_t)modes;
  L->side_len = GK_NVEC * L->m + GK_NMAT * L->m * L->m;
  L->len = 2 * L->side_len + 2 * L->m;
  gsl_integration_glfixed_table *gl = gsl_integration_glfixed_table_alloc(GQ);
  if (!gl) {
    free(t);
    return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  }
  for (size_t q = 0; q < GQ; q++) gsl_integration_glfixed_point(0.0, 1.0, q, &t->xq[q], &t->wq[q], gl);
  gsl_integration_glfixed_table_free(gl);
  choose_basis(t, inst, rho_min);
  builder b;
  builder_init(&b, t, inst);
  const size_t len = L->len, m = L->m;
  /* initial grid: about 1 % of the rope per interval, at least 8 intervals */
  size_t nint = (size_t)ceil((rho_max - rho_min) / (0.01 * lt));
  if (nint < 8) nint = 8;
  /* the finest interval refinement may reach (a guard against a quantity
   * that is not smooth, which no grid resolves) */
  const double hmin = 1e-7 * lt;
  double *scratch = malloc(len * sizeof *scratch);
  grid g;
  memset(&g, 0, sizeof g);
  g.len = len;
  g.m = m;
  g.n = nint + 1;
  g.node = malloc(g.n * sizeof *g.node);
  g.mid = malloc(nint * sizeof *g.mid);
  g.merr = malloc(nint * sizeof *g.merr);
  lv_status st = LV_OK;
  double errv = INFINITY, agree = 1.0;
  double scale[N_GROUPS];
  if (!scratch || !g.node || !g.mid || !g.merr || !grid_reserve(&g, 2 * nint + 1))
    st = lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  /* coarse nodes in order, each tracked from the previous one; then the
   * midpoints */
  for (size_t i = 0; st == LV_OK && i <= nint; i++) {
    const double x = i == nint ? rho_max : rho_min + (rho_max - rho_min) * (double)i / (double)nint;
    st = grid_point(&b, L, &g, x, i ? g.node[i - 1] : SIZE_MAX, SIZE_MAX, NULL, &g.node[i], err);
  }
  for (size_t i = 0; st == LV_OK && i < nint; i++)
    st = grid_point(&b, L, &g, 0.5 * (g.px[g.node[i]] + g.px[g.node[i + 1]]), g.node[i],
                    g.node[i + 1], &agree, &g.mid[i], err);
  while (st == LV_OK) {
    if (agree < 0.9) {
      st = lv_error_set(err, LV_ERR_NUMERIC,
                        "galerkin: mode identity ambiguous (neighbouring nodes track a mode to "
                        "states with overlap %.3f at rho = %g m)", agree, b.agree_rho);
      break;
    }
    if ((st = grid_gather(&g, err)) != LV_OK) break;
    t->nodes = g.n;
    t->x = g.x;
    t->val = g.val;
    t->der = g.der;
    t->dd = g.dd;
    group_scales(t, scale);
    errv = 0.0;
    size_t nsplit = 0;
    double hsplit = INFINITY, xworst = NAN;
    for (size_t i = 0; i + 1 < g.n; i++) {
      gk_table_eval(t, 0.5 * (g.x[i] + g.x[i + 1]), scratch, NULL);
      g.merr[i] = rel_error(L, scale, scratch, g.pval + g.mid[i] * len);
      if (g.merr[i] > errv) xworst = 0.5 * (g.x[i] + g.x[i + 1]);
      errv = fmax(errv, g.merr[i]);
      if (g.merr[i] > tol) {
        nsplit++;
        hsplit = fmin(hsplit, g.x[i + 1] - g.x[i]);
      }
    }
    t->x = t->val = t->der = t->dd = NULL;
    if (nsplit == 0) break;
    if (g.n + nsplit > MAX_NODES || 0.5 * hsplit < hmin) {
      st = lv_error_set(err, LV_ERR_NUMERIC,
                        "galerkin: modal table error %.2g above %.2g with %zu nodes (finest "
                        "interval %.3g m; largest error at rho = %.6g m)", errv, tol, g.n, hsplit,
                        xworst);
      break;
    }
    st = refine(&b, L, &g, tol, nsplit, &agree, err);
  }
  free(scratch);
  builder_free(&b);
  if (st == LV_OK) {
    t->tr = malloc(g.n * m * sizeof *t->tr);
    if (!t->tr) st = lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  }
  if (st != LV_OK) {
    grid_free(&g);
    free(t);
    return st;
  }
  for (size_t i = 0; i < g.n; i++) memcpy(t->tr + i * m, g.ptr + g.node[i] * m, m * sizeof *t->tr);
  t->nodes = g.n;
  t->x = g.x;
  t->val = g.val;
  t->der = g.der;
  t->dd = g.dd;
  g.x = g.val = g.der = g.dd = NULL;
  double hmn = INFINITY, hmx = 0.0;
  for (size_t i = 0; i + 1 < t->nodes; i++) {
    hmn = fmin(hmn, t->x[i + 1] - t->x[i]);
    hmx = fmax(hmx, t->x[i + 1] - t->x[i]);
  }
  grid_free(&g);
  t->hmin = hmn;
  t->hmax = hmx;
  t->agree = agree;
  t->info.nodes = t->nodes;
  t->info.rho_min = rho_min;
  t->info.rho_max = rho_max;
  t->info.max_interp_error = errv;
  t->info.min_overlap = b.min_overlap;
  t->info.solves = b.solves;
  t->info.swaps = b.swaps;
  *table = t;
  return LV_OK;
}

void lv_galerkin_table_free(lv_galerkin_table *t) {
  if (!t) return;
  free(t->x);
  free(t->val);
  free(t->der);
  free(t->dd);
  free(t->tr);
  free(t);
}

void lv_galerkin_table_get_info(const lv_galerkin_table *t, lv_galerkin_table_info *info) {
  *info = t->info;
}

void gk_table_grid(const lv_galerkin_table *t, double *h_min, double *h_max, double *agree) {
  if (h_min) *h_min = t->hmin;
  if (h_max) *h_max = t->hmax;
  if (agree) *agree = t->agree;
}

void gk_table_node_data(const lv_galerkin_table *t, const double **val, const double **der,
                        const double **dd) {
  *val = t->val;
  *der = t->der;
  *dd = t->dd;
}

size_t gk_table_nodes(const lv_galerkin_table *t, const double **x) {
  *x = t->x;
  return t->nodes;
}

lv_status gk_table_direct(const lv_galerkin_table *t, double rho, double *val, lv_error *err) {
  const long i = find_interval(t, rho);
  if (i < 0) return lv_error_set(err, LV_ERR_INPUT, "galerkin: rho %g m outside the table", rho);
  builder b;
  builder_init(&b, t, &t->inst);
  shape *tr = malloc(b.mt * sizeof *tr);
  lv_status st = LV_OK;
  if (!tr) st = lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  double agree = 1.0;
  /* as an inserted node: tracked from the interval's left node, checked
   * against its right one */
  if (st == LV_OK)
    st = node_eval(&b, &t->L, rho, t->tr + (size_t)i * b.mt, t->x[i], t->tr + (size_t)(i + 1) * b.mt,
                   t->x[i + 1], tr, val, &agree, err);
  if (st == LV_OK && agree < 0.9)
    st = lv_error_set(err, LV_ERR_NUMERIC, "galerkin: mode identity ambiguous at rho = %g m", rho);
  builder_free(&b);
  free(tr);
  return st;
}

lv_status lv_galerkin_table_frequencies(const lv_galerkin_table *t, double rho,
                                        double *interp_hz, double *direct_hz, lv_error *err) {
  const gk_layout *L = &t->L;
  double *v = malloc(L->len * sizeof *v);
  if (!v) return lv_error_set(err, LV_ERR_NOMEM, "galerkin: out of memory");
  lv_status st = LV_OK;
  if (gk_table_eval(t, rho, v, NULL) != 0)
    st = lv_error_set(err, LV_ERR_INPUT, "galerkin: rho %g m outside the table", rho);
  if (st == LV_OK && interp_hz)
    for (size_t j = 0; j < L->m; j++) interp_hz[j] = v[gk_w(L) + j] / (2.0 * M_PI);
  if (st == LV_OK && direct_hz) {
    st = gk_table_direct(t, rho, v, err);
    if (st == LV_OK)
      for (size_t j = 0; j < L->m; j++) direct_hz[j] = v[gk_w(L) + j] / (2.0 * M_PI);
  }
  free(v);
  return st;
}

bool lv_galerkin_supports(const lv_installation *inst) { return lv_installation_is_plain_1to1(inst); }
