/* Small vibrations of the network mechanics about a state at rest
 * (netmech.h): the mass matrix there and the stiffness -dF/dq by central
 * differences of the generalised force, as a dense generalised eigenproblem.
 * Meant for tests, the explicit integrator's step cap and models of up to a
 * few hundred degrees of freedom (docs/model-travel-network.md, section 7). */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "netmech.h"

lv_status nm_linear_frequencies(nm_mech *m, const double *q0, const double *qf, double *freq_hz,
                                lv_error *err) {
  const size_t nd = m->ndof;
  double *buf = malloc((3 * nd + 2 * nd * nd) * sizeof *buf);
  if (!buf) return lv_error_set(err, LV_ERR_NOMEM, "travel: out of memory");
  double *q = buf, *fp = q + nd, *fm = fp + nd, *K = fm + nd, *M = K + nd * nd;
  memcpy(q, q0, nd * sizeof *q);
  nm_mass_matrix(m, q, M);
  /* steps scaled to the static stretch (F is smooth: truncation O(step^2),
   * rounding O(eps / step)) */
  double scale = 1e-9;
  for (size_t i = 0; i < nd; i++) scale = fmax(scale, fabs(q[i]));
  for (size_t j = 0; j < nd; j++) {
    const double hstep = 1e-4 * fmax(scale, 1e-6), qj = q[j];
    q[j] = qj + hstep;
    nm_force_at_rest(m, q, qf, fp);
    q[j] = qj - hstep;
    nm_force_at_rest(m, q, qf, fm);
    q[j] = qj;
    for (size_t i = 0; i < nd; i++) K[i * nd + j] = -(fp[i] - fm[i]) / (2.0 * hstep);
  }
  for (size_t i = 0; i < nd; i++) /* symmetric part: V is a potential */
    for (size_t j = i + 1; j < nd; j++) {
      const double s = 0.5 * (K[i * nd + j] + K[j * nd + i]);
      K[i * nd + j] = K[j * nd + i] = s;
    }
  lapack_int info = LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'N', 'U', (lapack_int)nd, K,
                                  (lapack_int)nd, M, (lapack_int)nd, fp);
  if (info == 0)
    for (size_t i = 0; i < nd; i++)
      freq_hz[i] = (fp[i] >= 0 ? 1.0 : -1.0) * sqrt(fabs(fp[i])) / (2.0 * M_PI);
  free(buf);
  if (info != 0)
    return lv_error_set(err, LV_ERR_NUMERIC, "travel: eigenproblem failed (LAPACK info %d)",
                        (int)info);
  return LV_OK;
}
