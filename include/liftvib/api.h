/* Whole commands as library calls, for the command line and language bindings (the Python
 * package `liftvib`, docs/python.md): an installation handle and scalar options in; a result
 * out holding the command's columns (named as in its CSV) and its JSON summary text (what
 * its --json prints, written by the same functions the CLI uses, so the two agree to the
 * byte).
 *
 *   lv_error err;
 *   lv_installation *inst = lv_api_installation_load("lift.yaml", &err);  // NULL on failure
 *   lv_api_result *r = NULL;
 *   if (inst && lv_api_modes(inst, 6.6, NAN, "dpm", -1, 6, 0.0, &r, &err) == LV_OK)
 *     puts(lv_api_result_json(r));
 *   lv_api_result_free(r);
 *   lv_api_installation_free(inst);
 *
 * Strings are UTF-8, NULL where an option is left at its default; numbers take NaN (ropes,
 * sweep ends), 0 or -1 for "the command's default" as each function says. Every function
 * fills err (file, line, key, message) on failure; *out is then NULL. Functions are
 * reentrant: results and installations are owned by the caller and never shared. */
#ifndef LIFTVIB_API_H
#define LIFTVIB_API_H

#include <stddef.h>

#include "liftvib/json.h"
#include "liftvib/modal.h"
#include "liftvib/model.h"
#include "liftvib/network.h"
#include "liftvib/resonance.h"
#include "liftvib/ride.h"
#include "liftvib/signal.h"
#include "liftvib/status.h"
#include "liftvib/travel.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- results: named columns and a JSON summary ------------------------------------- */

typedef struct lv_api_result lv_api_result;

size_t lv_api_result_columns(const lv_api_result *r);
size_t lv_api_result_rows(const lv_api_result *r);
const char *lv_api_result_name(const lv_api_result *r, size_t j);  /* NULL when j is too big */
const double *lv_api_result_column(const lv_api_result *r, size_t j);
const char *lv_api_result_json(const lv_api_result *r);            /* NULL: no summary */
/* Warnings of the run (the CLI prints them to stderr). */
size_t lv_api_result_warnings(const lv_api_result *r);
const char *lv_api_result_warning(const lv_api_result *r, size_t i);
void lv_api_result_free(lv_api_result *r);

/* A table of n_cols columns of n_rows values to fill with lv_api_result_set (the input of
 * the analysis functions); NULL when out of memory. */
lv_api_result *lv_api_result_create(size_t n_cols, size_t n_rows);
/* Column j: the name and n_rows values (copied). */
lv_status lv_api_result_set(lv_api_result *r, size_t j, const char *name, const double *values,
                            lv_error *err);
/* Reads a recording (CSV, UFF 58, MAT: lv_recording_read) with every column in SI and the
 * time column in s (time_unit "s", "ms", "us", "min", or NULL: from the file), as the analysis
 * commands do; the reader's warnings are the result's. */
lv_status lv_api_read(const char *path, const char *time_column, const char *time_unit,
                      lv_api_result **out, lv_error *err);

/* ---- installations -------------------------------------------------------------------- */

lv_installation *lv_api_installation_load(const char *path, lv_error *err);
/* From YAML (or JSON) text; `name` stands for the file in messages. */
lv_installation *lv_api_installation_parse(const char *text, const char *name, lv_error *err);
lv_installation *lv_api_installation_default(void); /* NULL when out of memory */
void lv_api_installation_free(lv_installation *inst);
size_t lv_api_installation_warnings(const lv_installation *inst);
const char *lv_api_installation_warning(const lv_installation *inst, size_t i);
/* The installation as YAML text (lv_installation_write_yaml); free it with lv_api_free. */
char *lv_api_installation_yaml(const lv_installation *inst, lv_error *err);
void lv_api_free(void *p);

/* ---- commands ------------------------------------------------------------------------- */

/* liftvib modes: exactly one of car_rope, counterweight_rope (the other NaN); model "dpm"
 * (NULL), "lpm" or "fe"; lpm_masses < 0: the model's default (lpm 1, fe 20); count > 0, or
 * count <= 0 with fmax_hz > 0: every mode up to fmax_hz (neither: 6). JSON: modes --json;
 * no columns. */
lv_status lv_api_modes(const lv_installation *inst, double car_rope, double counterweight_rope,
                       const char *model, long lpm_masses, long count, double fmax_hz,
                       lv_api_result **out, lv_error *err);
/* The object modes --json prints (an open writer; begins and ends the object). */
void lv_api_modes_json(lv_json *j, const lv_installation *inst, const lv_position *pos,
                       const lv_network *net, const lv_modes *m);
/* The options of one model as modes and sweep use them (lpm_masses, count, fmax_hz as for
 * lv_api_modes). */
lv_modal_options lv_api_modal_options(lv_modal_model model, long lpm_masses, long count,
                                      double fmax_hz);

/* liftvib sweep: by "car-rope" (NULL) or "counterweight-rope"; from, to NaN: the default
 * range (lv_api_sweep_range); points >= 2 (0: 200); models a comma-separated list (NULL:
 * "dpm,lpm"); count as for modes (<= 0: 6). Columns: the CSV's (car_rope,
 * counterweight_rope, <model>_f<i>); no JSON. */
lv_status lv_api_sweep(const lv_installation *inst, const char *by, double from, double to,
                       long points, const char *models, long lpm_masses, long count,
                       lv_api_result **out, lv_error *err);
/* The travel's rope lengths of the rope `by`, or 2 % .. 98 % of the valid positions. */
void lv_api_sweep_range(const lv_installation *inst, lv_sweep_axis by, double *from, double *to);
/* A comma-separated list of distinct models, at most max. */
lv_status lv_api_modal_models(const char *list, lv_modal_model *models, size_t max, size_t *n,
                              lv_error *err);

/* liftvib simulate with the options opt (NULL: the defaults): columns the CSV's, JSON
 * simulate --json's. max_bytes: memory budget of the time series (0: LV_MAX_MEMORY_DEFAULT). */
lv_status lv_api_simulate(const lv_installation *inst, const lv_travel_options *opt,
                          size_t max_bytes, lv_api_result **out, lv_error *err);
/* The same with the options as scalars for bindings: model "lpm" (NULL) or "dpm"; masses,
 * modes < 0 and rate, rtol, duration <= 0: the defaults; integrator NULL: automatic;
 * max_order 0: automatic; ripple, modal_damping nonzero to include them. */
lv_status lv_api_simulate_with(const lv_installation *inst, const char *model, long masses,
                               long modes, double rate, double rtol, long max_order,
                               const char *integrator, int ripple, int modal_damping,
                               double duration, lv_api_result **out, lv_error *err);
/* The ride values of a run for its summary into *ride; NULL with the reason in *why when the
 * run holds no whole travel (*evaluated then says whether the ride evaluation itself failed,
 * which the CLI reports as a warning, or the run was cut short by opt->t_end). */
lv_ride_result *lv_api_simulate_ride(const lv_travel_result *r, const lv_travel_options *opt,
                                     lv_ride_result *ride, lv_error *why, int *evaluated);

/* liftvib psd of one column of a table (`file` names it in messages, may be NULL): time from
 * time_column (NULL: "t"; uniformly sampled) or fs > 0; method "welch" (NULL) or "burg";
 * order, segment, nfft 0 and overlap < 0 the defaults; window NULL: hann; fmax <= 0: all.
 * Columns f, psd, psd_db (the CSV's); JSON: the analysis settings. */
lv_status lv_api_psd(const lv_api_result *in, const char *file, const char *column,
                     const char *time_column, double fs, const char *method, long order,
                     long segment, double overlap, const char *window, long nfft, double fmax,
                     lv_api_result **out, lv_error *err);
/* liftvib spectrogram of one column, input as for lv_api_psd; method "burg" (NULL) or
 * "stft"; block, order, nfft 0 and overlap < 0 the defaults (200, 150, automatic, 0.9).
 * Columns t, f, psd, psd_db in the CSV's long form (block after block, f fastest); JSON: the
 * settings and the grid (n_times, n_frequencies). */
lv_status lv_api_spectrogram(const lv_api_result *in, const char *file, const char *column,
                             const char *time_column, double fs, const char *method, long block,
                             double overlap, long order, double fmax, const char *window,
                             long nfft, lv_api_result **out, lv_error *err);
/* The long-form columns t, f, psd, psd_db of a spectrogram (times as in s), its psd_db with
 * an exactly zero density at -3077 dB; LV_ERR_INPUT when it is zero everywhere (`what`
 * names the series). out NULL: only that check. max_bytes: budget (0: the default). */
lv_status lv_api_spectrogram_columns(const lv_signal_spectrogram *s, const char *what,
                                     size_t max_bytes, lv_api_result **out, lv_error *err);
/* liftvib ride of the column `column` (NULL: "a_car") against time_column (NULL: "t") of a
 * table; vertical_column for the horizontal axes; o NULL: the defaults (lv_ride_options).
 * JSON: ride --json's; columns t, weighted, acc_lp, jerk, speed (the figure's signals). */
lv_status lv_api_ride(const lv_api_result *in, const char *file, const char *column,
                      const char *time_column, const char *vertical_column,
                      const lv_ride_options *o, lv_api_result **out, lv_error *err);
/* The same with the options as scalars: units "m/s2" (NULL) or "g", axis "z" (NULL), "x",
 * "y"; remove_offset nonzero to remove the rest level; constant_fraction, hysteresis < 0:
 * the defaults. */
lv_status lv_api_ride_with(const lv_api_result *in, const char *file, const char *column,
                           const char *time_column, const char *vertical_column,
                           const char *units, const char *axis, int remove_offset,
                           double constant_fraction, double hysteresis, lv_api_result **out,
                           lv_error *err);
/* The object ride --json prints (begins and ends it); input_warnings: the resampling's;
 * limits: LV_RIDE_LIMIT_COUNT values (0: none) checked into "limits" and "verdict", or
 * NULL for none. */
void lv_api_ride_json(lv_json *j, const lv_ride_result *r, const lv_ride_options *o,
                      const lv_ride_warnings *input_warnings, const char *file,
                      const char *column, int resampled, const double *limits);
/* liftvib resonance: margin < 0, points 0, fmax 0: the defaults (0.1, 400, automatic);
 * closest > 0 adds the closest approaches. JSON: resonance --json's; columns: those of
 * resonance --mat. */
lv_status lv_api_resonance(const lv_installation *inst, double margin, double fmax,
                           long points, long closest, lv_api_result **out, lv_error *err);
/* The object resonance --json prints (begins and ends it; computes the closest approaches). */
lv_status lv_api_resonance_json(lv_json *j, const lv_installation *inst,
                                const lv_resonance_map *m, size_t closest, lv_error *err);

#ifdef __cplusplus
}
#endif
#endif
