/* Stationary modes of the plain 1:1 system in closed form (the table's modal
 * solver; docs/model-travel-dpm.md, section 5): counterweight mass, rope of
 * length l_w, sheave (rim mass I / r^2), rope of length l_c, car mass, with
 * the axial rope displacement u(s) along the path (src/model/network_1to1.c:
 * u(0) = y_w, u(l_w) = -r theta, u(l_t) = -y_c).
 *
 * Pruefer angle: with v = u' / g (g = omega / c, c = sqrt(EA / mu)) write
 * (v, u) = R (cos phi, sin phi). On a uniform span phi grows by g l; at a
 * point mass m, u is continuous and v drops by a u with a = m omega / Z
 * (Z = sqrt(EA mu)), i.e. phi grows by atan2(a sin^2 phi, 1 - a sin phi cos
 * phi), in [0, pi). The end masses are point masses at free ends (v = 0
 * beyond them), so from phi = pi/2 at the counterweight end the end angle
 * theta(omega) = phi_end - pi/2 is 0 at omega = 0 (the rigid-body mode),
 * strictly increasing (Sturm), and elastic mode k is the single root of
 * theta(omega) = k pi. Hence: the rank of every frequency is known without
 * any search (the number of natural frequencies below omega is
 * floor(theta / pi) + 1), each root is bracketed a priori
 * (omega l_t / c <= theta < omega l_t / c + 3 pi), and a safeguarded Newton
 * iteration on theta with its analytic derivative converges in a few
 * steps. Replaces the general network solve (Wittrick-Williams count,
 * Brent, SVD null space) for the one network the DPM covers. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>
#include <math.h>

#include "galerkin_internal.h"

void gk_chain_init(gk_chain *ch, const lv_installation *inst, double lc, double lw) {
  const double ea = inst->rope.axial_stiffness, mu = inst->rope.linear_density;
  ch->c = sqrt(ea / mu);
  ch->z = sqrt(ea * mu);
  ch->mu = mu;
  ch->m[0] = inst->counterweight.mass;
  ch->m[1] = inst->sheave.inertia / (inst->sheave.radius * inst->sheave.radius);
  ch->m[2] = inst->car.mass;
  ch->l[0] = lw;
  ch->l[1] = lc;
}

/* Pruefer angle grown by a point mass with a = m omega / Z, and its
 * derivative (dphi: d phi / d omega before and after; da: d a / d omega). */
static void mass_jump(double *phi, double *dphi, double a, double da) {
  const double s = sin(*phi), c = cos(*phi);
  const double n = a * s * s, d = 1.0 - a * s * c, q = n * n + d * d;
  const double dd_phi = (d * 2.0 * a * s * c + n * a * (c * c - s * s)) / q;
  const double dd_a = (d * s * s + n * s * c) / q;
  *phi += atan2(n, d);
  if (dphi) *dphi = *dphi * (1.0 + dd_phi) + dd_a * da;
}

double gk_chain_theta(const gk_chain *ch, double omega, double *dtheta) {
  double phi = 0.5 * M_PI, dphi = 0.0;
  double *dp = dtheta ? &dphi : NULL;
  for (int k = 0; k < 3; k++) {
    mass_jump(&phi, dp, ch->m[k] * omega / ch->z, ch->m[k] / ch->z);
    if (k < 2) {
      phi += omega * ch->l[k] / ch->c;
      dphi += ch->l[k] / ch->c;
    }
  }
  if (dtheta) *dtheta = dphi;
  return phi - 0.5 * M_PI;
}

size_t gk_chain_count_below(const gk_chain *ch, double omega) {
  if (!(omega > 0.0)) return 0;
  return (size_t)floor(gk_chain_theta(ch, omega, NULL) / M_PI);
}

/* The matching determinant at the sheave: the counterweight side shot from
 * its end, (u, v - a_sh u) just past the rim mass, against the car side shot
 * back from the car, (u_c, v_c): zero exactly at the natural frequencies, and
 * an entire, smooth function of omega (no staircase: both sides are
 * normalised, the heavy masses enter through bounded angles). */
static double match_det(double omega, void *p) {
  const gk_chain *ch = p;
  const double g = omega / ch->c, lw = ch->l[0], lc = ch->l[1];
  const double aw = ch->m[0] * omega / ch->z, ash = ch->m[1] * omega / ch->z;
  const double ac = ch->m[2] * omega / ch->z;
  const double nw = hypot(1.0, aw), Aw = 1.0 / nw, Bw = -aw / nw;
  const double uw = Aw * cos(g * lw) + Bw * sin(g * lw), vw = -Aw * sin(g * lw) + Bw * cos(g * lw);
  const double p0 = atan2(1.0, ac) - g * lc;
  return uw * cos(p0) - (vw - ash * uw) * sin(p0);
}

double gk_chain_root(const gk_chain *ch, size_t k, double guess) {
  const double lt = ch->l[0] + ch->l[1], target = (double)k * M_PI;
  double lo = fmax(0.0, ((double)k - 3.0) * M_PI * ch->c / lt), hi = target * ch->c / lt;
  /* the previous mode's frequency (theta = (k - 1) pi) is a lower bound */
  if (guess > lo && guess < hi && gk_chain_theta(ch, guess, NULL) <= target) lo = guess;
  /* bisection on the count (theta) until mode k is the only one in
   * (lo, hi); then Brent (GSL) on the smooth matching determinant, which
   * changes sign exactly once there. theta is a staircase where the masses
   * are heavy (plateaus at half multiples of pi, a steep rise through each
   * k pi), on which neither Newton nor Brent converge fast. */
  double tlo = gk_chain_theta(ch, lo, NULL), thi = gk_chain_theta(ch, hi, NULL);
  for (int it = 0; it < 200 && !(tlo >= target - M_PI && thi < target + M_PI); it++) {
    const double mid = 0.5 * (lo + hi), tm = gk_chain_theta(ch, mid, NULL);
    if (!(mid > lo && mid < hi)) break;
    if (tm < target) lo = mid, tlo = tm;
    else hi = mid, thi = tm;
  }
  if (tlo == target) return lo;
  gsl_function F = {match_det, (void *)ch};
  double flo = match_det(lo, (void *)ch), fhi = match_det(hi, (void *)ch);
  gsl_root_fsolver *sv = NULL;
  if (flo * fhi < 0.0) sv = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (sv && gsl_root_fsolver_set(sv, &F, lo, hi) == GSL_SUCCESS) {
    for (int it = 0; it < 100; it++) {
      if (gsl_root_fsolver_iterate(sv) != GSL_SUCCESS) break;
      const double a = gsl_root_fsolver_x_lower(sv), b = gsl_root_fsolver_x_upper(sv);
      if (gsl_root_test_interval(a, b, 0.0, 4e-16) == GSL_SUCCESS) {
        const double w = gsl_root_fsolver_root(sv);
        gsl_root_fsolver_free(sv);
        return w;
      }
    }
  }
  gsl_root_fsolver_free(sv);
  /* fallback: bisection on theta to rounding */
  while (hi - lo > 4e-16 * hi) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;
    if (gk_chain_theta(ch, mid, NULL) < target) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

/* int_0^l (A cos(g x) + B sin(g x))^2 dx */
static double span_square(double A, double B, double g, double l) {
  const double gl = g * l, s2 = sin(2.0 * gl), c2 = cos(2.0 * gl);
  return 0.5 * (A * A + B * B) * l + 0.25 * (A * A - B * B) * s2 / g + 0.5 * A * B * (1.0 - c2) / g;
}

/* Each side shot from its own end at omega: the counterweight side's
 * coefficients (Aw, Bw) with u(0) along its mass condition, the car side's
 * (Ac, Bc) with the car's, and the directions of the two matching
 * equations' solutions at the sheave, t[0] from continuity of u, t[1] from
 * the rim mass's jump of v (angles of (alpha, beta), the amplitudes of the
 * two sides). */
typedef struct {
  double Aw, Bw, Ac, Bc, uw, psi, t[2];
} sides;

static void shoot_sides(const gk_chain *ch, double omega, sides *sd) {
  const double g = omega / ch->c, lw = ch->l[0], lc = ch->l[1];
  const double aw = ch->m[0] * omega / ch->z, ash = ch->m[1] * omega / ch->z;
  const double ac = ch->m[2] * omega / ch->z;
  /* counterweight side: u(0) = 1, v(0) = u'/g = -aw (its mass at a free end) */
  const double nw = hypot(1.0, aw);
  sd->Aw = 1.0 / nw;
  sd->Bw = -aw / nw;
  const double uw = sd->Aw * cos(g * lw) + sd->Bw * sin(g * lw);
  const double vw = -sd->Aw * sin(g * lw) + sd->Bw * cos(g * lw);
  /* car side: at x = l_c, (u, v) along (1, ac) (v = ac u there) */
  sd->psi = atan2(1.0, ac);
  const double p0 = sd->psi - g * lc;
  sd->Ac = sin(p0);
  sd->Bc = cos(p0);
  sd->uw = uw;
  /* alpha uw = beta uc, alpha (vw - ash uw) = beta vc, (uc, vc) = (Ac, Bc) */
  sd->t[0] = atan2(uw, sd->Ac);
  sd->t[1] = atan2(vw - ash * uw, sd->Bc);
}

/* a - b reduced to (-pi/2, pi/2] (directions, not vectors) */
static double dir_diff(double a, double b) {
  double d = fmod(a - b, M_PI);
  if (d > 0.5 * M_PI) d -= M_PI;
  if (d <= -0.5 * M_PI) d += M_PI;
  return d;
}

void gk_chain_shape(const gk_chain *ch, double omega, double coef[4], double *delta) {
  /* Spans: 0 counterweight side (x from the counterweight), 1 car side (x
   * from the sheave); u = A cos(g x) + B sin(g x). Each side is shot from
   * its own end (so each satisfies its end condition exactly) and the two
   * are matched at the sheave. Shooting through the sheave instead leaves
   * the residual of the frequency equation in the far side: theta is so
   * steep at heavy masses (d theta / d ln omega ~ 1e13 on the lab rig at
   * 835 Hz) that a root exact to rounding leaves ~1e-3 of the far side
   * wrong. Of the two matching equations (continuity, the rim mass's jump)
   * at a root to rounding each gives the amplitude ratio with an error
   * proportional to its sensitivity to omega; the two directions are
   * combined with weights inverse to the squared sensitivities (measured by
   * a relative step of 1e-7 in omega), a smooth function of the position
   * (choosing one equation by size switched between them and put the worse
   * one's noise into the table: 2.6e-8 against 1.5e-9 on the lab rig). */
  const double g = omega / ch->c, lw = ch->l[0], lc = ch->l[1];
  sides sd, sp;
  shoot_sides(ch, omega, &sd);
  shoot_sides(ch, omega * (1.0 + 1e-7), &sp);
  const double s0 = fabs(dir_diff(sp.t[0], sd.t[0])), s1 = fabs(dir_diff(sp.t[1], sd.t[1]));
  const double w0 = s1 * s1 / (s0 * s0 + s1 * s1 + 1e-300);
  const double t = sd.t[0] + (1.0 - w0) * dir_diff(sd.t[1], sd.t[0]);
  const double al = cos(t), be = sin(t);
  coef[0] = al * sd.Aw;
  coef[1] = al * sd.Bw;
  coef[2] = be * sd.Ac;
  coef[3] = be * sd.Bc;
  const double u[3] = {coef[0], al * sd.uw, be * sin(sd.psi)};
  double mm = 0.0;
  for (int k = 0; k < 3; k++) mm += ch->m[k] * u[k] * u[k];
  mm += ch->mu * (span_square(coef[0], coef[1], g, lw) + span_square(coef[2], coef[3], g, lc));
  /* unit modal mass; sign: the body (coordinate) of largest kinetic share
   * positive, as lv_modal_sign_factor (coordinates y_w = u(0), theta =
   * -u(l_w) / r, y_c = -u(l_t)) */
  const double coord[3] = {u[0], -u[1], -u[2]};
  int best = 0;
  double wbest = -1.0;
  for (int k = 0; k < 3; k++) {
    const double wk = ch->m[k] * u[k] * u[k];
    if (wk > wbest * (1.0 + 1e-9)) wbest = wk, best = k;
  }
  const double f = (coord[best] < 0.0 ? -1.0 : 1.0) / sqrt(mm);
  for (int k = 0; k < 4; k++) coef[k] *= f;
  *delta = -u[1] * f;
}

typedef struct {
  const lv_installation *inst;
  double car_rope0, lt;
  size_t k1, k2;
} approach;

/* (w2^2 - w1^2) / (2 w1 w2) of modes k1 < k2 at rho */
static double separation(double rho, void *p) {
  const approach *a = p;
  gk_chain ch;
  const double lc = a->car_rope0 - rho;
  gk_chain_init(&ch, a->inst, lc, a->lt - lc);
  const double w1 = gk_chain_root(&ch, a->k1, 0.0), w2 = gk_chain_root(&ch, a->k2, w1);
  return (w2 * w2 - w1 * w1) / (2.0 * w1 * w2);
}

double gk_chain_closest_approach(const lv_installation *inst, double car_rope0, size_t k1,
                                 size_t k2, double lo, double x0, double hi, double *rho_star) {
  approach a = {inst, car_rope0, inst->rope.length, k1, k2};
  gsl_function F = {separation, &a};
  double flo = separation(lo, &a), fhi = separation(hi, &a), x = x0, fx = separation(x0, &a);
  /* a start below both ends: else the least of a few samples */
  for (int i = 1; i < 32 && !(fx < flo && fx < fhi); i++) {
    const double xi = lo + (hi - lo) * (double)i / 32.0, fi = separation(xi, &a);
    if (fi < fx) x = xi, fx = fi;
  }
  *rho_star = x;
  if (!(fx < flo && fx < fhi)) {
    *rho_star = flo < fhi ? lo : hi;
    return -1.0;
  }
  gsl_min_fminimizer *s = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
  if (!s) return -1.0;
  double best = fx;
  if (gsl_min_fminimizer_set_with_values(s, &F, x, fx, lo, flo, hi, fhi) == GSL_SUCCESS) {
    for (int it = 0; it < 200; it++) {
      if (gsl_min_fminimizer_iterate(s) != GSL_SUCCESS) break;
      const double l = gsl_min_fminimizer_x_lower(s), u = gsl_min_fminimizer_x_upper(s);
      /* rho to 1e-12 of the rope: the separation at its minimum is then
       * exact to ~(1e-12 l_t / width)^2 of itself */
      if (gsl_min_test_interval(l, u, 1e-12 * a.lt, 0.0) == GSL_SUCCESS) break;
    }
    *rho_star = gsl_min_fminimizer_x_minimum(s);
    best = gsl_min_fminimizer_f_minimum(s);
  }
  gsl_min_fminimizer_free(s);
  return best;
}

/* The side problem with the sheave rim held (docs/model-travel-dpm.md,
 * section 5, "Basis"): a rope of length l fixed at the sheave, u = sin(g s)
 * (s from the sheave), its end mass M free: M omega^2 u(l) = EA u'(l), i.e.
 * g l + atan(M omega / Z) = (p - 1/2) pi for side mode p >= 1 (the left
 * side strictly increasing in omega, so one root in
 * ((p - 1) pi, (p - 1/2) pi] of g l). */
typedef struct {
  double l, mass, c, z, target;
} side_eq;

static double side_residual(double omega, void *p) {
  const side_eq *e = p;
  return omega * e->l / e->c + atan(e->mass * omega / e->z) - e->target;
}

double gk_chain_side_root(const gk_chain *ch, int side, size_t p) {
  side_eq e = {side == 0 ? ch->l[1] : ch->l[0], side == 0 ? ch->m[2] : ch->m[0], ch->c, ch->z,
               ((double)p - 0.5) * M_PI};
  double lo = ((double)p - 1.0) * M_PI * ch->c / e.l, hi = e.target * ch->c / e.l;
  gsl_function F = {side_residual, &e};
  gsl_root_fsolver *sv = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (sv && side_residual(lo, &e) < 0.0 && side_residual(hi, &e) >= 0.0 &&
      gsl_root_fsolver_set(sv, &F, lo, hi) == GSL_SUCCESS) {
    for (int it = 0; it < 100; it++) {
      if (gsl_root_fsolver_iterate(sv) != GSL_SUCCESS) break;
      lo = gsl_root_fsolver_x_lower(sv);
      hi = gsl_root_fsolver_x_upper(sv);
      if (gsl_root_test_interval(lo, hi, 0.0, 4e-16) == GSL_SUCCESS) break;
    }
  }
  gsl_root_fsolver_free(sv);
  return 0.5 * (lo + hi);
}
