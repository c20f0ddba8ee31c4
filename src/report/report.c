/* liftvib report: the full analysis of one installation in a directory.
 *
 * Steps (each a figure or table, each file written atomically):
 *   1. natural frequencies over the travel, DPM and the thesis LPM overlaid;
 *   2. mode shapes at the start, middle and end of the travel;
 *   3. the resonance map of the reference travel;
 *   4. the simulated travel (travel_section.c): time histories, torque ripple
 *      spectrum, spectrograms with overlays, ride quality, the simulated car
 *      acceleration at each resonance;
 *   5. summary.json with the numbers; 6. index.html, last.
 * What this build cannot do is listed in the page and in summary.json as gaps. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "html.h"
#include "report_internal.h"
#include "liftvib/drive.h"
#include "liftvib/io.h"
#include "liftvib/json.h"
#include "liftvib/modal.h"
#include "liftvib/plots.h"
#include "liftvib/report.h"
#include "liftvib/resonance.h"
#include "liftvib_version.h"

#define N_STEPS 6

/* The gaps are those of the installation (no motor or travel block, 2:1 travel): the
 * travel section adds its own when it is skipped. Both travel models carry the same damping
 * (docs/model-damping.md), which was a gap before. */

void lv_report_options_default(lv_report_options *opt) {
  memset(opt, 0, sizeof *opt);
  opt->source = "built-in default";
  opt->margin = 0.1;
  opt->sweep_points = 300;
  opt->model = LV_TRAVEL_MODEL_LPM;
  opt->masses = 1;
  opt->modes = 2; /* elastic modes (the rigid-body coordinate is always in) */
  opt->rate = LV_TRAVEL_DEFAULT_RATE;
}

lv_travel_options lv_report_travel_options(const report *r) {
  lv_travel_options o = lv_travel_options_for(r->opt->model);
  o.masses = r->opt->masses;
  o.modes = r->opt->modes;
  o.rate = r->opt->rate;
  return o;
}

const char *lv_report_path(report *r, const char *file) {
  snprintf(r->path, sizeof r->path, "%s/%s", r->dir, file);
  return r->path;
}

/* The steps' shares of the run time (the travel simulations dominate). */
static const double STEP_END[N_STEPS] = {0.08, 0.11, 0.18, 0.98, 0.99, 1.0};

static void progress(report *r, int step, const char *what) {
  if (r->opt->progress) r->opt->progress(step, N_STEPS, what, r->opt->progress_ctx);
  r->prog_lo = step > 1 ? STEP_END[step - 2] : 0.0;
  r->prog_hi = STEP_END[step - 1];
  snprintf(r->prog_what, sizeof r->prog_what, "%s", what);
  lv_report_fraction(r, 0.0, 1.0, 0.0, NULL);
}

void lv_report_fraction(report *r, double a, double b, double f, const char *what) {
  if (!r->opt->progress_fraction) return;
  const double step = a + (b - a) * f;
  r->opt->progress_fraction(r->opt->progress_ctx, r->prog_lo + (r->prog_hi - r->prog_lo) * step,
                            what ? what : r->prog_what);
}

void lv_report_progress_cb(void *ctx, double f) {
  report_progress_part *p = ctx;
  lv_report_fraction(p->r, p->a, p->b, f, p->what);
}

static const char *roping_str(const lv_installation *inst) {
  return lv_installation_roping_str(inst->roping);
}

/* mkdir -p: the directory and any missing parents. */
static lv_status make_dir(const char *dir, lv_error *err) {
  char path[4096];
  int n = snprintf(path, sizeof path, "%s", dir);
  if (n <= 0 || (size_t)n >= sizeof path)
    return lv_error_set(err, LV_ERR_IO, "report directory name too long: %s", dir);
  for (char *p = path + 1; *p; p++) {
    if (*p != '/') continue;
    *p = '\0';
    int made = lv_outtx_mkdir(path) == 0; /* removed again (when empty) by a rollback */
    if (!made && errno != EEXIST)
      return lv_error_set(err, LV_ERR_IO, "cannot create the report directory %s: %s", path,
                          strerror(errno));
    *p = '/';
  }
  int made = lv_outtx_mkdir(path) == 0;
  if (made || errno == EEXIST) {
    struct stat sb;
    if (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode)) return LV_OK;
  }
  return lv_error_set(err, LV_ERR_IO, "cannot create the report directory %s: %s", dir,
                      strerror(errno));
}

/* The spectrograms' upper frequency (docs/report.md): the report's --fmax, else 15 % above the
 * machine's orders at the rated speed and the lowest elastic natural frequencies over the
 * travel (those of the sweep figure's lower panel, from the DPM sweep sw), within the
 * simulation's Nyquist frequency. 0 without motor or travel block (no spectrograms). */
static double report_fmax(const report *r, const lv_sweep *sw) {
  const lv_installation *in = r->inst;
  if (!in->has_motor || !in->has_travel) return 0.0;
  double exc[64];
  size_t ne = 0;
  lv_drive_params par;
  if (lv_drive_params_from_installation(in, 1.0, &par, NULL) == LV_OK)
    for (; ne < in->n_ripple && ne < 64; ne++)
      exc[ne] = lv_drive_ripple_frequency(&par, ne, in->travel.speed);
  size_t n_low = in->roping == LV_ROPING_2TO1 ? 5 : 2;
  double nat[8] = {0};
  size_t nn = 0;
  for (size_t m = 1; m <= n_low && m < sw->n_modes && nn < 8; m++, nn++)
    for (size_t k = 0; k < sw->n_points; k++)
      nat[nn] = fmax(nat[nn], sw->frequency_hz[k * sw->n_modes + m]);
  return lv_plot_spectrogram_fmax(exc, ne, nat, nn, r->opt->spectrogram_fmax, 0.5 * r->opt->rate);
}

/* DPM modes needed to draw every mode below fmax at every position of the travel: the most
 * found below it (Wittrick-Williams count) at nine positions, plus one. */
static lv_status modes_below(const report *r, double fmax, size_t *count, lv_error *err) {
  *count = 0;
  for (int k = 0; k <= 8; k++) {
    lv_position pos;
    lv_network net;
    size_t c = 0;
    lv_status st = lv_position_from_car_rope(r->inst, r->from + (r->to - r->from) * k / 8.0, &pos, err);
    if (st == LV_OK) st = lv_network_build(r->inst, &pos, &net, err);
    if (st == LV_OK) st = lv_modal_dpm_count_below(&net, 2.0 * M_PI * fmax, &c, err);
    if (st != LV_OK) return st;
    if (c + 1 > *count) *count = c + 1;
  }
  return LV_OK;
}

/* The sweep figure covers at least the spectrograms' range: the base count of modes when it
 * reaches above fmax (the lab rig: rope modes at 250 Hz over 90 Hz spectrograms), else as many
 * DPM modes as lie below fmax, drawn to fmax (the office lift: 24 modes to 300 Hz). */
static lv_status step_sweep(report *r, lv_error *err) {
  const lv_modal_model models[2] = {LV_MODAL_DPM, LV_MODAL_LPM};
  const size_t base = r->inst->roping == LV_ROPING_2TO1 ? 7 : 6;
  double plot_fmax = 0.0; /* 0: to the highest computed mode */
  for (int i = 0; i < 2; i++) {
    lv_modal_options o = lv_modal_options_default();
    o.model = models[i];
    o.elements = 1;
    o.count = base;
    report_progress_part part = {r, 0.5 * i, 0.5 * (i + 1), NULL};
    o.progress = lv_report_progress_cb;
    o.progress_ctx = &part;
    lv_status st = lv_modal_sweep(r->inst, LV_SWEEP_BY_CAR_ROPE, r->from, r->to,
                                  r->opt->sweep_points, &o, &r->sweep[i], err);
    if (st != LV_OK) return st;
    if (i > 0) continue;
    /* the DPM over the spectrograms' range: more modes when the base count ends below it */
    r->fmax = report_fmax(r, &r->sweep[0]);
    size_t need = 0;
    if (r->fmax > 0.0 && (st = modes_below(r, r->fmax, &need, err)) != LV_OK) return st;
    if (need > base) {
      lv_modal_sweep_free(&r->sweep[0]);
      o.count = need;
      plot_fmax = r->fmax;
      st = lv_modal_sweep(r->inst, LV_SWEEP_BY_CAR_ROPE, r->from, r->to, r->opt->sweep_points,
                          &o, &r->sweep[0], err);
      if (st != LV_OK) return st;
    }
  }
  const lv_sweep *sw[2] = {&r->sweep[0], &r->sweep[1]};
  const char *labels[2] = {"DPM (exact)", "LPM N=1 (thesis)"};
  char title[400];
  snprintf(title, sizeof title, "%s: natural frequencies over the travel", r->inst->name);
  /* 2:1: the five lowest non-zero modes as in thesis Fig 7.5; 1:1: two (Fig 4.7) */
  size_t n_low = r->inst->roping == LV_ROPING_2TO1 ? 5 : 2;
  lv_status st = lv_plot_sweep_range(sw, labels, 2, LV_SWEEP_BY_CAR_ROPE, n_low, plot_fmax, NULL,
                                     title, lv_report_path(r, "sweep.png"), err);
  if (st == LV_OK) st = lv_modal_sweep_write_csv(lv_report_path(r, "sweep.csv"), r->sweep, models, 2, err);
  if (st == LV_OK && r->opt->mat) /* the same columns as struct `sweep` (as sweep --mat) */
    st = lv_modal_sweep_write_mat(lv_report_path(r, "sweep.mat"), r->sweep, models, 2, err);
  return st;
}

static lv_status step_shapes(report *r, lv_error *err) {
  static const char *const names[3] = {"start", "middle", "end"};
  for (int k = 0; k < 3; k++) {
    report_position *p = &r->pos[k];
    p->car_rope = r->from + (r->to - r->from) * 0.5 * k;
    lv_position pos;
    lv_status st = lv_position_from_car_rope(r->inst, p->car_rope, &pos, err);
    if (st == LV_OK) st = lv_network_build(r->inst, &pos, &p->net, err);
    if (st != LV_OK) return st;
    p->cw_rope = pos.counterweight_rope;
    lv_modal_options o = lv_modal_options_default();
    o.count = 6;
    st = lv_modal_solve(&p->net, &o, &p->dpm, err);
    if (st != LV_OK) return st;
    o.model = LV_MODAL_LPM;
    o.elements = 1;
    st = lv_modal_solve(&p->net, &o, &p->lpm, err);
    if (st != LV_OK) return st;
    char file[64], title[400];
    snprintf(file, sizeof file, "shapes-%s.png", names[k]);
    snprintf(title, sizeof title, "%s: mode shapes at the %s of the travel (car rope %.3f m)",
             r->inst->name, names[k], p->car_rope);
    size_t first = p->dpm.n_rigid;
    st = lv_plot_mode_shapes(&p->net, &p->dpm, &p->lpm, "LPM N=1", first, 4, title,
                             lv_report_path(r, file), err);
    if (st != LV_OK) return st;
  }
  return LV_OK;
}

static lv_status step_resonance(report *r, lv_error *err) {
  if (!r->inst->has_motor || !r->inst->has_travel) return LV_OK; /* stated in the page */
  lv_status st = lv_resonance_map_compute(r->inst, 400, 0.0, r->opt->margin, &r->map, err);
  if (st != LV_OK) return st;
  r->have_map = 1;
  char title[400];
  snprintf(title, sizeof title, "%s: resonance map", r->inst->name);
  return lv_plot_resonance_map(&r->map, title, lv_report_path(r, "resonance.png"), err);
}

/* ---- summary.json ------------------------------------------------------- */

static void json_installation(lv_json *j, const lv_installation *in, const char *source) {
  lv_json_key(j, "installation");
  lv_json_begin_object(j);
  lv_json_kv_string(j, "source", source);
  lv_json_kv_string(j, "name", in->name);
  lv_json_kv_string(j, "roping", roping_str(in));
  lv_json_kv_number(j, "rope_length", in->rope.length);
  lv_json_kv_number(j, "linear_density", in->rope.linear_density);
  lv_json_kv_number(j, "axial_stiffness", in->rope.axial_stiffness);
  lv_json_kv_number(j, "car_mass", in->car.mass);
  lv_json_kv_number(j, "counterweight_mass", in->counterweight.mass);
  lv_json_kv_number(j, "sheave_radius", in->sheave.radius);
  lv_json_kv_number(j, "sheave_inertia", in->sheave.inertia);
  lv_json_end_object(j);
}

static lv_status write_summary(report *r, lv_error *err) {
  lv_outfile out;
  lv_status st = lv_outfile_open(&out, lv_report_path(r, "summary.json"), err);
  if (st != LV_OK) return st;
  lv_json j;
  lv_json_init(&j, out.fp, 2);
  lv_json_begin_object(&j);
  lv_json_kv_string(&j, "liftvib_version", LIFTVIB_VERSION_STRING);
  json_installation(&j, r->inst, r->opt->source);
  lv_json_key(&j, "modal");
  lv_json_begin_array(&j);
  for (int k = 0; k < 3; k++) {
    const report_position *p = &r->pos[k];
    lv_json_begin_object(&j);
    lv_json_kv_number(&j, "car_rope", p->car_rope);
    lv_json_kv_number(&j, "counterweight_rope", p->cw_rope);
    lv_json_key(&j, "dpm_hz");
    lv_json_number_array(&j, p->dpm.frequency_hz, p->dpm.n_modes);
    lv_json_key(&j, "lpm_hz");
    lv_json_number_array(&j, p->lpm.frequency_hz, p->lpm.n_modes);
    lv_json_end_object(&j);
  }
  lv_json_end_array(&j);
  lv_json_key(&j, "resonances");
  lv_json_begin_array(&j);
  for (size_t i = 0; r->have_map && i < r->map.n_resonances; i++) {
    const lv_resonance *res = &r->map.resonances[i];
    lv_json_begin_object(&j);
    lv_json_kv_number(&j, "order", res->order);
    lv_json_kv_string(&j, "reference", lv_installation_ripple_reference_str(res->reference));
    lv_json_kv_int(&j, "mode", (long long)res->mode);
    lv_json_kv_number(&j, "car_rope", res->car_rope);
    lv_json_kv_number(&j, "time", res->time);
    lv_json_kv_number(&j, "excitation_hz", res->excitation_hz);
    lv_json_kv_number(&j, "natural_hz", res->natural_hz);
    lv_json_kv_bool(&j, "crossing", res->crossing);
    lv_json_kv_number(&j, "car_speed", res->car_speed);
    lv_json_key(&j, "car_acceleration");
    lv_json_number_or_null(&j, r->travel.resonance_accel ? r->travel.resonance_accel[i] : (double)NAN);
    lv_json_end_object(&j);
  }
  lv_json_end_array(&j);
  lv_json_kv_number(&j, "resonance_margin", r->opt->margin);
  /* the spectrograms' upper frequency, to which the sweep's DPM modes reach (null: none) */
  lv_json_key(&j, "spectrogram_fmax");
  if (r->fmax > 0.0) lv_json_number(&j, r->fmax);
  else lv_json_null(&j);
  lv_report_travel_json(&j, r);
  lv_json_key(&j, "gaps");
  lv_json_begin_array(&j);
  if (!r->have_map) lv_json_string(&j, "resonance map: the installation has no motor or travel block");
  if (!r->travel.done) lv_json_string(&j, r->travel.skipped);
  lv_json_end_array(&j);
  lv_json_end_object(&j);
  st = lv_json_finish(&j, err);
  if (st != LV_OK) {
    lv_outfile_abort(&out);
    return st;
  }
  return lv_outfile_commit(&out, err);
}

/* ---- index.html --------------------------------------------------------- */

static void html_installation(FILE *fp, const report *r) {
  const lv_installation *in = r->inst;
  fputs("<h2>Installation</h2>\n<table>\n", fp);
  lv_html_row(fp, "source", "%s", r->opt->source);
  lv_html_row(fp, "name", "%s", in->name);
  lv_html_row(fp, "roping", "%s", roping_str(in));
  lv_html_row(fp, "car / counterweight", "%g kg / %g kg", in->car.mass, in->counterweight.mass);
  lv_html_row(fp, "rope", "%g m, %g kg/m, EA %g N (all ropes)", in->rope.length,
              in->rope.linear_density, in->rope.axial_stiffness);
  lv_html_row(fp, "sheave", "r %g m, I %g kg m² (I/r² = %.4g kg)", in->sheave.radius,
              in->sheave.inertia, lv_installation_sheave_mass(in));
  if (in->roping == LV_ROPING_2TO1)
    lv_html_row(fp, "pulleys", "car r %g m, I %g kg m²; counterweight r %g m, I %g kg m²; sheave %g m "
                "above the anchors", in->car.pulley.radius, in->car.pulley.inertia,
                in->counterweight.pulley.radius, in->counterweight.pulley.inertia,
                in->sheave.height_above_anchors);
  if (in->has_diverting_pulley)
    lv_html_row(fp, "diverting pulley", "r %g m, I %g kg m², span to the sheave %g m (damper %g "
                "kg/s at the rim)", in->diverting_pulley.radius, in->diverting_pulley.inertia,
                in->diverting_pulley.span, in->damping.diverting_pulley);
  if (in->has_compensation)
    lv_html_row(fp, "compensation", "%g m, %g kg/m, EA %g N (all ropes); tension pulley %g kg, "
                "r %g m, I %g kg m² (damper %g kg/s)", in->compensation.length,
                in->compensation.linear_density, in->compensation.axial_stiffness,
                in->compensation.pulley.mass, in->compensation.pulley.radius,
                in->compensation.pulley.inertia, in->damping.compensation_pulley);
  lv_html_row(fp, "damping",
              "modal ratio %g (total, lowest %zu elastic modes), guides car %g / counterweight %g "
              "kg/s, sheave %g kg/s; guide friction car %g N / counterweight %g N",
              in->damping.modal_ratio, lv_travel_modal_count(in, (size_t)-1),
              in->damping.car_guides, in->damping.counterweight_guides, in->damping.sheave,
              in->damping.car_guide_friction, in->damping.counterweight_guide_friction);
  if (in->has_motor)
    lv_html_row(fp, "motor", "%d pole pairs, R %g ohm, Ld %g H, Lq %g H, Kt %g N m/A",
                in->motor.pole_pairs, in->motor.resistance, in->motor.inductance_d,
                in->motor.inductance_q, in->motor.torque_constant);
  if (in->has_travel)
    lv_html_row(fp, "travel", "car rope %g m to %g m at %g m/s, %g m/s², %g m/s³",
                in->travel.from_car_rope, in->travel.to_car_rope, in->travel.speed,
                in->travel.acceleration, in->travel.jerk);
  for (size_t k = 0; k < in->n_ripple; k++) {
    const lv_ripple_term *t = &in->ripple[k];
    char key[32];
    snprintf(key, sizeof key, "ripple %zu", k + 1);
    if (t->proportional_to_iq)
      lv_html_row(fp, key, "order %g (%s), %g N m/A × i_q", t->order,
                  lv_installation_ripple_reference_str(t->reference), t->per_ampere);
    else
      lv_html_row(fp, key, "order %g (%s), %g N m", t->order,
                  lv_installation_ripple_reference_str(t->reference), t->amplitude);
  }
  fputs("</table>\n", fp);
}

static void html_modal(FILE *fp, const report *r) {
  fputs("<h2>Natural frequencies</h2>\n", fp);
  lv_html_figure(fp, "sweep.png",
                 "Natural frequencies against the car-side rope length over the travel: exact "
                 "distributed-parameter model (DPM) and the thesis's 5-DOF lumped model (LPM), "
                 "over at least the spectrograms' frequency range");
  fputs("<table><tr><th>position</th><th>car rope (m)</th><th>model</th>", fp);
  for (size_t i = 0; i < r->pos[0].dpm.n_modes; i++) fprintf(fp, "<th>mode %zu (Hz)</th>", i + 1);
  fputs("</tr>\n", fp);
  static const char *const names[3] = {"start", "middle", "end"};
  for (int k = 0; k < 3; k++) {
    const report_position *p = &r->pos[k];
    for (int mdl = 0; mdl < 2; mdl++) {
      const lv_modes *m = mdl ? &p->lpm : &p->dpm;
      fprintf(fp, "<tr><td>%s</td><td class=num>%.3f</td><td>%s</td>", names[k], p->car_rope,
              mdl ? "LPM N=1" : "DPM");
      for (size_t i = 0; i < p->dpm.n_modes; i++)
        if (i < m->n_modes) fprintf(fp, "<td class=num>%.3f</td>", m->frequency_hz[i]);
        else fputs("<td>-</td>", fp);
      fputs("</tr>\n", fp);
    }
  }
  fputs("</table>\n<h2>Mode shapes</h2>\n", fp);
  lv_html_figure(fp, "shapes-start.png", "Mode shapes 2-5 at the start of the travel");
  lv_html_figure(fp, "shapes-middle.png", "Mode shapes 2-5 in the middle of the travel");
  lv_html_figure(fp, "shapes-end.png", "Mode shapes 2-5 at the end of the travel");
}

static void html_resonance(FILE *fp, const report *r) {
  fputs("<h2>Resonance map</h2>\n", fp);
  if (!r->have_map) {
    fputs("<p class=gap>No resonance map: the installation has no motor or travel block.</p>\n", fp);
    return;
  }
  lv_html_figure(fp, "resonance.png",
                 "Natural frequencies (solid) and machine excitation orders at the speed the car "
                 "has at each position (dashed); crossings and near approaches marked");
  fprintf(fp, "<p>%zu crossings and near approaches (within %.0f %%) along the reference travel. "
              "The last column is the amplitude of the simulated car acceleration at the excitation "
              "frequency (within 3 %%) in a 1 s window around that instant (- when the window does "
              "not fit in the record or no simulation ran):</p>\n",
          r->map.n_resonances, 100.0 * r->opt->margin);
  fputs("<table><tr><th>time (s)</th><th>car rope (m)</th><th>speed (m/s)</th><th>order</th>"
        "<th>mode</th><th>excitation (Hz)</th><th>natural (Hz)</th><th>kind</th>"
        "<th>simulated car acceleration (m/s²)</th></tr>\n", fp);
  for (size_t i = 0; i < r->map.n_resonances; i++) {
    const lv_resonance *res = &r->map.resonances[i];
    fprintf(fp, "<tr><td class=num>%.3f</td><td class=num>%.3f</td><td class=num>%.3f</td>"
                "<td>%gx %s</td><td class=num>%zu</td><td class=num>%.3f</td><td class=num>%.3f</td>"
                "<td>%s</td>",
            res->time, res->car_rope, res->car_speed, res->order,
            lv_installation_ripple_reference_str(res->reference), res->mode, res->excitation_hz,
            res->natural_hz, res->crossing ? "crossing" : "near approach");
    double acc = r->travel.resonance_accel ? r->travel.resonance_accel[i] : (double)NAN;
    if (isnan(acc)) fputs("<td>-</td></tr>\n", fp);
    else fprintf(fp, "<td class=num>%.4f</td></tr>\n", acc);
  }
  fputs("</table>\n", fp);
}

static lv_status write_index(report *r, lv_error *err) {
  lv_outfile out;
  lv_status st = lv_outfile_open(&out, lv_report_path(r, "index.html"), err);
  if (st != LV_OK) return st;
  FILE *fp = out.fp;
  char title[400];
  snprintf(title, sizeof title, "liftvib report: %s", r->inst->name[0] ? r->inst->name : "installation");
  lv_html_begin(fp, title);
  fprintf(fp, "<p>liftvib %s &middot; %s roping &middot; numbers in <a href=\"summary.json\">"
              "summary.json</a></p>\n",
          LIFTVIB_VERSION_STRING, roping_str(r->inst));
  if (!r->have_map || !r->travel.done) {
    fputs("<div class=gap><b>Not in this report</b> (this build of liftvib cannot compute it):<ul>",
          fp);
    if (!r->have_map)
      fputs("<li>resonance map: the installation has no motor or travel block</li>", fp);
    if (!r->travel.done) {
      fputs("<li>travel simulation, spectrograms, torque ripple spectrum and ride quality: ", fp);
      lv_html_text(fp, r->travel.skipped);
      fputs("</li>", fp);
    }
    fputs("</ul></div>\n", fp);
  }
  html_installation(fp, r);
  html_modal(fp, r);
  html_resonance(fp, r);
  lv_report_travel_html(fp, r);
  lv_html_end(fp);
  return lv_outfile_commit(&out, err);
}

static void free_report(report *r) {
  lv_modal_sweep_free(&r->sweep[0]);
  lv_modal_sweep_free(&r->sweep[1]);
  for (int k = 0; k < 3; k++) {
    lv_modal_modes_free(&r->pos[k].dpm);
    lv_modal_modes_free(&r->pos[k].lpm);
  }
  lv_resonance_map_free(&r->map);
  lv_report_cases_free(r);
  lv_report_travel_free(r);
}

lv_status lv_report_write(const lv_installation *inst, const char *out_dir,
                          const lv_report_options *opt_in, lv_error *err) {
  lv_report_options defaults;
  lv_report_options_default(&defaults);
  report r;
  memset(&r, 0, sizeof r);
  r.inst = inst;
  r.opt = opt_in ? opt_in : &defaults;
  r.dir = out_dir;
  double lo, hi; /* valid car_rope values, narrowed by compensation ropes */
  lv_installation_position_range(inst, &lo, &hi);
  r.from = inst->has_travel ? inst->travel.from_car_rope : lo + 0.05 * (hi - lo);
  r.to = inst->has_travel ? inst->travel.to_car_rope : lo + 0.95 * (hi - lo);
  lv_status st = make_dir(out_dir, err);
  if (st == LV_OK) progress(&r, 1, "natural frequencies over the travel (DPM and LPM)");
  if (st == LV_OK) st = step_sweep(&r, err);
  if (st == LV_OK) st = lv_interrupt_check("the report", err);
  if (st == LV_OK) progress(&r, 2, "mode shapes at the start, middle and end");
  if (st == LV_OK) st = step_shapes(&r, err);
  if (st == LV_OK) st = lv_interrupt_check("the report", err);
  if (st == LV_OK) progress(&r, 3, "resonance map");
  if (st == LV_OK) st = step_resonance(&r, err);
  if (st == LV_OK) st = lv_interrupt_check("the report", err);
  if (st == LV_OK) progress(&r, 4, "travel simulation, spectrograms and ride quality");
  if (st == LV_OK) st = lv_report_travel(&r, err);
  if (st == LV_OK) st = lv_interrupt_check("the report", err);
  if (st == LV_OK) progress(&r, 5, "summary.json");
  if (st == LV_OK) st = write_summary(&r, err);
  if (st == LV_OK) st = lv_interrupt_check("the report", err);
  if (st == LV_OK) progress(&r, 6, "index.html");
  if (st == LV_OK) st = write_index(&r, err);
  free_report(&r);
  return st;
}
