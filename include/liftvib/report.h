/* The one-command report: the full analysis of an installation written to a
 * directory as figures, DIR/summary.json and a self-contained DIR/index.html. */
#ifndef LIFTVIB_REPORT_H
#define LIFTVIB_REPORT_H

#include "liftvib/model.h"
#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  const char *source;   /* installation file name shown in the report ("built-in default") */
  double margin;        /* resonance near-approach margin, default 0.1 */
  size_t sweep_points;  /* default 300 */
  /* Called before each longer step with its number, the total and a title
   * (e.g. to print progress on a terminal); may be NULL. */
  void (*progress)(int step, int total, const char *what, void *ctx);
  void *progress_ctx;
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
