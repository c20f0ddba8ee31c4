/* Internal to src/model: the parts the reeving builders share. */
#ifndef LIFTVIB_MODEL_NETWORK_INTERNAL_H
#define LIFTVIB_MODEL_NETWORK_INTERNAL_H

#include "liftvib/network.h"

/* Adds the compensation ropes (network_compensation.c) to a network holding
 * the hoist rope: two spans hanging from the translations `car` and `cw`
 * (at heights z_car and z_cw, m, relative to the sheave contacts) round the
 * tension pulley, and the pulley's translation and rotation coordinates. The
 * spans continue the path coordinate s after the hoist rope's last span.
 * Fails with key compensation.length when a span would not be > 0. */
lv_status network_add_compensation(const lv_installation *inst, const lv_position *pos,
                                   lv_network *net, int car, int cw, double z_car, double z_cw,
                                   lv_error *err);

#endif
