/* The report's ride section: the ISO 18738-1 figure and table of the simulated travel in the
 * chosen units, the limits (installation's ride_limits and the options') with the verdict, the
 * note when the jerk is vibration in the low-pass band, and the load cases (empty and full car,
 * up and down) with the worst one named. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "html.h"
#include "liftvib/io.h"
#include "liftvib/ride_plot.h"
#include "report_internal.h"

/* The limits in force: the options' where set, else the installation's. */
static void limits_of(const report *r, double *lim) {
  for (int k = 0; k < LV_RIDE_LIMIT_COUNT; k++)
    lim[k] = r->opt->ride_limits[k] > 0.0 ? r->opt->ride_limits[k] : r->inst->ride_limits[k];
}

lv_status lv_report_ride_figure(report *r, const lv_ride_result *q, const char *file,
                                lv_error *err) {
  double lim[LV_RIDE_LIMIT_COUNT];
  limits_of(r, lim);
  char title[400];
  snprintf(title, sizeof title, "%s: ride quality (ISO 18738-1), simulated travel", r->inst->name);
  return lv_plot_ride(q, r->opt->ride_units, lim, title, lv_report_path(r, file), err);
}

static void value_cell(FILE *fp, const lv_ride_result *q, int k, lv_ride_units u) {
  const double v = lv_ride_value(q, k);
  if (isnan(v)) fputs("<td>n/a</td>", fp);
  else fprintf(fp, "<td class=num>%.4g</td>", v * lv_ride_display_scale(k, u));
}

static const char *const LABELS[LV_RIDE_LIMIT_COUNT] = {
    "vibration max peak-to-peak (constant speed)", "vibration A95 peak-to-peak (constant speed)",
    "vibration max peak-to-peak (whole travel)",   "vibration A95 peak-to-peak (whole travel)",
    "acceleration max",                            "acceleration A95",
    "deceleration max",                            "deceleration A95",
    "jerk max",                                    "speed max",
    "V95",                                         "travel time"};

static void jerk_note(FILE *fp, const report *r, const lv_ride_result *q) {
  const double jr = lv_ride_jerk_ratio(q, r->inst->travel.jerk);
  if (!(jr > LV_RIDE_JERK_VIBRATION_FACTOR)) return;
  fprintf(fp, "<p>The maximum jerk, %.3g m/s³, is %.3g times the motion profile's %g m/s³: it is "
              "the car's vibration in the 10 Hz low-pass band of the standard's processing (the "
              "low-pass keeps vibration below 10 Hz and part of it above in the jerk), not the "
              "motion profile. Criterion: jerk above %.1f times the profile's "
              "(docs/ride-quality.md, \"Jerk\").</p>\n",
          q->jerk_max, jr, r->inst->travel.jerk, LV_RIDE_JERK_VIBRATION_FACTOR);
}

void lv_report_ride_html(FILE *fp, const report *r) {
  const report_travel *tr = &r->travel;
  const lv_ride_units u = r->opt->ride_units;
  fputs("<h2>Ride quality (ISO 18738-1)</h2>\n", fp);
  if (!tr->have_ride) {
    fputs("<p class=gap>No ride-quality values: ", fp);
    lv_html_text(fp, tr->ride_error);
    fputs("</p>\n", fp);
    return;
  }
  const lv_ride_result *q = &tr->ride;
  lv_html_figure(fp, "ride.png", "Wk-weighted car acceleration with the regions, the maximum "
                                 "and A95 peak-to-peak and the limits; the 10 Hz low-passed "
                                 "acceleration, jerk and speed");
  double lim[LV_RIDE_LIMIT_COUNT];
  limits_of(r, lim);
  lv_ride_check_row rows[LV_RIDE_LIMIT_COUNT];
  int verdict;
  const size_t nrows = lv_ride_check(q, lim, rows, &verdict);
  fputs("<table><tr><th>value</th><th>simulated</th><th>unit</th><th>limit</th><th>verdict</th>"
        "</tr>\n", fp);
  for (int k = 0; k < LV_RIDE_LIMIT_COUNT; k++) {
    fprintf(fp, "<tr><td>%s</td>", LABELS[k]);
    value_cell(fp, q, k, u);
    fprintf(fp, "<td>%s</td>", lv_ride_display_unit(k, u));
    if (lim[k] > 0.0) {
      const double v = lv_ride_value(q, k);
      fprintf(fp, "<td class=num>%.4g</td><td>%s</td></tr>\n", lim[k] * lv_ride_display_scale(k, u),
              isnan(v) ? "n/a" : v <= lim[k] ? "pass" : "<b>fail</b>");
    } else {
      fputs("<td>-</td><td>-</td></tr>\n", fp);
    }
  }
  fputs("</table>\n", fp);
  if (nrows)
    fprintf(fp, "<p><b>Verdict: %s</b> against %zu limit(s) (installation's ride_limits and the "
                "report's --limit).</p>\n",
            verdict < 0 ? "n/a" : verdict ? "pass" : "fail", nrows);
  else
    fputs("<p>No limits set (ride_limits in the installation, or report --limit).</p>\n", fp);
  if (isnan(q->vibration_max_pk_pk) && q->has_constant_speed)
    fputs("<p>n/a: the weighted vibration at constant speed stays below the 0.005 m/s² "
          "zero-crossing hysteresis, so no half-period counts.</p>\n", fp);
  jerk_note(fp, r, q);
  fputs("<p>Regions are found from the signal itself; definitions in the liftvib "
        "documentation (docs/ride-quality.md).</p>\n", fp);
  if (r->n_cases == 0) return;
  fputs("<h2>Load cases</h2>\n<p>Each case is the report's travel (the same model, --model, "
        "and options) with the car mass and the direction changed.</p>\n"
        "<table><tr><th>case</th><th>car mass (kg)</th><th>model</th>", fp);
  static const int cols[6] = {0, 1, 2, 4, 6, 8};
  for (int c = 0; c < 6; c++)
    fprintf(fp, "<th>%s (%s)</th>", LABELS[cols[c]], lv_ride_display_unit(cols[c], u));
  fputs("<th>verdict</th></tr>\n", fp);
  for (int i = 0; i < r->n_cases; i++) {
    const report_case *c = &r->cases[i];
    fprintf(fp, "<tr><td>%s%s</td><td class=num>%g</td><td>%s</td>", c->label,
            i == r->worst_case ? " (worst)" : "", c->car_mass, c->done ? c->model : "-");
    if (!c->have_ride) {
      fputs("<td colspan=8>", fp);
      lv_html_text(fp, c->error);
      fputs("</td></tr>\n", fp);
      continue;
    }
    for (int k = 0; k < 6; k++) value_cell(fp, &c->ride, cols[k], u);
    fprintf(fp, "<td>%s</td></tr>\n", c->verdict < 0 ? "-" : c->verdict ? "pass" : "fail");
  }
  fputs("</table>\n", fp);
  if (r->worst_case >= 0)
    fprintf(fp, "<p>Worst case: <b>%s</b> (a case failing a limit before one passing; among "
                "these the largest maximum peak-to-peak of the weighted vibration over the whole "
                "travel).</p>\n", r->cases[r->worst_case].label);
  for (int i = 0; i < r->n_cases; i++) {
    const report_case *c = &r->cases[i];
    if (!c->have_ride) continue;
    char file[64], cap[128];
    snprintf(file, sizeof file, "case-%s-ride.png", c->name);
    snprintf(cap, sizeof cap, "Ride quality, %s (%s)", c->label, c->model);
    lv_html_figure(fp, file, cap);
    snprintf(file, sizeof file, "case-%s-accel.png", c->name);
    snprintf(cap, sizeof cap, "Car and counterweight accelerations, %s", c->label);
    lv_html_figure(fp, file, cap);
  }
}

void lv_report_ride_json(lv_json *j, const report *r, const lv_ride_result *q) {
  double lim[LV_RIDE_LIMIT_COUNT];
  limits_of(r, lim);
  lv_ride_check_row rows[LV_RIDE_LIMIT_COUNT];
  int verdict;
  const size_t n = lv_ride_check(q, lim, rows, &verdict);
  lv_ride_check_json(j, rows, n, verdict);
  lv_json_key(j, "jerk_over_profile");
  lv_json_number_or_null(j, lv_ride_jerk_ratio(q, r->inst->travel.jerk));
}

/* One case: the installation with the car mass and the direction of travel changed. */
static lv_status run_case(report *r, report_case *c, int i, double mass, int down, lv_error *err) {
  lv_installation in = *r->inst;
  in.car.mass = mass;
  if (down) {
    in.travel.from_car_rope = r->inst->travel.to_car_rope;
    in.travel.to_car_rope = r->inst->travel.from_car_rope;
  }
  c->car_mass = mass;
  lv_travel_options o = lv_report_travel_options(r);
  /* the cases share the end of the travel step, after the main runs (travel_section.c) */
  report_progress_part part = {r, 0.65 + 0.0875 * i, 0.65 + 0.0875 * (i + 1), c->label};
  o.progress = lv_report_progress_cb;
  o.progress_ctx = &part;
  lv_travel_result res;
  lv_error e;
  lv_error_clear(&e);
  if (lv_travel_simulate(&in, &o, &res, &e) != LV_OK) {
    lv_travel_result_free(&res);
    snprintf(c->error, sizeof c->error, "%s", e.message);
    return LV_OK; /* stated in the table */
  }
  c->done = 1;
  c->a_car_rms = res.summary.a_car_rms;
  c->model_id = res.model;
  if (res.model == LV_TRAVEL_MODEL_DPM) snprintf(c->model, sizeof c->model, "DPM n = %d", res.modes);
  else snprintf(c->model, sizeof c->model, "LPM N = %d", res.masses);
  char prefix[96];
  snprintf(prefix, sizeof prefix, "case-%s", c->name);
  lv_status st = lv_travel_plot(&res, lv_report_path(r, prefix), err);
  lv_ride_options ro;
  lv_ride_options_default(&ro);
  ro.remove_offset = 0;
  ro.t0 = res.t[0];
  ro.keep_signals = 1;
  if (st == LV_OK) {
    c->have_ride = lv_ride_evaluate(res.a_car, res.n, res.rate, &ro, &c->ride, &e) == LV_OK;
    if (!c->have_ride) snprintf(c->error, sizeof c->error, "%s", e.message);
  }
  if (st == LV_OK && c->have_ride) {
    char file[96];
    snprintf(file, sizeof file, "case-%s-ride.png", c->name);
    double lim[LV_RIDE_LIMIT_COUNT];
    limits_of(r, lim);
    lv_ride_check_row rows[LV_RIDE_LIMIT_COUNT];
    lv_ride_check(&c->ride, lim, rows, &c->verdict);
    char title[400];
    snprintf(title, sizeof title, "%s: ride quality, %s", r->inst->name, c->label);
    st = lv_plot_ride(&c->ride, r->opt->ride_units, lim, title, lv_report_path(r, file), err);
  }
  lv_travel_result_free(&res);
  return st;
}

lv_status lv_report_cases(report *r, lv_error *err) {
  r->worst_case = -1;
  if (!(r->opt->rated_load > 0.0)) return LV_OK;
  static const char *const names[4] = {"empty-up", "empty-down", "full-up", "full-down"};
  static const char *const labels[4] = {"empty car, up", "empty car, down", "full car, up",
                                        "full car, down"};
  double worst = -1.0;
  int worst_fails = 0;
  for (int i = 0; i < 4; i++) {
    report_case *c = &r->cases[i];
    memset(c, 0, sizeof *c);
    snprintf(c->name, sizeof c->name, "%s", names[i]);
    snprintf(c->label, sizeof c->label, "%s", labels[i]);
    c->verdict = -1;
    r->n_cases = i + 1;
    const double mass = r->inst->car.mass + (i >= 2 ? r->opt->rated_load : 0.0);
    lv_status st = run_case(r, c, i, mass, i % 2, err);
    if (st != LV_OK) return st;
    /* failing a limit is worse than passing; then the larger whole-travel max pk-pk */
    const int fails = c->verdict == 0;
    const double v = c->have_ride ? c->ride.vibration_travel_max_pk_pk : (double)NAN;
    if (c->have_ride && !isnan(v) && (fails > worst_fails || (fails == worst_fails && v > worst))) {
      worst = v;
      worst_fails = fails;
      r->worst_case = i;
    }
    if ((st = lv_interrupt_check("the report", err)) != LV_OK) return st;
  }
  return LV_OK;
}

void lv_report_cases_json(lv_json *j, const report *r) {
  lv_json_key(j, "load_cases");
  lv_json_begin_array(j);
  for (int i = 0; i < r->n_cases; i++) {
    const report_case *c = &r->cases[i];
    lv_json_begin_object(j);
    lv_json_kv_string(j, "case", c->name);
    lv_json_kv_number(j, "car_mass", c->car_mass);
    lv_json_key(j, "model"); /* "lpm" or "dpm", null when the case did not run */
    if (c->done) lv_json_string(j, lv_travel_model_name(c->model_id));
    else lv_json_null(j);
    lv_json_kv_bool(j, "worst", i == r->worst_case);
    lv_json_key(j, "ride");
    if (c->have_ride) {
      lv_json_begin_object(j);
      lv_ride_result_json(j, &c->ride);
      lv_json_end_object(j);
    } else {
      lv_json_null(j);
      lv_json_kv_string(j, "error", c->error);
    }
    lv_json_end_object(j);
  }
  lv_json_end_array(j);
}

void lv_report_cases_free(report *r) {
  for (int i = 0; i < r->n_cases; i++)
    if (r->cases[i].have_ride) lv_ride_result_free(&r->cases[i].ride);
  r->n_cases = 0;
}
