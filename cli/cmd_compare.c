/* liftvib compare MEASURED.csv SIMULATED.csv --column NAME: a measured and a simulated signal
 * high-pass filtered alike, aligned at the start of motion, overlaid in time and as PSDs with
 * spectrograms side by side (thesis Figs 6.13-6.14), with band RMS ratios and matched spectral
 * peaks. Method: docs/measurements.md. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "liftvib/limits.h"
#include "liftvib/csv.h"
#include "liftvib/json.h"
#include "liftvib/plot.h"
#include "liftvib/plots.h"
#include "liftvib/recording.h"
#include "liftvib/signal.h"
#include "cli.h"
#include "signal_cli.h"

static const char *CMD = "compare";

static void usage(FILE *out) {
  fprintf(out,
          "usage: liftvib compare MEASURED.csv SIMULATED.csv --column NAME [--sim-column NAME]\n"
          "                       [--time-column NAME] [--highpass HZ] [--align motion|none|S]\n"
          "                       [--motion-column NAME] [--fmax HZ] [--bands F0,F1,...]\n"
          "                       [--json] [--plot FIG]\n\n"
          "Both signals are high-pass filtered (zero-phase 4-pole Butterworth, default 1 Hz as\n"
          "the thesis), aligned in time by the start of motion, and compared:\n"
          "  --column NAME        measured column (and simulated, unless --sim-column)\n"
          "  --time-column NAME   time column of both files, s (default t)\n"
          "  --time-unit U        its unit: s, ms, us, min (default: from the files, else s)\n"
          "  --highpass HZ        cut-off (default 1; 0 = none)\n"
          "  --align motion       (default) start of motion: first sample where the motion\n"
          "                       column (--motion-column, default v_car, else omega_m, when both\n"
          "                       files have it) exceeds 2 %% of its maximum; otherwise where the\n"
          "                       5 Hz low-passed signal departs from its initial value by 10 %%\n"
          "                       of its largest departure\n"
          "  --align none | S     no shift, or the measured time shifted by S seconds\n"
          "  --fmax HZ           upper frequency of PSDs, spectrograms and peaks (default:\n"
          "                       128 Hz or the lower Nyquist frequency)\n"
          "  --bands F0,F1,...    band edges in Hz for the RMS table (default 1,5,10,20,50,100,\n"
          "                       up to fmax)\n"
          "  --json               band RMS ratios and matched peaks as JSON on stdout\n"
          "  --plot FIG           time overlay, PSDs, Burg spectrograms side by side\n\n"
          "FIG: a figure file, .png, .svg or .pdf (the format by its extension).\n"
          "Exit codes: 0 success, 1 numerical or output failure, 2 bad input.\n");
}

typedef struct {
  const char *file;
  lv_table *tab;
  const double *t, *x;
  size_t n;
  double fs;
} sig;

static lv_status load(sig *s, const char *file, const char *col, const char *tcol,
                      double time_scale, lv_error *err) {
  s->file = file;
  lv_status st = signal_cli_read_recording(CMD, file, tcol, time_scale, &s->tab, err);
  if (st == LV_OK) st = lv_table_require(s->tab, col, file, &s->x, err);
  if (st == LV_OK) st = lv_table_require(s->tab, tcol, file, &s->t, err);
  if (st != LV_OK) return st == LV_ERR_IO ? LV_ERR_INPUT : st;
  s->n = s->tab->n_rows;
  st = lv_signal_time_check(s->t, s->n, 2, 0.0, lv_csv_display_name(file), tcol, err);
  if (st != LV_OK) return st;
  if (s->n < 64)
    return lv_error_set(err, LV_ERR_INPUT, "%s: column '%s': %zu rows (too few samples); a "
                        "comparison needs at least 64", file, col, s->n);
  double dt = (s->t[s->n - 1] - s->t[0]) / (double)(s->n - 1);
  for (size_t i = 1; i < s->n; i++)
    if (fabs(s->t[i] - s->t[i - 1] - dt) > 0.01 * dt)
      return lv_error_set(err, LV_ERR_INPUT, "%s: time column not uniformly sampled at row %zu",
                          file, i + 1);
  s->fs = 1.0 / dt;
  return LV_OK;
}

int cmd_compare(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    usage(stdout);
    return CLI_OK;
  }
  const char *col = NULL, *scol = NULL, *tcol = "t", *align = "motion", *mcol = NULL;
  const char *plot = NULL, *bands_arg = NULL;
  double hp = 1.0, fhi = 0.0, time_scale = 0.0;
  int json = 0;
  static const struct option lo[] = {{"column", required_argument, 0, 'c'},
                                     {"sim-column", required_argument, 0, 's'},
                                     {"time-column", required_argument, 0, 't'},
                                     {"time-unit", required_argument, 0, 'T'},
                                     {"highpass", required_argument, 0, 'h'},
                                     {"align", required_argument, 0, 'a'},
                                     {"motion-column", required_argument, 0, 'm'},
                                     {"fmax", required_argument, 0, 'f'},
                                     {"bands", required_argument, 0, 'b'},
                                     {"json", no_argument, 0, 'j'},
                                     {"plot", required_argument, 0, 'P'},
                                     {0, 0, 0, 0}};
  opterr = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", lo, NULL)) != -1) {
    bool ok = true;
    switch (c) {
    case 'c': col = optarg; break;
    case 's': scol = optarg; break;
    case 't': tcol = optarg; break;
    case 'T': {
      lv_error terr;
      ok = lv_recording_time_unit(optarg, &time_scale, &terr) == LV_OK;
      if (!ok) cli_error(CMD, "--time-unit: %s", terr.message);
      break;
    }
    case 'h': ok = cli_parse_double(CMD, "--highpass", optarg, 0.0, 1e9, &hp); break;
    case 'a': align = optarg; break;
    case 'm': mcol = optarg; break;
    case 'f': ok = cli_parse_double(CMD, "--fmax", optarg, 1e-6, 1e9, &fhi); break;
    case 'b': bands_arg = optarg; break;
    case 'j': json = 1; break;
    case 'P': plot = optarg; if (!cli_check_plot("compare", "--plot", optarg)) return CLI_BAD_INPUT; break;
    default:
      cli_error(CMD, "unknown or incomplete option '%s' (liftvib compare --help)", argv[optind - 1]);
      return CLI_BAD_INPUT;
    }
    if (!ok) return CLI_BAD_INPUT;
  }
  if (argc - optind != 2) {
    cli_error(CMD, "expected MEASURED.csv SIMULATED.csv");
    return CLI_BAD_INPUT;
  }
  if (!col) {
    cli_error(CMD, "--column NAME is required");
    return CLI_BAD_INPUT;
  }
  if (!scol) scol = col;
  double shift = 0.0;
  int by_motion = strcmp(align, "motion") == 0;
  if (!by_motion && strcmp(align, "none") != 0 &&
      !cli_parse_double(CMD, "--align", align, -1e9, 1e9, &shift))
    return CLI_BAD_INPUT;
  double edges[64] = {1, 5, 10, 20, 50, 100};
  size_t ne = 6;
  if (bands_arg) {
    ne = 0;
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", bands_arg);
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
      if (ne >= 64 || !cli_parse_double(CMD, "--bands", tok, 0.0, 1e9, &edges[ne])) return CLI_BAD_INPUT;
      if (ne > 0 && edges[ne] <= edges[ne - 1]) {
        cli_error(CMD, "--bands: edges must increase (%g after %g)", edges[ne], edges[ne - 1]);
        return CLI_BAD_INPUT;
      }
      ne++;
    }
    if (ne < 2) {
      cli_error(CMD, "--bands: need at least two edges");
      return CLI_BAD_INPUT;
    }
  }
  lv_error err;
  lv_error_clear(&err);
  sig m, s;
  memset(&m, 0, sizeof m);
  memset(&s, 0, sizeof s);
  lv_status st = load(&m, argv[optind], col, tcol, time_scale, &err);
  if (st == LV_OK) st = load(&s, argv[optind + 1], scol, tcol, time_scale, &err);
  /* the motion column: given, else v_car or omega_m when both files have it */
  const char *mc = mcol;
  if (!mc) mc = lv_table_column(m.tab, "v_car") && lv_table_column(s.tab, "v_car") ? "v_car"
                : lv_table_column(m.tab, "omega_m") && lv_table_column(s.tab, "omega_m")
                    ? "omega_m" : NULL;
  sig *both[2] = {&m, &s};
  lv_identify_compare_signal cs[2];
  for (int k = 0; k < 2 && st == LV_OK; k++) {
    cs[k] = (lv_identify_compare_signal){both[k]->file, both[k]->t, both[k]->x, both[k]->n,
                                         both[k]->fs, NULL};
    if (by_motion && mc) cs[k].motion = lv_table_column(both[k]->tab, mc);
    if (by_motion && mcol && !cs[k].motion)
      st = lv_error_set(&err, LV_ERR_INPUT, "%s: no motion column '%s'", both[k]->file, mcol);
  }
  lv_identify_compare_opts co;
  lv_identify_compare_opts_default(&co);
  co.highpass = hp;
  co.align = by_motion ? LV_IDENTIFY_ALIGN_MOTION : LV_IDENTIFY_ALIGN_SHIFT;
  co.shift = shift;
  co.fmax = fhi;
  co.edges = edges;
  co.n_edges = ne;
  lv_identify_compare_result r;
  memset(&r, 0, sizeof r);
  if (st == LV_OK) {
    st = lv_identify_compare(&cs[0], &cs[1], &co, &r, &err);
    /* name the options the library's checks concern */
    if (st == LV_ERR_INPUT &&
        (strncmp(err.message, "fmax", 4) == 0 || strncmp(err.message, "highpass", 8) == 0)) {
      char msg[LV_ERROR_MSG_MAX];
      snprintf(msg, sizeof msg, "%.1000s", err.message);
      lv_error_set(&err, st, "--%s", msg);
    }
  }
  /* values near 1e308 overflow in the filter or the PSD: a numerical failure, before any
   * output */
  for (int k = 0; k < 2 && st == LV_OK; k++) {
    st = lv_check_finite(r.y[k], both[k]->n, both[k]->file,
                         hp > 0.0 ? "the high-passed signal" : "the signal", &err);
    if (st == LV_OK) st = lv_check_finite(r.psd[k], r.nf[k], both[k]->file, "the PSD", &err);
  }
  fhi = r.fmax;
  if (st == LV_OK && plot) {
    lv_figure *fig = lv_figure_create(2, 2, 1600, 1000, &err);
    if (!fig) {
      st = err.status;
    } else {
      char title[1200];
      snprintf(title, sizeof title, "%s (red, measured) vs %s (black, simulated), %g Hz high-pass",
               m.file, s.file, hp);
      lv_figure_set_title(fig, title);
      lv_panel *p0 = lv_figure_panel(fig, 0), *p1 = lv_figure_panel(fig, 1);
      double *tt = malloc(fmax((double)m.n, (double)s.n) * sizeof *tt);
      if (tt) {
        lv_panel_set_labels(p0, "time from start of motion (s)", col, "time");
        for (size_t i = 0; i < m.n; i++) tt[i] = m.t[i] - r.start[0];
        lv_line_style rs = {.color = LV_COLOR_RED, .width = 1.0, .label = "measured"};
        lv_panel_line(p0, tt, r.y[0], m.n, &rs);
        for (size_t i = 0; i < s.n; i++) tt[i] = s.t[i] - r.start[1];
        lv_line_style bs = {.color = LV_COLOR_BLACK, .width = 1.0, .label = "simulated"};
        lv_panel_line(p0, tt, r.y[1], s.n, &bs);
        free(tt);
      }
      char db[64], ylab[80];
      lv_plot_psd_db_label(col, db, sizeof db);
      snprintf(ylab, sizeof ylab, "PSD (%s)", db);
      lv_panel_set_labels(p1, "frequency (Hz)", ylab, "PSD, common time span");
      for (int k = 0; k < 2; k++) {
        size_t nk = 0;
        while (nk < r.nf[k] && r.f[k][nk] <= fhi) nk++;
        double *d = malloc((r.nf[k] ? r.nf[k] : 1) * sizeof *d);
        for (size_t j = 0; d && j < r.nf[k]; j++) d[j] = lv_signal_db(r.psd[k][j]);
        lv_line_style ls = {.color = k ? LV_COLOR_BLACK : LV_COLOR_RED,
                            .label = k ? "simulated" : "measured"};
        if (d) lv_panel_line(p1, r.f[k], d, nk, &ls);
        free(d);
      }
      /* one colour scale for both: 80 dB below the larger maximum */
      lv_signal_spectrogram sp[2];
      memset(sp, 0, sizeof sp);
      double zmax = -INFINITY;
      for (int k = 0; k < 2 && st == LV_OK; k++)
        st = lv_identify_compare_spectrogram(r.y[k], both[k]->n, both[k]->fs, both[k]->t[0],
                                             r.start[k], fhi, &sp[k], &zmax, &err);
      for (int k = 0; k < 2 && st == LV_OK; k++) {
        lv_panel *p = lv_figure_panel(fig, 2 + k);
        lv_panel_set_labels(p, "time from start of motion (s)", "frequency (Hz)",
                            k ? "simulated (Burg)" : "measured (Burg)");
        if (sp[k].nt >= 2 && sp[k].nf >= 2)
          lv_panel_heatmap(p, sp[k].t, sp[k].nt, sp[k].f, sp[k].nf, sp[k].psd, zmax - 80.0, zmax,
                           db);
      }
      lv_signal_spectrogram_free(&sp[0]);
      lv_signal_spectrogram_free(&sp[1]);
      if (st == LV_OK) st = lv_figure_save_png(fig, plot, &err);
      lv_figure_free(fig);
    }
  }
  if (st == LV_OK) {
    lv_json j;
    FILE *o = stdout;
    if (json) {
      lv_json_init(&j, o, 2);
      lv_json_begin_object(&j);
      lv_json_kv_string(&j, "measured", m.file);
      lv_json_kv_string(&j, "simulated", s.file);
      lv_json_kv_number(&j, "highpass_hz", hp);
      lv_json_kv_number(&j, "measured_start", r.start[0]);
      lv_json_kv_number(&j, "simulated_start", r.start[1]);
      lv_json_kv_number(&j, "from", r.from);
      lv_json_kv_number(&j, "to", r.to);
      lv_json_key(&j, "bands");
      lv_json_begin_array(&j);
    } else {
      fprintf(o, "aligned: measured start of motion %.4g s, simulated %.4g s; common span %.4g .. %.4g s\n",
              r.start[0], r.start[1], r.from, r.to);
      fprintf(o, "%10s %10s %14s %14s %10s\n", "band lo Hz", "hi Hz", "rms measured", "rms simulated", "ratio");
    }
    for (size_t k = 0; k < r.n_bands; k++) {
      const lv_identify_band_rms *b = &r.bands[k];
      if (json) {
        lv_json_begin_object(&j);
        lv_json_kv_number(&j, "low_hz", b->low_hz);
        lv_json_kv_number(&j, "high_hz", b->high_hz);
        lv_json_kv_number(&j, "rms_measured", b->rms_measured);
        lv_json_kv_number(&j, "rms_simulated", b->rms_simulated);
        lv_json_key(&j, "ratio");
        lv_json_number_or_null(&j, b->ratio);
        lv_json_end_object(&j);
      } else {
        if (isfinite(b->ratio)) /* as the JSON's null: no ratio when the measured band is empty */
          fprintf(o, "%10g %10g %14.4g %14.4g %10.3g\n", b->low_hz, b->high_hz, b->rms_measured,
                  b->rms_simulated, b->ratio);
        else
          fprintf(o, "%10g %10g %14.4g %14.4g %10s\n", b->low_hz, b->high_hz, b->rms_measured,
                  b->rms_simulated, "-");
      }
    }
    if (json) {
      lv_json_end_array(&j);
      lv_json_key(&j, "peaks");
      lv_json_begin_array(&j);
    } else {
      fprintf(o, "%14s %14s %12s %12s\n", "peak meas Hz", "peak sim Hz", "meas dB", "sim dB");
    }
    for (size_t a = 0; a < r.n_peaks; a++) {
      const lv_identify_peak_pair *pk = &r.peaks[a];
      int matched = isfinite(pk->frequency_simulated_hz);
      if (json) {
        lv_json_begin_object(&j);
        lv_json_kv_number(&j, "frequency_measured_hz", pk->frequency_measured_hz);
        lv_json_kv_number(&j, "level_measured_db", pk->level_measured_db);
        lv_json_key(&j, "frequency_simulated_hz");
        lv_json_number_or_null(&j, pk->frequency_simulated_hz);
        lv_json_key(&j, "level_simulated_db");
        lv_json_number_or_null(&j, pk->level_simulated_db);
        lv_json_end_object(&j);
      } else if (matched) {
        fprintf(o, "%14.4g %14.4g %12.1f %12.1f\n", pk->frequency_measured_hz,
                pk->frequency_simulated_hz, pk->level_measured_db, pk->level_simulated_db);
      } else {
        fprintf(o, "%14.4g %14s %12.1f %12s\n", pk->frequency_measured_hz, "-",
                pk->level_measured_db, "-");
      }
    }
    if (json) {
      lv_json_end_array(&j);
      lv_json_end_object(&j);
      st = lv_json_finish(&j, &err);
    }
  }
  lv_identify_compare_result_free(&r);
  for (int k = 0; k < 2; k++) lv_table_free(both[k]->tab);
  if (st == LV_OK) return CLI_OK;
  cli_report(CMD, st, &err);
  return st == LV_ERR_INPUT ? CLI_BAD_INPUT : CLI_FAIL;
}
