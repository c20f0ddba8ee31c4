/* liftvib torque FILE.csv [INSTALLATION] --currents A,B,C [--speed-column NAME |
 * --angle-column NAME]: machine torque from the three phase currents by the Clarke/Park
 * transform (torque = K_t i_q), and the harmonic table of its ripple in the constant-speed
 * stage. Method: docs/measurements.md. */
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
#include "exchange_cli.h"
#include "liftvib/uff.h"
#include "signal_cli.h"

static const char *CMD = "torque";

static void usage(FILE *out) {
  fprintf(out,
          "usage: liftvib torque FILE.csv [INSTALLATION] --currents A,B,C\n"
          "                      [--speed-column NAME | --angle-column NAME]\n"
          "                      [--angle-offset RAD|auto] [--torque-sign 1|-1]\n"
          "                      [--pole-pairs P] [--torque-constant KT] [--from T0 --to T1]\n"
          "                      [--fmax HZ] [--snr X] [--min-amplitude NM] [--harmonics N]\n"
          "                      [--json] [--csv OUT] [--plot FIG]\n\n"
          "Torque from phase currents: amplitude-invariant Clarke and Park transforms at the\n"
          "electrical angle theta_s = p theta_m + offset, torque = K_t i_q. The angle comes from\n"
          "  --angle-column NAME  the shaft angle in rad (offset 0 unless --angle-offset), or\n"
          "  --speed-column NAME  the shaft speed in rad/s, integrated (offset calibrated so\n"
          "                       that the mean i_d is 0, as field-oriented control holds it), or\n"
          "  (neither)            the phase of the current space vector minus pi/2 (i_d = 0).\n"
          "The sign of i_q left open by the calibration is taken from --torque-sign, else from\n"
          "the installation: the sign of the static unbalance (car minus counterweight mass), or\n"
          "of the speed when they balance. Pole pairs and K_t come from INSTALLATION (default:\n"
          "built-in rig) unless --pole-pairs / --torque-constant are given.\n\n");
  signal_cli_usage_common(out);
  fprintf(out,
          "  --currents A,B,C     the three phase current columns, A (required)\n"
          "  --map MAP.yaml       column mapping and units of a recording (docs/measurements.md);\n"
          "                       the YAML may name the recording, then FILE.csv is left out\n"
          "  --map-column SPEC    NAME=COLUMN[:UNIT][*SCALE], repeatable (e.g. omega_m=Enc:rpm);\n"
          "                       mapped names are then used by the other options\n"
          "harmonics of the constant-speed stage (detected: speed within 3 %% of its maximum,\n"
          "or --from/--to in the file's time): linear trend removed, Hann window, exact two-bin\n"
          "interpolation of frequency and amplitude; orders w.r.t. electrical and shaft rotation:\n"
          "  --fmax HZ            highest frequency listed (default fs/2)\n"
          "  --snr X              a peak must exceed X times the median amplitude (default 10)\n"
          "  --min-amplitude NM   and this amplitude in N m (default 0)\n"
          "  --harmonics N        keep the N largest (default 30)\n"
          "output:\n"
          "  --csv OUT            columns t, torque, i_d, i_q, theta_e\n"
          "  --mat OUT.mat, --uff OUT.uff, --uff-ascii OUT.uff  the same columns as MAT\n"
          "                       struct 'torque' or UFF datasets 58 (docs/file-formats.md)\n"
          "  --json               JSON object with the harmonic list on stdout\n"
          "  --plot FIG           torque against time and its ripple spectrum\n\n"
          "FIG: a figure file, .png, .svg or .pdf (the format by its extension).\n"
          "Exit codes: 0 success, 1 numerical or output failure, 2 bad input.\n");
}

/* The recording through a column mapping (--map / --map-column): canonical SI columns and
 * "t"; the sampling rate from "t" (uniform within 1 %, as signal_cli_load requires). */
static int load_mapped(const lv_identify_map *m, const char *file, const char *col_a,
                       signal_cli_input *in) {
  memset(in, 0, sizeof *in);
  lv_error err;
  lv_error_clear(&err);
  lv_recording rec;
  lv_recording_options ro = {0};
  ro.time_column = m->time_column[0] ? m->time_column : "t";
  lv_status st = lv_recording_read(file, &ro, &rec, &err);
  for (size_t i = 0; i < rec.n_warnings; i++) cli_warn(CMD, "%s", rec.warnings[i]);
  if (st == LV_OK) st = lv_recording_map(m, &rec, file, &in->table, &err);
  lv_recording_free(&rec);
  if (st == LV_OK) st = lv_table_require(in->table, col_a, file, &in->x, &err);
  if (st == LV_OK) st = lv_table_require(in->table, "t", file, &in->t, &err);
  if (st == LV_OK && in->table->n_rows < 2)
    st = lv_error_set(&err, LV_ERR_INPUT, "%s: fewer than 2 data rows", file);
  if (st == LV_OK) {
    in->n = in->table->n_rows;
    double dt = (in->t[in->n - 1] - in->t[0]) / (double)(in->n - 1);
    for (size_t i = 1; st == LV_OK && i < in->n; i++)
      if (!(dt > 0) || fabs(in->t[i] - in->t[i - 1] - dt) > 0.01 * dt)
        st = lv_error_set(&err, LV_ERR_INPUT, "%s: time not uniformly sampled at data row %zu",
                          file, i + 1);
    in->fs = 1.0 / dt;
    in->t0 = in->t[0];
  }
  if (st == LV_OK) return CLI_OK;
  cli_report(CMD, st, &err);
  signal_cli_input_free(in);
  return st == LV_ERR_NOMEM ? CLI_FAIL : CLI_BAD_INPUT;
}

static bool split3(const char *arg, char out[3][128]) {
  const char *p = arg;
  for (int k = 0; k < 3; k++) {
    const char *e = k < 2 ? strchr(p, ',') : p + strlen(p);
    if (!e || e == p || (size_t)(e - p) >= 128) return false;
    memcpy(out[k], p, (size_t)(e - p));
    out[k][e - p] = '\0';
    p = e + 1;
  }
  return strchr(out[2], ',') == NULL;
}

int cmd_torque(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    usage(stdout);
    return CLI_OK;
  }
  signal_cli_args a;
  signal_cli_args_init(&a);
  char cur[3][128] = {"", "", ""};
  const char *speed_col = NULL, *angle_col = NULL, *csv = NULL, *plot = NULL, *offset_arg = NULL;
  long sign_opt = 0, pp = 0, nharm = 30;
  double kt = NAN, from = NAN, to = NAN;
  int json = 0;
  lv_identify_harmonic_opts ho;
  lv_identify_harmonic_opts_default(&ho);
  static const struct option lo[] = {{"time-column", required_argument, 0, SIGCLI_TIME_COLUMN},
                                     {"time-unit", required_argument, 0, SIGCLI_TIME_UNIT},
                                     {"fs", required_argument, 0, SIGCLI_FS},
                                     {"currents", required_argument, 0, 'c'},
                                     {"speed-column", required_argument, 0, 's'},
                                     {"angle-column", required_argument, 0, 'a'},
                                     {"angle-offset", required_argument, 0, 'O'},
                                     {"torque-sign", required_argument, 0, 'S'},
                                     {"pole-pairs", required_argument, 0, 'p'},
                                     {"torque-constant", required_argument, 0, 'k'},
                                     {"from", required_argument, 0, 'f'},
                                     {"to", required_argument, 0, 't'},
                                     {"fmax", required_argument, 0, 'F'},
                                     {"snr", required_argument, 0, 'n'},
                                     {"min-amplitude", required_argument, 0, 'm'},
                                     {"harmonics", required_argument, 0, 'H'},
                                     {"json", no_argument, 0, 'j'},
                                     {"csv", required_argument, 0, 'o'},
                                     {"plot", required_argument, 0, 'P'},
                                     {"map", required_argument, 0, 'M'},
                                     {"map-column", required_argument, 0, 'C'},
                                     CLI_EXCHANGE_LONGOPTS,
                                     {0, 0, 0, 0}};
  cli_exchange xch = {0};
  lv_identify_map map;
  lv_identify_map_init(&map);
  int mapped = 0;
  lv_error merr;
  lv_error_clear(&merr);
  opterr = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", lo, NULL)) != -1) {
    bool ok = true;
    switch (c) {
    case 'c':
      if (!split3(optarg, cur)) {
        cli_error(CMD, "--currents: expected three column names A,B,C, got '%s'", optarg);
        return CLI_BAD_INPUT;
      }
      break;
    case 's': speed_col = optarg; break;
    case 'a': angle_col = optarg; break;
    case 'O': offset_arg = optarg; break;
    case 'S':
      ok = cli_parse_int(CMD, "--torque-sign", optarg, -1, 1, &sign_opt) && sign_opt != 0;
      if (!ok) cli_error(CMD, "--torque-sign: expected 1 or -1");
      break;
    case 'p': ok = cli_parse_int(CMD, "--pole-pairs", optarg, 1, 1000, &pp); break;
    case 'k': ok = cli_parse_double(CMD, "--torque-constant", optarg, 1e-9, 1e9, &kt); break;
    case 'f': ok = cli_parse_double(CMD, "--from", optarg, -1e12, 1e12, &from); break;
    case 't': ok = cli_parse_double(CMD, "--to", optarg, -1e12, 1e12, &to); break;
    case 'F': ok = cli_parse_double(CMD, "--fmax", optarg, 1e-9, 1e12, &ho.fmax); break;
    case 'n': ok = cli_parse_double(CMD, "--snr", optarg, 0.0, 1e12, &ho.snr); break;
    case 'm': ok = cli_parse_double(CMD, "--min-amplitude", optarg, 0.0, 1e12, &ho.min_amplitude);
      break;
    case 'H': ok = cli_parse_int(CMD, "--harmonics", optarg, 1, 100000, &nharm); break;
    case 'j': json = 1; break;
    case 'o': csv = optarg; break;
    case 'P': plot = optarg; if (!cli_check_plot("torque", "--plot", optarg)) return CLI_BAD_INPUT; break;
    case 'M':
      if (mapped || lv_identify_map_load(optarg, &map, &merr) != LV_OK) {
        if (mapped) cli_error(CMD, "--map must come before --map-column, once");
        else cli_report(CMD, merr.status, &merr);
        return CLI_BAD_INPUT;
      }
      mapped = 1;
      break;
    case 'C':
      if (!mapped) map.fs = 0.0;
      mapped = 1;
      if (lv_identify_map_add_spec(&map, optarg, &merr) != LV_OK) {
        cli_report(CMD, merr.status, &merr);
        return CLI_BAD_INPUT;
      }
      break;
    case '?':
      cli_error(CMD, "unknown or incomplete option '%s' (liftvib torque --help)", argv[optind - 1]);
      return CLI_BAD_INPUT;
    default: ok = cli_exchange_option(&xch, c, optarg) || signal_cli_option(CMD, c, optarg, &a);
    }
    if (!ok) return CLI_BAD_INPUT;
  }
  ho.max_harmonics = (size_t)nharm;
  if (!cur[0][0]) {
    cli_error(CMD, "--currents A,B,C is required: the three phase current columns");
    return CLI_BAD_INPUT;
  }
  if (speed_col && angle_col) {
    cli_error(CMD, "give either --speed-column or --angle-column, not both");
    return CLI_BAD_INPUT;
  }
  double offset = 0.0;
  int auto_offset = angle_col ? 0 : 1;
  if (offset_arg) {
    if (strcmp(offset_arg, "auto") == 0) auto_offset = 1;
    else if (!cli_parse_double(CMD, "--angle-offset", offset_arg, -1e3, 1e3, &offset))
      return CLI_BAD_INPUT;
    else auto_offset = 0;
  }
  if (mapped && map.fs <= 0.0 && !map.time_column[0]) {
    if (a.fs > 0.0) map.fs = a.fs;
    else snprintf(map.time_column, sizeof map.time_column, "%s", a.time_column);
  }
  int nfile = map.file[0] ? 0 : 1; /* the YAML description may name the recording */
  if (argc - optind < nfile || argc - optind > nfile + 1) {
    cli_error(CMD, "expected FILE.csv [INSTALLATION]");
    return CLI_BAD_INPUT;
  }
  a.file = nfile ? argv[optind] : map.file;
  optind += nfile - 1;
  a.column = cur[0];
  lv_installation inst;
  int rc = cli_load_installation(CMD, argc - optind == 2 ? argv[optind + 1] : NULL, &inst);
  if (rc != CLI_OK) return rc;
  if (!pp) pp = inst.has_motor ? inst.motor.pole_pairs : 0;
  if (!isfinite(kt) && inst.has_motor) kt = inst.motor.torque_constant;
  if (!pp || !isfinite(kt)) {
    cli_error(CMD, "the installation has no motor block: give --pole-pairs and --torque-constant");
    return CLI_BAD_INPUT;
  }
  signal_cli_input in;
  if (a.time_scale > 0) {
    map.time_scale = a.time_scale;
    map.time_unit_given = 1;
  }
  rc = mapped ? load_mapped(&map, a.file, a.column, &in) : signal_cli_load(CMD, &a, &in);
  if (rc != CLI_OK) return rc;
  lv_error err;
  lv_error_clear(&err);
  const double *ia = in.x, *ib = NULL, *ic = NULL, *aux = NULL;
  lv_status st = lv_table_require(in.table, cur[1], a.file, &ib, &err);
  if (st == LV_OK) st = lv_table_require(in.table, cur[2], a.file, &ic, &err);
  if (st == LV_OK && (speed_col || angle_col))
    st = lv_table_require(in.table, speed_col ? speed_col : angle_col, a.file, &aux, &err);
  size_t n = in.n;
  const char *source = angle_col ? "encoder angle" : speed_col ? "encoder speed" : "currents";
  lv_identify_torque_opts tro;
  lv_identify_torque_opts_default(&tro);
  tro.source = angle_col ? LV_IDENTIFY_ANGLE_ENCODER : speed_col ? LV_IDENTIFY_ANGLE_SPEED
                                                               : LV_IDENTIFY_ANGLE_CURRENTS;
  tro.aux = aux;
  tro.pole_pairs = (int)pp;
  tro.torque_constant = kt;
  tro.torque_sign = (int)sign_opt;
  tro.static_unbalance = inst.car.mass - inst.counterweight.mass;
  tro.auto_offset = auto_offset;
  tro.angle_offset = offset;
  tro.t0 = in.t0;
  tro.from = from;
  tro.to = to;
  tro.harmonics = ho;
  tro.keep_spectrum = plot != NULL;
  lv_identify_torque_result r = {0};
  if (st == LV_OK) {
    st = lv_identify_torque_run(ia, ib, ic, n, in.fs, &tro, &r, &err);
    if (st == LV_ERR_INPUT) {
      char msg[LV_ERROR_MSG_MAX];
      snprintf(msg, sizeof msg, "%s", err.message);
      lv_error_set(&err, st, "%s: %s", a.file, msg);
    }
  }
  /* the names the output code below uses */
  double *th = r.theta_e, *id = r.i_d, *iq = r.i_q, *tq = r.torque, *tt = r.t;
  size_t i0 = r.i0, i1 = r.i1, nh = r.n_harmonics, nf = r.n_spectrum;
  double wm = r.shaft_speed, tm = r.mean_torque, rms = r.ripple_rms;
  int sign = r.torque_sign;
  offset = r.angle_offset;
  lv_identify_harmonic *h = r.harmonics;
  double *sf = r.spectrum_f, *sa = r.spectrum_amp;
  if (st == LV_OK && csv) {
    const char *names[5] = {"t", "torque", "i_d", "i_q", "theta_e"};
    const double *cols[5] = {tt, tq, id, iq, th};
    st = lv_csv_write(csv, names, cols, 5, n, &err);
  }
  if (st == LV_OK && cli_exchange_wanted(&xch)) {
    const char *names[5] = {"t", "torque", "i_d", "i_q", "theta_e"};
    const char *units[5] = {"s", "N m", "A", "A", "rad"};
    const double *cols[5] = {tt, tq, id, iq, th};
    st = cli_exchange_write_st(CMD, &xch, names, cols, units, 5, n, LV_UFF_TIME, NULL, &err);
  }
  double fmech = r.mechanical_hz, fel = r.electrical_hz;
  if (st == LV_OK && plot) {
    lv_figure *fig = lv_figure_create(2, 1, 1200, 900, &err);
    if (!fig) {
      st = err.status;
    } else {
      char title[600];
      snprintf(title, sizeof title, "%s: torque from currents (angle from %s)", a.file, source);
      lv_figure_set_title(fig, title);
      lv_panel *p0 = lv_figure_panel(fig, 0), *p1 = lv_figure_panel(fig, 1);
      lv_panel_set_labels(p0, "time (s)", "torque (N m)", NULL);
      lv_panel_band(p0, tt[i0], tt[i1 - 1], LV_COLOR_AUTO, "constant speed");
      lv_panel_plot(p0, tt, tq, n, "K_t i_q");
      snprintf(title, sizeof title, "ripple amplitude spectrum, %.4g..%.4g s (f_m %.3g Hz, f_s %.3g Hz)",
               tt[i0], tt[i1 - 1], fmech, fel);
      lv_panel_set_labels(p1, "frequency (Hz)", "amplitude (N m)", title);
      size_t nplot = nf;
      double fx = isfinite(ho.fmax) ? ho.fmax : 0.0;
      for (size_t j = 0; j < nh; j++) fx = fmax(fx, 1.2 * h[j].frequency_hz);
      if (fx > 0)
        while (nplot > 2 && sf[nplot - 1] > fx) nplot--;
      lv_panel_set_logy(p1, 1);
      lv_panel_plot(p1, sf, sa, nplot, NULL);
      for (size_t j = 0; j < nh; j++) {
        lv_line_style s = {.color = LV_COLOR_RED, .line = LV_LINE_NONE, .marker = LV_MARKER_CIRCLE,
                           .label = j == 0 ? "harmonics found" : NULL};
        lv_panel_point(p1, h[j].frequency_hz, h[j].amplitude, &s);
        char lab[64];
        snprintf(lab, sizeof lab, " %.2fe", h[j].order_electrical);
        if (j < 12) lv_panel_text(p1, h[j].frequency_hz, h[j].amplitude * 1.4, 0.0, lab);
      }
      st = lv_figure_save_png(fig, plot, &err);
      lv_figure_free(fig);
    }
  }
  if (st == LV_OK && json) {
    lv_json j;
    lv_json_init(&j, stdout, 2);
    lv_json_begin_object(&j);
    lv_json_kv_string(&j, "file", a.file);
    lv_json_kv_string(&j, "angle_source", source);
    lv_json_kv_number(&j, "angle_offset", offset);
    lv_json_kv_int(&j, "torque_sign", sign);
    lv_json_kv_int(&j, "pole_pairs", pp);
    lv_json_kv_number(&j, "torque_constant", kt);
    lv_json_key(&j, "constant_speed");
    lv_json_begin_object(&j);
    lv_json_kv_number(&j, "from", tt[i0]);
    lv_json_kv_number(&j, "to", tt[i1 - 1]);
    lv_json_kv_number(&j, "shaft_speed", wm);
    lv_json_kv_number(&j, "mechanical_hz", fmech);
    lv_json_kv_number(&j, "electrical_hz", fel);
    lv_json_kv_number(&j, "mean_torque", tm);
    lv_json_kv_number(&j, "ripple_rms", rms);
    lv_json_end_object(&j);
    lv_json_key(&j, "harmonics");
    lv_json_begin_array(&j);
    for (size_t k = 0; k < nh; k++) {
      lv_json_begin_object(&j);
      lv_json_kv_number(&j, "frequency_hz", h[k].frequency_hz);
      lv_json_kv_number(&j, "amplitude", h[k].amplitude);
      lv_json_key(&j, "order_electrical");
      lv_json_number_or_null(&j, h[k].order_electrical);
      lv_json_key(&j, "order_mechanical");
      lv_json_number_or_null(&j, h[k].order_mechanical);
      lv_json_end_object(&j);
    }
    lv_json_end_array(&j);
    lv_json_end_object(&j);
    st = lv_json_finish(&j, &err);
  } else if (st == LV_OK) {
    FILE *o = csv && strcmp(csv, "-") == 0 ? stderr : stdout;
    fprintf(o, "angle from %s (offset %.4f rad, torque sign %+d), p = %ld, K_t = %g N m/A\n",
            source, offset, sign, pp, kt);
    fprintf(o, "constant speed %.4g .. %.4g s: shaft %.4g rad/s (f_m %.4g Hz, f_s %.4g Hz), "
               "mean torque %.4g N m, ripple rms %.3g N m\n",
            tt[i0], tt[i1 - 1], wm, fmech, fel, tm, rms);
    fprintf(o, "%12s %12s %12s %12s\n", "freq Hz", "amp N m", "order el", "order mech");
    for (size_t k = 0; k < nh; k++)
      fprintf(o, "%12.4f %12.4g %12s %12s\n", h[k].frequency_hz, h[k].amplitude,
              cli_num(h[k].order_electrical), cli_num(h[k].order_mechanical));
  }
  lv_identify_torque_result_free(&r);
  signal_cli_input_free(&in);
  if (st == LV_OK) return CLI_OK;
  cli_report(CMD, st, &err);
  return st == LV_ERR_INPUT ? CLI_BAD_INPUT : CLI_FAIL;
}
