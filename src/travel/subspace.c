/* Subspace iteration for the lowest modes (subspace.h). */
#include "subspace.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_ITER 2000
#define RES_TOL 1e-8 /* relative residual |K x - w^2 S x| / (w^2 |S x|) */

static double dotn(const double *x, const double *y, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; i++) s += x[i] * y[i];
  return s;
}

int trv_subspace_alloc(trv_subspace *sp, size_t n, size_t q, size_t kmax) {
  sp->n = n;
  sp->q = q;
  sp->kmax = kmax;
  sp->warm = false;
  sp->iters = 0;
  double *p = calloc(4 * q * n + 2 * q * q + q, sizeof *p);
  sp->X = p;
  if (!p) return -1;
  sp->Y = p + q * n;
  sp->Z = sp->Y + q * n;
  sp->SY = sp->Z + q * n;
  sp->kr = sp->SY + q * n;
  sp->sr = sp->kr + q * q;
  sp->theta = sp->sr + q * q;
  return 0;
}

void trv_subspace_free(trv_subspace *sp) {
  free(sp->X);
  sp->X = NULL;
}

lv_status trv_subspace_solve(trv_subspace *sp, double rho, lv_error *err) {
  const size_t n = sp->n, q = sp->q;
  if (!sp->warm) { /* deterministic pseudo-random start (any start without a gap converges) */
    unsigned long long r = 0x9E3779B97F4A7C15ull;
    for (size_t i = 0; i < q * n; i++) {
      r = r * 6364136223846793005ull + 1442695040888963407ull;
      sp->X[i] = (double)(r >> 11) / 9007199254740992.0 - 0.5;
    }
  }
  for (size_t it = 0; it < MAX_ITER; it++) {
    sp->iters++;
    for (size_t k = 0; k < q; k++) {
      sp->apply_S(sp->ctx, sp->X + k * n, sp->Z + k * n);
      sp->solve_K(sp->ctx, sp->Z + k * n, sp->Y + k * n);
    }
    for (size_t k = 0; k < q; k++) {
      /* unit S-norm columns (and Z with them, K Y = Z): the stiff modes' 1 / theta
       * would otherwise make the Ritz mass matrix singular in rounding */
      double *y = sp->Y + k * n, *z = sp->Z + k * n, *sy = sp->SY + k * n;
      sp->apply_S(sp->ctx, y, sy);
      const double nrm = sqrt(dotn(y, sy, n));
      if (nrm > 0.0)
        for (size_t i = 0; i < n; i++) {
          y[i] /= nrm;
          z[i] /= nrm;
          sy[i] /= nrm;
        }
    }
    for (size_t a = 0; a < q; a++) /* Rayleigh-Ritz: K Y = Z, so Y^T K Y = Y^T Z */
      for (size_t b = a; b < q; b++) {
        sp->kr[a * q + b] = sp->kr[b * q + a] =
            0.5 * (dotn(sp->Y + a * n, sp->Z + b * n, n) + dotn(sp->Y + b * n, sp->Z + a * n, n));
        sp->sr[a * q + b] = sp->sr[b * q + a] = 0.5 * (dotn(sp->Y + a * n, sp->SY + b * n, n) +
                                                       dotn(sp->Y + b * n, sp->SY + a * n, n));
      }
    lapack_int info = LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'V', 'U', (lapack_int)q, sp->kr,
                                    (lapack_int)q, sp->sr, (lapack_int)q, sp->theta);
    if (info != 0)
      return lv_error_set(err, LV_ERR_NUMERIC,
                          "travel: modal damping: Ritz problem failed at rho = %g m (LAPACK %d)",
                          rho, (int)info);
    for (size_t k = 0; k < q; k++) { /* X = Y V (V in the columns of kr) */
      double *x = sp->X + k * n;
      memset(x, 0, n * sizeof *x);
      for (size_t a = 0; a < q; a++) {
        const double v = sp->kr[a * q + k], *y = sp->Y + a * n;
        for (size_t i = 0; i < n; i++) x[i] += v * y[i];
      }
    }
    /* converged when the residuals of the damped modes and the first
     * undamped one are small (the Ritz values converge twice as fast as the
     * vectors, so they are no criterion) */
    double res = 0.0;
    for (size_t k = 0; k < sp->kmax; k++) {
      double *kx = sp->Z, *sx = sp->SY; /* scratch: rows 0 (recomputed next iteration) */
      sp->apply_K(sp->ctx, sp->X + k * n, kx);
      sp->apply_S(sp->ctx, sp->X + k * n, sx);
      double r = 0.0, sn = 0.0;
      for (size_t i = 0; i < n; i++) {
        const double d = kx[i] - sp->theta[k] * sx[i];
        r += d * d;
        sn += sx[i] * sx[i];
      }
      res = fmax(res, sqrt(r) / (sp->theta[k] * sqrt(sn)));
    }
    if (res <= RES_TOL) break;
    if (it + 1 == MAX_ITER)
      return lv_error_set(err, LV_ERR_NUMERIC,
                          "travel: modal damping: modes not converged at rho = %g m "
                          "(residual %.2e after %d iterations)",
                          rho, res, MAX_ITER);
  }
  sp->warm = true;
  return LV_OK;
}
