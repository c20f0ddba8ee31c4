/* Identification from measurements (thesis chapter 6): rope EA from suspended-mass tests, damping
 * from free decays, sheave friction, machine torque from phase currents with its ripple
 * harmonics, and the import of measured CSV recordings (column mapping and units).
 *
 * Plain arrays in, plain structs out; SI units. Methods, derivations and file formats are in
 * docs/measurements.md. */
#ifndef LIFTVIB_IDENTIFY_H
#define LIFTVIB_IDENTIFY_H

#include <stddef.h>

#include "liftvib/csv.h"
#include "liftvib/signal.h"
#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------- rope with a suspended mass (EA) */

/* A rope of length l, linear density mu, fixed at the top through a termination of stiffness
 * k_t (N/m; INFINITY = rigid), carrying a point mass m at the bottom. With gamma = omega
 * sqrt(mu / EA), the first mode satisfies
 *   gamma l + atan(EA gamma / k_t) = atan(mu / (m gamma)),
 * which for k_t = INFINITY is beta tan(beta) = mu l / m with beta = gamma l (eq 6.1 corrected),
 * f = beta / (2 pi l) sqrt(EA / mu). */

/* The first root beta in (0, pi/2) of beta tan(beta) = q, q > 0 (Newton, to machine precision). */
lv_status lv_identify_rod_beta(double q, double *beta, lv_error *err);
/* First natural frequency (Hz) of the rope-mass system above. */
lv_status lv_identify_rod_frequency(double ea, double mu, double length, double mass,
                                    double k_term, double *f, lv_error *err);
/* EA (N) that gives the measured first frequency f (Hz). Rigid termination: exactly
 * EA = mu (2 pi l f / beta)^2. Finite k_term: by bracketing and Brent's method; LV_ERR_NUMERIC
 * when no EA can reach f (the termination alone is too soft). */
lv_status lv_identify_rod_ea(double f, double mu, double length, double mass, double k_term,
                             double *ea, lv_error *err);

typedef struct {
  double mass;          /* kg */
  double length;        /* m */
  double frequency;     /* Hz, measured first natural frequency */
  double damping_ratio; /* -, NAN when not measured */
} lv_identify_ea_row;

/* A fitted straight line y = a + b x with standard errors. */
typedef struct {
  double a, b;       /* intercept, slope */
  double a_se, b_se; /* standard errors (NAN with fewer than 3 points) */
  double rms;        /* rms residual, in units of y */
} lv_identify_line;

typedef struct {
  size_t n;
  double *axial_stiffness; /* EA per row, rigid termination, N (malloc'd) */
  double *tension;         /* mean static rope tension per row, (m + mu l / 2) g, N */
  double ea_mean, ea_std;  /* over the rows, N */
  lv_identify_line linear; /* EA = a + b T (N, N/N) */
  lv_identify_line power;  /* ln EA = a + b ln T: EA = e^a T^b */
  /* Termination compliance (computed when requested and the lengths differ): */
  int has_termination;
  /* (i) constant EA and termination stiffness, fitted to all frequencies */
  double term_ea, term_ea_se, term_k, term_k_se, term_rms_rel; /* N, N, N/m, N/m, - */
  /* (ii) EA = a + b T with a common termination stiffness */
  double term_lin_a, term_lin_a_se, term_lin_b, term_lin_b_se, term_lin_k, term_lin_k_se,
      term_lin_rms_rel;
  double rigid_rms_rel;  /* rms relative frequency residual of the rigid linear fit */
  double *ea_corrected;  /* EA per row with the fitted k_t of (ii) (NULL without) */
} lv_identify_ea_result;

/* EA per row and the fits. mu > 0 (kg/m), gravity > 0; with_termination nonzero requests the
 * termination fits (needs >= 3 rows and at least two different lengths). */
lv_status lv_identify_ea(const lv_identify_ea_row *rows, size_t n, double mu, double gravity,
                         int with_termination, lv_identify_ea_result *res, lv_error *err);
void lv_identify_ea_result_free(lv_identify_ea_result *res);

/* Reads a table with columns mass, length, frequency and optional damping_ratio (a fraction;
 * or damping_percent in %). *rows is malloc'd. */
lv_status lv_identify_ea_read(const char *path, lv_identify_ea_row **rows, size_t *n,
                              lv_error *err);
/* The same from a table already read (columns in SI; any recording format, e.g. MAT through
 * lv_recording_read): each of mass, length, frequency must lie in (0, 1e6 kg], (0, 1e4 m],
 * (0, 1e5 Hz] (bad input naming `path`, the column as key and the row otherwise). */
lv_status lv_identify_ea_rows(const lv_table *t, const char *path, lv_identify_ea_row **rows,
                              size_t *n, lv_error *err);

/* ------------------------------------------------------------------- free decay */

typedef struct {
  double from, to;    /* s from the first sample; NAN: from the largest peak to the end */
  double fmin, fmax;  /* Hz, band searched for the spectral peak; NAN: 0.5 Hz .. fs/2 (or the
                         band where the spectrum is evaluated after decimation) */
  int burg_order;     /* AR order of the Burg spectrum (default 20) */
  int bandpass;       /* nonzero (default): band-pass [f/1.6, 1.6 f] before the damping fits */
  double floor;       /* peaks below floor * largest peak end the decrement fit (default 0.05) */
} lv_identify_decay_opts;

void lv_identify_decay_opts_default(lv_identify_decay_opts *o);

typedef struct {
  double frequency_hz;         /* damped frequency: slope of the analytic signal's phase */
  double burg_frequency_hz;    /* peak of the Burg spectrum of the window (locates the mode;
                                  biased by up to a few per cent for a decaying signal) */
  double natural_frequency_hz; /* frequency_hz / sqrt(1 - zeta^2) */
  double peak_frequency_hz;    /* 1 / mean period between the decrement peaks */
  double zeta_logdec;          /* from the log-linear fit over the peaks */
  double zeta_logdec_std;      /* standard deviation of the per-cycle values (eq 5.52) */
  double zeta_envelope;        /* from the Hilbert envelope fit */
  double zeta_envelope_se;     /* standard error of that fit */
  double damping_ratio;        /* mean of the two estimates */
  double spread;               /* |zeta_logdec - zeta_envelope| */
  size_t n_peaks;              /* peaks used by the decrement */
  double t_from, t_to;         /* window used, s from the first sample */
  int decimation;              /* factor used before the Burg spectrum */
} lv_identify_decay_result;

/* Frequency and damping of the dominant mode of a free decay x[0..n-1] sampled at fs: the Burg
 * spectrum of the window locates the mode, a zero-phase band-pass [f/1.6, 1.6 f] isolates it,
 * then the decrement over the positive peaks, a line fitted to ln |analytic signal| and one
 * fitted to its unwrapped phase give zeta and the damped frequency. */
lv_status lv_identify_decay(const double *x, size_t n, double fs,
                            const lv_identify_decay_opts *opts, lv_identify_decay_result *res,
                            lv_error *err);

/* Equivalent viscous guide damper c = 2 zeta omega m (eq 5.53), omega = 2 pi f. */
double lv_identify_guide_damper(double zeta, double f_hz, double mass);

/* --------------------------------------------------------------- sheave friction */

typedef struct {
  double sheave_damper;   /* c_sh, kg/s at the sheave rim */
  double total_rim;       /* <tau omega> / (<omega^2> r^2), kg/s */
  double mean_torque;     /* N m */
  double mean_speed;      /* rad/s */
  size_t n;               /* samples used */
} lv_identify_friction_result;

/* Eq 6.2 generalised by the power balance of a constant-speed run with balanced masses:
 * tau omega = c_sh (omega r)^2 + (c_car + c_cw) v^2, v = omega r / roping, so
 * c_sh = <tau omega> / (<omega^2> r^2) - (c_car + c_cw) / roping^2. static_torque (N m) is
 * subtracted from tau first (0 for balanced masses). */
lv_status lv_identify_friction(const double *torque, const double *omega, size_t n,
                               double radius, int roping, double c_car, double c_cw,
                               double static_torque, lv_identify_friction_result *res,
                               lv_error *err);

/* ------------------------------------------ running resistance: Coulomb and viscous */

typedef struct {
  double coulomb_force;   /* N: the bodies' constant guide friction together (car + counterweight),
                             as forces on bodies moving at the car speed omega r / roping */
  double coulomb_torque;  /* N m at the shaft: coulomb_force r / roping */
  double viscous_rim;     /* kg/s: all viscous losses as one damper at the sheave rim
                             (c_sh + (c_car + c_cw) / roping^2) */
  double sheave_damper;   /* viscous_rim - (c_car + c_cw) / roping^2 with the given guides */
  double rms_residual;    /* N m, of the fit over the runs (0 for two runs) */
  size_t n_runs;
} lv_identify_resistance_result;

/* Running resistance from n >= 2 constant-speed runs at two or more speeds (docs/measurements.md,
 * "Running resistance"): per run i its mean shaft speed omega[i] (rad/s, sign = direction) and
 * its mean torque minus the static out-of-balance torque at the run's mean position,
 * dtau[i] (N m). The power balance at constant speed, tau omega = F0 |v| + c (omega r)^2 with
 * v = omega r / roping, gives dtau = (F0 r / roping) sgn(omega) + c r^2 omega: a linear least
 * squares in (F0, c). LV_ERR_INPUT when fewer than two runs, a speed is zero or not finite, or
 * the runs do not separate the two terms (all at the same |omega|: sgn(omega) and omega are
 * then proportional; the speeds must differ by at least 5 %). */
lv_status lv_identify_running_resistance(const double *omega, const double *dtau, size_t n,
                                         double radius, int roping, double c_car, double c_cw,
                                         lv_identify_resistance_result *res, lv_error *err);

/* The constant-speed stage of a run: the longest run of samples where the speed, low-passed
 * at 2 Hz (zero phase), stays within tol (fraction, e.g. 0.03) of its largest magnitude.
 * Returns [*i0, *i1) ; LV_ERR_INPUT when the record is shorter than 1 s or never moves. */
lv_status lv_identify_constant_speed(const double *omega, size_t n, double fs, double tol,
                                     size_t *i0, size_t *i1, lv_error *err);

/* ------------------------------------------------------------ torque from currents */

/* Amplitude-invariant Clarke transform: alpha = (2/3)(a - (b + c)/2), beta = (b - c)/sqrt(3). */
void lv_identify_clarke(double a, double b, double c, double *alpha, double *beta);

/* Phase of the current space vector, atan2(beta, alpha), unwrapped (continuous), rad. */
lv_status lv_identify_current_angle(const double *ia, const double *ib, const double *ic,
                                    size_t n, double *psi, lv_error *err);

/* Shaft angle by the trapezoid rule from the speed, starting at 0 (rad). */
void lv_identify_integrate_speed(const double *omega, size_t n, double fs, double *theta);

/* Park transform of the series at the electrical angles theta_s: i_d, i_q (A). */
void lv_identify_park(const double *ia, const double *ib, const double *ic,
                      const double *theta_s, size_t n, double *i_d, double *i_q);

/* Angle offset phi to add to theta_s so that the mean of i_d is zero and the mean of i_q has
 * the sign `sign` (+1 or -1): phi = arg(sum (i_d + j i_q)) - sign pi / 2 at offset 0. The
 * field-oriented control of a surface PMSM holds i_d* = 0, which makes this the calibration
 * of an encoder whose zero is unknown. */
double lv_identify_angle_offset(const double *i_d, const double *i_q, size_t n, int sign);

/* One harmonic found in a spectrum. */
typedef struct {
  double frequency_hz;
  double amplitude;         /* of the sinusoid, same unit as the signal */
  double order_electrical;  /* frequency / electrical frequency */
  double order_mechanical;  /* frequency / shaft rotation frequency */
} lv_identify_harmonic;

typedef struct {
  double fmin, fmax;      /* Hz, band searched (defaults 0 .. fs/2: NAN) */
  double snr;             /* a peak must exceed snr times the median amplitude (default 10) */
  double min_amplitude;   /* absolute threshold (default 0) */
  double rel_amplitude;   /* and this fraction of the largest peak (default 1e-3: 60 dB) */
  size_t max_harmonics;   /* keep the largest this many (default 30) */
} lv_identify_harmonic_opts;

void lv_identify_harmonic_opts_default(lv_identify_harmonic_opts *o);

/* Harmonics of x[0..n-1] (fs Hz): linear trend removed, periodic Hann window, one FFT over the
 * whole record; local maxima above the thresholds (and not a side lobe within 6 bins of a peak
 * 26 dB larger) are refined by the exact Hann two-bin interpolation (frequency offset
 * delta = (2 r - 1) / (r + 1), r the ratio of the larger neighbour to the peak bin) and their
 * amplitude corrected for the scalloping loss sinc(delta) / (1 - delta^2). Orders are
 * computed with the given electrical and mechanical frequencies (Hz; NAN gives NAN orders).
 * *out is malloc'd, sorted by frequency. Optional spectrum output: *freq, *amp (malloc'd,
 * *nf bins) when not NULL. */
lv_status lv_identify_harmonics(const double *x, size_t n, double fs,
                                const lv_identify_harmonic_opts *opts, double f_electrical,
                                double f_mechanical, lv_identify_harmonic **out, size_t *count,
                                double **freq, double **amp, size_t *nf, lv_error *err);

/* The whole torque analysis of a recording (`liftvib torque`): shaft angle from the source,
 * torque sign, angle offset, Park transform, torque = K_t i_q, the constant-speed stage and
 * the ripple harmonics there. */
typedef enum {
  LV_IDENTIFY_ANGLE_CURRENTS = 0, /* phase of the current space vector (i_d = 0 assumed) */
  LV_IDENTIFY_ANGLE_ENCODER,      /* aux: shaft angle, rad */
  LV_IDENTIFY_ANGLE_SPEED         /* aux: shaft speed, rad/s, integrated from 0 */
} lv_identify_angle_source;

typedef struct {
  lv_identify_angle_source source;
  const double *aux;        /* the encoder angle or speed (n values), NULL for CURRENTS */
  int pole_pairs;           /* > 0 */
  double torque_constant;   /* K_t, N m/A */
  int torque_sign;          /* +1 or -1; 0: the sign of static_unbalance, or of the mean
                               speed when it is 0 */
  double static_unbalance;  /* car minus counterweight mass, kg */
  int auto_offset;          /* ENCODER / SPEED: calibrate the offset on mean i_d = 0 */
  double angle_offset;      /* rad added to p theta_m when !auto_offset */
  double t0;                /* time of the first sample, s */
  double from, to;          /* stage in the record's time (s); NAN (both): detected, speed
                               within 3 % of its maximum, at least 0.5 s */
  lv_identify_harmonic_opts harmonics;
  int keep_spectrum;        /* nonzero: the ripple amplitude spectrum in the result */
} lv_identify_torque_opts;

/* SPEED source, auto offset, sign from the unbalance (0 kg: from the speed), no stage, the
 * harmonic defaults; pole_pairs and torque_constant must be set. */
void lv_identify_torque_opts_default(lv_identify_torque_opts *o);

typedef struct {
  size_t n;
  double *t, *theta_e, *omega, *i_d, *i_q, *torque; /* n values each (malloc'd) */
  double angle_offset;      /* rad, used (0 for CURRENTS) */
  int torque_sign;          /* used */
  size_t i0, i1;            /* the stage [i0, i1) */
  double shaft_speed;       /* mean over the stage, rad/s */
  double mechanical_hz, electrical_hz, mean_torque, ripple_rms;
  lv_identify_harmonic *harmonics; /* sorted by frequency (malloc'd) */
  size_t n_harmonics;
  double *spectrum_f, *spectrum_amp; /* keep_spectrum: n_spectrum bins (malloc'd) */
  size_t n_spectrum;
} lv_identify_torque_result;

/* Runs the analysis on the phase currents ia, ib, ic (A, n samples at fs Hz). LV_ERR_INPUT
 * when from/to hold fewer than 16 samples or the detected stage lasts under 0.5 s. */
lv_status lv_identify_torque_run(const double *ia, const double *ib, const double *ic, size_t n,
                                 double fs, const lv_identify_torque_opts *o,
                                 lv_identify_torque_result *r, lv_error *err);
void lv_identify_torque_result_free(lv_identify_torque_result *r);

/* ------------------------------------------------- measured against simulated */

/* One side of a comparison (`liftvib compare`): a uniformly sampled signal. */
typedef struct {
  const char *name;      /* for messages (the file) */
  const double *t, *x;   /* n time stamps (s) and values */
  size_t n;
  double fs;             /* Hz */
  const double *motion;  /* speed-like column for the alignment (NULL: the signal itself) */
} lv_identify_compare_signal;

typedef enum { LV_IDENTIFY_ALIGN_MOTION = 0, LV_IDENTIFY_ALIGN_SHIFT } lv_identify_align;

typedef struct {
  double highpass;       /* Hz, zero-phase 4-pole Butterworth; 0: none (default 1) */
  lv_identify_align align;
  double shift;          /* ALIGN_SHIFT: the measured time is shifted by this, s */
  double fmax;           /* Hz; 0: min(128, Nyquist) */
  const double *edges;   /* band edges, Hz, increasing */
  size_t n_edges;
} lv_identify_compare_opts;

typedef struct {
  double low_hz, high_hz, rms_measured, rms_simulated, ratio; /* ratio NAN when rms_measured is 0 */
} lv_identify_band_rms;

typedef struct {
  double frequency_measured_hz, level_measured_db;
  double frequency_simulated_hz, level_simulated_db; /* NAN when unmatched */
} lv_identify_peak_pair;

typedef struct {
  double start[2];       /* start of motion, measured and simulated, s */
  double from, to;       /* the common span in aligned time (from the start of motion) */
  double fmax;           /* Hz used */
  double *y[2];          /* the filtered signals (malloc'd) */
  double *f[2], *psd[2]; /* Welch PSDs over the common span (malloc'd) */
  size_t nf[2];
  lv_identify_band_rms *bands;  /* malloc'd */
  size_t n_bands;
  lv_identify_peak_pair *peaks; /* the measured peaks, each with its match (malloc'd) */
  size_t n_peaks;
} lv_identify_compare_result;

void lv_identify_compare_opts_default(lv_identify_compare_opts *o);

/* Both signals high-pass filtered alike, aligned at their start of motion (the motion series
 * above 2 % of its maximum; without one, where the 5 Hz low-passed signal departs from its
 * first value by 10 % of its largest departure) or by the given shift, Welch PSDs over the
 * common span (segments of about 4 s), band RMS over [edges[k], edges[k+1]) up to fmax and
 * spectral peaks (local maxima over +-1 Hz, 10 dB above the band's median, the 16 strongest)
 * of the measured PSD matched to the nearest simulated one within max(3 bins, 5 %). */
lv_status lv_identify_compare(const lv_identify_compare_signal *measured,
                              const lv_identify_compare_signal *simulated,
                              const lv_identify_compare_opts *o, lv_identify_compare_result *r,
                              lv_error *err);
void lv_identify_compare_result_free(lv_identify_compare_result *r);

/* Burg spectrogram up to fmax of a filtered signal y in dB, its times from the start of
 * motion (t0 the first time stamp); *zmax is raised to the largest finite level. */
lv_status lv_identify_compare_spectrogram(const double *y, size_t n, double fs, double t0,
                                          double start, double fmax, lv_signal_spectrogram *sp,
                                          double *zmax, lv_error *err);

/* ------------------------------------------------------------ measurement import */

/* Canonical signal names of a measurement (SI after conversion):
 *   a_car, a_cw, a_sheave (m/s^2), omega_m (rad/s), theta_m (rad), v_car (m/s),
 *   i_a, i_b, i_c (A), torque (N m); others are passed through with their unit factor. */
#define LV_IDENTIFY_MAP_MAX 32

typedef struct {
  char name[64];    /* canonical name in the output table */
  char column[128]; /* column of the recording */
  double scale;     /* SI value = scale * (raw - offset), from the unit and an extra factor */
  double offset;    /* raw units */
  int unit_given;   /* nonzero: the mapping named a unit (it overrides the file's unit label) */
} lv_identify_map_entry;

typedef struct {
  char time_column[128]; /* "" when the sampling rate is given */
  double time_scale;     /* to seconds (1, 1e-3 for ms) */
  double fs;             /* Hz, 0 when a time column is used */
  size_t n;
  lv_identify_map_entry entry[LV_IDENTIFY_MAP_MAX];
  char file[1024];       /* recording named in the YAML description ("" when none) */
  int time_unit_given;   /* nonzero: time_scale was set (overrides the file's time unit) */
} lv_identify_map;

void lv_identify_map_init(lv_identify_map *m);
/* Factor to SI of a unit name: m/s2 (m/s^2), mm/s2, g, rad/s, rpm, rps, Hz (rev/s), rad, deg,
 * rev, A, mA, kA, N m (Nm), kN m, m, mm, m/s, mm/s, s, ms, 1. LV_ERR_INPUT for others. */
lv_status lv_identify_unit_factor(const char *unit, double *factor, lv_error *err);
/* Adds "name=column[:unit][*scale]" (e.g. "a_car=Acc1:g", "omega_m=Enc:rpm*-1"). */
lv_status lv_identify_map_add_spec(lv_identify_map *m, const char *spec, lv_error *err);
/* Reads a YAML description (docs/measurements.md): time_column/time_unit or sampling_rate,
 * optional file (relative to the YAML file), and columns: {name: {column, unit, scale,
 * offset}} (or name: COLUMN). */
lv_status lv_identify_map_load(const char *path, lv_identify_map *m, lv_error *err);
/* A new table: column "t" (s; from the time column, or i / fs) followed by the mapped columns
 * in SI, and every other column of `in` unchanged (unless its name collides). */
lv_status lv_identify_map_apply(const lv_identify_map *m, const lv_table *in, const char *file,
                                lv_table **out, lv_error *err);
/* As lv_identify_map_apply with the file's units: headers[j] (may be NULL) is column j's name
 * as in the file, also accepted as a mapped column; factor[j] (may be NULL: all 1) converts
 * column j to SI and applies to the time column unless time_unit_given, to mapped columns
 * unless their entry has unit_given, and to unmapped columns. */
lv_status lv_identify_map_apply_units(const lv_identify_map *m, const lv_table *in,
                                      const char *const *headers, const double *factor,
                                      const char *file, lv_table **out, lv_error *err);

#ifdef __cplusplus
}
#endif
#endif
