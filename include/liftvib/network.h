/* Rope network: the stationary mechanical model every modal solver works on.
 *
 * A network is a set of generalised coordinates of lumped bodies (translation
 * of a car, rotation of a sheave or pulley, ...) and a set of uniform rope
 * spans. Each span end is attached to the bodies by a kinematic relation: the
 * axial displacement of the rope at that end, measured along the span's own
 * axis x (0 at end 0, `length` at end 1), is a linear combination of at most
 * two coordinates (translation: +-1; rotation: +-radius; fixed anchor: none).
 *
 * 1:1 and 2:1 roping are two builders of such a network, and a diverting
 * pulley (1:1) and compensation ropes (1:1, 2:1) are parts the builders add
 * (docs/model-reevings.md); the exact (dynamic stiffness) solver and the
 * FE/LPM assembly work on any network, so that a new reeving is a new
 * builder, not a new solver. Spans are listed in the order of the rope path
 * and each span's x runs along the path, so that the axial displacements of
 * consecutive spans form the rope's displacement along its material
 * coordinate s (span k starts at s = path_start). A second rope (the
 * compensation) continues s after the hoist rope's last span. */
#ifndef LIFTVIB_NETWORK_H
#define LIFTVIB_NETWORK_H

#include <stddef.h>

#include "liftvib/model.h"
#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LV_NETWORK_MAX_COORDS 16
#define LV_NETWORK_MAX_SPANS 16

typedef enum { LV_COORD_TRANSLATION, LV_COORD_ROTATION } lv_coord_kind;

typedef struct {
  char name[48];      /* e.g. "car", "sheave" */
  lv_coord_kind kind; /* translation (m, up positive: every translation is vertical) or
                         rotation (rad) */
  double mass;        /* kg for translation, kg m^2 for rotation */
  double damper;      /* viscous damper on the coordinate's velocity: kg/s for a
                         translation (guides), N m s/rad for a rotation (a rim damper c
                         of a pulley of radius r is c r^2); used by the travel model,
                         not by the undamped stationary solvers; 0 by default */
} lv_network_coord;

typedef struct {
  int n_terms;         /* 0: fixed anchor */
  int coord[2];        /* coordinate indices */
  double coef[2];      /* m/m for translation, m/rad for rotation */
} lv_span_end;

typedef struct {
  char name[48];       /* e.g. "counterweight side" */
  double length;       /* m */
  double axial_stiffness; /* EA, N */
  double linear_density;  /* mu, kg/m */
  double path_start;   /* material coordinate s of end 0 along the rope path, m */
  lv_span_end end[2];
  /* Geometry for gravity (travel model; the stationary solvers do not need it):
   * the direction cosine of the span's axis x with the vertical (+1: x runs up,
   * -1: down, 0: horizontal) and the height of end 0 at the build position, m,
   * relative to the traction sheave's contacts (height 0). Set by
   * lv_network_place_span; 0 and 0 by default. */
  double up;
  double height0;
} lv_network_span;

typedef struct {
  size_t n_coords;
  lv_network_coord coords[LV_NETWORK_MAX_COORDS];
  size_t n_spans;
  lv_network_span spans[LV_NETWORK_MAX_SPANS];
} lv_network;

/* Builds the network of an installation at a position (1:1 or 2:1 roping,
 * with its diverting pulley and compensation ropes when it has them). */
lv_status lv_network_build(const lv_installation *inst, const lv_position *pos, lv_network *net,
                           lv_error *err);

/* Builders for each reeving (lv_network_build dispatches on inst->roping);
 * each adds the installation's diverting pulley (1:1 only) and compensation. */
lv_status lv_network_build_1to1(const lv_installation *inst, const lv_position *pos,
                                lv_network *net, lv_error *err);
lv_status lv_network_build_2to1(const lv_installation *inst, const lv_position *pos,
                                lv_network *net, lv_error *err);

/* Low-level construction, used by the builders and by tests of odd networks. */
void lv_network_init(lv_network *net);
int lv_network_add_coord(lv_network *net, const char *name, lv_coord_kind kind, double mass);
int lv_network_add_span(lv_network *net, const char *name, double length, double ea, double mu,
                        double path_start, lv_span_end end0, lv_span_end end1);
/* Geometry of span k for gravity (see lv_network_span) and the damper of
 * coordinate c (see lv_network_coord). */
void lv_network_place_span(lv_network *net, int k, double up, double height0);
void lv_network_damp_coord(lv_network *net, int c, double damper);
lv_span_end lv_span_end_fixed(void);
lv_span_end lv_span_end_one(int coord, double coef);
lv_span_end lv_span_end_two(int coord0, double coef0, int coord1, double coef1);

/* Index of a coordinate by name, -1 when absent. */
int lv_network_find_coord(const lv_network *net, const char *name);

/* Checks that the network is usable: positive lengths, stiffnesses, masses,
 * valid coordinate indices. */
lv_status lv_network_check(const lv_network *net, lv_error *err);

/* Total rope length along the path, m. */
double lv_network_path_length(const lv_network *net);

#ifdef __cplusplus
}
#endif
#endif
