/* Travel simulation of a 1:1 lift with the distributed-parameter rope model
 * discretised by Galerkin (Ritz) on the stationary modes (thesis section
 * 5.2.1, re-derived: docs/model-travel-dpm.md).
 *
 * Same autonomous Lagrangian framework as the LPM travel model
 * (include/liftvib/travel.h, docs/model-travel.md): generalised coordinates
 * rho = r theta (sheave rim displacement, the rigid-body mode, lengths follow
 * the ACTUAL rotation) and the amplitudes a_1..a_m (m = modes) of the
 * elastic stationary 1:1 modes, computed at the current side lengths, in
 * the elongation field e_s(xi) = sum_k a_k psi_sk(xi; rho) of each side.
 * The modal quantities (integrals of the shapes and of their rho-derivatives)
 * are tabulated over the travel and interpolated by cubic splines whose
 * error is measured at every interval midpoint. Modes are tracked by the
 * mass-weighted overlap between neighbouring positions (veering).
 *
 * The travel runs through lv_travel_simulate (travel.h) with the options'
 * model LV_TRAVEL_MODEL_DPM, modes and table_tol; results, CSV, plots and
 * summary as for the LPM. */
#ifndef LIFTVIB_GALERKIN_H
#define LIFTVIB_GALERKIN_H

#include <stdbool.h>
#include <stddef.h>

#include "liftvib/model.h"
#include "liftvib/status.h"
#include "liftvib/travel.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LV_GALERKIN_MAX_MODES 12 /* elastic modes (Galerkin terms, as the thesis counts them);
                                    the rigid-body coordinate is always in */

/* The tabulated modal quantities over a range of rho (opaque). */
/* Whether the DPM travel covers the installation's reeving: 1:1 roping
 * with the hoist rope alone (no diverting pulley, no compensation). */
bool lv_galerkin_supports(const lv_installation *inst);

typedef struct lv_galerkin_table lv_galerkin_table;

typedef struct {
  size_t nodes;            /* grid points */
  double rho_min, rho_max; /* m */
  double max_interp_error; /* max relative error at the interval midpoints */
  double min_overlap;      /* min |mass overlap| of a tracked mode between neighbours */
  size_t solves;           /* stationary modal solutions computed */
  size_t swaps;            /* grid intervals where tracking differs from frequency order */
} lv_galerkin_table_info;

/* Builds the table of m = modes elastic modes for rho in [rho_min,
 * rho_max] (car rope l_c = car_rope0 - rho). */
lv_status lv_galerkin_table_build(const lv_installation *inst, int modes, double car_rope0,
                                  double rho_min, double rho_max, double tol,
                                  lv_galerkin_table **table, lv_error *err);
void lv_galerkin_table_free(lv_galerkin_table *table);
void lv_galerkin_table_get_info(const lv_galerkin_table *table, lv_galerkin_table_info *info);
/* Frequencies (Hz) of the m basis shapes at rho (the tracked body modes'
 * natural frequencies, then the held-rim side modes': docs/model-travel-dpm.md
 * section 5), interpolated, and their values computed directly (NULL to skip). */
lv_status lv_galerkin_table_frequencies(const lv_galerkin_table *table, double rho,
                                        double *interp_hz, double *direct_hz, lv_error *err);

/* Overlay figure PREFIX-compare.png (format by PREFIX's extension): car and
 * counterweight vibration (travel profile removed) of several results
 * (labels[i]) overlaid, thesis Figs 5.10-5.11, and beside them each result
 * minus the first with the rms of that difference. _named: the installation's
 * name in the title. */
lv_status lv_galerkin_compare_plot(const lv_travel_result *const *res, const char *const *labels,
                                   size_t n, const char *prefix, lv_error *err);
lv_status lv_galerkin_compare_plot_named(const lv_travel_result *const *res,
                                         const char *const *labels, size_t n, const char *name,
                                         const char *prefix, lv_error *err);

#ifdef __cplusplus
}
#endif
#endif
