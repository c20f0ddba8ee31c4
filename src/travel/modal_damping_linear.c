/* Damped small vibrations of the LPM/FE mechanics about a static
 * equilibrium: the check that the modal damping gives each damped elastic
 * mode the total ratio damping.modal_ratio (docs/model-damping.md). The
 * state matrix [0 I; dqdd/dq dqdd/dqd] comes from central differences of
 * the mechanics' own accelerations (trv_mech_accel, modal force included),
 * so the test sees exactly what the simulation integrates. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/travel.h"
#include "travel_internal.h"

typedef struct {
  double f, z;
} mode_pair;

static int by_freq(const void *a, const void *b) {
  const double x = ((const mode_pair *)a)->f, y = ((const mode_pair *)b)->f;
  return (x > y) - (x < y);
}

lv_status lv_travel_linear_damping(const lv_installation *inst, int masses, double car_rope,
                                   bool modal_damping, double *freq_hz, double *zeta,
                                   size_t *count, lv_error *err) {
  *count = 0;
  trv_mech m;
  lv_status st = trv_mech_init(&m, inst, masses, car_rope, err);
  if (st != LV_OK) return st;
  /* the guide friction is no linear damper: at rest the slope F0 / v_s of its smoothed law is
   * an artefact of the smoothing, in motion its slope vanishes (docs/model-damping.md,
   * section 6); the small vibrations here carry the viscous dampers only */
  m.side[0].friction = m.side[1].friction = 0.0;
  if (modal_damping && (st = trv_mech_modal_init(&m, inst, 0.0, 0.0, err)) != LV_OK) {
    trv_mech_free(&m);
    return st;
  }
  const size_t nd = m.ndof, ns = 2 * nd;
  double *buf = malloc((5 * nd + ns * ns + 2 * ns) * sizeof *buf);
  mode_pair *pairs = malloc(nd * sizeof *pairs);
  if (!buf || !pairs) {
    free(buf);
    free(pairs);
    trv_mech_free(&m);
    return lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory");
  }
  double *q = buf, *qd = q + nd, *ap = qd + nd, *am = ap + nd, *a0 = am + nd, *A = a0 + nd;
  double *wr = A + ns * ns, *wi = wr + ns;
  double tau;
  trv_mech_static(&m, 0.0, q, &tau);
  memset(qd, 0, nd * sizeof *qd);
  memset(A, 0, ns * ns * sizeof *A);
  for (size_t i = 0; i < nd; i++) A[i * ns + nd + i] = 1.0;
  /* steps scaled to each coordinate (as lv_travel_linear_frequencies); the
   * velocity terms are at most quadratic, so central differences are exact
   * for them up to rounding */
  double wscale = 1e-9;
  for (size_t i = 1; i < nd; i++) wscale = fmax(wscale, fabs(q[i]));
  for (size_t j = 0; j < ns; j++) {
    double *x = j < nd ? q + j : qd + (j - nd);
    const double h = j < nd ? 1e-4 * (j == 0 ? fmax(wscale, 1e-6) : wscale)
                            : 1e-4 * wscale * 2.0 * M_PI * 100.0;
    const double x0 = *x;
    *x = x0 + h;
    int r1 = trv_mech_accel(&m, q, qd, tau, ap, NULL);
    *x = x0 - h;
    int r2 = trv_mech_accel(&m, q, qd, tau, am, NULL);
    *x = x0;
    if (r1 || r2) {
      st = lv_error_set(err, LV_ERR_NUMERIC, "travel: linearisation left the rope");
      goto done;
    }
    for (size_t i = 0; i < nd; i++) A[(nd + i) * ns + j] = (ap[i] - am[i]) / (2.0 * h);
  }
  lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', (lapack_int)ns, A, (lapack_int)ns,
                                  wr, wi, NULL, 1, NULL, 1);
  if (info != 0) {
    st = lv_error_set(err, LV_ERR_NUMERIC, "travel: eigenvalues failed (LAPACK info %d)",
                      (int)info);
    goto done;
  }
  size_t c = 0;
  for (size_t i = 0; i < ns; i++)
    if (wi[i] > 0.0 && c < nd) {
      const double mag = hypot(wr[i], wi[i]);
      pairs[c].f = mag / (2.0 * M_PI);
      pairs[c].z = -wr[i] / mag;
      c++;
    }
  qsort(pairs, c, sizeof *pairs, by_freq);
  for (size_t i = 0; i < c; i++) {
    freq_hz[i] = pairs[i].f;
    zeta[i] = pairs[i].z;
  }
  *count = c;
done:
  free(buf);
  free(pairs);
  trv_mech_free(&m);
  return st;
}
