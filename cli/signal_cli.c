/* Input handling shared by liftvib filter, psd and spectrogram. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "liftvib/csv.h"
#include "liftvib/recording.h"
#include "liftvib/signal.h"
#include "signal_cli.h"

void signal_cli_args_init(signal_cli_args *a) {
  memset(a, 0, sizeof *a);
  a->time_column = "t";
}

bool signal_cli_option(const char *cmd, int c, const char *arg, signal_cli_args *a) {
  switch (c) {
  case SIGCLI_COLUMN: a->column = arg; return true;
  case SIGCLI_TIME_COLUMN: a->time_column = arg; return true;
  case SIGCLI_FS: return cli_parse_double(cmd, "--fs", arg, 1e-9, 1e12, &a->fs);
  case SIGCLI_TIME_UNIT: {
    lv_error err;
    if (lv_recording_time_unit(arg, &a->time_scale, &err) == LV_OK) return true;
    cli_error(cmd, "--time-unit: %s", err.message);
    return false;
  }
  default: cli_error(cmd, "internal: unknown option code %d", c); return false;
  }
}

bool signal_cli_file(const char *cmd, int argc, char **argv, int optind_, signal_cli_args *a) {
  if (optind_ >= argc) {
    cli_error(cmd, "no input FILE.csv given (liftvib %s --help)", cmd);
    return false;
  }
  if (optind_ < argc - 1) {
    cli_error(cmd, "more than one input file given ('%s', '%s')", argv[optind_], argv[optind_ + 1]);
    return false;
  }
  a->file = argv[optind_];
  if (!a->column) {
    cli_error(cmd, "--column NAME is required: the column of %s to analyse", a->file);
    return false;
  }
  return true;
}

lv_status signal_cli_read_recording(const char *cmd, const char *file, const char *time_column,
                                    double time_scale, lv_table **out, lv_error *err) {
  lv_recording rec;
  lv_recording_options o = {0};
  o.time_column = time_column;
  o.time_scale = time_scale;
  lv_status st = lv_recording_read(file, &o, &rec, err);
  for (size_t i = 0; i < rec.n_warnings; i++) cli_warn(cmd, "%s", rec.warnings[i]);
  if (st == LV_OK) st = lv_recording_si(&rec, out, err);
  lv_recording_free(&rec);
  return st == LV_ERR_IO ? LV_ERR_INPUT : st; /* an unreadable input is bad input */
}

int signal_cli_read_table(const char *cmd, const char *file, const char *time_column,
                          double time_scale, lv_table **out) {
  lv_error err;
  lv_error_clear(&err);
  lv_status st = signal_cli_read_recording(cmd, file, time_column, time_scale, out, &err);
  if (st != LV_OK) {
    cli_report(cmd, st, &err);
    return CLI_BAD_INPUT;
  }
  return CLI_OK;
}

int signal_cli_load(const char *cmd, const signal_cli_args *a, signal_cli_input *in) {
  memset(in, 0, sizeof *in);
  lv_error err;
  lv_error_clear(&err);
  int rc = signal_cli_read_table(cmd, a->file, a->time_column, a->time_scale, &in->table);
  if (rc != CLI_OK) return rc;
  lv_status st = lv_table_require(in->table, a->column, a->file, &in->x, &err);
  if (st == LV_OK && a->fs <= 0.0)
    st = lv_table_require(in->table, a->time_column, a->file, &in->t, &err);
  if (st != LV_OK) {
    cli_report(cmd, st, &err);
    if (a->fs <= 0.0 && !in->t && in->x)
      fprintf(stderr, "  (give the sampling rate with --fs HZ, or the time column with "
                      "--time-column NAME)\n");
    signal_cli_input_free(in);
    return CLI_BAD_INPUT;
  }
  in->n = in->table->n_rows;
  /* with --fs no time column is read: messages name the value column */
  st = lv_signal_sampling(in->t, in->n, a->fs, lv_csv_display_name(a->file),
                          a->fs > 0.0 ? a->column : a->time_column,
                          &in->fs, &in->t0, &err);
  if (st != LV_OK) {
    cli_report(cmd, st, &err);
    if (strstr(err.message, "uniformly")) fprintf(stderr, "  (resample the data or give --fs HZ)\n");
    signal_cli_input_free(in);
    return CLI_BAD_INPUT;
  }
  return CLI_OK;
}

void signal_cli_locate(lv_error *err, const char *file, const char *column) {
  const char *f = lv_csv_display_name(file);
  if (err->status != LV_ERR_INPUT || strncmp(err->message, f, strlen(f)) == 0) return;
  char m[2 * sizeof err->message];
  int k = snprintf(m, sizeof m, "%s: column '%s': %s", f, column, err->message);
  size_t n = k < 0 ? 0 : (size_t)k < sizeof err->message ? (size_t)k : sizeof err->message - 1;
  memcpy(err->message, m, n);
  err->message[n] = '\0';
}

void signal_cli_input_free(signal_cli_input *in) {
  lv_table_free(in->table);
  memset(in, 0, sizeof *in);
}

void signal_cli_usage_common(FILE *out) {
  fprintf(out,
          "input (a CSV file with a header row, a UFF 58 file .uff/.unv or a MAT file .mat;\n"
          "docs/file-formats.md):\n"
          "  --column NAME       the column to analyse (required)\n"
          "  --time-column NAME  uniformly sampled time column (default t); fs = 1/step\n"
          "  --time-unit U       its unit: s, ms, us, min (default: from the header, e.g.\n"
          "                      'Time (ms)', or the UFF abscissa; else s)\n"
          "  --fs HZ             sampling rate instead of a time column\n");
}
