/* liftvib filter FILE.csv --column NAME (--highpass HZ | --lowpass HZ |
 * --bandpass LO,HI) [--order N] [--causal] [--csv OUT]: Butterworth filtering
 * of one column, zero-phase (forward-backward) unless --causal. Writes the
 * time column and the filtered column under its own name. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "liftvib/csv.h"
#include "liftvib/signal.h"
#include "exchange_cli.h"
#include "liftvib/columns.h"
#include "liftvib/uff.h"
#include "signal_cli.h"

static const char *CMD = "filter";

static void usage(FILE *out) {
  fprintf(out,
          "usage: liftvib filter FILE.csv --column NAME (--highpass HZ | --lowpass HZ |\n"
          "                      --bandpass LO,HI) [--order N] [--causal] [--csv OUT]\n\n"
          "Butterworth filter (bilinear transform with pre-warping: -3 dB exactly at the\n"
          "given frequencies), applied forward and backward (zero phase, magnitude squared,\n"
          "edges handled as Octave's filtfilt) unless --causal.\n\n");
  signal_cli_usage_common(out);
  fprintf(out,
          "filter:\n"
          "  --lowpass HZ, --highpass HZ   cut-off in (0, fs/2)\n"
          "  --bandpass LO,HI              pass band, 0 < LO < HI < fs/2\n"
          "  --order N                     poles per edge, 1..32 (default 4; a band-pass has\n"
          "                                2N poles, as Octave's butter(N, [lo hi]))\n"
          "  --causal                      one forward pass (phase lag, no look-ahead)\n"
          "output:\n"
          "  --csv OUT                     CSV with the time column and NAME (default: stdout)\n");
  cli_exchange_usage(out);
  fprintf(out, "\n"
          "Exit codes: 0 success, 1 numerical or output failure, 2 bad input.\n");
}

int cmd_filter(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    usage(stdout);
    return CLI_OK;
  }
  signal_cli_args a;
  signal_cli_args_init(&a);
  const char *csv = "-";
  int nbands = 0, causal = 0;
  lv_signal_band type = LV_SIGNAL_LOWPASS;
  double f1 = 0.0, f2 = 0.0;
  long order = 4;
  static const struct option longopts[] = {SIGNAL_CLI_LONGOPTS,
                                           {"lowpass", required_argument, 0, 'l'},
                                           {"highpass", required_argument, 0, 'h'},
                                           {"bandpass", required_argument, 0, 'b'},
                                           {"order", required_argument, 0, 'n'},
                                           {"causal", no_argument, 0, 'c'},
                                           {"csv", required_argument, 0, 'o'},
                                           CLI_EXCHANGE_LONGOPTS,
                                           {0, 0, 0, 0}};
  cli_exchange xch = {0};
  int csv_given = 0;
  opterr = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
    switch (c) {
    case 'l':
    case 'h':
      nbands++;
      type = c == 'l' ? LV_SIGNAL_LOWPASS : LV_SIGNAL_HIGHPASS;
      if (!cli_parse_double(CMD, c == 'l' ? "--lowpass" : "--highpass", optarg, 0.0, 1e12, &f1))
        return CLI_BAD_INPUT;
      break;
    case 'b': {
      nbands++;
      type = LV_SIGNAL_BANDPASS;
      char buf[128];
      snprintf(buf, sizeof buf, "%s", optarg);
      char *comma = strchr(buf, ',');
      if (!comma) {
        cli_error(CMD, "--bandpass: expected LO,HI in Hz, got '%s'", optarg);
        return CLI_BAD_INPUT;
      }
      *comma = '\0';
      if (!cli_parse_double(CMD, "--bandpass LO", buf, 0.0, 1e12, &f1) ||
          !cli_parse_double(CMD, "--bandpass HI", comma + 1, 0.0, 1e12, &f2))
        return CLI_BAD_INPUT;
      break;
    }
    case 'n':
      if (!cli_parse_int(CMD, "--order", optarg, 1, 32, &order)) return CLI_BAD_INPUT;
      break;
    case 'c': causal = 1; break;
    case 'o': csv = optarg; csv_given = 1; break;
    case '?':
      cli_error(CMD, "unknown or incomplete option '%s' (liftvib filter --help)", argv[optind - 1]);
      return CLI_BAD_INPUT;
    default:
      if (!cli_exchange_option(&xch, c, optarg) && !signal_cli_option(CMD, c, optarg, &a))
        return CLI_BAD_INPUT;
    }
  }
  if (nbands != 1) {
    cli_error(CMD, "give exactly one of --lowpass HZ, --highpass HZ, --bandpass LO,HI (got %d)",
              nbands);
    return CLI_BAD_INPUT;
  }
  if (!signal_cli_file(CMD, argc, argv, optind, &a)) return CLI_BAD_INPUT;
  signal_cli_input in;
  int rc = signal_cli_load(CMD, &a, &in);
  if (rc != CLI_OK) return rc;
  lv_error err;
  lv_error_clear(&err);
  lv_signal_sos sos;
  lv_status st = lv_signal_butter((int)order, type, f1, f2, in.fs, &sos, &err);
  if (st != LV_OK) {
    /* the design rejects only bad frequencies or orders: bad input */
    cli_error(CMD, "%s (sampling rate %g Hz from %s)", err.message, in.fs,
              a.fs > 0.0 ? "--fs" : "the time column");
    signal_cli_input_free(&in);
    return CLI_BAD_INPUT;
  }
  double *y = malloc(in.n * sizeof *y), *t = NULL;
  if (!y) st = lv_error_set(&err, LV_ERR_NOMEM, "out of memory");
  if (st == LV_OK)
    st = causal ? lv_signal_sosfilt(&sos, in.x, in.n, y, NULL, &err)
                : lv_signal_filtfilt(&sos, in.x, in.n, y, &err);
  if (st != LV_OK) signal_cli_locate(&err, a.file, a.column);
  if (st == LV_OK && !in.t) {
    t = malloc(in.n * sizeof *t);
    if (!t) st = lv_error_set(&err, LV_ERR_NOMEM, "out of memory");
    for (size_t i = 0; t && i < in.n; i++) t[i] = (double)i / in.fs;
  }
  if (st == LV_OK) {
    const char *names[2] = {in.t ? a.time_column : "t", a.column};
    const double *cols[2] = {in.t ? in.t : t, y};
    if (csv_given || !cli_exchange_wanted(&xch)) st = lv_csv_write(csv, names, cols, 2, in.n, &err);
    const char *units[2] = {"s", lv_io_column_unit(a.column)};
    if (st == LV_OK && cli_exchange_wanted(&xch))
      st = cli_exchange_write_st(CMD, &xch, names, cols, units, 2, in.n, LV_UFF_TIME, NULL, &err);
  }
  /* a too-short signal is the input's fault */
  rc = st == LV_OK ? CLI_OK : (st == LV_ERR_INPUT ? (cli_report(CMD, st, &err), CLI_BAD_INPUT)
                                                  : cli_report(CMD, st, &err));
  if (st == LV_ERR_IO) rc = CLI_FAIL; /* output could not be written */
  free(y);
  free(t);
  lv_signal_sos_free(&sos);
  signal_cli_input_free(&in);
  return rc;
}
