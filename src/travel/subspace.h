/* The lowest modes of a stationary problem K w = omega^2 S w by subspace
 * iteration (the LPM/FE's modal damping, netmech_modal.c;
 * docs/model-damping.md): Y = K^-1 S X, Rayleigh-Ritz on Y,
 * warm-started from the previous position, converged when the residuals of the
 * kmax lowest Ritz vectors are below 1e-8. K^-1 and S come from the model, in
 * O(nodes) each. */
#ifndef LIFTVIB_TRAVEL_SUBSPACE_H
#define LIFTVIB_TRAVEL_SUBSPACE_H

#include <stdbool.h>
#include <stddef.h>

#include "liftvib/status.h"

typedef struct {
  void *ctx;
  size_t n, q, kmax; /* unknowns, subspace, modes whose residual decides */
  void (*apply_S)(void *ctx, const double *x, double *y);
  void (*solve_K)(void *ctx, const double *x, double *y);
  void (*apply_K)(void *ctx, const double *x, double *y);
  /* q x n: the Ritz vectors (S-orthonormal, ascending theta = omega^2) and
   * scratch; q x q and q: the Ritz problem */
  double *X, *Y, *Z, *SY, *kr, *sr, *theta;
  bool warm;
  size_t iters;
} trv_subspace;

/* Allocates the buffers for n unknowns and q vectors (-1 when out of memory). */
int trv_subspace_alloc(trv_subspace *sp, size_t n, size_t q, size_t kmax);
void trv_subspace_free(trv_subspace *sp);
/* Iterates to convergence; rho names the position in messages. */
lv_status trv_subspace_solve(trv_subspace *sp, double rho, lv_error *err);

#endif
