/* What can resonate along a travel: the natural frequencies of the lift at the
 * rope lengths of each instant and the frequencies of the machine's torque
 * ripple orders at the speed of that instant. Used for spectrogram overlays
 * and for the resonance (Campbell) map. */
#ifndef LIFTVIB_RESONANCE_H
#define LIFTVIB_RESONANCE_H

#include <stddef.h>

#include "liftvib/model.h"
#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  size_t n_times;
  double *t;            /* [n_times], s */
  double *car_rope;     /* [n_times], m */
  double *car_speed;    /* [n_times], m/s, up positive */
  size_t n_modes;       /* elastic modes traced (rigid-body mode left out) */
  double *natural_hz;   /* [i * n_modes + m]; NaN where mode m is above fmax at time i */
  size_t n_orders;      /* ripple terms of the installation (0 without a motor block) */
  double *excitation_hz;/* [i * n_orders + k] */
  char (*order_label)[48]; /* [n_orders], e.g. "6x electrical" */
} lv_travel_frequencies;

/* Natural frequencies (exact DPM, all below fmax_hz) and ripple excitation
 * frequencies at n instants with the given car-side rope lengths and car
 * speeds. Rope lengths outside the rope are an input error naming the time. */
lv_status lv_travel_frequencies_compute(const lv_installation *inst, const double *t,
                                        const double *car_rope, const double *car_speed,
                                        size_t n, double fmax_hz, lv_travel_frequencies *out,
                                        lv_error *err);
void lv_travel_frequencies_free(lv_travel_frequencies *f);

#ifdef __cplusplus
}
#endif
#endif
