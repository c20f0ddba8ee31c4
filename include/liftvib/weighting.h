/* Frequency weightings of ISO 2631-1 / ISO 8041 as digital filters: Wk (vertical, z) and Wd
 * (horizontal, x and y), each the cascade of the band limiting (2-pole Butterworth high-pass
 * f1 = 0.4 Hz and low-pass f2 = 100 Hz), the acceleration-velocity transition H_t and, for Wk,
 * the upward step H_s. Method, accuracy and the table values used are in docs/ride-quality.md.
 *
 * Digital form: one second-order section per analog section. The high-pass is the bilinear
 * transform with pre-warping (its corner is far below any usable fs, where the bilinear
 * transform is exact to 1e-5). The low-pass, H_t and H_s are "magnitude-matched" sections: the
 * poles are the exact images z = exp(p / fs) of the analog poles, and the zeros are chosen so
 * that the digital magnitude equals the analog one at DC, at fs/2 and at one frequency in
 * between. Unlike the bilinear transform, which compresses the whole analog axis into [0, fs/2]
 * (so the 1/f slope of H_t is off by 3 % already at 0.1 fs), this keeps the magnitude within 1 %
 * of the analog weighting over 0.1 Hz .. LV_WEIGHTING_ACCURATE_FRACTION * fs for every fs >=
 * LV_WEIGHTING_MIN_FS. For fs <= 200 Hz the 100 Hz band limit lies at or above fs/2; the
 * digital filter then simply follows the analog magnitude (including the low-pass roll-off that
 * falls inside [0, fs/2]) up to fs/2, and the band above fs/2 is absent from the signal.
 *
 * Filtering is causal (as an analog weighting instrument): the phase follows the analog
 * weighting closely at low frequencies (the poles are exact) and departs from it towards fs/2. */
#ifndef LIFTVIB_WEIGHTING_H
#define LIFTVIB_WEIGHTING_H

#include <stddef.h>

#include "liftvib/signal.h"
#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  LV_WEIGHTING_WK = 0, /* vertical (z) whole-body, ISO 2631-1 Table 3 / ISO 8041 */
  LV_WEIGHTING_WD      /* horizontal (x, y) */
} lv_weighting_type;

/* Lowest sampling rate accepted: the Wk main band (4-8 Hz) must lie below fs/2 with room. */
#define LV_WEIGHTING_MIN_FS 20.0
/* The digital magnitude is within 1 % of the analog weighting for 0.1 Hz <= f <= this * fs
 * (verified by tests/test_weighting.c for fs from 20 Hz to 20 kHz). */
#define LV_WEIGHTING_ACCURATE_FRACTION 0.3

/* Parameters of the analog definition (ISO 8041 / ISO 2631-1 Annex A), in Hz; f5 = f6 = 0
 * means no upward-step section (Wd). k is the overall gain factor (1 for Wk and Wd). */
typedef struct {
  double f1, f2;     /* band limits: high-pass, low-pass corner */
  double f3, f4, q4; /* H_t: (1 + s/w3) / (1 + s/(q4 w4) + s^2/w4^2) */
  double f5, q5, f6, q6; /* H_s: (1 + s/(q5 w5) + s^2/w5^2) / (1 + s/(q6 w6) + s^2/w6^2) (w5/w6)^2 */
  double k;
} lv_weighting_params;

/* The ISO parameters of a weighting. */
lv_status lv_weighting_params_get(lv_weighting_type type, lv_weighting_params *p, lv_error *err);

/* "Wk" or "Wd". */
const char *lv_weighting_name(lv_weighting_type type);

/* The analog weighting H(j 2 pi f) evaluated directly from the definition. */
void lv_weighting_analog(const lv_weighting_params *p, double f, double *re, double *im);
double lv_weighting_analog_mag(const lv_weighting_params *p, double f);

/* The digital weighting for sampling rate fs >= LV_WEIGHTING_MIN_FS as second-order sections
 * (3 for Wd, 4 for Wk: high-pass, low-pass, H_t[, H_s]); release with lv_signal_sos_free. Its
 * response is evaluated with lv_signal_sos_freqz. */
lv_status lv_weighting_design(lv_weighting_type type, double fs, lv_signal_sos *sos,
                              lv_error *err);

/* Weights x[0..n-1] sampled at fs (causal, zero initial state) into y (y may equal x). */
lv_status lv_weighting_apply(lv_weighting_type type, double fs, const double *x, size_t n,
                             double *y, lv_error *err);

#ifdef __cplusplus
}
#endif
#endif
