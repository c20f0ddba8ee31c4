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
#include "liftvib/signal.h"
#include "cli.h"

static const char *CMD = "compare";

static void usage(FILE *out) {
  fprintf(out,
          "usage: liftvib compare MEASURED.csv SIMULATED.csv --column NAME [--sim-column NAME]\n"
          "                       [--time-column NAME] [--highpass HZ] [--align motion|none|S]\n"
          "                       [--motion-column NAME] [--fmax HZ] [--bands F0,F1,...]\n"
          "                       [--json] [--plot OUT.png]\n\n"
          "Both signals are high-pass filtered (zero-phase 4-pole Butterworth, default 1 Hz as\n"
          "the thesis), aligned in time by the start of motion, and compared:\n"
          "  --column NAME        measured column (and simulated, unless --sim-column)\n"
          "  --time-column NAME   time column of both files, s (default t)\n"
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
          "  --plot OUT.png       time overlay, PSDs, Burg spectrograms side by side\n\n"
          "Exit codes: 0 success, 1 numerical or output failure, 2 bad input.\n");
}

typedef struct {
  const char *file;
  lv_table *tab;
  const double *t, *x;
  size_t n;
  double fs, start;
  double *y; /* filtered */
  double *f, *psd;
  size_t nf;
} sig;

static lv_status load(sig *s, const char *file, const char *col, const char *tcol, lv_error *err) {
  s->file = file;
  lv_status st = lv_csv_read(file, NULL, &s->tab, err);
  if (st == LV_OK) st = lv_table_require(s->tab, col, file, &s->x, err);
  if (st == LV_OK) st = lv_table_require(s->tab, tcol, file, &s->t, err);
  if (st != LV_OK) return st == LV_ERR_IO ? LV_ERR_INPUT : st;
  s->n = s->tab->n_rows;
  if (s->n < 64) return lv_error_set(err, LV_ERR_INPUT, "%s: %zu rows; need at least 64", file, s->n);
  double dt = (s->t[s->n - 1] - s->t[0]) / (double)(s->n - 1);
  if (!(dt > 0.0)) return lv_error_set(err, LV_ERR_INPUT, "%s: time column does not increase", file);
  for (size_t i = 1; i < s->n; i++)
    if (fabs(s->t[i] - s->t[i - 1] - dt) > 0.01 * dt)
      return lv_error_set(err, LV_ERR_INPUT, "%s: time column not uniformly sampled at row %zu",
                          file, i + 1);
  s->fs = 1.0 / dt;
  s->y = malloc(s->n * sizeof *s->y);
  return s->y ? LV_OK : lv_error_set(err, LV_ERR_NOMEM, "out of memory");
}

static lv_status motion_start(sig *s, const char *mcol, lv_error *err) {
  const double *m = mcol ? lv_table_column(s->tab, mcol) : NULL;
  if (m) {
    double mx = 0.0;
    for (size_t i = 0; i < s->n; i++) mx = fmax(mx, fabs(m[i]));
    size_t i = 0;
    while (i < s->n && !(fabs(m[i]) > 0.02 * mx)) i++;
    s->start = s->t[i < s->n ? i : 0];
    return LV_OK;
  }
  double *lp = malloc(s->n * sizeof *lp);
  if (!lp) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  lv_signal_sos sos = {0};
  lv_status st = LV_OK;
  if (5.0 < 0.45 * s->fs) {
    st = lv_signal_butter(2, LV_SIGNAL_LOWPASS, 5.0, 0.0, s->fs, &sos, err);
    if (st == LV_OK) st = lv_signal_filtfilt(&sos, s->x, s->n, lp, err);
    lv_signal_sos_free(&sos);
  } else {
    memcpy(lp, s->x, s->n * sizeof *lp);
  }
  double mx = 0.0;
  for (size_t i = 0; st == LV_OK && i < s->n; i++) mx = fmax(mx, fabs(lp[i] - lp[0]));
  size_t i = 0;
  while (st == LV_OK && i < s->n && !(fabs(lp[i] - lp[0]) > 0.1 * mx)) i++;
  s->start = s->t[i < s->n ? i : 0];
  free(lp);
  return st;
}

/* Welch PSD of y over [t0, t1] (aligned time), segments of about 4 s (resolution 0.25 Hz). */
static lv_status psd_of(sig *s, double t0, double t1, lv_error *err) {
  size_t i0 = (size_t)fmax(0.0, ceil((t0 + s->start - s->t[0]) * s->fs));
  size_t i1 = (size_t)fmin((double)s->n, floor((t1 + s->start - s->t[0]) * s->fs) + 1);
  if (i1 < i0 + 64)
    return lv_error_set(err, LV_ERR_INPUT, "%s: fewer than 64 samples in the common time span",
                        s->file);
  lv_signal_welch_opts o;
  lv_signal_welch_opts_default(&o);
  size_t seg = 64;
  while (seg * 2 <= (size_t)(4.0 * s->fs) && seg * 2 <= (i1 - i0) / 2) seg *= 2;
  o.segment = seg;
  return lv_signal_welch(s->y + i0, i1 - i0, s->fs, &o, &s->f, &s->psd, &s->nf, err);
}

static double band_rms(const sig *s, double lo, double hi) {
  double sum = 0.0, df = s->f[1] - s->f[0];
  for (size_t j = 0; j < s->nf; j++)
    if (s->f[j] >= lo && s->f[j] < hi) sum += s->psd[j] * df;
  return sqrt(sum);
}

/* Spectral peaks: local maxima over +-1 Hz, 10 dB above the median of [flo, fhi]. */
static size_t peaks(const sig *s, double flo, double fhi, double *pf, double *pdb, size_t cap) {
  double df = s->f[1] - s->f[0];
  size_t w = (size_t)fmax(2.0, ceil(1.0 / df)), m = 0, np = 0;
  double *tmp = malloc(s->nf * sizeof *tmp);
  if (!tmp) return 0;
  for (size_t j = 0; j < s->nf; j++)
    if (s->f[j] >= flo && s->f[j] <= fhi) tmp[m++] = s->psd[j];
  double med = 0.0;
  if (m) {
    for (size_t a = 1; a < m; a++) /* insertion sort is enough for a few thousand bins */
      for (size_t b = a; b > 0 && tmp[b - 1] > tmp[b]; b--) {
        double q = tmp[b];
        tmp[b] = tmp[b - 1];
        tmp[b - 1] = q;
      }
    med = tmp[m / 2];
  }
  free(tmp);
  for (size_t j = 1; j + 1 < s->nf; j++) {
    if (s->f[j] < flo || s->f[j] > fhi || !(s->psd[j] > 10.0 * med)) continue;
    int top = 1;
    for (size_t k = j >= w ? j - w : 0; k <= j + w && k < s->nf; k++)
      if (s->psd[k] > s->psd[j]) top = 0;
    if (!top) continue;
    if (np < cap) {
      pf[np] = s->f[j];
      pdb[np] = lv_signal_db(s->psd[j]);
      np++;
    } else { /* keep the strongest */
      size_t wk = 0;
      for (size_t k = 1; k < cap; k++)
        if (pdb[k] < pdb[wk]) wk = k;
      if (lv_signal_db(s->psd[j]) > pdb[wk]) {
        pf[wk] = s->f[j];
        pdb[wk] = lv_signal_db(s->psd[j]);
      }
    }
  }
  return np;
}

/* Burg spectrogram of the filtered signal in dB, times from the start of motion. */
static lv_status spectro(const sig *s, double fhi, lv_signal_spectrogram *sp, double *zmax,
                         lv_error *err) {
  memset(sp, 0, sizeof *sp);
  lv_signal_spec_opts o;
  lv_signal_spec_opts_default(&o);
  o.fmax = fhi;
  lv_status st = lv_signal_spectrogram_compute(s->y, s->n, s->fs, &o, sp, err);
  if (st != LV_OK) return st;
  for (size_t i = 0; i < sp->nt; i++) sp->t[i] += s->t[0] - s->start;
  lv_signal_db_array(sp->psd, sp->nt * sp->nf);
  for (size_t k = 0; k < sp->nt * sp->nf; k++)
    if (isfinite(sp->psd[k])) *zmax = fmax(*zmax, sp->psd[k]);
  return LV_OK;
}

int cmd_compare(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    usage(stdout);
    return CLI_OK;
  }
  const char *col = NULL, *scol = NULL, *tcol = "t", *align = "motion", *mcol = NULL;
  const char *plot = NULL, *bands_arg = NULL;
  double hp = 1.0, fhi = 0.0;
  int json = 0;
  static const struct option lo[] = {{"column", required_argument, 0, 'c'},
                                     {"sim-column", required_argument, 0, 's'},
                                     {"time-column", required_argument, 0, 't'},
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
    case 'h': ok = cli_parse_double(CMD, "--highpass", optarg, 0.0, 1e9, &hp); break;
    case 'a': align = optarg; break;
    case 'm': mcol = optarg; break;
    case 'f': ok = cli_parse_double(CMD, "--fmax", optarg, 1e-6, 1e9, &fhi); break;
    case 'b': bands_arg = optarg; break;
    case 'j': json = 1; break;
    case 'P': plot = optarg; break;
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
  lv_status st = load(&m, argv[optind], col, tcol, &err);
  if (st == LV_OK) st = load(&s, argv[optind + 1], scol, tcol, &err);
  double nyq = fmin(m.fs, s.fs) / 2.0;
  if (st == LV_OK && fhi <= 0.0) fhi = fmin(128.0, nyq);
  if (st == LV_OK && fhi > nyq)
    st = lv_error_set(&err, LV_ERR_INPUT, "--fmax %g Hz is above the Nyquist frequency %g Hz", fhi, nyq);
  if (st == LV_OK && hp > 0.0 && hp >= 0.45 * fmin(m.fs, s.fs))
    st = lv_error_set(&err, LV_ERR_INPUT, "--highpass %g Hz is too close to fs/2", hp);
  sig *both[2] = {&m, &s};
  for (int k = 0; k < 2 && st == LV_OK; k++) {
    sig *q = both[k];
    if (hp > 0.0) {
      lv_signal_sos sos = {0};
      st = lv_signal_butter(4, LV_SIGNAL_HIGHPASS, hp, 0.0, q->fs, &sos, &err);
      if (st == LV_OK) st = lv_signal_filtfilt(&sos, q->x, q->n, q->y, &err);
      lv_signal_sos_free(&sos);
    } else {
      memcpy(q->y, q->x, q->n * sizeof *q->y);
    }
    /* values near 1e308 overflow in the filter: a numerical failure, before any output */
    if (st == LV_OK)
      st = lv_check_finite(q->y, q->n, q->file, hp > 0.0 ? "the high-passed signal" : "the signal",
                           &err);
    if (st != LV_OK) break;
    if (by_motion) {
      const char *mc = mcol;
      if (!mc) mc = lv_table_column(m.tab, "v_car") && lv_table_column(s.tab, "v_car") ? "v_car"
                    : lv_table_column(m.tab, "omega_m") && lv_table_column(s.tab, "omega_m")
                        ? "omega_m" : NULL;
      if (mcol && !lv_table_column(q->tab, mcol))
        st = lv_error_set(&err, LV_ERR_INPUT, "%s: no motion column '%s'", q->file, mcol);
      else
        st = motion_start(q, mc, &err);
    } else {
      q->start = k == 0 ? -shift : 0.0;
    }
  }
  double t0 = 0, t1 = 0;
  if (st == LV_OK) {
    t0 = fmax(m.t[0] - m.start, s.t[0] - s.start);
    t1 = fmin(m.t[m.n - 1] - m.start, s.t[s.n - 1] - s.start);
    if (!(t1 > t0)) st = lv_error_set(&err, LV_ERR_INPUT, "the aligned records do not overlap in time");
  }
  if (st == LV_OK) st = psd_of(&m, t0, t1, &err);
  if (st == LV_OK) st = psd_of(&s, t0, t1, &err);
  if (st == LV_OK) st = lv_check_finite(m.psd, m.nf, m.file, "the PSD", &err);
  if (st == LV_OK) st = lv_check_finite(s.psd, s.nf, s.file, "the PSD", &err);
  double pfm[16], pdm[16], pfs[16], pds[16];
  size_t npm = 0, nps = 0;
  if (st == LV_OK) {
    double flo = fmax(hp, 2.0 * (m.f[1] - m.f[0]));
    npm = peaks(&m, flo, fhi, pfm, pdm, 16);
    nps = peaks(&s, flo, fhi, pfs, pds, 16);
  }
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
        for (size_t i = 0; i < m.n; i++) tt[i] = m.t[i] - m.start;
        lv_line_style rs = {.color = LV_COLOR_RED, .width = 1.0, .label = "measured"};
        lv_panel_line(p0, tt, m.y, m.n, &rs);
        for (size_t i = 0; i < s.n; i++) tt[i] = s.t[i] - s.start;
        lv_line_style bs = {.color = LV_COLOR_BLACK, .width = 1.0, .label = "simulated"};
        lv_panel_line(p0, tt, s.y, s.n, &bs);
        free(tt);
      }
      char db[64], ylab[80];
      lv_plot_psd_db_label(col, db, sizeof db);
      snprintf(ylab, sizeof ylab, "PSD (%s)", db);
      lv_panel_set_labels(p1, "frequency (Hz)", ylab, "PSD, common time span");
      size_t nm = 0, ns = 0;
      while (nm < m.nf && m.f[nm] <= fhi) nm++;
      while (ns < s.nf && s.f[ns] <= fhi) ns++;
      double *dm = malloc(m.nf * sizeof *dm), *ds = malloc(s.nf * sizeof *ds);
      if (dm && ds) {
        for (size_t j = 0; j < m.nf; j++) dm[j] = lv_signal_db(m.psd[j]);
        for (size_t j = 0; j < s.nf; j++) ds[j] = lv_signal_db(s.psd[j]);
        lv_line_style rs = {.color = LV_COLOR_RED, .label = "measured"};
        lv_line_style bs = {.color = LV_COLOR_BLACK, .label = "simulated"};
        lv_panel_line(p1, m.f, dm, nm, &rs);
        lv_panel_line(p1, s.f, ds, ns, &bs);
      }
      free(dm);
      free(ds);
      /* one colour scale for both: 80 dB below the larger maximum */
      lv_signal_spectrogram sp[2];
      memset(sp, 0, sizeof sp);
      double zmax = -INFINITY;
      st = spectro(&m, fhi, &sp[0], &zmax, &err);
      if (st == LV_OK) st = spectro(&s, fhi, &sp[1], &zmax, &err);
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
      lv_json_kv_number(&j, "measured_start", m.start);
      lv_json_kv_number(&j, "simulated_start", s.start);
      lv_json_kv_number(&j, "from", t0);
      lv_json_kv_number(&j, "to", t1);
      lv_json_key(&j, "bands");
      lv_json_begin_array(&j);
    } else {
      fprintf(o, "aligned: measured start of motion %.4g s, simulated %.4g s; common span %.4g .. %.4g s\n",
              m.start, s.start, t0, t1);
      fprintf(o, "%10s %10s %14s %14s %10s\n", "band lo Hz", "hi Hz", "rms measured", "rms simulated", "ratio");
    }
    for (size_t k = 0; k + 1 < ne; k++) {
      if (edges[k] >= fhi) break;
      double hi = fmin(edges[k + 1], fhi);
      double rm = band_rms(&m, edges[k], hi), rs = band_rms(&s, edges[k], hi);
      if (json) {
        lv_json_begin_object(&j);
        lv_json_kv_number(&j, "low_hz", edges[k]);
        lv_json_kv_number(&j, "high_hz", hi);
        lv_json_kv_number(&j, "rms_measured", rm);
        lv_json_kv_number(&j, "rms_simulated", rs);
        lv_json_key(&j, "ratio");
        lv_json_number_or_null(&j, rm > 0 ? rs / rm : (double)NAN);
        lv_json_end_object(&j);
      } else {
        if (rm > 0) /* as the JSON's null: no ratio when the measured band is empty */
          fprintf(o, "%10g %10g %14.4g %14.4g %10.3g\n", edges[k], hi, rm, rs, rs / rm);
        else
          fprintf(o, "%10g %10g %14.4g %14.4g %10s\n", edges[k], hi, rm, rs, "-");
      }
    }
    if (json) {
      lv_json_end_array(&j);
      lv_json_key(&j, "peaks");
      lv_json_begin_array(&j);
    } else {
      fprintf(o, "%14s %14s %12s %12s\n", "peak meas Hz", "peak sim Hz", "meas dB", "sim dB");
    }
    for (size_t a = 0; a < npm; a++) {
      size_t best = nps;
      double tol = fmax(3.0 * (m.f[1] - m.f[0]), 0.05 * pfm[a]);
      for (size_t b = 0; b < nps; b++)
        if (fabs(pfs[b] - pfm[a]) <= tol && (best == nps || fabs(pfs[b] - pfm[a]) < fabs(pfs[best] - pfm[a])))
          best = b;
      if (json) {
        lv_json_begin_object(&j);
        lv_json_kv_number(&j, "frequency_measured_hz", pfm[a]);
        lv_json_kv_number(&j, "level_measured_db", pdm[a]);
        lv_json_key(&j, "frequency_simulated_hz");
        lv_json_number_or_null(&j, best < nps ? pfs[best] : (double)NAN);
        lv_json_key(&j, "level_simulated_db");
        lv_json_number_or_null(&j, best < nps ? pds[best] : (double)NAN);
        lv_json_end_object(&j);
      } else if (best < nps) {
        fprintf(o, "%14.4g %14.4g %12.1f %12.1f\n", pfm[a], pfs[best], pdm[a], pds[best]);
      } else {
        fprintf(o, "%14.4g %14s %12.1f %12s\n", pfm[a], "-", pdm[a], "-");
      }
    }
    if (json) {
      lv_json_end_array(&j);
      lv_json_end_object(&j);
      st = lv_json_finish(&j, &err);
    }
  }
  for (int k = 0; k < 2; k++) {
    lv_table_free(both[k]->tab);
    free(both[k]->y);
    free(both[k]->f);
    free(both[k]->psd);
  }
  if (st == LV_OK) return CLI_OK;
  cli_report(CMD, st, &err);
  return st == LV_ERR_INPUT ? CLI_BAD_INPUT : CLI_FAIL;
}
