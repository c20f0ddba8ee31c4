/* liftvib spectrogram FILE.csv --column NAME [--method burg|stft] [--block N]
 * [--overlap F] [--order P] [--fmax HZ] [--window W] [--nfft N] [--csv OUT]
 * [--plot FIG] [--installation FILE]: time-frequency PSD of one column.
 * Defaults are the reference thesis's: Burg, blocks of 200 samples, 90 %
 * overlap, AR order 150. CSV in long form: t, f, psd, psd_db. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "liftvib/api.h"
#include "liftvib/csv.h"
#include "liftvib/plots.h"
#include "liftvib/resonance.h"
#include "liftvib/signal.h"
#include "exchange_cli.h"
#include "liftvib/columns.h"
#include "liftvib/mat.h"
#include "liftvib/uff.h"
#include "liftvib/limits.h"
#include "signal_cli.h"

static const char *CMD = "spectrogram";

static void usage(FILE *out) {
  fprintf(out,
          "usage: liftvib spectrogram FILE.csv --column NAME [--method burg|stft] [--block N]\n"
          "                   [--overlap F] [--order P] [--fmax HZ] [--window W] [--nfft N]\n"
          "                   [--csv OUT] [--plot FIG] [--installation FILE]\n\n"
          "Power spectral density of overlapping blocks, one-sided in (unit)^2/Hz.\n\n");
  signal_cli_usage_common(out);
  fprintf(out,
          "method:\n"
          "  --method burg|stft  Burg AR spectrum per block (default) or windowed FFT\n"
          "  --block N           samples per block at the analysis rate (default 200)\n"
          "  --overlap F         overlap fraction in [0, 0.99] (default 0.9)\n"
          "  --order P           Burg AR order, below the block (default 150)\n"
          "  --fmax HZ           band 0..HZ (default fs/2). The signal is first decimated by\n"
          "                      the largest q with fs/q >= 4 HZ (zero-phase 8-pole\n"
          "                      Butterworth anti-alias filter at 0.4 fs/q); blocks are\n"
          "                      counted at the decimated rate fs/q. q is printed.\n"
          "  --window W          STFT window: hann (default), hamming, blackman, rect\n"
          "  --nfft N            frequency grid k (fs/q)/N (default: the smallest power of\n"
          "                      two >= 2 N_block with at least 256 bins in the band)\n"
          "output:\n"
          "  --csv OUT           long-form CSV, one row per cell: t (s, block centre), f (Hz),\n"
          "                      psd, psd_db (dB re 1 (unit)^2/Hz); stdout when no --plot\n"
          "  --plot FIG          heat map in dB\n"
          "  --mat OUT.mat       the CSV's columns as MATLAB/Octave struct 'spectrogram'\n"
          "  --uff OUT.uff       one UFF dataset 58b (PSD, function type 9) per block, its\n"
          "                      block time the z-axis value (--uff-ascii: ASCII 58)\n"
          "  --installation FILE overlay on the plot the natural frequencies of that lift\n"
          "                      at each block's rope lengths (exact DPM) and the machine\n"
          "                      excitation frequencies (each ripple order at the block's\n"
          "                      speed); needs the columns car_rope and v_car, as in a\n"
          "                      liftvib simulation\n\n"
          "FIG: a figure file, .png, .svg or .pdf (the format by its extension).\n"
          "Each block's mean is removed first. Exit codes: 0 success, 1 numerical or output\n"
          "failure, 2 bad input.\n");
}

/* Value of a uniformly sampled column at time t (linear interpolation). */
static double column_at(const signal_cli_input *in, const double *col, double t) {
  double x = (t - in->t0) * in->fs;
  if (x <= 0.0) return col[0];
  size_t i = (size_t)x;
  if (i + 1 >= in->n) return col[in->n - 1];
  double f = x - (double)i;
  return col[i] * (1.0 - f) + col[i + 1] * f;
}

/* Natural and excitation frequencies at the block times of a travel record. */
static lv_status overlay_frequencies(const lv_installation *inst, const signal_cli_input *in,
                                     const double *col_rope, const double *col_speed,
                                     const double *t, size_t nt, double fmax,
                                     lv_travel_frequencies *fr, lv_error *err) {
  double *rope = malloc(nt * sizeof *rope), *speed = malloc(nt * sizeof *speed);
  lv_status st = rope && speed ? LV_OK : lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  for (size_t i = 0; st == LV_OK && i < nt; i++) {
    rope[i] = column_at(in, col_rope, t[i]);
    speed[i] = column_at(in, col_speed, t[i]);
  }
  if (st == LV_OK) st = lv_travel_frequencies_compute(inst, t, rope, speed, nt, fmax, fr, err);
  free(rope), free(speed);
  return st;
}

int cmd_spectrogram(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    usage(stdout);
    return CLI_OK;
  }
  signal_cli_args a;
  signal_cli_args_init(&a);
  const char *csv = NULL, *plot = NULL, *method = "burg", *window = "hann", *inst = NULL;
  long order = 150, block = 200, nfft = 0;
  double overlap = 0.9, fmax = 0.0;
  static const struct option longopts[] = {SIGNAL_CLI_LONGOPTS,
                                           {"method", required_argument, 0, 'm'},
                                           {"order", required_argument, 0, 'p'},
                                           {"block", required_argument, 0, 'B'},
                                           {"overlap", required_argument, 0, 'v'},
                                           {"window", required_argument, 0, 'w'},
                                           {"nfft", required_argument, 0, 'N'},
                                           {"fmax", required_argument, 0, 'f'},
                                           {"csv", required_argument, 0, 'o'},
                                           {"plot", required_argument, 0, 'P'},
                                           {"installation", required_argument, 0, 'I'},
                                           CLI_EXCHANGE_LONGOPTS,
                                           {0, 0, 0, 0}};
  cli_exchange xch = {0};
  opterr = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
    bool ok = true;
    switch (c) {
    case 'm': method = optarg; break;
    case 'p': ok = cli_parse_int(CMD, "--order", optarg, 1, 100000, &order); break;
    case 'B': ok = cli_parse_int(CMD, "--block", optarg, 4, 1L << 24, &block); break;
    case 'v': ok = cli_parse_double(CMD, "--overlap", optarg, 0.0, 0.99, &overlap); break;
    case 'w': window = optarg; break;
    case 'N': ok = cli_parse_int(CMD, "--nfft", optarg, 4, 1L << 24, &nfft); break;
    case 'f': ok = cli_parse_double(CMD, "--fmax", optarg, 1e-12, 1e12, &fmax); break;
    case 'o': csv = optarg; break;
    case 'P': plot = optarg; if (!cli_check_plot("spectrogram", "--plot", optarg)) return CLI_BAD_INPUT; break;
    case 'I': inst = optarg; break;
    case '?':
      cli_error(CMD, "unknown or incomplete option '%s' (liftvib spectrogram --help)",
                argv[optind - 1]);
      return CLI_BAD_INPUT;
    default: ok = cli_exchange_option(&xch, c, optarg) || signal_cli_option(CMD, c, optarg, &a);
    }
    if (!ok) return CLI_BAD_INPUT;
  }
  lv_signal_spec_opts o;
  lv_signal_spec_opts_default(&o);
  if (strcmp(method, "burg") == 0) {
    o.method = LV_SIGNAL_SPEC_BURG;
  } else if (strcmp(method, "stft") == 0) {
    o.method = LV_SIGNAL_SPEC_STFT;
  } else {
    cli_error(CMD, "--method: expected burg or stft, got '%s'", method);
    return CLI_BAD_INPUT;
  }
  lv_error err;
  lv_error_clear(&err);
  if (lv_signal_window_parse(window, &o.window, &err) != LV_OK) {
    cli_error(CMD, "--window: %s", err.message);
    return CLI_BAD_INPUT;
  }
  if (o.method == LV_SIGNAL_SPEC_BURG && order >= block) {
    cli_error(CMD, "--order: %ld must be below the block length %ld", order, block);
    return CLI_BAD_INPUT;
  }
  if (!signal_cli_file(CMD, argc, argv, optind, &a)) return CLI_BAD_INPUT;
  lv_installation installation;
  if (inst && !plot) {
    cli_error(CMD, "--installation draws an overlay: it needs --plot FIG");
    return CLI_BAD_INPUT;
  }
  if (inst) {
    int irc = cli_load_installation(CMD, inst, &installation);
    if (irc != CLI_OK) return irc;
  }
  signal_cli_input in;
  int rc = signal_cli_load(CMD, &a, &in);
  if (rc != CLI_OK) return rc;
  const double *col_rope = NULL, *col_speed = NULL;
  if (inst) {
    lv_status cst = lv_table_require(in.table, "car_rope", a.file, &col_rope, &err);
    if (cst == LV_OK) cst = lv_table_require(in.table, "v_car", a.file, &col_speed, &err);
    if (cst != LV_OK) {
      cli_report(CMD, cst, &err);
      signal_cli_input_free(&in);
      return CLI_BAD_INPUT;
    }
  }
  if (fmax > 0.5 * in.fs) {
    cli_error(CMD, "--fmax: %g Hz is above fs/2 = %g Hz", fmax, 0.5 * in.fs);
    signal_cli_input_free(&in);
    return CLI_BAD_INPUT;
  }
  if (!csv && !plot && !cli_exchange_wanted(&xch)) csv = "-";
  FILE *info = csv && strcmp(csv, "-") == 0 ? stderr : stdout;
  o.block = (size_t)block;
  o.overlap = overlap;
  o.order = (int)order;
  o.fmax = fmax;
  o.nfft = (size_t)nfft;
  o.max_bytes = cli_max_memory;
  lv_signal_spectrogram s;
  lv_status st = lv_signal_spectrogram_compute(in.x, in.n, in.fs, &o, &s, &err);
  if (st != LV_OK) signal_cli_locate(&err, a.file, a.column);
  if (st == LV_OK) {
    for (size_t i = 0; i < s.nt; i++) s.t[i] += in.t0; /* times on the file's clock */
    fprintf(info,
            "spectrogram: %s, decimation %d (analysis rate %g Hz), %zu blocks of %zu samples "
            "(%g s), step %zu, %zu bins of %g Hz up to %g Hz\n",
            method, s.decimation, s.fs_analysis, s.nt, o.block, (double)o.block / s.fs_analysis,
            s.step, s.nf, s.fs_analysis / (double)s.nfft, s.f[s.nf - 1]);
    /* the long-form columns for the CSV and MAT; the check of a zero spectrogram always */
    char what[400];
    snprintf(what, sizeof what, "%s: column '%s'", a.file, a.column);
    lv_api_result *cols = NULL;
    st = lv_api_spectrogram_columns(&s, what, cli_max_memory, csv || xch.mat ? &cols : NULL, &err);
    if (st == LV_OK && (csv || xch.mat)) {
      const char *names[4];
      const double *colv[4];
      for (size_t k = 0; k < 4; k++) {
        names[k] = lv_api_result_name(cols, k);
        colv[k] = lv_api_result_column(cols, k);
      }
      size_t m = lv_api_result_rows(cols);
      if (csv) st = lv_csv_write(csv, names, colv, 4, m, &err);
      char pu[64];
      lv_io_psd_unit(lv_io_column_unit(a.column), pu, sizeof pu);
      const char *units[4] = {"s", "Hz", pu, "dB"};
      lv_mat_struct ms = {"spectrogram", names, colv, units, 4, m, NULL, LV_MAT_AUTO};
      if (st == LV_OK && xch.mat) st = lv_mat_write(xch.mat, &ms, &err);
    }
    lv_api_result_free(cols);
    if (st == LV_OK && xch.uff) {
      char pu[64];
      lv_io_psd_unit(lv_io_column_unit(a.column), pu, sizeof pu);
      st = lv_uff58_write_waterfall(xch.uff, s.f, s.nf, s.t, s.nt, s.psd, "psd", pu, "t", "s",
                                    LV_UFF_PSD, "liftvib spectrogram", !xch.uff_ascii, &err);
    }
    if (st == LV_OK && plot) {
      char title[512];
      snprintf(title, sizeof title, "%s: %s (%s, block %zu, overlap %g)", a.file, a.column,
               o.method == LV_SIGNAL_SPEC_BURG ? "Burg" : "STFT", o.block, overlap);
      lv_travel_frequencies fr;
      int have_fr = 0;
      if (inst) {
        st = overlay_frequencies(&installation, &in, col_rope, col_speed, s.t, s.nt,
                                 s.f[s.nf - 1], &fr, &err);
        have_fr = st == LV_OK;
      }
      if (st == LV_OK) st = lv_plot_spectrogram(&s, title, a.column, have_fr ? &fr : NULL, 0.0, plot, &err);
      if (have_fr) lv_travel_frequencies_free(&fr);
    }
    lv_signal_spectrogram_free(&s);
  }
  if (st == LV_OK)
    rc = CLI_OK;
  else if (st == LV_ERR_INPUT)
    rc = (cli_report(CMD, st, &err), CLI_BAD_INPUT);
  else
    rc = (cli_report(CMD, st, &err), CLI_FAIL);
  signal_cli_input_free(&in);
  return rc;
}
