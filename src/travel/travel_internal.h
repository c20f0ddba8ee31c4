/* Internal interface of the travel module: the non-stationary rope
 * mechanics (mechanics.c) used by the simulation driver (simulate.c), the
 * linearisation (linear.c) and the static equilibrium. Derivation and
 * notation: docs/model-travel.md. */
#ifndef LIFTVIB_TRAVEL_INTERNAL_H
#define LIFTVIB_TRAVEL_INTERNAL_H

#include <stddef.h>

#include "liftvib/model.h"
#include "liftvib/status.h"

/* One rope side: the unstretched length is l = l0 - kappa * rho; the
 * elongation field has nodal values w_1..w_n (n = N + 1, node n is the end
 * body) on n equal elements of xi = sigma / l in [0, 1]. */
typedef struct {
  double kappa;  /* +1 car side, -1 counterweight side */
  double l0;     /* m, unstretched length at rho = 0 */
  double mass;   /* kg, end body */
  double damper; /* kg/s, guide damper of the end body */
  size_t n;      /* nodes with unknowns (N + 1) */
  double h;      /* element length in xi, 1 / n */
  /* per element e = 0..n-1 (nodes e and e+1 in 0-based node numbering,
   * node 0 the sheave contact): I_a = int (1 - xi) phi_a, I_b likewise,
   * gam = int (1 - xi)^2 over the element */
  double *ia, *ib, *gam;
  /* scratch, n each */
  double *b, *td, *to, *fw, *cw, *kw, *dtw, *dv, *dtv, *pv, *x, *y, *cp;
} trv_side;

typedef struct {
  trv_side side[2]; /* 0 car, 1 counterweight */
  double mu, ea, g; /* rope linear density, EA, gravity */
  double radius;    /* sheave radius, m */
  double m_sheave;  /* I / r^2, kg */
  double c_sheave;  /* kg/s at the rim */
  size_t n;         /* nodes per side */
  size_t ndof;      /* 1 + 2 n */
  double *mem;      /* all arrays */
} trv_mech;

/* Energies and powers at one state. */
typedef struct {
  double kinetic, gravity, strain; /* J */
  double dissipation;              /* W, >= 0 */
  double car_height, cw_height;    /* m, relative to the sheave contact */
} trv_energy;

lv_status trv_mech_init(trv_mech *m, const lv_installation *inst, int masses, double car_rope0,
                        lv_error *err);
void trv_mech_free(trv_mech *m);

/* Accelerations qdd (ndof) of the generalised coordinates q = [rho, w_car,
 * w_cw] at velocities qd under the motor torque tau (N m). en may be NULL.
 * Returns 0, or -1 when a side length is no longer positive. */
int trv_mech_accel(trv_mech *m, const double *q, const double *qd, double tau, double *qdd,
                   trv_energy *en);

/* Static equilibrium at rho: fills q (ndof, rho included) and the holding torque. */
void trv_mech_static(trv_mech *m, double rho, double *q, double *torque);

/* Generalised force vector -dV/dq + Q(tau) at rest (qd = 0) and the mass
 * matrix at q (ndof x ndof, row-major), for the linearisation. */
void trv_mech_force_at_rest(trv_mech *m, const double *q, double tau, double *f);
void trv_mech_mass_matrix(trv_mech *m, const double *q, double *mass);

#endif
