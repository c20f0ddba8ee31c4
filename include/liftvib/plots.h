/* Figures of liftvib results (domain plots built on the lv_figure API):
 * natural frequencies against position, mode shapes along the rope. */
#ifndef LIFTVIB_PLOTS_H
#define LIFTVIB_PLOTS_H

#include <stddef.h>

#include "liftvib/modal.h"
#include "liftvib/resonance.h"
#include "liftvib/signal.h"
#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Frequencies against position for several models overlaid (thesis Figs
 * 4.4-4.8): top panel all computed modes, bottom panel the rigid-body mode and
 * the lowest n_low non-zero ones (2 for the 1:1 figure; 2:1 roping: 5, thesis
 * Fig 7.5), the x axis labelled x_label (NULL: by the rope of `by`).
 * labels[i] names sweeps[i] in the legend. */
lv_status lv_plot_sweep_lowest(const lv_sweep *const sweeps[], const char *const labels[],
                               size_t n, lv_sweep_axis by, size_t n_low, const char *x_label,
                               const char *title, const char *path, lv_error *err);
/* The same with the top panel's frequency axis from 0 to fmax (> 0; 0: to the highest
 * frequency of sweeps[0], as lv_plot_sweep_lowest), titled "All modes up to fmax Hz": the
 * report's sweep over the range of its spectrograms. */
lv_status lv_plot_sweep_range(const lv_sweep *const sweeps[], const char *const labels[],
                              size_t n, lv_sweep_axis by, size_t n_low, double fmax,
                              const char *x_label, const char *title, const char *path,
                              lv_error *err);

/* Mode shapes along the rope path (material coordinate s from the start of the
 * first span), modes first..first+count-1 (0-based) in a grid of panels, the
 * exact model as lines and an optional discrete model as markers (thesis Fig
 * 4.9). Each exact mode is drawn with the discrete mode of the most similar
 * shape (MAC on the discrete sample points, lv_modal_mac_pair), whose number,
 * frequency and MAC are in the legend. Shapes are scaled to a unit maximum and
 * the discrete ones are given the sign of the exact ones. `discrete` may be NULL. */
lv_status lv_plot_mode_shapes(const lv_network *net, const lv_modes *exact,
                              const lv_modes *discrete, const char *discrete_label, size_t first,
                              size_t count, const char *title, const char *path, lv_error *err);

/* Resonance (Campbell) map: natural frequencies (solid) and the excitation
 * frequency of each ripple order (dashed) against the car-side rope length
 * over the reference travel, crossings (circles) and near approaches
 * (triangles) marked. */
lv_status lv_plot_resonance_map(const lv_resonance_map *map, const char *title, const char *path,
                                lv_error *err);

/* SI unit of a liftvib time-series column from its name (docs/interfaces.md:
 * a_* m/s², v_* m/s, torque* N m, i_* A, omega* rad/s, *rope* m; a
 * "file:column" label counts by its column), NULL when unknown. */
const char *lv_plot_column_unit(const char *column);
/* "dB re 1 (U)²/Hz" for that unit U ("dB re 1 unit²/Hz" when unknown). */
void lv_plot_psd_db_label(const char *column, char *buf, size_t size);

/* Upper frequency of a spectrogram figure: user_fmax when > 0, else 15 % above the highest
 * finite value of excitation_hz[] (the machine's orders at the cruise speed) and
 * natural_hz[] (the natural frequencies to show), rounded up to 10 Hz (25 Hz above 200 Hz,
 * 50 Hz above 500 Hz), at least 10 Hz, 128 Hz when both lists are empty; never above nyquist
 * (when > 0). */
double lv_plot_spectrogram_fmax(const double *excitation_hz, size_t n_exc,
                                const double *natural_hz, size_t n_nat, double user_fmax,
                                double nyquist);
/* Colour limits for the n values z (NaN and infinities ignored): *hi the 99.9th percentile
 * (a handful of peak cells saturate rather than one transient darkening every ridge), *lo `range`
 * below it (<= 0: 60) but not below the 5th percentile of the data. -1 when no value is
 * finite (or no memory), else 0. */
int lv_plot_color_range(const double *z, size_t n, double range, double *lo, double *hi);

/* Spectrogram heat map in dB re 1 U²/Hz, U the unit of `column` (NULL or
 * unknown: "unit"; colour range lv_plot_color_range with dynamic_range_db,
 * <= 0: 60 dB), optionally with the overlay's natural frequencies (thin dotted
 * white lines, so the ridge under them stays visible) and each ripple order
 * marked by short ticks at the left and right frame at its highest frequency
 * (the cruise speed), one colour per order, so the order's ridge is not
 * covered; the overlay's instants are the spectrogram's block times. The
 * spectrogram's times are used as they are. */
lv_status lv_plot_spectrogram(const lv_signal_spectrogram *s, const char *title,
                              const char *column, const lv_travel_frequencies *overlay,
                              double dynamic_range_db, const char *path, lv_error *err);

#ifdef __cplusplus
}
#endif
#endif
