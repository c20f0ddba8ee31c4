/* --mat / --uff / --uff-ascii outputs shared by the commands (exchange_cli.h). */
#include "exchange_cli.h"

#include <getopt.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/columns.h"
#include "liftvib/mat.h"
#include "liftvib/uff.h"

bool cli_exchange_option(cli_exchange *x, int c, const char *arg) {
  switch (c) {
  case CLI_EXCH_MAT: x->mat = arg; return true;
  case CLI_EXCH_UFF: x->uff = arg; x->uff_ascii = 0; return true;
  case CLI_EXCH_UFF_ASCII: x->uff = arg; x->uff_ascii = 1; return true;
  default: return false;
  }
}

bool cli_exchange_wanted(const cli_exchange *x) { return x->mat || x->uff; }

int cli_exchange_write(const char *cmd, const cli_exchange *x, const char *const names[],
                       const double *const cols[], const char *const units[], size_t n_cols,
                       size_t n_rows, int func_type, const char *summary_json) {
  lv_error err;
  lv_error_clear(&err);
  lv_status st = cli_exchange_write_st(cmd, x, names, cols, units, n_cols, n_rows, func_type,
                                       summary_json, &err);
  return st == LV_OK ? CLI_OK : cli_report(cmd, st, &err);
}

lv_status cli_exchange_write_st(const char *cmd, const cli_exchange *x, const char *const names[],
                                const double *const cols[], const char *const units[],
                                size_t n_cols, size_t n_rows, int func_type,
                                const char *summary_json, lv_error *errp) {
  const char **u = NULL;
  if (!units) {
    u = malloc((n_cols ? n_cols : 1) * sizeof *u);
    if (!u) return lv_error_set(errp, LV_ERR_NOMEM, "out of memory");
    for (size_t j = 0; j < n_cols; j++) u[j] = lv_io_column_unit(names[j]);
    units = u;
  }
  lv_error err;
  lv_error_clear(&err);
  lv_status st = LV_OK;
  if (x->mat) {
    lv_mat_struct s = {cmd, names, cols, units, n_cols, n_rows, summary_json, LV_MAT_AUTO};
    st = lv_mat_write(x->mat, &s, &err);
  }
  if (st == LV_OK && x->uff) {
    char id2[64];
    snprintf(id2, sizeof id2, "liftvib %s", cmd);
    st = lv_uff58_write_table(x->uff, names, cols, units, n_cols, n_rows, func_type, id2,
                              !x->uff_ascii, &err);
  }
  free(u);
  if (st != LV_OK && errp) *errp = err;
  return st;
}

void cli_exchange_usage(FILE *out) {
  fprintf(out,
          "  --mat OUT.mat       the same columns as a MATLAB/Octave struct named after the\n"
          "                      command, with a units field (docs/file-formats.md)\n"
          "  --uff OUT.uff       the same columns as Universal File datasets 58, binary (58b)\n"
          "  --uff-ascii OUT.uff ... ASCII (13 significant digits)\n");
}
