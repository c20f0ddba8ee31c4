/* The data-exchange outputs every command writing a time series or a spectrum offers beside
 * --csv: --mat OUT.mat (one struct named after the command) and --uff OUT.uff (binary 58b)
 * or --uff-ascii OUT.uff (ASCII 58). docs/file-formats.md describes both layouts. */
#ifndef LIFTVIB_EXCHANGE_CLI_H
#define LIFTVIB_EXCHANGE_CLI_H

#include <stdbool.h>
#include <stdio.h>

#include "cli.h"

typedef struct {
  const char *mat;
  const char *uff;
  int uff_ascii;
} cli_exchange;

enum { CLI_EXCH_MAT = 1100, CLI_EXCH_UFF, CLI_EXCH_UFF_ASCII };
#define CLI_EXCHANGE_LONGOPTS                                                                    \
  {"mat", required_argument, 0, CLI_EXCH_MAT}, {"uff", required_argument, 0, CLI_EXCH_UFF},      \
      {"uff-ascii", required_argument, 0, CLI_EXCH_UFF_ASCII}

/* Handles an exchange option code; false when c is not one. */
bool cli_exchange_option(cli_exchange *x, int c, const char *arg);
bool cli_exchange_wanted(const cli_exchange *x);

/* Writes the requested files. Column 0 is the abscissa (t, or f for spectra: func_type
 * LV_UFF_PSD etc.); units NULL: by lv_io_column_unit of the names. summary_json may be NULL.
 * Returns CLI_OK or the exit code (message printed). */
int cli_exchange_write(const char *cmd, const cli_exchange *x, const char *const names[],
                       const double *const cols[], const char *const units[], size_t n_cols,
                       size_t n_rows, int func_type, const char *summary_json);

/* The same without printing: the status and the error. */
lv_status cli_exchange_write_st(const char *cmd, const cli_exchange *x, const char *const names[],
                                const double *const cols[], const char *const units[],
                                size_t n_cols, size_t n_rows, int func_type,
                                const char *summary_json, lv_error *err);

void cli_exchange_usage(FILE *out);

#endif
