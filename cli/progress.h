/* Progress of long commands on standard error (simulate, sweep, report, study): percentage
 * done, elapsed time and an estimate of the time left. On a terminal one line refreshed in
 * place (at most 5 times a second); otherwise a plain line at every 10 % or every 10 s,
 * whichever comes first; nothing in the first 2 s (quick runs stay quiet). Quiet: nothing. The library reports fractions through callbacks;
 * only the CLI prints. */
#ifndef LIFTVIB_CLI_PROGRESS_H
#define LIFTVIB_CLI_PROGRESS_H

#include <stdbool.h>

typedef struct {
  const char *cmd;
  bool tty, quiet, shown;
  double t_start, last, last_fraction;
  int last_decile;
  char text[160];   /* what is being done, shown after the numbers */
  double lo, hi;    /* the current stage's share of the whole: fraction f maps to lo + f (hi - lo) */
} cli_progress;

/* Starts the clock. quiet: print nothing. */
void cli_progress_init(cli_progress *p, const char *cmd, bool quiet);
/* The next stage takes the share [lo, hi] of the whole, described by what (may be NULL). */
void cli_progress_stage(cli_progress *p, double lo, double hi, const char *what);
/* The current stage is fraction f (0..1) done; prints when due. */
void cli_progress_update(cli_progress *p, double f);
/* Callback form of cli_progress_update for the library's progress hooks (ctx: cli_progress). */
void cli_progress_cb(void *ctx, double f);
/* Sets the text shown after the numbers (e.g. "12/40 cases, 0 failed"). */
void cli_progress_text(cli_progress *p, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* The end: a last line (100 %, the total time, the text) and, on a terminal, the newline;
 * only when something was shown, or always with cli_progress_summary (a run's last word). */
void cli_progress_done(cli_progress *p);
void cli_progress_summary(cli_progress *p);

#endif
