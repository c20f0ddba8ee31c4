/* Internal interface of the LPM/FE travel model: the non-stationary rope
 * mechanics (mechanics.c), run as a model of the travel runner
 * (lpm_model.c, runner.h), the linearisation (linear.c), the static
 * equilibrium and the structured preconditioner (precond.c). Derivation
 * and notation: docs/model-travel.md. */
#ifndef LIFTVIB_TRAVEL_INTERNAL_H
#define LIFTVIB_TRAVEL_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include "liftvib/drive.h"
#include "liftvib/model.h"
#include "liftvib/status.h"
#include "liftvib/travel.h"
#include "modal_table.h"
#include "runner.h"

/* One rope side: the unstretched length is l = l0 - kappa * rho; the
 * elongation field has nodal values w_1..w_n (n = N + 1, node n is the end
 * body) on n equal elements of xi = sigma / l in [0, 1]. */
typedef struct {
  double kappa;  /* +1 car side, -1 counterweight side */
  double l0;     /* m, unstretched length at rho = 0 */
  double mass;   /* kg, end body */
  double damper; /* kg/s, guide damper of the end body */
  double friction; /* N, its guide friction (lv_guide_friction_force) */
  size_t n;      /* nodes with unknowns (N + 1) */
  double h;      /* element length in xi, 1 / n */
  /* per element e = 0..n-1 (nodes e and e+1 in 0-based node numbering,
   * node 0 the sheave contact): I_a = int (1 - xi) phi_a, I_b likewise,
   * gam = int (1 - xi)^2 over the element */
  double *ia, *ib, *gam;
  /* scratch, n each */
  double *b, *td, *to, *fw, *cw, *kw, *dtw, *dv, *dtv, *pv, *x, *y, *cp;
} trv_side;

/* Table of the modal damping over the travel (modal_damping.c builds it on
 * the shared adaptive table, modal_table.h). */
typedef trv_modal_table trv_modal;

typedef struct {
  trv_side side[2]; /* 0 car, 1 counterweight */
  double mu, ea, g; /* rope linear density, EA, gravity */
  double radius;    /* sheave radius, m */
  double m_sheave;  /* I / r^2, kg */
  double c_sheave;  /* kg/s at the rim */
  size_t n;         /* nodes per side */
  size_t ndof;      /* 1 + 2 n */
  double *mem;      /* all arrays */
  trv_modal *modal; /* modal damping (owned), NULL: point dampers only */
  double *fmodal;   /* 2 n scratch: the modal damping force */
  double modal_power; /* W, modal damping power at the last trv_mech_accel */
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
/* The same in its bands: m_rr, border b, tridiagonal blocks td (diagonal)
 * and to (super-diagonal), side-major, 2 n values each. */
void trv_mech_mass_bands(trv_mech *m, const double *q, double *mrr, double *b, double *td,
                         double *to);

/* Energies and dissipation power at (q, qd) alone, without the
 * accelerations: the cheap per-output-sample evaluation (car_height and
 * cw_height are left 0). */
void trv_mech_energy(const trv_mech *m, const double *q, const double *qd, trv_energy *en);

/* ---- modal damping (modal_damping.c, docs/model-damping.md) ---------- */

/* Builds the table of the modal damping of m's lowest elastic modes for rho
 * in [rho_min, rho_max] (a single position when rho_max <= rho_min) with
 * midpoint error <= tol. *out stays NULL when no mode gets any (zeta = 0). */
lv_status trv_modal_build(trv_mech *m, const lv_installation *inst, double rho_min,
                          double rho_max, double tol, trv_modal **out, lv_error *err);
/* The force and the table's description: trv_modal_table_force (on the
 * elongation velocities, 2 n values) and trv_modal_table_info. */
/* The rho range of the table: the travel of inst plus a margin. */
void trv_modal_travel_range(const lv_installation *inst, double *rho_min, double *rho_max);
/* Builds m->modal over [rho_min, rho_max] with LV_TRAVEL_MODAL_TOL. */
lv_status trv_mech_modal_init(trv_mech *m, const lv_installation *inst, double rho_min,
                              double rho_max, lv_error *err);

/* ---- preconditioner of BDF + GMRES and bdf-structured (precond.c) ----- */
/* For the mechanics m inside the runner's system sys (its right-hand side
 * gives the drive block by differences). NULL: out of memory. */
typedef struct trv_prec trv_prec;
trv_prec *trv_prec_create(trv_mech *m, const trv_system *sys);
void trv_prec_free(trv_prec *p);
/* The model ops' prec_setup and prec_solve (runner.h; prec = trv_prec) */
int trv_prec_setup(double t, N_Vector y, N_Vector fy, sunbooleantype jok, sunbooleantype *jcur,
                   double gamma, void *prec);
int trv_prec_solve(double t, N_Vector y, N_Vector fy, N_Vector r, N_Vector z, double gamma,
                   double delta, int lr, void *prec);

#endif
