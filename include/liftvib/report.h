/* The one-command report: the full analysis of an installation written to a
 * directory as figures, DIR/summary.json and a self-contained DIR/index.html. */
#ifndef LIFTVIB_REPORT_H
#define LIFTVIB_REPORT_H

#include "liftvib/model.h"
#include "liftvib/ride.h"
#include "liftvib/status.h"
#include "liftvib/travel.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  const char *source;   /* installation file name shown in the report ("built-in default") */
  double margin;        /* resonance near-approach margin, default 0.1 */
  size_t sweep_points;  /* default 300 */
  double spectrogram_fmax; /* Hz, upper frequency of the spectrograms; 0 (default): chosen
                              above the machine's orders and the lowest natural frequencies */
  lv_travel_model model; /* the report's travel simulation: LPM (default) or DPM; the other
                            model is overlaid as before */
  int masses;           /* LPM: interior rope nodes per side (default 1) */
  int modes;            /* DPM: modes (default 3) */
  double rate;          /* Hz, output sampling rate of the simulations (default 2048) */
  lv_ride_units ride_units; /* ride values and figures: m/s^2 (default) or mg */
  double ride_limits[LV_RIDE_LIMIT_COUNT]; /* SI, 0: none; a key set here replaces the
                                              installation's ride_limits */
  double rated_load;    /* kg; > 0: the load cases (empty car as given, full car with this
                           load added, each up and down) */
  /* Called before each longer step with its number, the total and a title
   * (e.g. to print progress on a terminal); may be NULL. */
  void (*progress)(int step, int total, const char *what, void *ctx);
  void *progress_ctx;
  /* Finer: the fraction (0..1) of the whole report done and what is being done, called often
   * during the long steps (sweeps, travel simulations); may be NULL. Same progress_ctx. */
  void (*progress_fraction)(void *ctx, double fraction, const char *what);
  int mat;              /* nonzero: every CSV also as a MAT file beside it (sweep.mat) */
} lv_report_options;

void lv_report_options_default(lv_report_options *opt);

/* Writes the report of `inst` into out_dir (created if needed). Every file is
 * written atomically; index.html comes last, so a failed run leaves no index. */
lv_status lv_report_write(const lv_installation *inst, const char *out_dir,
                          const lv_report_options *opt, lv_error *err);

#ifdef __cplusplus
}
#endif
#endif
