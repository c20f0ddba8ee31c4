/* Option parsing and error reporting shared by all subcommands. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "liftvib/plot.h"

void cli_error(const char *cmd, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "liftvib %s: error: ", cmd);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
  va_end(ap);
}

void cli_warn(const char *cmd, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "liftvib %s: warning: ", cmd);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
  va_end(ap);
}

const char *cli_num(double v) {
  static char buf[8][32];
  static unsigned k;
  char *b = buf[k++ % 8];
  if (isfinite(v))
    snprintf(b, sizeof buf[0], "%.4g", v);
  else
    snprintf(b, sizeof buf[0], "n/a");
  return b;
}

int cli_report(const char *cmd, lv_status st, const lv_error *err) {
  if (st == LV_OK) return CLI_OK;
  cli_error(cmd, "%s", err && err->message[0] ? err->message : lv_status_str(st));
  return lv_status_exit_code(st);
}

bool cli_parse_double(const char *cmd, const char *opt, const char *text, double lo, double hi,
                      double *out) {
  char *end = NULL;
  errno = 0;
  double v = text ? strtod(text, &end) : (double)NAN;
  if (!text || end == text || *end != '\0' || errno == ERANGE || !isfinite(v)) {
    cli_error(cmd, "%s: expected a finite number, got '%s'", opt, text ? text : "");
    return false;
  }
  if (v < lo || v > hi) {
    cli_error(cmd, "%s: %g is out of range [%g, %g]", opt, v, lo, hi);
    return false;
  }
  *out = v;
  return true;
}

bool cli_parse_int(const char *cmd, const char *opt, const char *text, long lo, long hi,
                   long *out) {
  char *end = NULL;
  errno = 0;
  long v = text ? strtol(text, &end, 10) : 0;
  if (!text || end == text || *end != '\0' || errno == ERANGE) {
    cli_error(cmd, "%s: expected a whole number, got '%s'", opt, text ? text : "");
    return false;
  }
  if (v < lo || v > hi) {
    cli_error(cmd, "%s: %ld is out of range [%ld, %ld]", opt, v, lo, hi);
    return false;
  }
  *out = v;
  return true;
}

int cli_load_installation(const char *cmd, const char *path, lv_installation *inst) {
  lv_error err;
  lv_error_clear(&err);
  if (!path) {
    lv_installation_default(inst);
  } else {
    lv_status st = lv_installation_load(path, inst, &err);
    /* An unreadable input file is bad input too (exit 2), unlike a failed output. */
    if (st != LV_OK) return cli_report(cmd, st, &err) == CLI_OK ? CLI_OK : CLI_BAD_INPUT;
  }
  for (size_t i = 0; i < inst->n_warnings; i++) cli_warn(cmd, "%s", inst->warnings[i]);
  return CLI_OK;
}

bool cli_check_plot(const char *cmd, const char *opt, const char *path) {
  lv_error err;
  lv_error_clear(&err);
  if (lv_plot_check_path(opt, path, &err) == LV_OK) return true;
  cli_error(cmd, "%s", err.message);
  return false;
}

bool cli_wants_help(int argc, char **argv) {
  for (int i = 1; i < argc; i++)
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) return true;
  return false;
}
