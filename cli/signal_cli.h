/* Pieces shared by the analysis commands filter, psd and spectrogram: the
 * input time series (CSV file, --column, --time-column or --fs) and outputs. */
#ifndef LIFTVIB_SIGNAL_CLI_H
#define LIFTVIB_SIGNAL_CLI_H

#include <stdbool.h>
#include <stddef.h>

#include "cli.h"

typedef struct {
  const char *file;        /* positional FILE.csv */
  const char *column;      /* --column NAME (required) */
  const char *time_column; /* --time-column NAME (default "t") */
  double fs;               /* --fs HZ, 0 when not given */
  double time_scale;       /* --time-unit: factor to s, 0 when not given (the file's unit) */
} signal_cli_args;

typedef struct {
  lv_table *table;
  const double *x; /* the analysed column */
  size_t n;
  double fs;       /* given or derived from the time column */
  const double *t; /* time column, NULL with --fs */
  double t0;       /* first time stamp (0 with --fs) */
} signal_cli_input;

/* getopt_long codes of the shared options */
enum { SIGCLI_COLUMN = 1000, SIGCLI_TIME_COLUMN, SIGCLI_FS, SIGCLI_TIME_UNIT };
#define SIGNAL_CLI_LONGOPTS                                                                      \
  {"column", required_argument, 0, SIGCLI_COLUMN},                                              \
      {"time-column", required_argument, 0, SIGCLI_TIME_COLUMN}, {"fs", required_argument, 0, SIGCLI_FS}, \
      {"time-unit", required_argument, 0, SIGCLI_TIME_UNIT}

void signal_cli_args_init(signal_cli_args *a);
/* Handles a shared option code; false (message printed) on a bad value. */
bool signal_cli_option(const char *cmd, int c, const char *arg, signal_cli_args *a);
/* Takes the positional FILE (exactly one) after getopt; false with a message. */
bool signal_cli_file(const char *cmd, int argc, char **argv, int optind_, signal_cli_args *a);
/* Reads a recording (CSV, UFF 58, MAT: lv_recording_read) with every column in SI, the time
 * column in the unit --time-unit gives; warnings printed. Returns CLI_OK or CLI_BAD_INPUT. */
int signal_cli_read_table(const char *cmd, const char *file, const char *time_column,
                          double time_scale, lv_table **out);
/* The same without printing the error (an unreadable file is LV_ERR_INPUT). */
lv_status signal_cli_read_recording(const char *cmd, const char *file, const char *time_column,
                                    double time_scale, lv_table **out, lv_error *err);
/* Reads the file and resolves the column and sampling rate. Returns CLI_OK or
 * the exit code (2 for a missing column, a non-uniform time column, ...). */
int signal_cli_load(const char *cmd, const signal_cli_args *a, signal_cli_input *in);
void signal_cli_input_free(signal_cli_input *in);
/* Prefixes an input error of an analysis with the series it is about, "FILE: column 'NAME': "
 * (unless the message already starts with the file's name), so that a signal too short for
 * a method names the file and the column. */
void signal_cli_locate(lv_error *err, const char *file, const char *column);

/* Prints the options' help text shared by the three commands. */
void signal_cli_usage_common(FILE *out);

#endif
