/* liftvib psd FILE.csv [FILE2.csv ...] --column NAME[,NAME2...] [--method welch|burg]
 * [--order P] [--segment N] [--overlap F] [--window W] [--nfft N] [--fmax HZ]
 * [--csv OUT] [--plot FIG]: one-sided power spectral density of one or
 * several series (every column of every file), by Welch or by Burg's AR
 * method, on one common frequency grid and overlaid in one plot.
 * CSV columns: one series f, psd, psd_db; several f, psd_<label>, psd_db_<label>. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "exchange_cli.h"
#include "liftvib/columns.h"
#include "liftvib/csv.h"
#include "liftvib/plot.h"
#include "liftvib/plots.h"
#include "liftvib/signal.h"
#include "liftvib/uff.h"
#include "liftvib/limits.h"
#include "signal_cli.h"

static const char *CMD = "psd";

static void usage(FILE *out) {
  fprintf(out,
          "usage: liftvib psd FILE.csv [FILE2.csv ...] --column NAME[,NAME2,...]\n"
          "                   [--method welch|burg] [--order P] [--segment N] [--overlap F]\n"
          "                   [--window W] [--nfft N] [--fmax HZ] [--csv OUT] [--plot FIG]\n\n"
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
          "                       --plot is given); with several series f, then\n"
          "                       psd_<label>, psd_db_<label> for each\n"
          "  --plot FIG           PSD in dB re 1 (unit)^2/Hz against frequency, all series\n");
  cli_exchange_usage(out);
  fprintf(out, "\n"
          "Several series: every --column (comma-separated) of every FILE. They must share\n"
          "the sampling rate; Welch's default segment follows the shortest. Labels are the\n"
          "column names, prefixed by the file name when several files are given.\n\n"
          "FIG: a figure file, .png, .svg or .pdf (the format by its extension).\n"
          "Both methods remove the mean (Welch per segment). Exit codes: 0 success,\n"
          "1 numerical or output failure, 2 bad input.\n");
}

typedef struct {
  int burg;
  long order, segment, nfft;
  double overlap, fmax;
  lv_signal_window win;
  const char *window;
} psd_settings;

#define PSD_MAX_SERIES 32

typedef struct {
  signal_cli_input in;
  char label[192];
  lv_signal_psd p;
} psd_series;

/* Splits --column into names (modifies the copy in buf). */
static size_t split_columns(char *buf, const char **names, size_t max) {
  size_t n = 0;
  for (char *tok = strtok(buf, ","); tok && n < max; tok = strtok(NULL, ",")) names[n++] = tok;
  return n;
}

/* The output columns: one series f, psd, psd_db; several f, psd_<label>, psd_db_<label>. */
typedef struct {
  const char *names[1 + 2 * PSD_MAX_SERIES];
  const double *cols[1 + 2 * PSD_MAX_SERIES];
  const char *units[1 + 2 * PSD_MAX_SERIES];
  char buf[2 * PSD_MAX_SERIES][224];
  char ubuf[PSD_MAX_SERIES][64];
  size_t n;
} psd_columns;

static void series_columns(psd_series *sr, size_t ns, psd_columns *pc) {
  pc->names[0] = "f";
  pc->cols[0] = sr[0].p.f;
  pc->units[0] = "Hz";
  for (size_t i = 0; i < ns; i++) {
    if (ns == 1) {
      snprintf(pc->buf[0], sizeof pc->buf[0], "psd");
      snprintf(pc->buf[1], sizeof pc->buf[1], "psd_db");
    } else {
      snprintf(pc->buf[2 * i], sizeof pc->buf[0], "psd_%s", sr[i].label);
      snprintf(pc->buf[2 * i + 1], sizeof pc->buf[0], "psd_db_%s", sr[i].label);
    }
    const char *col = strrchr(sr[i].label, ':');
    lv_io_psd_unit(lv_io_column_unit(col ? col + 1 : sr[i].label), pc->ubuf[i], sizeof pc->ubuf[i]);
    pc->names[1 + 2 * i] = pc->buf[2 * i];
    pc->names[2 + 2 * i] = pc->buf[2 * i + 1];
    pc->cols[1 + 2 * i] = sr[i].p.psd;
    pc->cols[2 + 2 * i] = sr[i].p.db;
    pc->units[1 + 2 * i] = pc->ubuf[i];
    pc->units[2 + 2 * i] = "dB";
  }
  pc->n = 1 + 2 * ns;
}

static lv_status plot_series(const char *path, psd_series *sr, size_t ns, const char *method,
                             lv_error *err) {
  lv_figure *fig = lv_figure_create(1, 1, 0, 0, err);
  if (!fig) return err->status;
  char title[512], ylab[320], db[64];
  /* one unit on the axis: that of the first series when all share it */
  const char *u0 = lv_plot_column_unit(sr[0].label);
  int same = u0 != NULL;
  for (size_t i = 1; i < ns && same; i++) {
    const char *u = lv_plot_column_unit(sr[i].label);
    same = u && strcmp(u, u0) == 0;
  }
  lv_plot_psd_db_label(same ? sr[0].label : NULL, db, sizeof db);
  if (ns == 1) {
    snprintf(title, sizeof title, "%s (%s)", sr[0].label, method);
    snprintf(ylab, sizeof ylab, "PSD of %s (%s)", sr[0].label, db);
  } else {
    snprintf(title, sizeof title, "Power spectral densities (%s)", method);
    snprintf(ylab, sizeof ylab, "PSD (%s)", db);
  }
  lv_panel *p = lv_figure_panel(fig, 0);
  lv_panel_set_labels(p, "frequency (Hz)", ylab, title);
  for (size_t i = 0; i < ns; i++)
    lv_panel_plot(p, sr[i].p.f, sr[i].p.db, sr[i].p.nf, ns > 1 ? sr[i].label : NULL);
  lv_status st = lv_figure_save_png(fig, path, err);
  lv_figure_free(fig);
  return st;
}

int cmd_psd(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    usage(stdout);
    return CLI_OK;
  }
  signal_cli_args a;
  signal_cli_args_init(&a);
  const char *csv = NULL, *plot = NULL, *method = "welch";
  psd_settings ps = {0, 150, 0, 0, 0.5, 0.0, LV_SIGNAL_WINDOW_HANN, "hann"};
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
    case 'p': ok = cli_parse_int(CMD, "--order", optarg, 1, 100000, &ps.order); break;
    case 's': ok = cli_parse_int(CMD, "--segment", optarg, 2, 1L << 30, &ps.segment); break;
    case 'v': ok = cli_parse_double(CMD, "--overlap", optarg, 0.0, 0.95, &ps.overlap); break;
    case 'w': ps.window = optarg; break;
    case 'N': ok = cli_parse_int(CMD, "--nfft", optarg, 2, 1L << 30, &ps.nfft); break;
    case 'f': ok = cli_parse_double(CMD, "--fmax", optarg, 1e-12, 1e12, &ps.fmax); break;
    case 'o': csv = optarg; break;
    case 'P': plot = optarg; if (!cli_check_plot("psd", "--plot", optarg)) return CLI_BAD_INPUT; break;
    case '?':
      cli_error(CMD, "unknown or incomplete option '%s' (liftvib psd --help)", argv[optind - 1]);
      return CLI_BAD_INPUT;
    default: ok = cli_exchange_option(&xch, c, optarg) || signal_cli_option(CMD, c, optarg, &a);
    }
    if (!ok) return CLI_BAD_INPUT;
  }
  ps.burg = strcmp(method, "burg") == 0;
  if (!ps.burg && strcmp(method, "welch") != 0) {
    cli_error(CMD, "--method: expected welch or burg, got '%s'", method);
    return CLI_BAD_INPUT;
  }
  lv_error err;
  lv_error_clear(&err);
  if (lv_signal_window_parse(ps.window, &ps.win, &err) != LV_OK) {
    cli_error(CMD, "--window: %s", err.message);
    return CLI_BAD_INPUT;
  }
  if (optind >= argc) {
    cli_error(CMD, "no input FILE.csv given (liftvib %s --help)", CMD);
    return CLI_BAD_INPUT;
  }
  if (!a.column) {
    cli_error(CMD, "--column NAME is required: the column(s) of %s to analyse", argv[optind]);
    return CLI_BAD_INPUT;
  }
  char colbuf[1024];
  snprintf(colbuf, sizeof colbuf, "%s", a.column);
  const char *columns[PSD_MAX_SERIES];
  size_t ncol = split_columns(colbuf, columns, PSD_MAX_SERIES);
  size_t nfiles = (size_t)(argc - optind);
  if (ncol == 0 || ncol * nfiles > PSD_MAX_SERIES) {
    cli_error(CMD, "--column: between 1 and %d series in all (got %zu columns x %zu files)",
              PSD_MAX_SERIES, ncol, nfiles);
    return CLI_BAD_INPUT;
  }
  size_t ns = ncol * nfiles;
  psd_series *sr = calloc(ns, sizeof *sr);
  if (!sr) {
    cli_error(CMD, "out of memory");
    return CLI_FAIL;
  }
  int rc = CLI_OK;
  size_t loaded = 0;
  for (size_t fi = 0; rc == CLI_OK && fi < nfiles; fi++)
    for (size_t ci = 0; rc == CLI_OK && ci < ncol; ci++, loaded++) {
      signal_cli_args one = a;
      one.file = argv[optind + (int)fi];
      one.column = columns[ci];
      rc = signal_cli_load(CMD, &one, &sr[loaded].in);
      const char *base = strrchr(one.file, '/');
      base = base ? base + 1 : one.file;
      if (nfiles > 1) snprintf(sr[loaded].label, sizeof sr[loaded].label, "%s:%s", base, columns[ci]);
      else snprintf(sr[loaded].label, sizeof sr[loaded].label, "%s", columns[ci]);
      if (rc == CLI_OK && loaded > 0 && fabs(sr[loaded].in.fs - sr[0].in.fs) > 1e-9 * sr[0].in.fs) {
        cli_error(CMD, "%s has %g Hz but %s has %g Hz: series on one grid need one sampling rate "
                       "(resample with liftvib filter, or analyse them separately)",
                  sr[loaded].label, sr[loaded].in.fs, sr[0].label, sr[0].in.fs);
        rc = CLI_BAD_INPUT;
      }
    }
  if (rc == CLI_OK && ps.fmax > 0.5 * sr[0].in.fs) {
    cli_error(CMD, "--fmax: %g Hz is above fs/2 = %g Hz", ps.fmax, 0.5 * sr[0].in.fs);
    rc = CLI_BAD_INPUT;
  }
  if (!csv && !plot && !cli_exchange_wanted(&xch)) csv = "-";
  FILE *info = csv && strcmp(csv, "-") == 0 ? stderr : stdout;
  lv_status st = LV_OK;
  if (rc == CLI_OK) {
    /* One Welch segment for all series (from the shortest, after decimation),
     * so that they share the frequency grid. */
    size_t nmin = (size_t)-1, imin = 0;
    for (size_t i = 0; i < ns; i++)
      if (sr[i].in.n < nmin) {
        nmin = sr[i].in.n;
        imin = i;
      }
    size_t segment = (size_t)ps.segment;
    if (!segment) st = lv_signal_psd_segment(nmin, sr[0].in.fs, ps.fmax, &segment, &err);
    if (st != LV_OK) signal_cli_locate(&err, argv[optind + (int)(imin / ncol)], columns[imin % ncol]);
    lv_signal_psd_opts po;
    lv_signal_psd_opts_default(&po);
    po.burg = ps.burg;
    po.order = (int)ps.order;
    po.overlap = ps.overlap;
    po.window = ps.win;
    po.nfft = (size_t)ps.nfft;
    po.fmax = ps.fmax;
    po.max_bytes = cli_max_memory;
    for (size_t i = 0; st == LV_OK && i < ns; i++) {
      const lv_signal_psd *p = &sr[i].p;
      st = lv_signal_psd_compute(sr[i].in.x, sr[i].in.n, sr[i].in.fs, &po, segment, sr[i].label,
                                 &sr[i].p, &err);
      if (st != LV_OK) signal_cli_locate(&err, argv[optind + (int)(i / ncol)], columns[i % ncol]);
      if (st == LV_OK && ps.burg)
        fprintf(info, "psd %s: Burg AR(%ld) of %zu samples at %g Hz (decimation %d), %zu bins of %g Hz\n",
                sr[i].label, ps.order, p->n, p->fs, p->decimation, p->bins, p->resolution);
      else if (st == LV_OK)
        fprintf(info,
                "psd %s: Welch, %zu samples at %g Hz (decimation %d), segment %zu, overlap %g, "
                "window %s, %zu bins of %g Hz\n",
                sr[i].label, p->n, p->fs, p->decimation, p->segment, ps.overlap, ps.window, p->bins,
                p->resolution);
      if (st == LV_OK && p->nf != sr[0].p.nf)
        st = lv_error_set(&err, LV_ERR_INPUT, "%s: %zu frequency bins, %s has %zu", sr[i].label,
                          p->nf, sr[0].label, sr[0].p.nf);
    }
    psd_columns pc;
    if (st == LV_OK) series_columns(sr, ns, &pc);
    if (st == LV_OK && csv) st = lv_csv_write(csv, pc.names, pc.cols, pc.n, sr[0].p.nf, &err);
    if (st == LV_OK && cli_exchange_wanted(&xch))
      rc = cli_exchange_write(CMD, &xch, pc.names, pc.cols, pc.units, pc.n, sr[0].p.nf, LV_UFF_PSD,
                              NULL);
    if (st == LV_OK && plot) st = plot_series(plot, sr, ns, ps.burg ? "Burg" : "Welch", &err);
    if (st == LV_ERR_INPUT) rc = (cli_report(CMD, st, &err), CLI_BAD_INPUT);
    else if (st != LV_OK) rc = (cli_report(CMD, st, &err), CLI_FAIL);
  }
  for (size_t i = 0; i < ns; i++) {
    lv_signal_psd_free(&sr[i].p);
    signal_cli_input_free(&sr[i].in);
  }
  free(sr);
  return rc;
}
