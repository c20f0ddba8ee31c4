/* Stationary modal analysis of a rope network: natural frequencies and mode
 * shapes by the exact distributed-parameter model (DPM: dynamic stiffness of
 * the spans, Wittrick-Williams mode counting) and by discrete models (the
 * thesis's lumped-parameter model, LPM, and consistent-mass finite elements,
 * FE), all on the same lv_network.
 *
 * Mode shapes are mass-normalised with the orthogonality condition of thesis
 * eq. 4.34 extended to any network:
 *   sum_k m_k q_ki q_kj + sum_spans mu * int u_i u_j dx = delta_ij
 * (m_k: mass or moment of inertia of coordinate k). */
#ifndef LIFTVIB_MODAL_H
#define LIFTVIB_MODAL_H

#include <stdbool.h>
#include <stddef.h>

#include "liftvib/csv.h"
#include "liftvib/network.h"
#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { LV_MODAL_DPM, LV_MODAL_LPM, LV_MODAL_FE } lv_modal_model;

const char *lv_modal_model_name(lv_modal_model model);
/* Parses "dpm", "lpm" or "fe"; returns false for anything else. */
bool lv_modal_model_parse(const char *text, lv_modal_model *model);

typedef struct {
  lv_modal_model model;
  int elements;      /* LPM: lumped masses per span (N >= 0, N+1 springs, N = 1 is the
                        thesis's 5-DOF model for 1:1); FE: elements per span (>= 1) */
  size_t count;      /* number of modes wanted, rigid-body modes included; 0: use fmax */
  double fmax_hz;    /* all modes up to this frequency when count == 0 */
  bool shapes;       /* compute mode shapes: coord_shape, modal_mass, dpm_coef and the
                        span tables of lv_modes are filled only when this is true */
  int shape_points;  /* DPM: samples per span for the shape tables (>= 2), default 101 */
  bool no_modal_mass; /* DPM: leave modal_mass at 0 (its maximum-displacement scan, 201
                         points per span and mode, is a quarter of a modal solve; for callers
                         that need the shapes only); default false */
  /* lv_modal_sweep: called after each position with the fraction (0..1] done; NULL: none */
  void (*progress)(void *ctx, double fraction);
  void *progress_ctx;
} lv_modal_options;

/* Defaults: DPM, 8 modes, shapes on, 101 points, LPM/FE with 1/20 elements. */
lv_modal_options lv_modal_options_default(void);

/* One span's sampled shape for every mode. */
typedef struct {
  size_t n_points;
  double *x;   /* positions along the span, m, 0..length */
  double *u;   /* [mode * n_points + j] axial displacement, mass-normalised */
} lv_span_shape;

typedef struct {
  lv_modal_model model;
  int elements;
  size_t n_modes;
  size_t n_coords, n_spans;
  double *frequency_hz; /* [n_modes], ascending, rigid-body modes (0 Hz) first */
  double *coord_shape;  /* [mode * n_coords + k], mass-normalised (m or rad) */
  double *modal_mass;   /* [n_modes] kg: modal mass of the shape scaled to a unit
                           maximum axial rope displacement (a size-independent
                           measure of how much mass moves in the mode) */
  double *dpm_coef;     /* DPM only: [mode * 2 * n_spans + 2 k + {0,1}] = (A, B) of
                           u_k(x) = A cos(gamma x) + B sin(gamma x); gamma from
                           the frequency. Rigid modes: u = A + B x. NULL otherwise */
  lv_span_shape *spans; /* [n_spans] when shapes were asked for, else NULL */
  size_t n_rigid;       /* number of rigid-body (0 Hz) modes */
} lv_modes;

/* Natural frequencies (and shapes) of a network. */
lv_status lv_modal_solve(const lv_network *net, const lv_modal_options *opt, lv_modes *out,
                         lv_error *err);
void lv_modal_modes_free(lv_modes *modes);

/* DPM details, exposed for tests and for callers that need them. */

/* Number of natural frequencies strictly below omega (rad/s), rigid-body modes
 * included (Wittrick-Williams: J = J0 + s{K(omega)}). */
lv_status lv_modal_dpm_count_below(const lv_network *net, double omega, size_t *count, lv_error *err);

/* Pole-free characteristic function det(K(omega)) * prod_spans sin(gamma l),
 * whose zeros are the natural frequencies (scaled to be O(1)). */
double lv_modal_dpm_characteristic(const lv_network *net, double omega);

/* Modal assurance criterion of two shapes sampled at the same n points:
 * (a.b)^2 / ((a.a)(b.b)), 1 for proportional shapes, 0 for orthogonal ones (or a zero one). */
double lv_modal_mac(const double *a, const double *b, size_t n);
/* Pairs the na shapes a[i * len ..] with the nb shapes b[j * len ..] by MAC: the best remaining
 * pair first, each b used once. pair[i] = j (SIZE_MAX when b ran out), mac[i] its MAC. */
void lv_modal_mac_pair(const double *a, size_t na, const double *b, size_t nb, size_t len,
                       size_t *pair, double *mac);
/* Radius (m) at which the rope leaves the body of rotation coordinate `coord` (the largest
 * |coefficient| of the span ends on it), so that radius x rotation is the rim displacement in
 * metres; 1 for a translation. */
double lv_modal_rim_radius(const lv_network *net, size_t coord);

/* Axial displacement of mode `mode` on span `span` at x (m), DPM only. */
double lv_modal_dpm_displacement(const lv_modes *modes, const lv_network *net, size_t mode,
                                 size_t span, double x);


/* ---- sweeps over the travel ------------------------------------------- */

typedef enum { LV_SWEEP_BY_CAR_ROPE, LV_SWEEP_BY_COUNTERWEIGHT_ROPE } lv_sweep_axis;

typedef struct {
  size_t n_points, n_modes;
  double *car_rope;           /* [n_points], m */
  double *counterweight_rope; /* [n_points], m */
  double *frequency_hz;       /* [point * n_modes + mode] */
} lv_sweep;

/* Natural frequencies at n_points positions evenly spaced from `from` to `to`
 * (lengths of the rope chosen by `by`). opt->count must be > 0; shapes are not
 * computed. n_modes is opt->count, or fewer when a discrete model has fewer
 * degrees of freedom. */
lv_status lv_modal_sweep(const lv_installation *inst, lv_sweep_axis by, double from, double to,
                         size_t n_points, const lv_modal_options *opt, lv_sweep *out,
                         lv_error *err);
void lv_modal_sweep_free(lv_sweep *sweep);

/* Writes sweeps of several models as one CSV (atomically; "-" is stdout):
 * car_rope, counterweight_rope (m), then <model>_f<i> (Hz) for each model in
 * order and each mode i from 1. All sweeps must share the positions. */
lv_status lv_modal_sweep_write_csv(const char *path, const lv_sweep *sweeps, const lv_modal_model *models,
                             size_t n, lv_error *err);
/* The columns of that CSV as a table (lv_table_free). */
lv_status lv_modal_sweep_table(const lv_sweep *sweeps, const lv_modal_model *models, size_t n,
                         lv_table **out, lv_error *err);
/* The same columns as MAT struct `sweep` with units (m, Hz) (docs/file-formats.md). */
lv_status lv_modal_sweep_write_mat(const char *path, const lv_sweep *sweeps, const lv_modal_model *models,
                             size_t n, lv_error *err);

/* Position of the installation where the chosen rope length is `length`. */
lv_status lv_modal_position_by(const lv_installation *inst, lv_sweep_axis by, double length,
                         lv_position *pos, lv_error *err);

#ifdef __cplusplus
}
#endif
#endif
