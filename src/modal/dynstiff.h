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

/* Number of rigid-body (0 Hz) modes: the dimension of the null space of the
 * span elongations (no strain anywhere), from an SVD; (size_t)-1 if LAPACK
 * failed. Independent of masses and stiffnesses. */
size_t lv_network_rigid_count(const lv_network *net);

/* Number of natural frequencies below omega and the characteristic function
 * value from one factorisation; returns 0 on success, -1 if LAPACK failed. */
int lv_network_count_and_char(const lv_network *net, double omega, double kscale, size_t *count,
                              double *charfun);

#endif
