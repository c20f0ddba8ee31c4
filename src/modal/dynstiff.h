/* Internal: dynamic stiffness of rope spans and of a whole network, with the
 * Wittrick-Williams count and the pole-free characteristic function. */
#ifndef LIFTVIB_MODAL_DYNSTIFF_H
#define LIFTVIB_MODAL_DYNSTIFF_H

#include "liftvib/network.h"

/* Dynamic stiffness of a uniform rod between its two end displacements:
 * D = [[d, o], [o, d]] with d = EA g cos(gl)/sin(gl), o = -EA g/sin(gl),
 * g = omega sqrt(mu/EA). *sin_gl receives sin(g l) (the pole factor) and
 * *gl receives g l. Exact static limit as omega -> 0. */
void lv_span_dynamic_stiffness(const lv_network_span *s, double omega, double *d, double *o,
                               double *sin_gl, double *gl);

/* Reference stiffness used to scale the global matrix to O(1): max EA/l. */
double lv_network_stiffness_scale(const lv_network *net);

/* Global dynamic stiffness K(omega) / kscale (column-major n x n, n = n_coords)
 * and the product of the span pole factors sin(g l). */
void lv_network_dynamic_stiffness(const lv_network *net, double omega, double kscale,
                                  double *K, double *pole_product);

/* Static stiffness K(0) / kscale. */
void lv_network_static_stiffness(const lv_network *net, double kscale, double *K);

/* A frequency (rad/s) far below the first elastic natural frequency, at which
 * the count equals the number of rigid-body modes. */
double lv_network_omega_tiny(const lv_network *net);

/* What the count and the characteristic function need besides omega, fixed
 * per network. The rigid-body modes are a property of the kinematics alone:
 * the coordinate motions that strain no span, i.e. the null space of the
 * strain matrix C (row s: end-1 minus end-0 coefficients of span s, so that
 * K(0) = C^T diag(EA/l) C). Its dimension is found by an SVD of C, whose
 * entries are +-1 and radii: it does not depend on rope lengths, EA or the
 * masses. K(omega) is then factorised after the congruence Q^T K Q that
 * replaces one pivot coordinate per rigid-body mode by that mode's motion R
 * (Q: the identity with those columns replaced), with K(0) R = 0 imposed
 * exactly: the rigid rows of Q^T K Q are those of the dynamic part
 * K(omega) - K(0) alone, accurate to relative rounding, so their eigenvalue
 * -omega^2 * (rigid mass) has the right sign at every omega > 0 and the count
 * J(omega) is n_rigid right above 0, however large the static stiffness
 * (factorised as assembled, rounding of K(0), ~1e-16 max EA/l, decided the
 * sign below ~1e-6 rad/s in the MRL example). The other rows and columns are
 * those of K(omega) itself, so bodies of very different mass (a heavy sheave)
 * stay as well separated as in the coordinate basis. Q is regular, so the
 * inertia (Sylvester) and the zeros of det are those of K. */
typedef struct {
  const lv_network *net;
  double kscale;   /* lv_network_stiffness_scale */
  size_t n_rigid;  /* number of rigid-body modes */
  int pivot[LV_NETWORK_MAX_COORDS]; /* [n_rigid]: coordinate whose column R_a replaces */
  int is_pivot[LV_NETWORK_MAX_COORDS];
  double R[LV_NETWORK_MAX_COORDS * LV_NETWORK_MAX_COORDS]; /* [k + a n_coords]: rigid mode a,
                      1 at its pivot and 0 at the other pivots */
} lv_dynstiff;

/* Fills ds for net; returns 0 on success, -1 if LAPACK failed. */
int lv_dynstiff_init(lv_dynstiff *ds, const lv_network *net);

/* Number of natural frequencies below omega (> 0; rigid-body modes included)
 * and the characteristic function value from one factorisation; returns 0 on
 * success, -1 if LAPACK failed. */
int lv_dynstiff_count_and_char(const lv_dynstiff *ds, double omega, size_t *count,
                               double *charfun);

#endif
