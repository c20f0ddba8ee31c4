/* Damped small vibrations of the LPM/FE mechanics about a static
 * equilibrium: the check that the modal damping gives each damped elastic
 * mode the total ratio damping.modal_ratio (docs/model-damping.md). The
 * state matrix [0 I; dqdd/dq dqdd/dqd] comes from central differences of
 * the mechanics' own accelerations (nm_accel on the installation's network,
 * modal force included), so the test sees exactly what the simulation
 * integrates. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/travel.h"
#include "network_model.h"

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
  /* without the guide friction: at rest the slope F0 / v_s of its smoothed law is an artefact
   * of the smoothing, in motion its slope vanishes (docs/model-damping.md section 6); the
   * small vibrations carry the viscous dampers only. The modal damping's table at this one
   * position. */
  nm_mech m;
  lv_status st = trv_network_mechanics_at(inst, masses, car_rope, &m, err);
  if (st == LV_OK && modal_damping)
    st = nm_modal_build(&m, inst, 0.0, 0.0, LV_TRAVEL_MODAL_TOL, &m.modal, err);
  const size_t nd = m.ndof, ns = 2 * nd;
  double *buf = st == LV_OK ? malloc((5 * nd + ns * ns + 2 * ns) * sizeof *buf) : NULL;
  mode_pair *pairs = st == LV_OK ? malloc(nd * sizeof *pairs) : NULL;
  if (st == LV_OK && (!buf || !pairs)) st = lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory");
  if (st != LV_OK) goto done;
  double *q = buf, *qd = q + nd, *ap = qd + nd, *am = ap + nd, *a0 = am + nd, *A = a0 + nd;
  double *wr = A + ns * ns, *wi = wr + ns, qf[NM_MAXC] = {0}, force = 0.0;
  memset(q, 0, nd * sizeof *q);
  if ((st = nm_static(&m, q, &force, err)) != LV_OK) goto done;
  qf[m.sheave] = force;
  memset(qd, 0, nd * sizeof *qd);
  memset(A, 0, ns * ns * sizeof *A);
  for (size_t i = 0; i < nd; i++) A[i * ns + nd + i] = 1.0;
  /* steps scaled to the static deformation (as nm_linear_frequencies); the
   * velocity terms are at most quadratic, so central differences are exact
   * for them up to rounding */
  double wscale = 1e-9;
  for (size_t i = 0; i < nd; i++) wscale = fmax(wscale, fabs(q[i]));
  for (size_t j = 0; j < ns; j++) {
    double *x = j < nd ? q + j : qd + (j - nd);
    const double h = j < nd ? 1e-4 * fmax(wscale, 1e-6) : 1e-4 * wscale * 2.0 * M_PI * 100.0;
    const double x0 = *x;
    *x = x0 + h;
    const int r1 = nm_accel(&m, q, qd, qf, ap, NULL);
    *x = x0 - h;
    const int r2 = nm_accel(&m, q, qd, qf, am, NULL);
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
  nm_free(&m);
  return st;
}
