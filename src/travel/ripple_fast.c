/* Torque ripple and phase currents for the travel's hot loops. The drive's
 * lv_drive_ripple calls sin once per harmonic; with integer orders (the
 * usual case: orders are harmonics of the shaft or electrical revolution)
 * every harmonic follows from ONE sin/cos pair of the shaft angle: the
 * electrical angle is p times it (p, the pole pairs, is an integer), the
 * powers e^{i 2^j theta} come by squaring and e^{i k theta} as the product
 * of those of k's binary digits (a few multiplications; rounding ~ 100 eps
 * for the 72nd harmonic of the shaft, order 12 electrical of 6 pole
 * pairs). Other
 * cases (non-integer orders, a measured ripple signal) use lv_drive_ripple. */
#include <math.h>
#include <string.h>

#include "runner.h"

#define FAST_MAX_ORDER 64
#define POW2 7 /* binary powers kept: orders and pole pairs below 2^7 */

void trv_ripple_init(trv_ripple *rp, const lv_drive_params *par) {
  memset(rp, 0, sizeof *rp);
  rp->par = par;
  rp->fast = par->ripple_signal == NULL && par->pole_pairs >= 1 && par->pole_pairs < (1 << POW2);
  for (size_t k = 0; k < par->n_ripple && rp->fast; k++) {
    const double o = par->ripple[k].order;
    if (!(fabs(o) <= FAST_MAX_ORDER) || o != floor(o) || o == 0.0) {
      rp->fast = false;
      break;
    }
    rp->cph[k] = cos(par->ripple[k].phase);
    rp->sph[k] = sin(par->ripple[k].phase);
    const int ko = (int)fabs(o);
    if (par->ripple[k].reference == LV_RIPPLE_ELECTRICAL) {
      if (ko > rp->kmax_e) rp->kmax_e = ko;
    } else if (ko > rp->kmax_m) {
      rp->kmax_m = ko;
    }
  }
}

/* e^{i theta 2^j} for j = 0..6 by repeated squaring from (c0, s0) =
 * e^{i theta} (7 values cover orders up to 127) */
static void powers(double c0, double s0, int kmax, double *c, double *s) {
  c[0] = c0;
  s[0] = s0;
  for (int j = 1; j < POW2 && (1 << j) <= kmax; j++) {
    c[j] = c[j - 1] * c[j - 1] - s[j - 1] * s[j - 1];
    s[j] = 2.0 * s[j - 1] * c[j - 1];
  }
}

/* cos and sin of k theta from the binary powers */
static void harmonic(const double *pc, const double *ps, int k, double *c, double *s) {
  double cr = 1.0, sr = 0.0;
  for (int j = 0; k; j++, k >>= 1) {
    if (!(k & 1)) continue;
    const double cn = cr * pc[j] - sr * ps[j];
    sr = sr * pc[j] + cr * ps[j];
    cr = cn;
  }
  *c = cr;
  *s = sr;
}

double trv_ripple_eval(const trv_ripple *rp, double theta_m, double i_q, double t) {
  const lv_drive_params *par = rp->par;
  if (par->n_ripple == 0 && !par->ripple_signal) return 0.0;
  if (!rp->fast) return lv_drive_ripple(par, theta_m, i_q, t);
  double cm[POW2], sm[POW2], ce[POW2], se[POW2];
  const double c1 = cos(theta_m), s1 = sin(theta_m);
  if (rp->kmax_m) powers(c1, s1, rp->kmax_m, cm, sm);
  if (rp->kmax_e) {
    /* e^{i p theta}: p's binary digits over the shaft angle's powers */
    double pc[POW2], ps[POW2], ce1, se1;
    powers(c1, s1, par->pole_pairs, pc, ps);
    harmonic(pc, ps, par->pole_pairs, &ce1, &se1);
    powers(ce1, se1, rp->kmax_e, ce, se);
  }
  double sum = 0.0;
  for (size_t k = 0; k < par->n_ripple; k++) {
    const lv_ripple_term *r = &par->ripple[k];
    const double amp = r->proportional_to_iq ? r->per_ampere * i_q : r->amplitude;
    const int ko = (int)fabs(r->order);
    const bool el = r->reference == LV_RIPPLE_ELECTRICAL;
    double c, s;
    harmonic(el ? ce : cm, el ? se : sm, ko, &c, &s);
    if (r->order < 0) s = -s;
    /* sin(k theta + phase) */
    sum += amp * (s * rp->cph[k] + c * rp->sph[k]);
  }
  return sum;
}

/* lv_drive_dq_to_abc with one sin/cos pair: cos(theta - 2 pi k / 3) by the
 * addition theorem. */
void trv_dq_to_abc(double theta_s, double d, double q, double *a, double *b, double *c) {
  const double co = cos(theta_s), si = sin(theta_s);
  const double h = 0.5, r = 0.5 * sqrt(3.0);
  /* x_k = d cos(th_k) - q sin(th_k), th_k = theta_s - 2 pi k / 3 */
  const double c1 = -h * co + r * si, s1 = -h * si - r * co; /* k = 1 */
  const double c2 = -h * co - r * si, s2 = -h * si + r * co; /* k = 2 */
  *a = d * co - q * si;
  *b = d * c1 - q * s1;
  *c = d * c2 - q * s2;
}
