/* The LPM/FE moving-rope model on any rope network as a travel model
 * (network_model.c; the mechanics: netmech.h, docs/model-travel-network.md). */
#ifndef LIFTVIB_TRAVEL_NETWORK_MODEL_H
#define LIFTVIB_TRAVEL_NETWORK_MODEL_H

#include <stdbool.h>

#include "liftvib/model.h"
#include "liftvib/travel.h"
#include "netmech.h"
#include "runner.h"

typedef struct {
  nm_mech mech;
  const lv_installation *inst; /* the caller's, alive as long as the model */
  int masses;
  double rate[NM_MAXC];        /* inextensible motion per unit sheave rim displacement */
  double radius;               /* m, the traction sheave's */
  double car_rope0, cw_rope0;  /* m, the position at the start */
  int extra[LV_TRAVEL_MAX_EXTRA];        /* coordinates of the extra columns */
  char extra_name[LV_TRAVEL_MAX_EXTRA][56];
  size_t n_extra;
  double *qdd;                 /* ndof scratch */
} trv_network;

/* The model of the installation's reeving at travel.from_car_rope with
 * `masses` interior nodes per span (both ends of the travel checked to be
 * valid positions), with the modal damping table over the travel when
 * modal_damping. */
lv_status trv_network_create(const lv_installation *inst, int masses, bool modal_damping,
                             trv_network **out, lv_error *err);
void trv_network_free(trv_network *m);
/* The sheave positions (rim displacement, m) the travel covers, with a margin. */
void trv_network_travel_range(const trv_network *m, double *rho_min, double *rho_max);

/* The mechanics alone at car_rope (a position of inst; no guide friction, no
 * modal damping): the network built there with `masses` interior nodes per
 * span. m is zeroed first, so nm_free is safe whatever the result. */
lv_status trv_network_mechanics_at(const lv_installation *inst, int masses, double car_rope,
                                   nm_mech *m, lv_error *err);

/* The model at rest at car_rope (a position of inst, not necessarily the
 * travel's start; the travel block is not needed): the holding torque (N m,
 * > 0 lifts the car; may be NULL) and, when freq_hz is given, the
 * small-vibration frequencies (Hz, ascending, ndof values; torque held) of
 * the linearisation. *ndof (may be NULL) gets the count. */
lv_status trv_network_at_rest(const lv_installation *inst, int masses, double car_rope,
                              double *torque, double *freq_hz, size_t *ndof, lv_error *err);

/* Its table of operations, trv_network_ops, is declared in runner.h. */

#endif
