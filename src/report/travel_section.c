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
#include "liftvib/identify.h"
#include "liftvib/plot.h"
#include "liftvib/plots.h"
#include "liftvib/signal.h"
#include "report_internal.h"

/* Upper frequency of the spectrograms: chosen with the sweep (report.c, report_fmax), so that
 * the sweep figure covers the same range. */
static double spectrogram_fmax(const report *r) { return r->fmax; }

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

/* The torque ripple in the constant-speed stage as an amplitude spectrum in N m (what ripple
 * data sheets and FEA give: the amplitude of each order), Hann window over the whole stage
 * (lv_identify_harmonics), with the harmonics it finds marked at their scalloping-corrected
 * amplitude and the configured orders at the cruise speed as reference lines. */
static lv_status ripple_spectrum(report *r, lv_error *err) {
  report_travel *tr = &r->travel;
  const lv_travel_result *res = &tr->res;
  const lv_travel_summary *s = &res->summary;
  size_t i0 = (size_t)ceil((s->t_cruise0 - res->t[0]) * res->rate);
  size_t i1 = (size_t)floor((s->t_cruise1 - res->t[0]) * res->rate);
  if (!(s->t_cruise1 > s->t_cruise0) || i1 <= i0 + 64) return LV_OK; /* no cruise: no spectrum */
  double f_top = 0.0;
  for (size_t k = 0; k < tr->n_ripple_lines; k++) f_top = f_top > tr->ripple_hz[k] ? f_top : tr->ripple_hz[k];
  f_top = f_top > 0.0 ? 1.3 * f_top : 100.0;
  lv_identify_harmonic_opts ho;
  lv_identify_harmonic_opts_default(&ho);
  ho.fmax = f_top < 0.5 * res->rate ? f_top : (double)NAN;
  ho.max_harmonics = 12;
  lv_identify_harmonic *h = NULL;
  size_t nh = 0, nf = 0;
  double *f = NULL, *amp = NULL;
  lv_status st = lv_identify_harmonics(res->torque_ripple + i0, i1 - i0, res->rate, &ho,
                                       (double)NAN, (double)NAN, &h, &nh, &f, &amp, &nf, err);
  if (st != LV_OK) return st;
  size_t nshow = 0;
  while (nshow < nf && f[nshow] <= f_top) nshow++;
  lv_figure *fig = lv_figure_create(1, 1, 1200, 700, err);
  if (!fig) st = err ? err->status : LV_ERR_NOMEM;
  if (fig) {
    char title[512];
    snprintf(title, sizeof title, "%s: torque ripple in the constant-speed stage (amplitude "
             "spectrum, Hann, %.2f s)", r->inst->name, (double)(i1 - i0) / res->rate);
    lv_figure_set_title(fig, title);
    lv_panel *p = lv_figure_panel(fig, 0);
    lv_panel_set_labels(p, "frequency (Hz)", "amplitude (N m)", NULL);
    lv_panel_set_logy(p, 1);
    lv_panel_plot(p, f, amp, nshow > 1 ? nshow : nf, "torque ripple");
    for (size_t k = 0; k < tr->n_ripple_lines; k++) {
      lv_line_style ls = {LV_PALETTE(k + 1), LV_LINE_DASHED, 1.0, LV_MARKER_NONE, 0.0, tr->ripple_label[k]};
      lv_panel_vline(p, tr->ripple_hz[k], &ls);
    }
    /* 80 dB below the largest harmonic: the numerical floor below is no ripple */
    double amax = 0.0;
    for (size_t k = 0; k < nshow; k++) amax = fmax(amax, amp[k]);
    /* headroom above for the legend, which then covers no peak */
    if (amax > 0.0) lv_panel_set_ylim(p, 1e-4 * amax, 1e3 * amax);
    /* the harmonics found, largest first (h is sorted by frequency): labels on the largest
     * few that are apart from each other */
    double labelled[6];
    size_t nl = 0;
    for (size_t pass = 0; pass < nh && nl < 6; pass++) {
      size_t best = nh;
      for (size_t k = 0; k < nh; k++) {
        int done = 0;
        for (size_t q = 0; q < nl; q++) done |= fabs(h[k].frequency_hz - labelled[q]) < 0.06 * f_top;
        if (!done && (best == nh || h[k].amplitude > h[best].amplitude)) best = k;
      }
      if (best == nh || h[best].amplitude < 1e-3 * amax) break;
      char lbl[96];
      snprintf(lbl, sizeof lbl, "%.3g N m at %.1f Hz", h[best].amplitude, h[best].frequency_hz);
      lv_panel_text(p, h[best].frequency_hz + 0.01 * f_top, h[best].amplitude, 0.0, lbl);
      labelled[nl++] = h[best].frequency_hz;
    }
    for (size_t k = 0; k < nh; k++) {
      lv_line_style ps = {LV_COLOR_BLACK, LV_LINE_NONE, 1.0, LV_MARKER_CROSS, 1.0,
                          k == 0 ? "harmonics found (window-corrected)" : NULL};
      lv_panel_point(p, h[k].frequency_hz, h[k].amplitude, &ps);
    }
    st = lv_figure_save_png(fig, lv_report_path(r, "ripple-psd.png"), err);
    lv_figure_free(fig);
  }
  free(f), free(amp), free(h);
  return st;
}

static lv_status spectrogram_of(report *r, const double *x, const char *what, const char *column,
                                const char *file,
                                lv_error *err) {
  const lv_travel_result *res = &r->travel.res;
  lv_signal_spec_opts o;
  lv_signal_spec_opts_default(&o); /* Burg, block 200, 90 %, order 150 */
  double f_top = spectrogram_fmax(r);
  o.fmax = f_top < 0.5 * res->rate ? f_top : 0.0;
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
  char title[512];
  snprintf(title, sizeof title, "%s: %s acceleration, simulated travel (Burg, block %zu, overlap %g, order %d)",
           r->inst->name, what, o.block, o.overlap, o.order);
  if (st == LV_OK) st = lv_plot_spectrogram(&s, title, column, &fr, 60.0, lv_report_path(r, file), err);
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
  return lv_galerkin_compare_plot_named(res, labels, 2, r->inst->name, lv_report_path(r, "travel"), err);
}

/* The same travel with the distributed-parameter (Galerkin) rope model with
 * the thesis's two and five terms (elastic modes; the rigid-body coordinate
 * is always in), overlaid on the LPM (thesis Figs 5.10-5.11). A DPM that
 * cannot run is stated, not an error; n = 2 first, as it is the cheaper. */
static lv_status dpm_travel(report *r, lv_error *err) {
  report_travel *tr = &r->travel;
  /* the DPM as the main model: the finer LPM beside it */
  if (!lv_galerkin_supports(r->inst) || tr->res.model == LV_TRAVEL_MODEL_DPM)
    return lpm_fine_travel(r, err);
  static const int n[2] = {2, 5};
  for (int k = 0; k < 2; k++) {
    lv_travel_result *res = k ? &tr->dpm5 : &tr->dpm;
    lv_travel_options o = lv_report_travel_options(r);
    o.model = LV_TRAVEL_MODEL_DPM;
    o.modes = n[k];
    char what[64];
    snprintf(what, sizeof what, "travel simulation, DPM with %d modes", n[k]);
    report_progress_part part = {r, 0.3 + 0.15 * k, 0.45 + 0.15 * k, what};
    o.progress = lv_report_progress_cb;
    o.progress_ctx = &part;
    lv_error e;
    lv_error_clear(&e);
    if (lv_travel_simulate(r->inst, &o, res, &e) == LV_OK) {
      if (k) tr->dpm5_done = 1;
      else tr->dpm_done = 1, tr->dpm_modes = n[k];
    } else {
      lv_travel_result_free(res);
      snprintf(tr->dpm_note, sizeof tr->dpm_note, "DPM with %d modes: %s", n[k], e.message);
    }
  }
  if (!tr->dpm_done) return LV_OK;
  const lv_travel_result *res[3] = {&tr->res, &tr->dpm, &tr->dpm5};
  char l0[64], l1[64], l2[64];
  snprintf(l0, sizeof l0, "LPM N = %d", tr->res.masses);
  snprintf(l1, sizeof l1, "DPM n = %d", tr->dpm_modes);
  snprintf(l2, sizeof l2, "DPM n = %d", n[1]);
  const char *labels[3] = {l0, l1, l2};
  return lv_galerkin_compare_plot_named(res, labels, tr->dpm5_done ? 3 : 2, r->inst->name,
                                        lv_report_path(r, "travel"), err);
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
  st = lv_travel_plot_named(&tr->res, in->name, lv_report_path(r, "travel"), err);
  if (st == LV_OK) st = dpm_travel(r, err);
  lv_report_fraction(r, 0.6, 0.65, 0.0, "spectrograms and ride quality");
  if (st == LV_OK) st = ripple_spectrum(r, err);
  if (st == LV_OK) st = spectrogram_of(r, tr->res.a_car, "car", "a_car", "spectrogram-car.png", err);
  if (st == LV_OK) st = spectrogram_of(r, tr->res.a_cw, "counterweight", "a_cw", "spectrogram-cw.png", err);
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
  if (tr->dpm5_done) lv_travel_result_free(&tr->dpm5);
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
  lv_html_figure(fp, "travel-accel.png", "Car and counterweight accelerations (thesis Figs 5.10-5.11) and, beside them, "
                                         "the vibration: the acceleration minus the travel profile's");
  lv_html_figure(fp, "travel-torque.png", "Machine torque");
  if (tr->dpm_done && tr->fine_lpm) {
    const lv_travel_summary *d = &tr->dpm.summary;
    fprintf(fp, "<p>The distributed-parameter travel model covers plain 1:1 roping only; the "
                "same travel with %d nodes per span instead (the discrete model's convergence): "
                "car acceleration at constant speed %.4g m/s² rms (N = %d: %.4g), counterweight "
                "%.4g m/s² rms (%.4g).</p>\n",
            tr->fine_lpm, d->a_car_rms, tr->res.masses, s->a_car_rms, d->a_cw_rms, s->a_cw_rms);
    lv_html_figure(fp, "travel-compare.png", "Car and counterweight vibration (travel profile "
                                             "removed) of the LPM at two resolutions, and their "
                                             "difference with its rms");
  } else if (tr->dpm_done) {
    const lv_travel_summary *d = &tr->dpm.summary;
    fprintf(fp, "<p>The same travel with the distributed-parameter rope model (Galerkin on %d "
                "tracked elastic stationary modes and the rigid-body coordinate): car acceleration "
                "at constant speed %.4g m/s² rms (LPM %.4g), counterweight %.4g m/s² rms (LPM "
                "%.4g).",
            tr->dpm_modes, d->a_car_rms, s->a_car_rms, d->a_cw_rms, s->a_cw_rms);
    if (tr->dpm5_done)
      fprintf(fp, " With the thesis's five terms (n = 5): car %.4g m/s² rms, counterweight %.4g "
                  "m/s² rms.",
              tr->dpm5.summary.a_car_rms, tr->dpm5.summary.a_cw_rms);
    if (tr->dpm_note[0]) {
      fputs(" Not drawn: ", fp);
      lv_html_text(fp, tr->dpm_note);
    }
    fputs("</p>\n", fp);
    fprintf(fp, "<p>Both models carry the same damping (docs/model-damping.md): the point dampers "
                "and, on the lowest %zu elastic modes of each model's stationary problem at the "
                "current rope lengths, the installation's modal ratio %g in total (the excess over "
                "the point dampers' modal share is added, so no loss is counted twice).</p>\n",
            lv_travel_modal_count(r->inst, (size_t)-1), r->inst->damping.modal_ratio);
    lv_html_figure(fp, "travel-compare.png", "Car and counterweight vibration (travel profile "
                                             "removed) of the LPM and the DPM overlaid (thesis Figs "
                                             "5.10-5.11), and their difference with its rms");
  } else {
    fputs("<p class=gap>No DPM travel: ", fp);
    lv_html_text(fp, tr->dpm_note);
    fputs("</p>\n", fp);
  }
  fputs("<h2>Torque ripple spectrum</h2>\n", fp);
  lv_html_figure(fp, "ripple-psd.png", "Amplitude spectrum (N m) of the torque ripple in the "
                                       "constant-speed stage with the configured orders at the "
                                       "cruise speed (dashed) and the harmonics found (crosses, "
                                       "amplitude corrected for the window; cf. thesis Fig 5.9)");
  fputs("<h2>Spectrograms</h2>\n", fp);
  lv_html_figure(fp, "spectrogram-car.png", "Car acceleration: Burg spectrogram with the natural "
                                            "frequencies (dotted white) and the machine orders at "
                                            "cruise speed (ticks at the frame)");
  lv_html_figure(fp, "spectrogram-cw.png", "Counterweight acceleration, as above (thesis Figs 5.12-5.13)");
  lv_report_ride_html(fp, r);
}

/* key: the travel summary object, or null when the travel did not run */
static void summary_or_null(lv_json *j, const char *key, int done, const lv_travel_result *res) {
  lv_json_key(j, key);
  if (!done) {
    lv_json_null(j);
    return;
  }
  lv_json_begin_object(j);
  lv_travel_summary_json(j, res);
  lv_json_end_object(j);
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
  summary_or_null(j, "simulation_dpm", tr->dpm_done, &tr->dpm);
  summary_or_null(j, "simulation_dpm5", tr->dpm5_done, &tr->dpm5);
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
