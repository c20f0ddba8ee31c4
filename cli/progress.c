/* The one progress display of the command line (progress.h). */
#include "progress.h"

#include <stdarg.h>
#include <stdio.h>
#include <time.h>
#include <unistd.h>

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void fmt_time(double s, char *buf, size_t cap) {
  if (s < 90) snprintf(buf, cap, "%.0f s", s);
  else if (s < 5400) snprintf(buf, cap, "%.1f min", s / 60);
  else snprintf(buf, cap, "%.1f h", s / 3600);
}

void cli_progress_init(cli_progress *p, const char *cmd, bool quiet) {
  *p = (cli_progress){.cmd = cmd, .quiet = quiet, .tty = isatty(STDERR_FILENO) == 1, .lo = 0.0,
                      .hi = 1.0, .last_decile = -1};
  p->t_start = now();
  p->last = p->t_start - 1e9;
}

void cli_progress_stage(cli_progress *p, double lo, double hi, const char *what) {
  p->lo = lo;
  p->hi = hi;
  snprintf(p->text, sizeof p->text, "%s", what ? what : "");
  cli_progress_update(p, 0.0);
}

void cli_progress_text(cli_progress *p, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(p->text, sizeof p->text, fmt, ap);
  va_end(ap);
}

static void show(cli_progress *p, double whole, double t, bool final) {
  char el[32], left[48] = "";
  fmt_time(t - p->t_start, el, sizeof el);
  /* the estimate once there is something to extrapolate from: 2 % done, 1 s elapsed */
  if (!final && whole >= 0.02 && whole < 1.0 && t - p->t_start >= 1.0) {
    char tl[32];
    fmt_time((t - p->t_start) * (1.0 - whole) / whole, tl, sizeof tl);
    snprintf(left, sizeof left, ", about %s left", tl);
  }
  fprintf(stderr, "%sliftvib %s: %3.0f %%, %s elapsed%s%s%s%s", p->tty ? "\r" : "", p->cmd,
          100.0 * whole, el, left, p->text[0] ? " - " : "", p->text, p->tty ? "\033[K" : "\n");
  fflush(stderr);
  p->shown = true;
}

void cli_progress_update(cli_progress *p, double f) {
  if (p->quiet) return;
  f = f < 0.0 ? 0.0 : f > 1.0 ? 1.0 : f;
  const double whole = p->lo + f * (p->hi - p->lo);
  const double t = now();
  if (t - p->t_start < 2.0) return; /* quick runs stay quiet */
  const int decile = (int)(10.0 * whole + 1e-9);
  const bool due = p->tty ? t - p->last >= 0.2 : decile > p->last_decile || t - p->last >= 10.0;
  if (!due) return;
  p->last = t;
  p->last_decile = decile;
  p->last_fraction = whole;
  show(p, whole, t, false);
}

void cli_progress_cb(void *ctx, double f) { cli_progress_update(ctx, f); }

static void finish(cli_progress *p) {
  show(p, 1.0, now(), true);
  if (p->tty) fputc('\n', stderr);
  fflush(stderr);
}

void cli_progress_done(cli_progress *p) {
  if (p->quiet || !p->shown) return;
  if (p->last_fraction >= 1.0) { /* the 100 % line is out already */
    if (p->tty) fputc('\n', stderr);
    return;
  }
  p->text[0] = '\0';
  finish(p);
}

void cli_progress_summary(cli_progress *p) {
  if (!p->quiet) finish(p);
}
