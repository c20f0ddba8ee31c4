/* What can resonate along a travel: the natural frequencies of the lift at the
 * rope lengths of each instant and the frequencies of the machine's torque
 * ripple orders at the speed of that instant. Used for spectrogram overlays
 * and for the resonance (Campbell) map. */
#ifndef LIFTVIB_RESONANCE_H
#define LIFTVIB_RESONANCE_H

#include <stdbool.h>
#include <stddef.h>

#include "liftvib/csv.h"
#include "liftvib/json.h"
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

/* ---- resonance (Campbell) map of the reference travel ------------------ */

/* One crossing (or near approach) of a ripple order with a natural frequency. */
typedef struct {
  size_t order_index;  /* into the installation's ripple list */
  double order;        /* ripple order */
  lv_ripple_reference reference;
  size_t mode;         /* mode index as in `modes` (1 = rigid-body mode), so >= 2 */
  double time;         /* s, on the reference travel's clock (dwell included) */
  double car_rope;     /* m */
  double car_speed;    /* m/s, up positive */
  double excitation_hz, natural_hz;
  int crossing;        /* 1: the frequencies cross; 0: nearest approach within the margin */
  double separation;   /* |excitation - natural| / natural at that point (0 for a crossing) */
} lv_resonance;

typedef struct {
  lv_travel_frequencies freq; /* along the reference travel (motion only) */
  size_t n_resonances;
  lv_resonance *resonances;   /* in time order */
  double margin;              /* relative margin used for near approaches */
  double fmax_hz;             /* band analysed */
} lv_resonance_map;

/* The reference travel of the installation's travel block (motor and travel
 * blocks required) sampled at n_points instants of motion; natural
 * frequencies up to fmax_hz (<= 0: 1.25 times the highest ripple frequency
 * at rated speed); crossings and near approaches within `margin` (e.g. 0.1). */
lv_status lv_resonance_map_compute(const lv_installation *inst, size_t n_points, double fmax_hz,
                                   double margin, lv_resonance_map *out, lv_error *err);
void lv_resonance_map_free(lv_resonance_map *map);

/* The resonance list as MAT struct `resonance`: n x 1 columns order, electrical (1: the
 * order refers to the electrical frequency, 0: mechanical), mode, time, car_rope, car_speed,
 * excitation_hz, natural_hz, crossing (1/0), separation, and their units. */
lv_status lv_resonance_write_mat(const char *path, const lv_resonance_map *map, lv_error *err);
/* The same columns as a table (lv_table_free). */
lv_status lv_resonance_table(const lv_resonance_map *map, lv_table **out, lv_error *err);
/* The members of `resonance --json`: margin, fmax_hz and the list `resonances`. */
void lv_resonance_map_json(lv_json *j, const lv_resonance_map *map);

/* ---- closest approach of each order to each mode ------------------------ */

/* Over the whole reference travel: the smallest relative separation
 * |f_exc - f_nat| / f_nat of one ripple order and one mode, and where. */
typedef struct {
  size_t order_index;  /* into the installation's ripple list */
  double order;
  lv_ripple_reference reference;
  size_t mode;         /* as in `modes` (1 = rigid-body mode), so >= 2 */
  int found;           /* 0: the mode is above fmax at every instant (other fields 0) */
  int crossing;        /* 1: the frequencies cross (separation 0, at the first crossing) */
  double separation;   /* smallest |f_exc - f_nat| / f_nat over the sampled instants */
  double time, car_rope, car_speed, excitation_hz, natural_hz; /* where it is smallest */
} lv_resonance_closest;

/* For every ripple order and the lowest n_modes elastic modes (modes 2 ..
 * n_modes + 1): out[k * n_modes + m], n_orders * n_modes entries. Over the
 * whole travel every order sweeps up from 0 Hz while the car accelerates and
 * so crosses every mode below its frequency at rated speed; cruise_only
 * restricts the search to the constant-speed samples, where the car spends
 * most of its time and the excitation is steady. */
lv_status lv_resonance_closest_compute(const lv_installation *inst, const lv_resonance_map *map,
                                       size_t n_modes, bool cruise_only,
                                       lv_resonance_closest *out, lv_error *err);
/* Writes them as members of an open object: "min_separation<suffix>" (the
 * smallest of all, null when no mode was found) and "closest<suffix>":
 * {"<order>x_<reference>": {"mode_<m>": {separation, crossing, time, car_rope,
 * car_speed, excitation_hz, natural_hz}}} (values null where not found). */
void lv_resonance_closest_json(lv_json *j, const lv_resonance_closest *c, size_t n_orders,
                               size_t n_modes, const char *suffix);

#ifdef __cplusplus
}
#endif
#endif
