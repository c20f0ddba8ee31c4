/* The report's travel section: the simulated travel (LPM, thesis 5-DOF model with
 * the drive in the loop), its figures, the torque ripple spectrum, spectrograms of
 * the car and counterweight accelerations with the natural and excitation
 * frequencies traced over them, the ISO 18738-1 values, and the simulated car
 * acceleration at each resonance of the map. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "html.h"
#include "liftvib/galerkin.h"
#include "liftvib/plot.h"
#include "liftvib/plots.h"
#include "liftvib/signal.h"
#include "report_internal.h"

#define SPEC_FMAX 128.0 /* Hz, the thesis's band */

/* Value of a uniformly sampled series at time t (linear interpolation). */
static double series_at(const lv_travel_result *res, const double *x, double t) {
  double p = (t - res->t[0]) * res->rate;
  if (p <= 0.0) return x[0];
  size_t i = (size_t)p;
  if (i + 1 >= res->n) return x[res->n - 1];
  return x[i] + (x[i + 1] - x[i]) * (p - (double)i);
}

/* Amplitude of the tone near f (within +-3 %) in x around time t: a 1 s Hann
 * window, the largest |DFT| in the band, scaled so that A sin(2 pi f t) gives A. */
static double local_amplitude(const lv_travel_result *res, const double *x, double t, double f) {
  size_t half = (size_t)(0.5 * res->rate);
  double c = (t - res->t[0]) * res->rate;
  if (c < (double)half || c + (double)half >= (double)res->n || !(f > 0.0)) return NAN;
  size_t i0 = (size_t)c - half, len = 2 * half;
  double best = 0.0, wsum = 0.0;
  for (size_t k = 0; k < len; k++) wsum += 0.5 - 0.5 * cos(2.0 * M_PI * (double)k / (double)(len - 1));
  for (double g = 0.97 * f; g <= 1.03 * f; g += 0.002 * f) {
    double re = 0.0, im = 0.0;
    for (size_t k = 0; k < len; k++) {
      double w = 0.5 - 0.5 * cos(2.0 * M_PI * (double)k / (double)(len - 1));
      double ph = 2.0 * M_PI * g * (double)k / res->rate;
      re += w * x[i0 + k] * cos(ph);
      im -= w * x[i0 + k] * sin(ph);
    }
    double a = 2.0 * sqrt(re * re + im * im) / wsum;
    if (a > best) best = a;
  }
  return best;
}

static lv_status ripple_spectrum(report *r, lv_error *err) {
  report_travel *tr = &r->travel;
  const lv_travel_result *res = &tr->res;
  const lv_travel_summary *s = &res->summary;
  size_t i0 = (size_t)ceil((s->t_cruise0 - res->t[0]) * res->rate);
  size_t i1 = (size_t)floor((s->t_cruise1 - res->t[0]) * res->rate);
  if (!(s->t_cruise1 > s->t_cruise0) || i1 <= i0 + 64) return LV_OK; /* no cruise: no spectrum */
  lv_signal_welch_opts o;
  lv_signal_welch_opts_default(&o);
  size_t seg = 64;
  while (seg * 2 <= (i1 - i0) / 2) seg *= 2;
  o.segment = seg;
  double *f = NULL, *psd = NULL;
  size_t nf = 0;
  lv_status st = lv_signal_welch(res->torque_ripple + i0, i1 - i0, res->rate, &o, &f, &psd, &nf, err);
  if (st != LV_OK) return st;
  double fmax = 0.0;
  for (size_t k = 0; k < tr->n_ripple_lines; k++) fmax = fmax > tr->ripple_hz[k] ? fmax : tr->ripple_hz[k];
  fmax = fmax > 0.0 ? 1.3 * fmax : 100.0;
  size_t nshow = 0;
  while (nshow < nf && f[nshow] <= fmax) nshow++;
  for (size_t k = 0; k < nf; k++) psd[k] = lv_signal_db(psd[k]);
  lv_figure *fig = lv_figure_create(1, 1, 1200, 600, err);
  if (!fig) st = err ? err->status : LV_ERR_NOMEM;
  if (fig) {
    lv_figure_set_title(fig, "Torque ripple in the constant-speed stage (Welch PSD)");
    lv_panel *p = lv_figure_panel(fig, 0);
    lv_panel_set_labels(p, "frequency (Hz)", "PSD (dB re 1 (N m)²/Hz)", NULL);
    lv_panel_plot(p, f, psd, nshow > 1 ? nshow : nf, "torque ripple");
    for (size_t k = 0; k < tr->n_ripple_lines; k++) {
      lv_line_style ls = {LV_PALETTE(k + 1), LV_LINE_DASHED, 1.0, LV_MARKER_NONE, 0.0, tr->ripple_label[k]};
      lv_panel_vline(p, tr->ripple_hz[k], &ls);
    }
    st = lv_figure_save_png(fig, lv_report_path(r, "ripple-psd.png"), err);
    lv_figure_free(fig);
  }
  free(f), free(psd);
  return st;
}

static lv_status spectrogram_of(report *r, const double *x, const char *what, const char *column,
                                const char *file,
                                lv_error *err) {
  const lv_travel_result *res = &r->travel.res;
  lv_signal_spec_opts o;
  lv_signal_spec_opts_default(&o); /* Burg, block 200, 90 %, order 150 */
  const double fmax = r->opt->fmax_hz > 0.0 ? r->opt->fmax_hz : SPEC_FMAX;
  o.fmax = fmax < 0.5 * res->rate ? fmax : 0.0;
  lv_signal_spectrogram s;
  lv_status st = lv_signal_spectrogram_compute(x, res->n, res->rate, &o, &s, err);
  if (st != LV_OK) return st;
  for (size_t i = 0; i < s.nt; i++) s.t[i] += res->t[0];
  double *rope = malloc(s.nt * sizeof *rope), *v = malloc(s.nt * sizeof *v);
  lv_travel_frequencies fr;
  int have = 0;
  if (!rope || !v) st = lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  for (size_t i = 0; st == LV_OK && i < s.nt; i++) {
    rope[i] = series_at(res, res->car_rope, s.t[i]);
    v[i] = series_at(res, res->v_car, s.t[i]);
  }
  if (st == LV_OK) st = lv_travel_frequencies_compute(r->inst, s.t, rope, v, s.nt, s.f[s.nf - 1], &fr, err);
  have = st == LV_OK;
  char title[256];
  snprintf(title, sizeof title, "%s acceleration, simulated travel (Burg, block %zu, overlap %g, order %d)",
           what, o.block, o.overlap, o.order);
  if (st == LV_OK) st = lv_plot_spectrogram(&s, title, column, &fr, 80.0, lv_report_path(r, file), err);
  if (have) lv_travel_frequencies_free(&fr);
  free(rope), free(v);
  lv_signal_spectrogram_free(&s);
  return st;
}

/* Reevings the DPM travel does not cover (2:1, diverting pulley,
 * compensation): the same travel with a finer LPM (N = 8 per span) overlaid
 * on the report's N = 1, the discrete model's convergence, in the figure slot
 * of the DPM comparison. */
static lv_status lpm_fine_travel(report *r, lv_error *err) {
  report_travel *tr = &r->travel;
  lv_travel_options o = lv_report_travel_options(r);
  o.model = LV_TRAVEL_MODEL_LPM;
  o.masses = 8;
  report_progress_part part = {r, 0.3, 0.6, "travel simulation, LPM with N = 8"};
  o.progress = lv_report_progress_cb;
  o.progress_ctx = &part;
  lv_error e;
  lv_error_clear(&e);
  if (lv_travel_simulate(r->inst, &o, &tr->dpm, &e) != LV_OK) {
    lv_travel_result_free(&tr->dpm);
    snprintf(tr->dpm_note, sizeof tr->dpm_note, "LPM with N = 8: %s", e.message);
    return LV_OK;
  }
  tr->dpm_done = 1;
  tr->fine_lpm = o.masses;
  const lv_travel_result *res[2] = {&tr->res, &tr->dpm};
  char l0[64], l1[64];
  if (tr->res.model == LV_TRAVEL_MODEL_DPM) snprintf(l0, sizeof l0, "DPM n = %d", tr->res.modes);
  else snprintf(l0, sizeof l0, "LPM N = %d", tr->res.masses);
  snprintf(l1, sizeof l1, "LPM N = %d", o.masses);
  const char *labels[2] = {l0, l1};
  return lv_galerkin_compare_plot(res, labels, 2, lv_report_path(r, "travel"), err);
}

/* The same travel with the distributed-parameter (Galerkin) rope model on three
 * tracked modes (the rigid-body mode and both body modes), or two if three cannot
 * be set up, overlaid on the LPM (thesis Figs 5.10-5.11). Five modes would need
 * about 15 s of modal table on the lab rig (docs/model-travel-dpm.md), beyond the
 * report's time budget. A DPM that cannot run is stated, not an error. */
static lv_status dpm_travel(report *r, lv_error *err) {
  report_travel *tr = &r->travel;
  /* the DPM as the main model: the finer LPM beside it */
  if (!lv_galerkin_supports(r->inst) || tr->res.model == LV_TRAVEL_MODEL_DPM)
    return lpm_fine_travel(r, err);
  for (int modes = 3; modes >= 2 && !tr->dpm_done; modes--) {
    lv_travel_options o = lv_report_travel_options(r);
    o.model = LV_TRAVEL_MODEL_DPM;
    o.modes = modes;
    char what[64];
    snprintf(what, sizeof what, "travel simulation, DPM with %d modes", modes);
    report_progress_part part = {r, 0.3, 0.6, what};
    o.progress = lv_report_progress_cb;
    o.progress_ctx = &part;
    lv_error e;
    lv_error_clear(&e);
    if (lv_travel_simulate(r->inst, &o, &tr->dpm, &e) == LV_OK) {
      tr->dpm_done = 1;
      tr->dpm_modes = modes;
    } else {
      lv_travel_result_free(&tr->dpm);
      snprintf(tr->dpm_note, sizeof tr->dpm_note, "DPM with %d modes: %s", modes, e.message);
    }
  }
  if (!tr->dpm_done) return LV_OK;
  const lv_travel_result *res[2] = {&tr->res, &tr->dpm};
  char l0[64], l1[64];
  snprintf(l0, sizeof l0, "LPM N = %d", tr->res.masses);
  snprintf(l1, sizeof l1, "DPM n = %d", tr->dpm_modes);
  const char *labels[2] = {l0, l1};
  return lv_galerkin_compare_plot(res, labels, 2, lv_report_path(r, "travel"), err);
}

lv_status lv_report_travel(report *r, lv_error *err) {
  report_travel *tr = &r->travel;
  const lv_installation *in = r->inst;
  if (!in->has_motor || !in->has_travel) {
    snprintf(tr->skipped, sizeof tr->skipped, "the installation has no motor or travel block");
    return LV_OK;
  }
  lv_travel_options o = lv_report_travel_options(r);
  report_progress_part part = {r, 0.0, 0.3, "travel simulation"};
  o.progress = lv_report_progress_cb;
  o.progress_ctx = &part;
  lv_status st = lv_travel_simulate(in, &o, &tr->res, err);
  if (st != LV_OK) return st;
  tr->done = 1;
  for (size_t k = 0; k < in->n_ripple && k < 64; k++) {
    lv_drive_params par;
    if (lv_drive_params_from_installation(in, 1.0, &par, NULL) != LV_OK) break;
    tr->ripple_hz[k] = lv_drive_ripple_frequency(&par, k, tr->res.summary.speed_peak);
    snprintf(tr->ripple_label[k], sizeof tr->ripple_label[k], "%gx %s, %.1f Hz", in->ripple[k].order,
             lv_installation_ripple_reference_str(in->ripple[k].reference), tr->ripple_hz[k]);
    tr->n_ripple_lines = k + 1;
  }
  st = lv_travel_plot(&tr->res, lv_report_path(r, "travel"), err);
  if (st == LV_OK) st = dpm_travel(r, err);
  lv_report_fraction(r, 0.6, 0.65, 0.0, "spectrograms and ride quality");
  if (st == LV_OK) st = ripple_spectrum(r, err);
  if (st == LV_OK) st = spectrogram_of(r, tr->res.a_car, "Car", "a_car", "spectrogram-car.png", err);
  if (st == LV_OK) st = spectrogram_of(r, tr->res.a_cw, "Counterweight", "a_cw", "spectrogram-cw.png", err);
  if (st != LV_OK) return st;
  lv_ride_options ro;
  lv_ride_options_default(&ro);
  ro.remove_offset = 0; /* the simulated acceleration has no gravity */
  ro.t0 = tr->res.t[0];
  ro.keep_signals = 1; /* for the ride figure */
  lv_error rerr;
  lv_error_clear(&rerr);
  tr->have_ride = lv_ride_evaluate(tr->res.a_car, tr->res.n, tr->res.rate, &ro, &tr->ride, &rerr) == LV_OK;
  if (!tr->have_ride) snprintf(tr->ride_error, sizeof tr->ride_error, "%s", rerr.message);
  if (tr->have_ride && (st = lv_report_ride_figure(r, &tr->ride, "ride.png", err)) != LV_OK)
    return st;
  if ((st = lv_report_cases(r, err)) != LV_OK) return st;
  if (r->have_map && r->map.n_resonances) {
    tr->resonance_accel = malloc(r->map.n_resonances * sizeof(double));
    if (!tr->resonance_accel) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < r->map.n_resonances; i++) {
      const lv_resonance *res = &r->map.resonances[i];
      tr->resonance_accel[i] = local_amplitude(&tr->res, tr->res.a_car, res->time, res->excitation_hz);
    }
  }
  return LV_OK;
}

void lv_report_travel_free(report *r) {
  report_travel *tr = &r->travel;
  if (tr->done) lv_travel_result_free(&tr->res);
  if (tr->dpm_done) lv_travel_result_free(&tr->dpm);
  if (tr->have_ride) lv_ride_result_free(&tr->ride);
  free(tr->resonance_accel);
  memset(tr, 0, sizeof *tr);
}

void lv_report_travel_html(FILE *fp, const report *r) {
  const report_travel *tr = &r->travel;
  fputs("<h2>Simulated travel</h2>\n", fp);
  if (!tr->done) {
    fputs("<p class=gap>No travel simulation: ", fp);
    lv_html_text(fp, tr->skipped);
    fputs(".</p>\n", fp);
    return;
  }
  const lv_travel_summary *s = &tr->res.summary;
  if (tr->res.model == LV_TRAVEL_MODEL_DPM)
    fprintf(fp, "<p>Distributed-parameter rope model (Galerkin on %d tracked stationary modes, "
                "rigid-body mode included), the PMSM with its cascaded PI control and the "
                "configured torque ripple in the loop, sampled at %g Hz. Energy balance residual "
                "%.2g (relative).</p>\n",
            tr->res.modes, tr->res.rate, s->energy_residual_rel);
  else
    fprintf(fp, "<p>Lumped-parameter rope model with %d node(s) per span (the thesis's 5-DOF "
                "model for 1 with 1:1 roping), the PMSM with its cascaded PI control and the "
                "configured torque ripple in the loop, sampled at %g Hz. Energy balance residual "
                "%.2g (relative).</p>\n",
            tr->res.masses, tr->res.rate, s->energy_residual_rel);
  fputs("<table>\n", fp);
  lv_html_row(fp, "travel time", "%.3f s (%.3f to %.3f s)", s->travel_time, s->t_start, s->t_stop);
  lv_html_row(fp, "constant speed", "%.3f m/s from %.3f to %.3f s", s->speed_peak, s->t_cruise0, s->t_cruise1);
  lv_html_row(fp, "max speed error", "%.4g m/s", s->max_speed_error);
  lv_html_row(fp, "car acceleration (cruise)", "%.4g m/s² max, %.4g m/s² rms", s->a_car_max, s->a_car_rms);
  lv_html_row(fp, "counterweight acceleration (cruise)", "%.4g m/s² max, %.4g m/s² rms", s->a_cw_max, s->a_cw_rms);
  fputs("</table>\n", fp);
  lv_html_figure(fp, "travel-speed.png", "Reference and simulated speed with the rope lengths (thesis Fig 5.8)");
  lv_html_figure(fp, "travel-accel.png", "Car and counterweight accelerations (thesis Figs 5.10-5.11)");
  lv_html_figure(fp, "travel-torque.png", "Machine torque");
  if (tr->dpm_done && tr->fine_lpm) {
    const lv_travel_summary *d = &tr->dpm.summary;
    fprintf(fp, "<p>The distributed-parameter travel model covers plain 1:1 roping only; the "
                "same travel with %d nodes per span instead (the discrete model's convergence): "
                "car acceleration at constant speed %.4g m/s² rms (N = %d: %.4g), counterweight "
                "%.4g m/s² rms (%.4g).</p>\n",
            tr->fine_lpm, d->a_car_rms, tr->res.masses, s->a_car_rms, d->a_cw_rms, s->a_cw_rms);
    lv_html_figure(fp, "travel-compare.png", "Car and counterweight accelerations of the LPM at "
                                             "two resolutions");
  } else if (tr->dpm_done) {
    const lv_travel_summary *d = &tr->dpm.summary;
    fprintf(fp, "<p>The same travel with the distributed-parameter rope model (Galerkin on %d "
                "tracked stationary modes, rigid-body mode included): car acceleration at constant "
                "speed %.4g m/s² rms (LPM %.4g), counterweight %.4g m/s² rms (LPM %.4g).",
            tr->dpm_modes, d->a_car_rms, s->a_car_rms, d->a_cw_rms, s->a_cw_rms);
    if (tr->dpm_note[0]) {
      fputs(" Fewer modes than asked: ", fp);
      lv_html_text(fp, tr->dpm_note);
    }
    fputs("</p>\n", fp);
    fprintf(fp, "<p>Both models carry the same damping (docs/model-damping.md): the point dampers "
                "and, on the lowest %zu elastic modes of each model's stationary problem at the "
                "current rope lengths, the installation's modal ratio %g in total (the excess over "
                "the point dampers' modal share is added, so no loss is counted twice).</p>\n",
            lv_travel_modal_count(r->inst, (size_t)-1), r->inst->damping.modal_ratio);
    lv_html_figure(fp, "travel-compare.png", "Car and counterweight accelerations of the LPM and "
                                             "the DPM overlaid (thesis Figs 5.10-5.11)");
  } else {
    fputs("<p class=gap>No DPM travel: ", fp);
    lv_html_text(fp, tr->dpm_note);
    fputs("</p>\n", fp);
  }
  fputs("<h2>Torque ripple spectrum</h2>\n", fp);
  lv_html_figure(fp, "ripple-psd.png", "PSD of the torque ripple in the constant-speed stage with the "
                                       "configured orders at the cruise speed (thesis Fig 5.9)");
  fputs("<h2>Spectrograms</h2>\n", fp);
  lv_html_figure(fp, "spectrogram-car.png", "Car acceleration: Burg spectrogram with the natural "
                                            "frequencies (white) and machine excitation frequencies (dashed)");
  lv_html_figure(fp, "spectrogram-cw.png", "Counterweight acceleration, as above (thesis Figs 5.12-5.13)");
  lv_report_ride_html(fp, r);
}

void lv_report_travel_json(lv_json *j, const report *r) {
  const report_travel *tr = &r->travel;
  lv_json_key(j, "simulation");
  if (!tr->done) {
    lv_json_null(j);
    lv_json_kv_string(j, "simulation_skipped", tr->skipped);
  } else {
    lv_json_begin_object(j);
    lv_travel_summary_json(j, &tr->res);
    lv_json_end_object(j);
  }
  lv_json_key(j, "simulation_dpm");
  if (!tr->dpm_done) {
    lv_json_null(j);
  } else {
    lv_json_begin_object(j);
    lv_travel_summary_json(j, &tr->dpm);
    lv_json_end_object(j);
  }
  lv_json_key(j, "ride");
  if (tr->have_ride) {
    lv_json_begin_object(j);
    lv_ride_result_json(j, &tr->ride);
    lv_report_ride_json(j, r, &tr->ride);
    lv_json_end_object(j);
  } else {
    lv_json_null(j);
  }
  lv_report_cases_json(j, r);
}
