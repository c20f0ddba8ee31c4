/* Recordings as measurement systems export them, read into one table by a single path that
 * every command reading a recording uses (import, psd, spectrogram, filter, ride, torque,
 * identify decay, compare):
 *
 *   - CSV (by extension or by default): lv_csv_read, with a '#' comment header, ',' ';' or
 *     tab separators, a decimal comma with ';' or tab separators, and units in the header
 *     ("Accel Z (g)", "Time [ms]": the column is then "Accel Z", its unit g);
 *   - UFF dataset 58/58b (.uff, .unv): every real time response (function type 1) sharing
 *     the first one's abscissa becomes a column named by its ID line 1 (trimmed; repeats get
 *     _2, _3), and "t" the abscissa; the ordinate units label gives the unit;
 *   - MAT (.mat): every real numeric vector variable or 1 x 1 struct field of the most common
 *     length becomes a column named by the variable or field (repeats get _2, ...), with the
 *     unit from a `units` struct of strings beside the fields (as liftvib writes them).
 *
 * Values stay as in the file; factor[j] converts column j to SI where its unit is known
 * (lv_identify_unit_factor), and a mapping that names a unit overrides it. */
#ifndef LIFTVIB_RECORDING_H
#define LIFTVIB_RECORDING_H

#include <stddef.h>

#include "liftvib/csv.h"
#include "liftvib/identify.h"
#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { LV_RECORDING_AUTO = 0, LV_RECORDING_CSV, LV_RECORDING_UFF, LV_RECORDING_MAT } lv_recording_format;

typedef struct {
  lv_recording_format format;  /* AUTO: by the extension (.uff .unv, .mat; else CSV) */
  const char *time_column;     /* column whose unit time_scale sets ("t" when NULL) */
  double time_scale;           /* > 0: factor to s of the time column, overriding the file */
  lv_csv_read_options csv;     /* CSV reader options */
} lv_recording_options;

/* One dataset, variable or column found (what `import --list` prints). */
typedef struct {
  char name[128];   /* column name it gives (or would give) */
  char source[192]; /* "column 3", "dataset 2 (line 40)", "field simulate.a_car" */
  char unit[64];    /* unit label in the file, "" when none */
  size_t n;         /* values */
  char note[160];   /* why it is not a column, "" when it is one */
} lv_recording_item;

typedef struct {
  lv_table *table;         /* columns, values as in the file */
  char **header;           /* per column: the name as in the file (with its unit) */
  char **unit;             /* per column: unit label, "" when none */
  double *factor;          /* per column: to SI (1 when no unit or an unknown one) */
  lv_recording_format format;
  lv_recording_item *items; /* everything found, columns or not */
  size_t n_items;
  char **warnings;         /* unknown units, datasets left out */
  size_t n_warnings;
} lv_recording;

/* Reads `path` into *rec (zeroed first; free with lv_recording_free also on failure). */
lv_status lv_recording_read(const char *path, const lv_recording_options *opt, lv_recording *rec,
                            lv_error *err);
void lv_recording_free(lv_recording *rec);

/* A new table of every column in SI (value * factor). */
lv_status lv_recording_si(const lv_recording *rec, lv_table **out, lv_error *err);

/* lv_identify_map_apply on a recording: a mapped column is found by its name or its header
 * as in the file; it is converted by the mapping's unit when it names one, else by the
 * file's unit; the time column by the map's time unit when given, else by the file's;
 * unmapped columns pass through in SI. */
lv_status lv_recording_map(const lv_identify_map *m, const lv_recording *rec, const char *file,
                           lv_table **out, lv_error *err);

/* Factor to seconds of a time unit: s, ms, us, min. */
lv_status lv_recording_time_unit(const char *unit, double *factor, lv_error *err);

#ifdef __cplusplus
}
#endif
#endif
