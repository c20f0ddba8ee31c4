/* The mechanics alone: static equilibrium and the small-vibration
 * frequencies about it (torque held), for the tests that compare the
 * non-stationary model's stationary limit with the modal solvers. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/travel.h"
#include "travel_internal.h"

lv_status lv_travel_static(const lv_installation *inst, int masses, double car_rope,
                           double *torque, double *w_car, double *w_cw, lv_error *err) {
  trv_mech m;
  lv_status st = trv_mech_init(&m, inst, masses, car_rope, err);
  if (st != LV_OK) return st;
  double *q = malloc(m.ndof * sizeof *q);
  if (!q) {
    trv_mech_free(&m);
    return lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory");
  }
  double tq;
  trv_mech_static(&m, 0.0, q, &tq);
  if (torque) *torque = tq;
  if (w_car) memcpy(w_car, q + 1, m.n * sizeof *q);
  if (w_cw) memcpy(w_cw, q + 1 + m.n, m.n * sizeof *q);
  free(q);
  trv_mech_free(&m);
  return LV_OK;
}

lv_status lv_travel_linear_frequencies(const lv_installation *inst, int masses, double car_rope,
                                       double *freq_hz, lv_error *err) {
  trv_mech m;
  lv_status st = trv_mech_init(&m, inst, masses, car_rope, err);
  if (st != LV_OK) return st;
  const size_t nd = m.ndof;
  double *buf = malloc((3 * nd + 2 * nd * nd) * sizeof *buf);
  if (!buf) {
    trv_mech_free(&m);
    return lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory");
  }
  double *q = buf, *fp = q + nd, *fm = fp + nd, *K = fm + nd, *M = K + nd * nd;
  double tau;
  trv_mech_static(&m, 0.0, q, &tau);
  trv_mech_mass_matrix(&m, q, M);
  /* K = -dF/dq by central differences; steps scaled to each coordinate's
   * size (F is smooth, truncation O(step^2), rounding O(eps / step)). */
  double wscale = 1e-9;
  for (size_t i = 1; i < nd; i++) wscale = fmax(wscale, fabs(q[i]));
  for (size_t j = 0; j < nd; j++) {
    const double hstep = 1e-4 * (j == 0 ? fmax(wscale, 1e-6) : wscale);
    const double qj = q[j];
    q[j] = qj + hstep;
    trv_mech_force_at_rest(&m, q, tau, fp);
    q[j] = qj - hstep;
    trv_mech_force_at_rest(&m, q, tau, fm);
    q[j] = qj;
    for (size_t i = 0; i < nd; i++) K[i * nd + j] = -(fp[i] - fm[i]) / (2.0 * hstep);
  }
  for (size_t i = 0; i < nd; i++) /* symmetric part: V is a potential */
    for (size_t j = i + 1; j < nd; j++) {
      const double s = 0.5 * (K[i * nd + j] + K[j * nd + i]);
      K[i * nd + j] = K[j * nd + i] = s;
    }
  double *lam = fp; /* reuse */
  lapack_int info = LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'N', 'U', (lapack_int)nd, K,
                                  (lapack_int)nd, M, (lapack_int)nd, lam);
  if (info != 0) {
    free(buf);
    trv_mech_free(&m);
    return lv_error_set(err, LV_ERR_NUMERIC, "travel: eigenproblem failed (LAPACK info %d)",
                        (int)info);
  }
  for (size_t i = 0; i < nd; i++)
    freq_hz[i] = (lam[i] >= 0 ? 1.0 : -1.0) * sqrt(fabs(lam[i])) / (2.0 * M_PI);
  free(buf);
  trv_mech_free(&m);
  return LV_OK;
}
