/* Non-stationary LPM/FE mechanics on a rope network (docs/model-travel-network.md).
 *
 * Any reeving that a builder of src/model/network*.c describes (1:1, 2:1, a
 * diverting pulley, compensation ropes, ...) moves in this one model: span
 * lengths, their rope masses and stiffnesses and the material flowing over
 * every pulley follow the ACTUAL motion, and the equations come from the
 * Lagrangian of the moving rope, so that the energy identity
 * d(T + V)/dt = Q.q_dot - D holds exactly.
 *
 * Generalised coordinates q = [c (nc network coordinates) | interior nodes of
 * span 0 | span 1 | ...]. A translation coordinate is the body's upward
 * displacement (m); a rotation coordinate is the rim displacement r theta (m)
 * of its pulley or sheave, with mass I / r^2. Zero is the build position with
 * every span unstretched; the static state at rest is found by nm_static.
 *
 * Span k: unstretched length l = l0 + F0 - F1 (F0, F1: the rim displacements
 * feeding rope into the span at end 0 and carrying it out at end 1, from the
 * rotation terms of its ends), contact displacements X0, X1 along its axis
 * (translation terms), elongation E(xi) = sum_j W_j phi_j(xi), xi = sigma / l,
 * on n linear elements, W_0 = 0, W_1..W_{n-1} free, W_n = X1 - X0 - F0 + F1.
 * The mass matrix is a dense border (the coordinates) over one tridiagonal
 * block per span: accelerations in O(total nodes). */
#ifndef LIFTVIB_TRAVEL_NETMECH_H
#define LIFTVIB_TRAVEL_NETMECH_H

#include <stdbool.h>
#include <stddef.h>

#include "liftvib/model.h"
#include "liftvib/network.h"
#include "liftvib/status.h"
#include "liftvib/travel.h"
#include "modal_table.h"
#include "runner.h"

#define NM_MAXC LV_NETWORK_MAX_COORDS

/* Local border dofs of a span: the contact displacements and the flows. */
enum { NM_X0, NM_X1, NM_F0, NM_F1, NM_NB };

/* dW_n / dp_B: the span's elongation W_n = X1 - X0 - F0 + F1. */
static const double nm_wn_sign[NM_NB] = {-1.0, 1.0, -1.0, 1.0};

typedef struct {
  int n;          /* terms */
  int coord[2];   /* network coordinate */
  double coef[2]; /* per unit of the scaled coordinate (+-1 for a rotation's rim) */
} nm_map;

/* A border dof's value (or rate) from the coordinates q. */
static inline double nm_map_value(const nm_map *mp, const double *q) {
  double s = 0.0;
  for (int t = 0; t < mp->n; t++) s += mp->coef[t] * q[mp->coord[t]];
  return s;
}

typedef struct {
  nm_map map[NM_NB];   /* X0, X1, F0, F1 as combinations of the coordinates */
  int nb;              /* active border dofs (a map with terms) */
  int act[NM_NB];      /* their indices */
  double l0, mu, ea;   /* m, kg/m, N */
  double up, z0;       /* direction cosine with the vertical, height of end 0, m */
  size_t ne;           /* elements (N + 1) */
  size_t off;          /* index of its first interior node in q */
  double h;            /* 1 / ne */
  /* scratch, ne + 1 each (node 0..ne), and the border columns */
  double *W, *Wd, *td, *to, *fi, *cp, *ip, *x;
  double *to1, *tcp, *tip; /* T1 = T / (mu l): off-diagonal, Thomas factors (netmech.c) */
  double mul;          /* mu l at the last nm_span_terms */
  double *mb[NM_NB];   /* M(interior, border dof) */
  double *y[NM_NB];    /* T^-1 mb */
  double fb[NM_NB];    /* border forces (local) */
  double mbb[NM_NB][NM_NB];
  /* The border's scatter onto the coordinates, compiled from the maps at
   * nm_init: S[idx] += w sbc[i][j] and r[coord] += w rb[i] over the active
   * dofs i, j (one entry per pair of map terms). */
  int n_sc, n_sr;
  struct { int idx, i, j; double w; } sc[4 * NM_NB * NM_NB];
  struct { int coord, i, B; double w, ws; } sr[2 * NM_NB]; /* ws: w dW_n/dp_B */
} nm_span;

typedef struct {
  size_t nc, ns, ndof;
  nm_span span[LV_NETWORK_MAX_SPANS];
  double mass[NM_MAXC];   /* kg (rotations: I / r^2) */
  double damper[NM_MAXC]; /* kg/s on the scaled coordinate */
  double friction[NM_MAXC]; /* N, guide friction (lv_guide_friction_force; car and
                               counterweight, set by the caller after nm_init) */
  double radius[NM_MAXC]; /* m for rotations, 0 for translations */
  bool translation[NM_MAXC];
  double g;               /* m/s^2 */
  int sheave, car, cw;    /* coordinate indices */
  char names[NM_MAXC][48];
  double *mem;
  /* modal damping (netmech_modal.c), NULL: point dampers only */
  trv_modal_table *modal;
  size_t nz;            /* deformation coordinates: per span W_1..W_n */
  double *zd, *fz;      /* nz scratch: their rates and the modal force */
  double modal_power;   /* W, of the last nm_accel */
  size_t modal_hint;    /* the modal table's interval of the last nm_accel */
} nm_mech;



/* Energies and dissipation at one state. */
typedef struct {
  double kinetic, gravity, strain; /* J */
  double dissipation;              /* W */
} nm_energy;

/* Builds the model of net (a builder's network at the start position, whose
 * span lengths are the unstretched lengths at q = 0) with `masses` interior
 * nodes per span. */
lv_status nm_init(nm_mech *m, const lv_network *net, int masses, double gravity, lv_error *err);
/* The installation's guide friction on the car and counterweight coordinates (after nm_init). */
void nm_set_guide_friction(nm_mech *m, const lv_installation *inst);
void nm_free(nm_mech *m);

/* Accelerations qdd at (q, qd) under the generalised forces qf on the
 * coordinates (nc values, e.g. tau / r on the sheave; may be NULL) and the
 * point dampers. en may be NULL. Returns 0, or -1 when a span length is no
 * longer positive or the border system is singular. */
int nm_accel(nm_mech *m, const double *q, const double *qd, const double *qf, double *qdd,
             nm_energy *en);

/* The stored energies at (q, qd) alone, without solving (output samples);
 * en->dissipation is left 0: the dissipated work is the runner's integrated
 * state D_int, and its rate comes with nm_accel. */
void nm_energy_at(nm_mech *m, const double *q, const double *qd, nm_energy *en);

/* Unstretched length of span k at q. */
double nm_span_length(const nm_mech *m, size_t k, const double *q);

/* Generalised force -dV/dq at q (ndof values, point loads qf on the
 * coordinates added; velocities zero) and the mass matrix at q (dense, ndof^2,
 * row-major): the linearisation and the tests. */
void nm_force_at_rest(nm_mech *m, const double *q, const double *qf, double *f);
void nm_mass_matrix(nm_mech *m, const double *q, double *mass);

/* Rigid (inextensible) motion per unit sheave rim displacement: the
 * coordinates' rates (nc values) that keep every span's elongation, from the
 * network's kinematics; fails when they are not unique. */
lv_status nm_rigid_mode(const nm_mech *m, double *rate, lv_error *err);

/* Static equilibrium with the sheave held at q_sheave = 0: q (ndof) and the
 * generalised force on the sheave coordinate that holds it (N; times the
 * sheave radius: the holding torque). Free pulleys find their balance by
 * Newton's method on their rotations. */
lv_status nm_static(nm_mech *m, double *q, double *holding_force, lv_error *err);

/* Small-vibration frequencies (Hz, ascending, ndof values) about the state
 * q0 at rest under the loads qf (the holding force on the sheave: a torque
 * held, no controller). A negative value -f is an unstable mode of rate
 * 2 pi f (the rigid-body mode under the rope's own out-of-balance). Dense. */
lv_status nm_linear_frequencies(nm_mech *m, const double *q0, const double *qf, double *freq_hz,
                                lv_error *err);

/* The mass matrix's blocks at q kept in the spans' scratch (nm_mass_at), and
 * y = M x with them (both nd values): the modal solver's operators. */
void nm_mass_at(nm_mech *m, const double *q);
void nm_mass_apply(const nm_mech *m, const double *x, double *y);

/* Deformation rates z_dot (nz: per span W_1..W_n) of the velocities qd, and
 * the transpose: a force fz on them added to the generalised forces f (nd). */
void nm_deformation_rates(const nm_mech *m, const double *qd, double *zd);
void nm_deformation_force(const nm_mech *m, const double *fz, double *f);

/* Modal damping (netmech_modal.c): the table (modal_table.h) over the sheave
 * position rho in [rho_min, rho_max] (one position when rho_max <= rho_min)
 * with midpoint error <= tol, on the deformation rates (nm_deformation_rates);
 * *out stays NULL when no mode gets any. nm_init'ed m is used as scratch
 * (call before a simulation). */
lv_status nm_modal_build(nm_mech *m, const lv_installation *inst, double rho_min,
                         double rho_max, double tol, trv_modal_table **out, lv_error *err);

/* The structured Newton matrix for BDF (netmech_newton.c): set up at the
 * state q (copies the mass blocks), then solves
 * (M + gamma C + gamma^2 K) z_v = M r_v - gamma K r_q with sheave_diag added
 * to the sheave's diagonal and sheave_rhs to its right-hand side (the drive's
 * coupling); z_v has ndof values. nm_newton_sheave_row is M's sheave row at
 * set-up. Returns 0, or -1 when singular. */
typedef struct nm_newton nm_newton;
nm_newton *nm_newton_create(const nm_mech *m);
void nm_newton_free(nm_newton *nw);
void nm_newton_setup(nm_newton *nw, nm_mech *m, const double *q);
const double *nm_newton_sheave_row(const nm_newton *nw);
int nm_newton_solve(nm_newton *nw, double gamma, const double *rq, const double *rv,
                    double sheave_diag, double sheave_rhs, double *zv);

/* A span's kinematic state: its border values and rates, the unstretched
 * length and its rate. */
typedef struct {
  double x0, x1, f0, f1;     /* X0, X1, F0, F1 */
  double x0d, x1d, f0d, f1d; /* their rates */
  double l, ld;
} nm_kin;

/* Span s's mass blocks (td, to interior tridiagonal; mb border columns; mbb)
 * and, when `forces`, its generalised forces -dV/dp - h (fi interior, fb
 * border) at the state k, with W, Wd in the span's scratch (netmech_span.c).
 * en (may be NULL) accumulates its energies. */
void nm_span_terms(nm_span *s, const nm_kin *k, double g, bool forces, nm_energy *en);

/* Helpers shared by the files of the model: Thomas on span s's interior
 * block (td, to; nodes 1..ne-1) for r in place (the Cholesky solve of the
 * border system is runner.h's trv_chol_solve). */
void nm_span_solve(nm_span *s, double *r);
/* Thomas for any symmetric tridiagonal system (d, o; n unknowns): its
 * factors (cp, ip; n values each), then a solve for x in place. */
void nm_thomas_factor(const double *d, const double *o, double *cp, double *ip, size_t n);
void nm_thomas_solve(const double *o, const double *cp, const double *ip, size_t n, double *x);

#endif
