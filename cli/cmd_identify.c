/* liftvib identify ea|decay|friction: parameters from laboratory measurements (thesis
 * chapter 6): rope EA from suspended-mass tests, damping from a free decay, sheave friction
 * from a constant-speed run. Methods: docs/measurements.md. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "liftvib/identify.h"
#include "liftvib/json.h"
#include "liftvib/plot.h"
#include "liftvib/recording.h"
#include "signal_cli.h"

static void usage(FILE *out) {
  fprintf(out,
          "usage: liftvib identify ea TABLE.csv|.mat [--linear-density MU] [--gravity G]\n"
          "                        [--termination] [--json] [--csv OUT] [--plot FIG]\n"
          "       liftvib identify decay FILE.csv --column NAME [--from T0 --to T1] [--mass M]\n"
          "                        [--fmin HZ --fmax HZ] [--order P] [--no-bandpass]\n"
          "                        [--floor F] [--json]\n"
          "       liftvib identify friction FILE.csv [FILE2.csv ...] [INSTALLATION.yaml]\n"
          "                        [--torque-column NAME]\n"
          "                        [--speed-column NAME] [--from T0 --to T1] [--radius R]\n"
          "                        [--roping 1|2] [--guide-dampers C_CAR,C_CW]\n"
          "                        [--static-torque NM] [--tolerance F] [--json]\n\n"
          "ea: EA per row of a suspended-mass table (columns mass kg, length m, frequency Hz,\n"
          "  optional damping_ratio; or a MAT file of these vectors) from beta tan(beta) = mu l / m, EA = mu (2 pi l f / beta)^2,\n"
          "  fits of EA against the mean rope tension (m + mu l / 2) g, and with --termination\n"
          "  a termination stiffness fitted together with EA to all frequencies.\n"
          "  --linear-density MU  kg/m (default 0.095, the laboratory rope)\n"
          "  --gravity G          m/s^2 (default 9.81)\n"
          "  --csv OUT            the rows with tension and EA (and corrected EA)\n"
          "  --plot FIG           EA against the suspended mass, one series per rope length\n\n"
          "decay: frequency and damping ratio of a free decay of column NAME: Burg spectrum of\n"
          "  the window locates the mode, a zero-phase band-pass [f/1.6, 1.6 f] isolates it, the\n"
          "  logarithmic decrement over its peaks (eq 5.52, exact form) and a fit to its Hilbert\n"
          "  envelope give zeta; with --mass M the guide damper c = 2 zeta omega m (eq 5.53).\n");
  signal_cli_usage_common(out);
  fprintf(out,
          "  --from T0, --to T1   window in the file's time (default: largest excursion to end)\n"
          "  --fmin, --fmax HZ    band searched for the mode (default: around the periodogram\n"
          "                       maximum)\n"
          "  --order P            Burg AR order (default 20)\n"
          "  --no-bandpass        analyse the mean-removed signal unfiltered\n"
          "  --floor F            peaks below F x the largest end the fits (default 0.05)\n\n"
          "friction: sheave damper c_sh from a constant-speed run with balanced masses (eq 6.2\n"
          "  as a power balance): c_sh = <tau w>/(<w^2> r^2) - (c_car + c_cw)/roping^2. The\n"
          "  radius, roping and guide dampers come from INSTALLATION (default: built-in rig)\n"
          "  unless given; the constant-speed stage is detected (speed within --tolerance,\n"
          "  default 0.03, of its maximum) unless --from/--to are given.\n"
          "  With two or more runs at two or more speeds: the running resistance, Coulomb\n"
          "  friction F0 (N, the bodies together) and all viscous losses c (kg/s at the rim),\n"
          "  by least squares of each run's mean torque minus static torque against its mean\n"
          "  speed, tau - tau_s = (F0 r / roping) sgn(w) + c r^2 w. The static torque is the\n"
          "  installation's at each run's mean car_rope (when the run has that column, as\n"
          "  simulate's CSV), else --static-torque.\n\n"
          "FIG: a figure file, .png, .svg or .pdf (the format by its extension).\n"
          "Exit codes: 0 success, 1 numerical or output failure, 2 bad input.\n");
}

static bool parse_pair(const char *cmd, const char *opt, const char *arg, double *a, double *b) {
  char buf[256];
  snprintf(buf, sizeof buf, "%s", arg);
  char *comma = strchr(buf, ',');
  if (!comma) {
    cli_error(cmd, "%s: expected two numbers A,B, got '%s'", opt, arg);
    return false;
  }
  *comma = '\0';
  return cli_parse_double(cmd, opt, buf, 0.0, 1e12, a) &&
         cli_parse_double(cmd, opt, comma + 1, 0.0, 1e12, b);
}

static int finish(const char *cmd, lv_status st, const lv_error *err) {
  if (st == LV_OK) return CLI_OK;
  cli_report(cmd, st, err);
  return st == LV_ERR_INPUT ? CLI_BAD_INPUT : CLI_FAIL;
}

/* ------------------------------------------------------------------ ea */

static void json_line(lv_json *j, const char *key, const lv_identify_line *l, const char *a,
                      const char *b) {
  lv_json_key(j, key);
  lv_json_begin_object(j);
  lv_json_kv_number(j, a, l->a);
  lv_json_key(j, "intercept_se");
  lv_json_number_or_null(j, l->a_se);
  lv_json_kv_number(j, b, l->b);
  lv_json_key(j, "slope_se");
  lv_json_number_or_null(j, l->b_se);
  lv_json_kv_number(j, "rms", l->rms);
  lv_json_end_object(j);
}

static lv_status ea_plot(const char *path, const char *file, const lv_identify_ea_row *r,
                         size_t n, const lv_identify_ea_result *res, double mu, double g,
                         lv_error *err) {
  (void)mu; /* the tension of the fit lines is taken at l = 0 (mu l g / 2 is negligible) */
  lv_figure *fig = lv_figure_create(1, 1, 1000, 700, err);
  if (!fig) return err->status;
  char title[600];
  snprintf(title, sizeof title, "EA from suspended-mass tests (%s)", file);
  lv_figure_set_title(fig, title);
  lv_panel *p = lv_figure_panel(fig, 0);
  lv_panel_set_labels(p, "suspended mass (kg)", "EA (N)", NULL);
  double lengths[64];
  size_t nl = 0;
  double mmin = INFINITY, mmax = 0;
  for (size_t i = 0; i < n; i++) {
    mmin = fmin(mmin, r[i].mass);
    mmax = fmax(mmax, r[i].mass);
    size_t k = 0;
    while (k < nl && lengths[k] != r[i].length) k++;
    if (k == nl && nl < 64) lengths[nl++] = r[i].length;
  }
  double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y), *yc = malloc(n * sizeof *yc);
  enum { NC = 50 };
  double cx[NC], cy[NC];
  if (!x || !y || !yc) {
    free(x);
    free(y);
    free(yc);
    lv_figure_free(fig);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  for (size_t k = 0; k < nl; k++) {
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
      if (r[i].length == lengths[k]) {
        x[m] = r[i].mass;
        y[m] = res->axial_stiffness[i];
        yc[m] = res->ea_corrected ? res->ea_corrected[i] : (double)NAN;
        m++;
      }
    char lab[128];
    snprintf(lab, sizeof lab, "l = %g m (rigid end)", lengths[k]);
    lv_line_style s = {.color = LV_PALETTE(k), .line = LV_LINE_NONE, .marker = LV_MARKER_CIRCLE,
                       .marker_size = 1.3, .label = lab};
    lv_panel_line(p, x, y, m, &s);
    if (res->has_termination) {
      snprintf(lab, sizeof lab, "l = %g m, with termination", lengths[k]);
      lv_line_style sc = {.color = LV_PALETTE(k), .line = LV_LINE_NONE,
                          .marker = LV_MARKER_TRIANGLE, .marker_size = 1.3, .label = lab};
      lv_panel_line(p, x, yc, m, &sc);
    }
  }
  /* the mean tension differs between lengths by mu l g / 2 only: one line, at l = 0 */
  for (int j = 0; j < NC; j++) {
    cx[j] = mmin + (mmax - mmin) * j / (NC - 1.0);
    cy[j] = res->linear.a + res->linear.b * cx[j] * g;
  }
  lv_line_style ls0 = {.color = LV_COLOR_GREY, .line = LV_LINE_SOLID, .width = 1.5,
                       .label = "EA = a + b T, rigid end"};
  lv_panel_line(p, cx, cy, NC, &ls0);
  if (res->has_termination) {
    for (int j = 0; j < NC; j++) {
      cx[j] = mmin + (mmax - mmin) * j / (NC - 1.0);
      cy[j] = res->term_lin_a + res->term_lin_b * cx[j] * g;
    }
    char lab[160];
    snprintf(lab, sizeof lab, "EA = a + b T with k_t = %.3g N/m", res->term_lin_k);
    lv_line_style ls = {.color = LV_COLOR_BLACK, .line = LV_LINE_DASHED, .label = lab};
    lv_panel_line(p, cx, cy, NC, &ls);
  }
  free(x);
  free(y);
  free(yc);
  lv_status st = lv_figure_save_png(fig, path, err);
  lv_figure_free(fig);
  return st;
}

/* The table through the shared recording reader (CSV, MAT or UFF by the extension; units in
 * the header converted to SI), NaN allowed for a damping ratio not measured. */
static lv_status read_ea_table(const char *cmd, const char *file, lv_identify_ea_row **rows,
                               size_t *n, lv_error *err) {
  lv_recording rec;
  lv_recording_options o = {0};
  o.csv.allow_nonfinite = 1;
  lv_table *t = NULL;
  lv_status st = lv_recording_read(file, &o, &rec, err);
  for (size_t i = 0; i < rec.n_warnings; i++) cli_warn(cmd, "%s", rec.warnings[i]);
  if (st == LV_OK) st = lv_recording_si(&rec, &t, err);
  lv_recording_free(&rec);
  if (st == LV_OK) st = lv_identify_ea_rows(t, lv_csv_display_name(file), rows, n, err);
  lv_table_free(t);
  return st;
}

static int identify_ea(int argc, char **argv) {
  const char *cmd = "identify ea";
  double mu = 0.095, g = 9.81;
  int json = 0, term = 0;
  const char *plot = NULL, *csv = NULL;
  static const struct option lo[] = {{"linear-density", required_argument, 0, 'm'},
                                     {"gravity", required_argument, 0, 'g'},
                                     {"termination", no_argument, 0, 't'},
                                     {"json", no_argument, 0, 'j'},
                                     {"plot", required_argument, 0, 'p'},
                                     {"csv", required_argument, 0, 'o'},
                                     {0, 0, 0, 0}};
  opterr = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", lo, NULL)) != -1) {
    bool ok = true;
    switch (c) {
    case 'm': ok = cli_parse_double(cmd, "--linear-density", optarg, 1e-9, 1e6, &mu); break;
    case 'g': ok = cli_parse_double(cmd, "--gravity", optarg, 1e-6, 1e3, &g); break;
    case 't': term = 1; break;
    case 'j': json = 1; break;
    case 'p': plot = optarg; if (!cli_check_plot("identify", "--plot", optarg)) return CLI_BAD_INPUT; break;
    case 'o': csv = optarg; break;
    default:
      cli_error(cmd, "unknown or incomplete option '%s' (liftvib identify --help)",
                argv[optind - 1]);
      return CLI_BAD_INPUT;
    }
    if (!ok) return CLI_BAD_INPUT;
  }
  if (optind != argc - 1) {
    cli_error(cmd, "expected one TABLE.csv (columns mass, length, frequency)");
    return CLI_BAD_INPUT;
  }
  const char *file = argv[optind];
  lv_error err;
  lv_error_clear(&err);
  lv_identify_ea_row *rows = NULL;
  size_t n = 0;
  lv_status st = read_ea_table(cmd, file, &rows, &n, &err);
  if (st != LV_OK) {
    cli_report(cmd, st, &err);
    return CLI_BAD_INPUT;
  }
  lv_identify_ea_result res;
  st = lv_identify_ea(rows, n, mu, g, term, &res, &err);
  if (st != LV_OK) {
    free(rows);
    return finish(cmd, st, &err);
  }
  if (csv) {
    double *cols[7];
    const char *names[7] = {"mass", "length", "frequency", "damping_ratio", "tension",
                            "axial_stiffness", "axial_stiffness_termination"};
    for (int k = 0; k < 4; k++) cols[k] = malloc(n * sizeof(double));
    for (size_t i = 0; cols[3] && i < n; i++) {
      cols[0][i] = rows[i].mass;
      cols[1][i] = rows[i].length;
      cols[2][i] = rows[i].frequency;
      cols[3][i] = rows[i].damping_ratio;
    }
    cols[4] = res.tension;
    cols[5] = res.axial_stiffness;
    cols[6] = res.ea_corrected;
    if (!cols[0] || !cols[1] || !cols[2] || !cols[3])
      st = lv_error_set(&err, LV_ERR_NOMEM, "out of memory");
    else
      st = lv_csv_write(csv, names, (const double *const *)cols, res.has_termination ? 7 : 6, n,
                        &err);
    for (int k = 0; k < 4; k++) free(cols[k]);
  }
  if (st == LV_OK && plot) st = ea_plot(plot, file, rows, n, &res, mu, g, &err);
  if (st == LV_OK && json) {
    lv_json j;
    lv_json_init(&j, stdout, 2);
    lv_json_begin_object(&j);
    lv_json_kv_number(&j, "linear_density", mu);
    lv_json_kv_number(&j, "gravity", g);
    lv_json_key(&j, "rows");
    lv_json_begin_array(&j);
    for (size_t i = 0; i < n; i++) {
      lv_json_begin_object(&j);
      lv_json_kv_number(&j, "mass", rows[i].mass);
      lv_json_kv_number(&j, "length", rows[i].length);
      lv_json_kv_number(&j, "frequency", rows[i].frequency);
      if (isfinite(rows[i].damping_ratio))
        lv_json_kv_number(&j, "damping_ratio", rows[i].damping_ratio);
      lv_json_kv_number(&j, "tension", res.tension[i]);
      lv_json_kv_number(&j, "axial_stiffness", res.axial_stiffness[i]);
      if (res.has_termination)
        lv_json_kv_number(&j, "axial_stiffness_termination", res.ea_corrected[i]);
      lv_json_end_object(&j);
    }
    lv_json_end_array(&j);
    lv_json_key(&j, "fits");
    lv_json_begin_object(&j);
    lv_json_key(&j, "mean");
    lv_json_begin_object(&j);
    lv_json_kv_number(&j, "axial_stiffness", res.ea_mean);
    lv_json_key(&j, "std");
    lv_json_number_or_null(&j, res.ea_std);
    lv_json_end_object(&j);
    json_line(&j, "linear_tension", &res.linear, "intercept", "slope");
    lv_json_key(&j, "linear_tension_frequency_rms_rel");
    lv_json_number_or_null(&j, res.rigid_rms_rel);
    json_line(&j, "power_tension", &res.power, "log_coefficient", "exponent");
    if (res.has_termination) {
      lv_json_key(&j, "termination_constant");
      lv_json_begin_object(&j);
      lv_json_kv_number(&j, "axial_stiffness", res.term_ea);
      lv_json_kv_number(&j, "axial_stiffness_se", res.term_ea_se);
      lv_json_kv_number(&j, "termination_stiffness", res.term_k);
      lv_json_kv_number(&j, "termination_stiffness_se", res.term_k_se);
      lv_json_kv_number(&j, "frequency_rms_rel", res.term_rms_rel);
      lv_json_end_object(&j);
      lv_json_key(&j, "termination_linear_tension");
      lv_json_begin_object(&j);
      lv_json_kv_number(&j, "intercept", res.term_lin_a);
      lv_json_kv_number(&j, "intercept_se", res.term_lin_a_se);
      lv_json_kv_number(&j, "slope", res.term_lin_b);
      lv_json_kv_number(&j, "slope_se", res.term_lin_b_se);
      lv_json_kv_number(&j, "termination_stiffness", res.term_lin_k);
      lv_json_kv_number(&j, "termination_stiffness_se", res.term_lin_k_se);
      lv_json_kv_number(&j, "frequency_rms_rel", res.term_lin_rms_rel);
      lv_json_end_object(&j);
    }
    lv_json_end_object(&j);
    lv_json_end_object(&j);
    st = lv_json_finish(&j, &err);
  } else if (st == LV_OK) {
    printf("%8s %8s %10s %10s %12s%s\n", "mass kg", "length m", "freq Hz", "tension N", "EA N",
           res.has_termination ? "  EA(k_t) N" : "");
    for (size_t i = 0; i < n; i++) {
      printf("%8g %8g %10g %10.1f %12.4g", rows[i].mass, rows[i].length, rows[i].frequency,
             res.tension[i], res.axial_stiffness[i]);
      if (res.has_termination) printf(" %11.4g", res.ea_corrected[i]);
      printf("\n");
    }
    /* values the JSON writes as null print as n/a */
    printf("mean EA %.4g N (std %s N)\n", res.ea_mean, cli_num(res.ea_std));
    printf("EA = %.4g N + %.4g x T (rms %.3g N, frequencies %s %% rms)\n", res.linear.a,
           res.linear.b, res.linear.rms, cli_num(100 * res.rigid_rms_rel));
    printf("EA = %.4g x T^%.3f\n", exp(res.power.a), res.power.b);
    if (res.has_termination) {
      printf("constant EA %.4g +- %.2g N with termination %.4g +- %.2g N/m (frequencies %.2f %% "
             "rms)\n", res.term_ea, res.term_ea_se, res.term_k, res.term_k_se,
             100 * res.term_rms_rel);
      printf("EA = %.4g + %.4g x T with termination %.4g +- %.2g N/m (frequencies %.2f %% rms)\n",
             res.term_lin_a, res.term_lin_b, res.term_lin_k, res.term_lin_k_se,
             100 * res.term_lin_rms_rel);
    }
  }
  lv_identify_ea_result_free(&res);
  free(rows);
  return finish(cmd, st, &err);
}

/* ----------------------------------------------------------------- decay */

static int identify_decay(int argc, char **argv) {
  const char *cmd = "identify decay";
  signal_cli_args a;
  signal_cli_args_init(&a);
  lv_identify_decay_opts o;
  lv_identify_decay_opts_default(&o);
  double from = NAN, to = NAN, mass = NAN;
  long order = 20;
  int json = 0;
  static const struct option lo[] = {SIGNAL_CLI_LONGOPTS,
                                     {"from", required_argument, 0, 'f'},
                                     {"to", required_argument, 0, 't'},
                                     {"mass", required_argument, 0, 'm'},
                                     {"fmin", required_argument, 0, 'a'},
                                     {"fmax", required_argument, 0, 'b'},
                                     {"order", required_argument, 0, 'p'},
                                     {"no-bandpass", no_argument, 0, 'n'},
                                     {"floor", required_argument, 0, 'l'},
                                     {"json", no_argument, 0, 'j'},
                                     {0, 0, 0, 0}};
  opterr = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", lo, NULL)) != -1) {
    bool ok = true;
    switch (c) {
    case 'f': ok = cli_parse_double(cmd, "--from", optarg, -1e12, 1e12, &from); break;
    case 't': ok = cli_parse_double(cmd, "--to", optarg, -1e12, 1e12, &to); break;
    case 'm': ok = cli_parse_double(cmd, "--mass", optarg, 1e-9, 1e9, &mass); break;
    case 'a': ok = cli_parse_double(cmd, "--fmin", optarg, 0.0, 1e9, &o.fmin); break;
    case 'b': ok = cli_parse_double(cmd, "--fmax", optarg, 1e-9, 1e9, &o.fmax); break;
    case 'p': ok = cli_parse_int(cmd, "--order", optarg, 2, 1000, &order); break;
    case 'n': o.bandpass = 0; break;
    case 'l': ok = cli_parse_double(cmd, "--floor", optarg, 1e-6, 0.9, &o.floor); break;
    case 'j': json = 1; break;
    case '?':
      cli_error(cmd, "unknown or incomplete option '%s' (liftvib identify --help)",
                argv[optind - 1]);
      return CLI_BAD_INPUT;
    default: ok = signal_cli_option(cmd, c, optarg, &a);
    }
    if (!ok) return CLI_BAD_INPUT;
  }
  o.burg_order = (int)order;
  if (!signal_cli_file(cmd, argc, argv, optind, &a)) return CLI_BAD_INPUT;
  signal_cli_input in;
  int rc = signal_cli_load(cmd, &a, &in);
  if (rc != CLI_OK) return rc;
  if (isfinite(from)) o.from = from - in.t0;
  if (isfinite(to)) o.to = to - in.t0;
  lv_error err;
  lv_error_clear(&err);
  lv_identify_decay_result r;
  lv_status st = lv_identify_decay(in.x, in.n, in.fs, &o, &r, &err);
  if (st == LV_OK) {
    double damper = isfinite(mass) ? lv_identify_guide_damper(r.damping_ratio,
                                                               r.natural_frequency_hz, mass)
                                   : (double)NAN;
    if (json) {
      lv_json j;
      lv_json_init(&j, stdout, 2);
      lv_json_begin_object(&j);
      lv_json_kv_string(&j, "file", a.file);
      lv_json_kv_string(&j, "column", a.column);
      lv_json_kv_number(&j, "from", r.t_from + in.t0);
      lv_json_kv_number(&j, "to", r.t_to + in.t0);
      lv_json_kv_number(&j, "frequency_hz", r.frequency_hz);
      lv_json_kv_number(&j, "natural_frequency_hz", r.natural_frequency_hz);
      lv_json_kv_number(&j, "burg_frequency_hz", r.burg_frequency_hz);
      lv_json_kv_number(&j, "peak_frequency_hz", r.peak_frequency_hz);
      lv_json_kv_number(&j, "damping_ratio", r.damping_ratio);
      lv_json_kv_number(&j, "damping_ratio_logdec", r.zeta_logdec);
      lv_json_key(&j, "damping_ratio_logdec_std");
      lv_json_number_or_null(&j, r.zeta_logdec_std);
      lv_json_kv_number(&j, "damping_ratio_envelope", r.zeta_envelope);
      lv_json_kv_number(&j, "damping_ratio_envelope_se", r.zeta_envelope_se);
      lv_json_kv_number(&j, "spread", r.spread);
      lv_json_kv_int(&j, "peaks", (long long)r.n_peaks);
      lv_json_kv_int(&j, "decimation", r.decimation);
      if (isfinite(mass)) {
        lv_json_kv_number(&j, "mass", mass);
        lv_json_kv_number(&j, "damper", damper);
      }
      lv_json_end_object(&j);
      st = lv_json_finish(&j, &err);
    } else {
      printf("window %g .. %g s, %zu peaks\n", r.t_from + in.t0, r.t_to + in.t0, r.n_peaks);
      printf("frequency %.5g Hz damped, %.5g Hz natural (Burg peak %.5g Hz, peaks %.5g Hz)\n",
             r.frequency_hz, r.natural_frequency_hz, r.burg_frequency_hz, r.peak_frequency_hz);
      printf("damping ratio %.4g (log decrement %.4g, per cycle std %s; envelope %.4g +- "
             "%.2g; spread %.2g)\n", r.damping_ratio, r.zeta_logdec, cli_num(r.zeta_logdec_std),
             r.zeta_envelope, r.zeta_envelope_se, r.spread);
      if (isfinite(mass)) printf("guide damper c = 2 zeta omega m = %.4g kg/s (m = %g kg)\n",
                                 damper, mass);
    }
  }
  signal_cli_input_free(&in);
  return finish(cmd, st, &err);
}

/* -------------------------------------------------------------- friction */

#define RES_MAX_RUNS 64

static bool is_yaml(const char *p) {
  size_t n = strlen(p);
  return (n > 5 && strcmp(p + n - 5, ".yaml") == 0) || (n > 4 && strcmp(p + n - 4, ".yml") == 0);
}

typedef struct {
  signal_cli_args *a;
  const char *speed_col;
  double tol, tau_s;
  bool static_given;
  double radius;
  int roping;
  double ccar, ccw;
  int json;
} res_setup;

/* One run: the mean shaft speed and the mean torque minus the static out-of-balance over its
 * constant-speed stage; the static torque from the installation at the mean car_rope (when the
 * run has that column, as simulate's CSV) or --static-torque. */
static lv_status run_mean(const char *cmd, const res_setup *rs, const lv_installation *inst,
                          const char *file, double *omega, double *dtau, double *t0, double *t1,
                          double *tstat, int *rc) {
  signal_cli_args a = *rs->a;
  a.file = file;
  signal_cli_input in;
  *rc = signal_cli_load(cmd, &a, &in);
  if (*rc != CLI_OK) return LV_ERR_INPUT;
  lv_error err;
  lv_error_clear(&err);
  const double *w = NULL, *rope = NULL;
  size_t i0 = 0, i1 = 0;
  lv_status st = lv_table_require(in.table, rs->speed_col, file, &w, &err);
  if (st == LV_OK) st = lv_identify_constant_speed(w, in.n, in.fs, rs->tol, &i0, &i1, &err);
  if (st == LV_OK && i1 < i0 + 2)
    st = lv_error_set(&err, LV_ERR_INPUT, "%s: no constant-speed stage found", file);
  double tau = 0.0, om = 0.0, lc = 0.0;
  if (st == LV_OK) {
    rope = lv_table_column(in.table, "car_rope");
    for (size_t i = i0; i < i1; i++) {
      tau += in.x[i];
      om += w[i];
      if (rope) lc += rope[i];
    }
    const double m = (double)(i1 - i0);
    *omega = om / m;
    *tstat = rs->tau_s;
    if (rope && !rs->static_given)
      st = lv_travel_static(inst, 1, lc / m, tstat, &err);
    *dtau = tau / m - *tstat;
    *t0 = in.t0 + (double)i0 / in.fs;
    *t1 = in.t0 + (double)(i1 - 1) / in.fs;
  }
  signal_cli_input_free(&in);
  if (st != LV_OK) *rc = finish(cmd, st, &err);
  return st;
}

/* Several runs at two or more speeds: Coulomb friction and viscous losses by least squares. */
static int identify_resistance(const char *cmd, const res_setup *rs, const lv_installation *inst,
                               const char *const *runs, size_t n) {
  double w[RES_MAX_RUNS], d[RES_MAX_RUNS], t0[RES_MAX_RUNS], t1[RES_MAX_RUNS], ts[RES_MAX_RUNS];
  int rc = CLI_OK;
  for (size_t i = 0; i < n; i++)
    if (run_mean(cmd, rs, inst, runs[i], &w[i], &d[i], &t0[i], &t1[i], &ts[i], &rc) != LV_OK)
      return rc;
  lv_identify_resistance_result r;
  lv_error err;
  lv_error_clear(&err);
  lv_status st = lv_identify_running_resistance(w, d, n, rs->radius, rs->roping, rs->ccar,
                                                rs->ccw, &r, &err);
  if (st != LV_OK) return finish(cmd, st, &err);
  if (rs->json) {
    lv_json j;
    lv_json_init(&j, stdout, 2);
    lv_json_begin_object(&j);
    lv_json_key(&j, "runs");
    lv_json_begin_array(&j);
    for (size_t i = 0; i < n; i++) {
      lv_json_begin_object(&j);
      lv_json_kv_string(&j, "file", runs[i]);
      lv_json_kv_number(&j, "from", t0[i]);
      lv_json_kv_number(&j, "to", t1[i]);
      lv_json_kv_number(&j, "mean_speed", w[i]);
      lv_json_kv_number(&j, "static_torque", ts[i]);
      lv_json_kv_number(&j, "torque_minus_static", d[i]);
      lv_json_end_object(&j);
    }
    lv_json_end_array(&j);
    lv_json_kv_number(&j, "radius", rs->radius);
    lv_json_kv_int(&j, "roping", rs->roping);
    lv_json_kv_number(&j, "coulomb_force", r.coulomb_force);
    lv_json_kv_number(&j, "coulomb_torque", r.coulomb_torque);
    lv_json_kv_number(&j, "viscous_rim_damper", r.viscous_rim);
    lv_json_kv_number(&j, "car_guides", rs->ccar);
    lv_json_kv_number(&j, "counterweight_guides", rs->ccw);
    lv_json_kv_number(&j, "sheave_damper", r.sheave_damper);
    lv_json_kv_number(&j, "rms_residual", r.rms_residual);
    lv_json_end_object(&j);
    st = lv_json_finish(&j, &err);
  } else {
    for (size_t i = 0; i < n; i++)
      printf("%s: constant speed %g .. %g s, mean shaft speed %.4g rad/s, torque - static "
             "%.4g N m (static %.4g N m)\n", runs[i], t0[i], t1[i], w[i], d[i], ts[i]);
    printf("Coulomb friction %.4g N on the bodies together (%.4g N m at the shaft)\n",
           r.coulomb_force, r.coulomb_torque);
    printf("viscous losses %.4g kg/s at the rim; with guides %g + %g kg/s (roping %d): sheave "
           "damper c_sh = %.4g kg/s\n", r.viscous_rim, rs->ccar, rs->ccw, rs->roping,
           r.sheave_damper);
    if (n > 2) printf("fit residual %.3g N m rms\n", r.rms_residual);
  }
  if (r.coulomb_force < 0 || r.viscous_rim < 0)
    cli_warn(cmd, "a negative resistance: the runs' static torques are not removed well (give "
                  "--static-torque or runs with a car_rope column and the installation)");
  return finish(cmd, st, &err);
}

static int identify_friction(int argc, char **argv) {
  const char *cmd = "identify friction";
  signal_cli_args a;
  signal_cli_args_init(&a);
  a.column = "torque";
  const char *speed_col = "omega_m";
  double from = NAN, to = NAN, radius = NAN, ccar = NAN, ccw = NAN, tau_s = 0.0, tol = 0.03;
  long roping = 0;
  int json = 0;
  bool static_given = false;
  static const struct option lo[] = {{"torque-column", required_argument, 0, SIGCLI_COLUMN},
                                     {"time-column", required_argument, 0, SIGCLI_TIME_COLUMN},
                                     {"time-unit", required_argument, 0, SIGCLI_TIME_UNIT},
                                     {"fs", required_argument, 0, SIGCLI_FS},
                                     {"speed-column", required_argument, 0, 's'},
                                     {"from", required_argument, 0, 'f'},
                                     {"to", required_argument, 0, 't'},
                                     {"radius", required_argument, 0, 'r'},
                                     {"roping", required_argument, 0, 'R'},
                                     {"guide-dampers", required_argument, 0, 'g'},
                                     {"static-torque", required_argument, 0, 'T'},
                                     {"tolerance", required_argument, 0, 'l'},
                                     {"json", no_argument, 0, 'j'},
                                     {0, 0, 0, 0}};
  opterr = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", lo, NULL)) != -1) {
    bool ok = true;
    switch (c) {
    case 's': speed_col = optarg; break;
    case 'f': ok = cli_parse_double(cmd, "--from", optarg, -1e12, 1e12, &from); break;
    case 't': ok = cli_parse_double(cmd, "--to", optarg, -1e12, 1e12, &to); break;
    case 'r': ok = cli_parse_double(cmd, "--radius", optarg, 1e-6, 100, &radius); break;
    case 'R': ok = cli_parse_int(cmd, "--roping", optarg, 1, 2, &roping); break;
    case 'g': ok = parse_pair(cmd, "--guide-dampers", optarg, &ccar, &ccw); break;
    case 'T':
      ok = cli_parse_double(cmd, "--static-torque", optarg, -1e9, 1e9, &tau_s);
      static_given = true;
      break;
    case 'l': ok = cli_parse_double(cmd, "--tolerance", optarg, 1e-6, 0.5, &tol); break;
    case 'j': json = 1; break;
    case '?':
      cli_error(cmd, "unknown or incomplete option '%s' (liftvib identify --help)",
                argv[optind - 1]);
      return CLI_BAD_INPUT;
    default: ok = signal_cli_option(cmd, c, optarg, &a);
    }
    if (!ok) return CLI_BAD_INPUT;
  }
  /* positional: the runs (CSV) and at most one installation (.yaml / .yml) */
  const char *runs[RES_MAX_RUNS], *inst_file = NULL;
  size_t n_runs = 0;
  for (int i = optind; i < argc; i++) {
    if (is_yaml(argv[i]) && !inst_file) inst_file = argv[i];
    else if (n_runs < RES_MAX_RUNS) runs[n_runs++] = argv[i];
    else {
      cli_error(cmd, "more than %d runs given", RES_MAX_RUNS);
      return CLI_BAD_INPUT;
    }
  }
  if (n_runs == 0) {
    cli_error(cmd, "expected FILE.csv [FILE2.csv ...] [INSTALLATION.yaml]");
    return CLI_BAD_INPUT;
  }
  a.file = runs[0];
  lv_installation inst;
  int rc = cli_load_installation(cmd, inst_file, &inst);
  if (rc != CLI_OK) return rc;
  if (!isfinite(radius)) radius = inst.sheave.radius;
  if (!roping) roping = inst.roping == LV_ROPING_2TO1 ? 2 : 1;
  if (!isfinite(ccar)) {
    ccar = inst.damping.car_guides;
    ccw = inst.damping.counterweight_guides;
  }
  if (n_runs > 1) {
    if (isfinite(from) || isfinite(to)) {
      cli_error(cmd, "--from/--to apply to one run; with several runs each run's constant-speed "
                     "stage is detected");
      return CLI_BAD_INPUT;
    }
    res_setup rs = {&a, speed_col, tol, tau_s, static_given, radius, (int)roping, ccar, ccw, json};
    return identify_resistance(cmd, &rs, &inst, runs, n_runs);
  }
  signal_cli_input in;
  rc = signal_cli_load(cmd, &a, &in);
  if (rc != CLI_OK) return rc;
  lv_error err;
  lv_error_clear(&err);
  const double *w = NULL;
  lv_status st = lv_table_require(in.table, speed_col, a.file, &w, &err);
  size_t i0 = 0, i1 = in.n;
  if (st == LV_OK && (isfinite(from) || isfinite(to))) {
    if (isfinite(from)) i0 = (size_t)fmax(0.0, ceil((from - in.t0) * in.fs));
    if (isfinite(to)) i1 = (size_t)fmin((double)in.n, floor((to - in.t0) * in.fs) + 1);
    if (i1 <= i0 + 1)
      st = lv_error_set(&err, LV_ERR_INPUT, "--from/--to: the window holds no samples of %s",
                        a.file);
  } else if (st == LV_OK) {
    st = lv_identify_constant_speed(w, in.n, in.fs, tol, &i0, &i1, &err);
  }
  lv_identify_friction_result fr;
  if (st == LV_OK)
    st = lv_identify_friction(in.x + i0, w + i0, i1 - i0, radius, (int)roping, ccar, ccw, tau_s,
                              &fr, &err);
  if (st == LV_OK) {
    double t0 = in.t0 + (double)i0 / in.fs, t1 = in.t0 + (double)(i1 - 1) / in.fs;
    if (json) {
      lv_json j;
      lv_json_init(&j, stdout, 2);
      lv_json_begin_object(&j);
      lv_json_kv_number(&j, "from", t0);
      lv_json_kv_number(&j, "to", t1);
      lv_json_kv_number(&j, "mean_torque", fr.mean_torque);
      lv_json_kv_number(&j, "mean_speed", fr.mean_speed);
      lv_json_kv_number(&j, "radius", radius);
      lv_json_kv_int(&j, "roping", roping);
      lv_json_kv_number(&j, "car_guides", ccar);
      lv_json_kv_number(&j, "counterweight_guides", ccw);
      lv_json_kv_number(&j, "static_torque", tau_s);
      lv_json_kv_number(&j, "total_rim_damper", fr.total_rim);
      lv_json_kv_number(&j, "sheave_damper", fr.sheave_damper);
      lv_json_end_object(&j);
      st = lv_json_finish(&j, &err);
    } else {
      printf("constant speed %g .. %g s: mean torque %.4g N m, mean shaft speed %.4g rad/s\n",
             t0, t1, fr.mean_torque, fr.mean_speed);
      printf("total damping at the rim %.4g kg/s; guides %g + %g kg/s (roping %ld)\n",
             fr.total_rim, ccar, ccw, roping);
      printf("sheave damper c_sh = %.4g kg/s\n", fr.sheave_damper);
    }
    if (fr.sheave_damper < 0)
      cli_warn(cmd, "negative c_sh: the guide dampers exceed the measured losses, or the masses "
                    "are not balanced (give --static-torque)");
  }
  signal_cli_input_free(&in);
  return finish(cmd, st, &err);
}

int cmd_identify(int argc, char **argv) {
  if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? CLI_BAD_INPUT : CLI_OK;
  }
  if (cli_wants_help(argc - 1, argv + 1)) {
    usage(stdout);
    return CLI_OK;
  }
  if (strcmp(argv[1], "ea") == 0) return identify_ea(argc - 1, argv + 1);
  if (strcmp(argv[1], "decay") == 0) return identify_decay(argc - 1, argv + 1);
  if (strcmp(argv[1], "friction") == 0) return identify_friction(argc - 1, argv + 1);
  cli_error("identify", "unknown subcommand '%s': expected ea, decay or friction", argv[1]);
  return CLI_BAD_INPUT;
}
