/* The adaptive table of the modal damping over the sheave position, shared
 * by the travel models' modal damping (netmech_modal.c for the rope
 * network's LPM/FE; docs/model-damping.md).
 *
 * A model's stationary problem gives, at a sheave position rho, the damped
 * operators y_k = sqrt(c_k) z_k (nm rows of nz values; the damping force on the
 * deformation rates v is -sum_k y_k (y_k . v)), the frequencies omega of the
 * modes 1..kw and, for the error control, the S-normalised modes x_k and
 * |z_k| = |S x_k| of the modes 1..kmax. Between nodes the operator
 * C = sum y y' is interpolated linearly (a convex combination of the two
 * nodes' operators: positive semi-definite, independent of the order of the
 * modes within the damped set, so modes need no tracking); an interval is
 * bisected while the force error at its midpoint, per unit modal velocity of
 * the midpoint's modes and relative to 2 zeta omega_k |z_k|, is above the
 * tolerance; at the finest width an interval across a near-crossing of the
 * modes is accepted and counted. */
#ifndef LIFTVIB_TRAVEL_MODAL_TABLE_H
#define LIFTVIB_TRAVEL_MODAL_TABLE_H

#include <stddef.h>

#include "liftvib/status.h"
#include "liftvib/travel.h"

typedef struct {
  size_t nz, nm, nodes;
  double *rho;  /* m, increasing */
  double *y;    /* [node][k][nz] */
  double *c;    /* [node][nz][nz]: C = sum_k y_k y_k' when nz < 2 nm (cheaper than the
                   modes there, see trv_modal_table_force); else NULL */
  double tol, max_error, cross_error;
  size_t n_cross, iterations;
} trv_modal_table;

typedef struct {
  void *ctx;
  size_t nz, nm;   /* values per operator row, damped modes */
  size_t kw;       /* frequencies per position (nm + 1) */
  size_t kmax;     /* modes checked at a midpoint (nm + 1 when available, else nm) */
  double zeta;     /* the modal ratio of the error's reference */
  /* The position rho: y (nm x nz), omega (kmax values), x (kmax x nz) and
   * znorm (kmax values). */
  lv_status (*point)(void *ctx, double rho, double *y, double *omega, double *x, double *znorm,
                     lv_error *err);
} trv_modal_source;

/* Builds the table for rho in [rho_min, rho_max] (one position when
 * rho_max <= rho_min) with midpoint error <= tol. */
lv_status trv_modal_table_build(const trv_modal_source *src, double rho_min, double rho_max,
                                double tol, trv_modal_table **out, lv_error *err);
void trv_modal_table_free(trv_modal_table *t);
/* Adds the damping force at rho for the rates v (nz) to f (may be NULL) and
 * returns its power v' C v (W, >= 0). hint (may be NULL): the caller's last
 * interval, tried before the search and updated. */
double trv_modal_table_force(const trv_modal_table *t, double rho, const double *v, double *f,
                             size_t *hint);
void trv_modal_table_info(const trv_modal_table *t, lv_travel_modal_info *info);

#endif
