/* The ride-quality figure (src/plots/ride_plot.c): the ISO 18738-1 weighted vibration over time
 * with the regions, the maximum and A95 peak-to-peak and the limit lines, above the 10 Hz
 * low-passed acceleration (with its limits), the jerk and the speed. Used by `ride --plot` and
 * the report. */
#ifndef LIFTVIB_RIDE_PLOT_H
#define LIFTVIB_RIDE_PLOT_H

#include "liftvib/ride.h"

#ifdef __cplusplus
extern "C" {
#endif

/* r must hold its signals (lv_ride_options.keep_signals). Values in units u; limits
 * [LV_RIDE_LIMIT_COUNT] (SI, 0: none; NULL: no limits) drawn as red dashed lines: a
 * peak-to-peak limit L at +-L/2 around zero (the half-amplitude of a sine of that
 * peak-to-peak), the acceleration and deceleration limits at +L and -L, the jerk limit at +-L. */
lv_status lv_plot_ride(const lv_ride_result *r, lv_ride_units u, const double *limits,
                       const char *title, const char *path, lv_error *err);

#ifdef __cplusplus
}
#endif
#endif
