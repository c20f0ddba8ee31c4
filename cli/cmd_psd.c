/* liftvib psd FILE.csv --column NAME [--method welch|burg] [--order P]
 * [--segment N] [--overlap F] [--window W] [--nfft N] [--fmax HZ] [--csv OUT]
 * [--plot OUT.png]: one-sided power spectral density of one column, by Welch
 * or by Burg's AR method. CSV columns f (Hz), psd ((unit)^2/Hz), psd_db. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "liftvib/csv.h"
#include "liftvib/plot.h"
#include "liftvib/signal.h"
#include "signal_cli.h"

static const char *CMD = "psd";

static void usage(FILE *out) {
  fprintf(out,
          "usage: liftvib psd FILE.csv --column NAME [--method welch|burg] [--order P]\n"
          "                   [--segment N] [--overlap F] [--window W] [--nfft N] [--fmax HZ]\n"
          "                   [--csv OUT] [--plot OUT.png]\n\n"
          "One-sided power spectral density in (unit)^2/Hz (its integral over 0..fs/2 is the\n"
          "variance), scaled as GNU Octave's pwelch and pburg.\n\n");
  signal_cli_usage_common(out);
  fprintf(out,
          "method:\n"
          "  --method welch|burg  averaged periodogram (default) or Burg AR spectrum\n"
          "  --segment N          Welch segment in samples (default: the largest power of two\n"
          "                       <= n/4, at most 65536)\n"
          "  --overlap F          Welch overlap fraction in [0, 0.95] (default 0.5)\n"
          "  --window W           Welch window: hann (default), hamming, blackman, rect\n"
          "  --order P            Burg AR order (default 150)\n"
          "  --nfft N             frequency grid k fs/N (default: Welch the segment, Burg 4096)\n"
          "  --fmax HZ            analyse only 0..HZ: the signal is first decimated by the\n"
          "                       largest q with fs/q >= 4 HZ (zero-phase 8-pole anti-alias\n"
          "                       filter); the factor is printed\n"
          "output:\n"
          "  --csv OUT            CSV with columns f, psd, psd_db (default: stdout when no\n"
          "                       --plot is given)\n"
          "  --plot OUT.png       PSD in dB re 1 (unit)^2/Hz against frequency\n\n"
          "Both methods remove the mean (Welch per segment). Exit codes: 0 success,\n"
          "1 numerical or output failure, 2 bad input.\n");
}

int cmd_psd(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    usage(stdout);
    return CLI_OK;
  }
  signal_cli_args a;
  signal_cli_args_init(&a);
  const char *csv = NULL, *plot = NULL, *method = "welch", *window = "hann";
  long order = 150, segment = 0, nfft = 0;
  double overlap = 0.5, fmax = 0.0;
  static const struct option longopts[] = {SIGNAL_CLI_LONGOPTS,
                                           {"method", required_argument, 0, 'm'},
                                           {"order", required_argument, 0, 'p'},
                                           {"segment", required_argument, 0, 's'},
                                           {"overlap", required_argument, 0, 'v'},
                                           {"window", required_argument, 0, 'w'},
                                           {"nfft", required_argument, 0, 'N'},
                                           {"fmax", required_argument, 0, 'f'},
                                           {"csv", required_argument, 0, 'o'},
                                           {"plot", required_argument, 0, 'P'},
                                           {0, 0, 0, 0}};
  opterr = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
    bool ok = true;
    switch (c) {
    case 'm': method = optarg; break;
    case 'p': ok = cli_parse_int(CMD, "--order", optarg, 1, 100000, &order); break;
    case 's': ok = cli_parse_int(CMD, "--segment", optarg, 2, 1L << 30, &segment); break;
    case 'v': ok = cli_parse_double(CMD, "--overlap", optarg, 0.0, 0.95, &overlap); break;
    case 'w': window = optarg; break;
    case 'N': ok = cli_parse_int(CMD, "--nfft", optarg, 2, 1L << 30, &nfft); break;
    case 'f': ok = cli_parse_double(CMD, "--fmax", optarg, 1e-12, 1e12, &fmax); break;
    case 'o': csv = optarg; break;
    case 'P': plot = optarg; break;
    case '?':
      cli_error(CMD, "unknown or incomplete option '%s' (liftvib psd --help)", argv[optind - 1]);
      return CLI_BAD_INPUT;
    default: ok = signal_cli_option(CMD, c, optarg, &a);
    }
    if (!ok) return CLI_BAD_INPUT;
  }
  int burg = strcmp(method, "burg") == 0;
  if (!burg && strcmp(method, "welch") != 0) {
    cli_error(CMD, "--method: expected welch or burg, got '%s'", method);
    return CLI_BAD_INPUT;
  }
  lv_error err;
  lv_error_clear(&err);
  lv_signal_window win;
  if (lv_signal_window_parse(window, &win, &err) != LV_OK) {
    cli_error(CMD, "--window: %s", err.message);
    return CLI_BAD_INPUT;
  }
  if (!signal_cli_file(CMD, argc, argv, optind, &a)) return CLI_BAD_INPUT;
  signal_cli_input in;
  int rc = signal_cli_load(CMD, &a, &in);
  if (rc != CLI_OK) return rc;
  if (!csv && !plot) csv = "-";
  FILE *info = csv && strcmp(csv, "-") == 0 ? stderr : stdout;

  /* band selection: decimate first, as the spectrogram does */
  const double *x = in.x;
  size_t n = in.n;
  double fs = in.fs, *xd = NULL;
  int q = 1;
  lv_status st = LV_OK;
  if (fmax > 0.0) {
    if (fmax > 0.5 * in.fs) {
      cli_error(CMD, "--fmax: %g Hz is above fs/2 = %g Hz", fmax, 0.5 * in.fs);
      signal_cli_input_free(&in);
      return CLI_BAD_INPUT;
    }
    q = lv_signal_decimation_factor(in.fs, fmax);
    if (q > 1) {
      st = lv_signal_decimate(in.x, in.n, q, &xd, &n, &err);
      x = xd;
      fs = in.fs / q;
    }
  }
  double *f = NULL, *psd = NULL;
  size_t nf = 0;
  if (st == LV_OK && burg) {
    if ((size_t)order >= n) {
      st = lv_error_set(&err, LV_ERR_INPUT, "--order %ld must be below the %zu samples analysed",
                        order, n);
    } else {
      size_t grid = nfft ? (size_t)nfft : 4096;
      if (grid < (size_t)order + 1) grid = (size_t)order + 1;
      nf = grid / 2 + 1;
      double *a_ = malloc(((size_t)order + 1) * sizeof *a_), *xc = malloc(n * sizeof *xc), v;
      f = malloc(nf * sizeof *f);
      psd = malloc(nf * sizeof *psd);
      lv_signal_arpsd_plan *plan = NULL;
      if (!a_ || !xc || !f || !psd) st = lv_error_set(&err, LV_ERR_NOMEM, "out of memory");
      if (st == LV_OK) {
        memcpy(xc, x, n * sizeof *xc);
        lv_signal_detrend_apply(LV_SIGNAL_DETREND_MEAN, xc, n);
        st = lv_signal_burg(xc, n, (int)order, a_, &v, NULL, NULL, &err);
      }
      if (st == LV_OK) st = lv_signal_arpsd_plan_create(grid, (int)order, &plan, &err);
      if (st == LV_OK) st = lv_signal_arpsd_execute(plan, a_, (int)order, v, fs, nf, psd, &err);
      for (size_t j = 0; f && j < nf; j++) f[j] = (double)j * fs / (double)grid;
      lv_signal_arpsd_plan_free(plan);
      free(a_);
      free(xc);
      if (st == LV_OK)
        fprintf(info, "psd: Burg AR(%ld) of %zu samples at %g Hz (decimation %d), %zu bins of %g Hz\n",
                order, n, fs, q, nf, fs / (double)grid);
    }
  } else if (st == LV_OK) {
    lv_signal_welch_opts o;
    lv_signal_welch_opts_default(&o);
    if (segment) {
      o.segment = (size_t)segment;
    } else {
      size_t s = 2;
      while (s * 2 <= n / 4 && s * 2 <= 65536) s *= 2;
      o.segment = n / 4 >= 2 ? s : n;
    }
    o.overlap = overlap;
    o.window = win;
    o.nfft = nfft ? (size_t)nfft : 0;
    st = lv_signal_welch(x, n, fs, &o, &f, &psd, &nf, &err);
    if (st == LV_OK)
      fprintf(info,
              "psd: Welch, %zu samples at %g Hz (decimation %d), segment %zu, overlap %g, "
              "window %s, %zu bins of %g Hz\n",
              n, fs, q, o.segment, overlap, window, nf, fs / (double)(o.nfft ? o.nfft : o.segment));
  }
  if (st == LV_OK && fmax > 0.0)
    while (nf > 1 && f[nf - 1] > fmax * (1.0 + 1e-12)) nf--;
  double *db = st == LV_OK ? malloc(nf * sizeof *db) : NULL;
  if (st == LV_OK && !db) st = lv_error_set(&err, LV_ERR_NOMEM, "out of memory");
  if (st == LV_OK) {
    for (size_t j = 0; j < nf; j++) db[j] = lv_signal_db(psd[j]);
    if (csv) {
      const char *names[3] = {"f", "psd", "psd_db"};
      const double *cols[3] = {f, psd, db};
      st = lv_csv_write(csv, names, cols, 3, nf, &err);
    }
  }
  if (st == LV_OK && plot) {
    lv_figure *fig = lv_figure_create(1, 1, 0, 0, &err);
    if (!fig) {
      st = err.status;
    } else {
      char title[512], ylab[256];
      snprintf(title, sizeof title, "%s: %s (%s)", a.file, a.column, burg ? "Burg" : "Welch");
      snprintf(ylab, sizeof ylab, "PSD of %s (dB re 1 unit²/Hz)", a.column);
      lv_panel *p = lv_figure_panel(fig, 0);
      lv_panel_set_labels(p, "frequency (Hz)", ylab, title);
      lv_panel_plot(p, f, db, nf, NULL);
      st = lv_figure_save_png(fig, plot, &err);
      lv_figure_free(fig);
    }
  }
  if (st == LV_OK)
    rc = CLI_OK;
  else if (st == LV_ERR_INPUT)
    rc = (cli_report(CMD, st, &err), CLI_BAD_INPUT);
  else
    rc = (cli_report(CMD, st, &err), CLI_FAIL);
  free(f);
  free(psd);
  free(db);
  free(xd);
  signal_cli_input_free(&in);
  return rc;
}
