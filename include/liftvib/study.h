/* Design studies (docs/study.md): parameter sweeps and Monte Carlo over
 * installations. A study file names a base installation, the numeric keys that
 * vary (lists, ranges, distributions), the design (grid, random, Latin
 * hypercube) and what to compute per case (modes, resonance, simulate).
 *
 * Each case is the base installation file with the varied scalars replaced (or
 * added) at their dotted paths, loaded like any installation file, so it is
 * validated exactly as one. A case's result is one line of JSON (the per-case
 * objects of the commands, see docs/file-formats.md); results.csv holds the
 * same values flattened, one row per case.
 *
 * The runner (lv_study_run) shares the cases among threads and, when built
 * with MPI, among ranks; every finished case is written to its own file under
 * OUT/cases/ (written beside and renamed), so --resume loses nothing. Results
 * per case do not depend on the number of jobs. */
#ifndef LIFTVIB_STUDY_H
#define LIFTVIB_STUDY_H

#include <stdbool.h>
#include <stddef.h>

#include "liftvib/model.h"
#include "liftvib/modal.h"
#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LV_STUDY_MAX_VARS 16
#define LV_STUDY_MAX_POSITIONS 32
#define LV_STUDY_MAX_CASES 1000000
#define LV_STUDY_MAX_FIGURES 16

typedef enum {
  LV_STUDY_LIST,      /* values given one by one */
  LV_STUDY_RANGE,     /* from, to, steps: ends included */
  LV_STUDY_UNIFORM,   /* low, high */
  LV_STUDY_NORMAL,    /* mean, sd */
  LV_STUDY_LOGNORMAL  /* mean, sd of the variable itself (not of its logarithm) */
} lv_study_var_kind;

typedef struct {
  char key[128];          /* dotted installation key, e.g. "car.mass", "ripple.2.amplitude" */
  int line;               /* line of the key in the study file */
  lv_study_var_kind kind;
  size_t n_values;        /* list and range */
  double *values;
  double a, b;            /* uniform low/high, normal and lognormal mean/sd */
} lv_study_var;

typedef enum { LV_STUDY_GRID, LV_STUDY_RANDOM, LV_STUDY_LHS } lv_study_design;

/* A figure drawn from the results: y against x (line), z over x and y (heat map)
 * or the histogram of `metric`. Names are results.csv columns. */
typedef enum { LV_STUDY_FIG_LINE, LV_STUDY_FIG_MAP, LV_STUDY_FIG_HISTOGRAM } lv_study_fig_kind;
typedef struct {
  lv_study_fig_kind kind;
  char x[128], y[128], z[128]; /* line: x, y; map: x, y, z; histogram: z */
  char file[128];              /* PNG name inside the output directory */
} lv_study_figure;

typedef struct {
  char file[4096];        /* the study file (messages) */
  char name[256];         /* title of figures: `name`, else the base installation's */
  char base_name[4096];   /* the base installation file, "" = the built-in default */
  char *base_yaml;        /* its text */
  size_t base_len;

  size_t n_vars;
  lv_study_var vars[LV_STUDY_MAX_VARS];
  lv_study_design design; /* how distributions are drawn (grid: like random) */
  size_t samples;         /* draws of the distributions; each grid point of the lists and
                             ranges gets the same draws (cases = grid points x samples) */
  unsigned long seed;

  bool do_modes, do_resonance, do_simulate;
  struct {
    size_t n_positions;
    double car_rope[LV_STUDY_MAX_POSITIONS];
    char label[LV_STUDY_MAX_POSITIONS][32]; /* as written in the study file */
    size_t count;          /* modes per position, rigid-body mode included (default 4) */
    lv_modal_model model;  /* default dpm */
    int elements;          /* lpm/fe resolution (default 1 lpm, 20 fe) */
  } modes;
  struct {
    size_t points;         /* default 400 */
    double margin;         /* default 0.1 */
    double fmax_hz;        /* 0 = the command's default */
    size_t closest_modes;  /* elastic modes in the closest-approach table (default 2) */
  } resonance;
  struct {
    bool dpm;              /* model: lpm (default) or dpm */
    int lpm_masses;        /* default 1 */
    int dpm_modes;         /* default 2 */
    double rate;           /* Hz, default 2048 */
    bool ripple;           /* default true */
    bool modal_damping;    /* default true */
  } simulate;

  /* results: figures and the table of worst cases */
  size_t n_figures;
  lv_study_figure figures[LV_STUDY_MAX_FIGURES];
  char worst_metric[128];  /* "" = none */
  bool worst_smallest;     /* rank by the smallest values (e.g. a separation) */
  size_t worst_count;      /* default 10 */

  /* the cases, in design order: value of variable v in case c at [c * n_vars + v] */
  size_t n_cases;
  double *values;
} lv_study;

/* Reads a study file: keys checked (unknown ones suggested), the base
 * installation read (relative to the study file), the design expanded into
 * cases. Every case's installation is then loaded and validated: the first bad
 * one is an LV_ERR_INPUT naming the study file, the variable, the case and the
 * loader's message with the valid range. */
lv_status lv_study_load(const char *path, lv_study *s, lv_error *err);
lv_status lv_study_load_string(const char *yaml, size_t len, const char *name, lv_study *s,
                               lv_error *err);
void lv_study_free(lv_study *s);

/* The installation of case c (the base file with the case's values). */
lv_status lv_study_case_installation(const lv_study *s, size_t c, lv_installation *inst,
                                     lv_error *err);
/* The YAML text of case c (malloc'ed, NUL-terminated), for `liftvib` runs by hand. */
lv_status lv_study_case_yaml(const lv_study *s, size_t c, char **yaml, size_t *len,
                             lv_error *err);

/* Runs case c and returns its result line: one line of JSON ending in "\n"
 * (malloc'ed): {"case": c, <varied keys>, "status": "ok" | message, "modes": {...},
 * "resonance": {...}, "simulate": {...}}. A failure of the case is its status,
 * not an error: only out-of-memory returns non-LV_OK. *ok tells whether the
 * case succeeded (may be NULL). */
lv_status lv_study_case_run(const lv_study *s, size_t c, char **line, bool *ok, lv_error *err);

/* ---- the runner ------------------------------------------------------- */

typedef struct {
  size_t done, total, failed; /* cases of this run (shard), skipped ones excluded */
  size_t skipped;             /* found on disk (--resume) */
  size_t remote;              /* of done: run by other MPI ranks */
  double elapsed;             /* s */
  /* the cases run by this process's threads, summed: wall time and thread CPU time
   * (CLOCK_THREAD_CPUTIME_ID) inside lv_study_case_run, so that the work of the cases can be
   * told from the machinery around it (bench/bench_study.c) */
  double case_wall, case_cpu; /* s */
} lv_study_progress;

typedef struct {
  const char *out_dir;        /* results, cases/ and figures */
  size_t jobs;                /* threads per process; 0 = all cores (1 per rank under MPI) */
  size_t shard_index, shard_count; /* run cases c with c % count == index; count 0 or 1: all */
  bool resume;                /* skip cases whose files are on disk */
  bool mpi;                   /* share the cases among the MPI ranks (after lv_study_mpi_init) */
  /* called after each case (under a lock, on any thread) and at the end; may be NULL */
  void (*progress)(void *ctx, const lv_study_progress *p, bool final);
  void *progress_ctx;
} lv_study_run_options;

lv_study_run_options lv_study_run_options_default(void);

/* Runs the cases of this shard that are not on disk (with resume) and writes
 * each to OUT/cases/. When the run covers every case (no shard), it then
 * writes the results (lv_study_write_results). Under MPI every rank calls
 * this; rank 0 hands out the cases one by one and writes. *failed gets the
 * number of failed cases (may be NULL). */
lv_status lv_study_run(const lv_study *s, const lv_study_run_options *opt, size_t *failed,
                       lv_error *err);

/* Joins the case files found in dirs[0..n) (n = 0: OUT/cases) and writes the
 * results into out_dir. Every case must be present. */
lv_status lv_study_merge(const lv_study *s, const char *out_dir, const char *const *dirs,
                         size_t n, lv_error *err);

/* From the result lines of every case (in case order): OUT/results.csv,
 * OUT/results.jsonl, OUT/worst.csv (with a worst metric) and the figures. */
lv_status lv_study_write_results(const lv_study *s, const char *out_dir, char *const *lines,
                                 lv_error *err);

/* ---- helpers shared with tests ----------------------------------------- */

/* Flattens one JSON object (a result line) into its scalars: keys joined by
 * dots, arrays left out, values as written ("" for null, strings unquoted).
 * keys[i] and vals[i] are malloc'ed; free with lv_study_flat_free. */
typedef struct {
  size_t n;
  char **keys, **vals;
} lv_study_flat;
lv_status lv_study_flatten(const char *json, size_t len, lv_study_flat *out, lv_error *err);
void lv_study_flat_free(lv_study_flat *f);

/* MPI: lv_study_mpi_built tells whether liftvib was built with MPI;
 * lv_study_mpi_init/finalize wrap MPI_Init_thread (MPI_THREAD_SERIALIZED) and
 * MPI_Finalize for the program (no-ops without MPI): call them once, around
 * lv_study_run with opt.mpi on every rank. */
bool lv_study_mpi_built(void);
lv_status lv_study_mpi_init(int *argc, char ***argv, int *rank, int *size, lv_error *err);
void lv_study_mpi_finalize(void);

#ifdef __cplusplus
}
#endif
#endif
