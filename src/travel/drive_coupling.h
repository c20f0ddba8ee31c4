/* The drive's part of the structured Newton matrix (network_precond.c;
 * docs/model-travel.md section 9): the drive states' own block I - gamma J_dd and their coupling
 * to the mechanics, which acts on the sheave coordinate only. At set-up, by
 * forward differences of the runner's right-hand side: J_dd, the motor's
 * force on the sheave per drive state g = (M's sheave row) . d(qdd)/dx_d, and
 * the drive rows' dependence on the sheave's position and speed, J_dq and
 * J_dv. In a solve, with A = I - gamma J_dd:
 *   z_d = z_d0 + w z_v,sheave,  z_d0 = A^-1 (r_d + gamma J_dq r_q,sheave),
 *   w = gamma A^-1 (gamma J_dq + J_dv),
 * and the sheave's equation of the mechanics gains -gamma g.w on its diagonal
 * and gamma g.z_d0 on its right-hand side. */
#ifndef LIFTVIB_TRAVEL_DRIVE_COUPLING_H
#define LIFTVIB_TRAVEL_DRIVE_COUPLING_H

#include <stddef.h>

#include "runner.h"

#define TRV_DRIVE_MAX 8 /* drive states */

typedef struct {
  trv_system sys;
  size_t sheave;                   /* index of the sheave coordinate in q */
  double jdd[TRV_DRIVE_MAX * TRV_DRIVE_MAX], lu[TRV_DRIVE_MAX * TRV_DRIVE_MAX], lu_gamma;
  double g[TRV_DRIVE_MAX], jdq[TRV_DRIVE_MAX], jdv[TRV_DRIVE_MAX], w[TRV_DRIVE_MAX];
  int piv[TRV_DRIVE_MAX];
  double *y1, *f1;                 /* ny each */
} trv_drive_coupling;

/* Returns -1 when the drive has more than TRV_DRIVE_MAX states or out of memory. */
int trv_drive_coupling_init(trv_drive_coupling *dc, const trv_system *sys, size_t sheave);
void trv_drive_coupling_free(trv_drive_coupling *dc);
/* The differences at (t, y) with f0 = f(t, y); sheave_row: M's sheave row
 * (nd values). Returns 0, -1 (out of memory), or 1 when a right-hand side
 * failed (recoverable). */
int trv_drive_coupling_setup(trv_drive_coupling *dc, double t, N_Vector y, N_Vector fy,
                             const double *sheave_row);
/* First half of a solve: z's drive part (and work, dissipation) from r,
 * the sheave's extra diagonal and right-hand side for the mechanics. */
void trv_drive_coupling_begin(trv_drive_coupling *dc, double gamma, const double *r, double *z,
                              double *diag, double *rhs);
/* Second half, once the sheave's velocity correction z_v,sheave is known. */
void trv_drive_coupling_end(const trv_drive_coupling *dc, double zv_sheave, double *z);

#endif
