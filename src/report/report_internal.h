/* Internal: the state of one report run, shared by its sections. */
#ifndef LIFTVIB_REPORT_INTERNAL_H
#define LIFTVIB_REPORT_INTERNAL_H

#include <stdio.h>

#include "liftvib/json.h"
#include "liftvib/modal.h"
#include "liftvib/report.h"
#include "liftvib/resonance.h"
#include "liftvib/ride.h"
#include "liftvib/travel.h"

typedef struct {
  double car_rope, cw_rope;
  lv_modes dpm, lpm;
  lv_network net;
} report_position;

/* The simulated travel and what is read from it. */
typedef struct {
  int done;                 /* the simulation ran */
  char skipped[256];        /* why not, when !done */
  lv_travel_result res;
  int dpm_done;             /* the DPM (Galerkin) travel ran */
  int dpm_modes;            /* its number of elastic modes (2) */
  int dpm5_done;            /* the DPM travel with the thesis's five terms ran (in dpm5) */
  int fine_lpm;             /* instead of the DPM (reevings it does not cover): the N of a
                               finer LPM in tr->dpm, 0 when the DPM ran */
  char dpm_note[LV_ERROR_MSG_MAX + 64]; /* why fewer modes or none */
  lv_travel_result dpm;
  lv_travel_result dpm5;
  int have_ride;
  lv_ride_result ride;
  char ride_error[LV_ERROR_MSG_MAX];
  double *resonance_accel;  /* [n_resonances] car acceleration amplitude, m/s^2 (NaN: none) */
  size_t n_ripple_lines;
  double ripple_hz[64];     /* ripple frequencies at the cruise speed */
  char ripple_label[64][48];
} report_travel;

/* One load case (ride_section.c): empty or full car, up or down. */
typedef struct {
  char name[32], label[64];
  int done;
  char error[LV_ERROR_MSG_MAX];
  double car_mass;
  char model[32]; /* the travel model that ran it: "DPM n = 2", "LPM N = 1" */
  lv_travel_model model_id;
  lv_ride_result ride;
  int have_ride;
  double a_car_rms;
  int verdict;
} report_case;

typedef struct {
  const lv_installation *inst;
  const lv_report_options *opt;
  const char *dir;
  char path[4096];
  double from, to; /* car-side rope lengths of the travel */
  lv_sweep sweep[2];
  double fmax; /* upper end of the spectrograms and of the sweep figure (Hz); 0: no travel */
  report_position pos[3];
  lv_resonance_map map;
  int have_map;
  report_travel travel;
  report_case cases[4];
  int n_cases, worst_case; /* worst_case: index, -1 none */
  /* progress: the current share [prog_lo, prog_hi] of the whole and its title */
  double prog_lo, prog_hi;
  char prog_what[160];
} report;

/* Progress inside the current step: its part [a, b] (fractions of the step) is fraction f done,
 * titled what (NULL: the step's title). */
void lv_report_fraction(report *r, double a, double b, double f, const char *what);
/* A travel or sweep progress callback (ctx: report_progress_part) for lv_report_fraction. */
typedef struct {
  report *r;
  double a, b;
  const char *what;
} report_progress_part;
void lv_report_progress_cb(void *ctx, double f);

/* DIR/file (a buffer inside r, valid until the next call). */
const char *lv_report_path(report *r, const char *file);

/* The travel section: simulation, figures, ride values, resonance amplitudes. */
lv_status lv_report_travel(report *r, lv_error *err);
void lv_report_travel_html(FILE *fp, const report *r);
void lv_report_travel_json(lv_json *j, const report *r);
void lv_report_travel_free(report *r);

/* The travel options of the report's simulations (model, N, rate from the options). */
lv_travel_options lv_report_travel_options(const report *r);
/* The ride section (ride_section.c): figure, table in the chosen units, limits, verdict, the
 * jerk note, and the load cases. */
lv_status lv_report_ride_figure(report *r, const lv_ride_result *q, const char *file,
                                lv_error *err);
void lv_report_ride_html(FILE *fp, const report *r);
void lv_report_ride_json(lv_json *j, const report *r, const lv_ride_result *q);
lv_status lv_report_cases(report *r, lv_error *err);
void lv_report_cases_json(lv_json *j, const report *r);
void lv_report_cases_free(report *r);

#endif
