/* Universal File Format dataset 58 (function at nodal DOF), ASCII and binary (58b): the
 * exchange format of vibration analysers. Reads every dataset 58 of a file (other datasets
 * are skipped and counted) and writes series and spectra.
 *
 * Layout (published SDRC/I-DEAS dataset 58; as liftvib reads and writes it, see
 * docs/file-formats.md, "UFF 58"): a dataset is delimited by lines "    -1"; the next line
 * holds the dataset number (I6), for 58b followed by "b", byte order (1 little, 2 big
 * endian), floating-point format (2 IEEE 754), the number of ASCII lines that follow (11)
 * and the number of binary bytes after them. Records 1-5 are the ID lines (80A1); record 6
 * the DOF identification (function type, ids, response and reference node/direction);
 * record 7 the data form (ordinate type 2/4 real single/double, 5/6 complex single/double,
 * number of points, even (1) or uneven (0) abscissa, abscissa minimum and increment, z
 * value); records 8-11 the abscissa, ordinate numerator, ordinate denominator and z axis
 * (specific data type, length/force/temperature exponents, axis label, units label);
 * record 12 the values: real even y..., real uneven (x, y)..., complex even (re, im)...,
 * complex uneven (x, re, im)... (ASCII: 6E13.5 single, 4E20.12 double with the abscissa of
 * uneven data as E13.5; binary: every value in the ordinate's precision). */
#ifndef LIFTVIB_UFF_H
#define LIFTVIB_UFF_H

#include <stddef.h>

#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Function types of record 6 liftvib uses (others are read and kept as numbers). */
enum { LV_UFF_TIME = 1, LV_UFF_AUTO_SPECTRUM = 2, LV_UFF_FRF = 4, LV_UFF_PSD = 9,
       LV_UFF_SPECTRUM = 12 };
/* Specific data types of records 8-11 liftvib writes. */
enum { LV_UFF_DATA_UNKNOWN = 0, LV_UFF_DATA_GENERAL = 1, LV_UFF_DATA_DISPLACEMENT = 8,
       LV_UFF_DATA_VELOCITY = 11, LV_UFF_DATA_ACCELERATION = 12, LV_UFF_DATA_TIME = 17,
       LV_UFF_DATA_FREQUENCY = 18 };

typedef struct {
  int data_type;          /* specific data type */
  int len_exp, force_exp, temp_exp;
  char label[21];         /* axis label, trimmed ("NONE" when unused) */
  char unit[21];          /* axis units label, trimmed */
} lv_uff_axis;

typedef struct {
  char id[5][81];         /* ID lines 1-5, trailing blanks removed */
  int func_type, func_id, version, load_case;
  char rsp_entity[11], ref_entity[11];
  int rsp_node, rsp_dir, ref_node, ref_dir;
  int ord_type;           /* 2, 4 real; 5, 6 complex (single, double) */
  size_t n;               /* points */
  int even;               /* 1: x = x0 + i dx; 0: x stored */
  double x0, dx, z;       /* record 7 (as written, E13.5) */
  lv_uff_axis axis[4];    /* abscissa, ordinate (numerator), ordinate denominator, z */
  double *x;              /* n abscissa values (even: x0 + i dx) */
  double *re, *im;        /* n ordinate values; im NULL for real data */
  int binary;             /* read from / to be written as 58b */
  int byte_order;         /* 58b: 1 little endian, 2 big endian */
  int line;               /* line of the dataset's "58" record in the file (reading) */
} lv_uff58;

/* Reads every dataset 58 of `path` into *ds (malloc'd, *n of them; free with lv_uff58_free).
 * *skipped (may be NULL) receives the number of other datasets. An even abscissa
 * increment whose reciprocal is within the E13.5 rounding (6e-6 relative) of a whole number
 * of Hz is taken as 1 / that number exactly (analysers sample at whole rates; record 7 only
 * carries 6 digits), and x[i] = x0 + i / rate then. */
lv_status lv_uff58_read(const char *path, lv_uff58 **ds, size_t *n, size_t *skipped,
                        lv_error *err);
void lv_uff58_free(lv_uff58 *ds, size_t n);

/* Writes n datasets atomically. binary: 0 ASCII (double precision, ord_type 4 or 6), 1 58b.
 * byte_order (58b): 0 the machine's, 1 little, 2 big endian. Each dataset's fields: id[0..4]
 * (empty lines become "NONE"), func_type, axis[0..3] labels and units, n, even with x0, dx
 * or else x, re and (complex) im. ord_type is set from im (4 or 6). */
lv_status lv_uff58_write(const char *path, const lv_uff58 *ds, size_t n, int binary,
                         int byte_order, lv_error *err);

/* Fills a dataset header with liftvib's defaults (NONE labels, response node 0, scalar). */
void lv_uff58_init(lv_uff58 *d);

/* A table as datasets 58: column 0 is the abscissa (t in s for func_type LV_UFF_TIME, f in
 * Hz for spectra), each further column one dataset with ID line 1 its name, ID line 2 `id2`
 * (e.g. "liftvib simulate"), function type func_type, response node = its column number,
 * the abscissa and ordinate labels the column names and the units labels units[] (NULL or
 * "" entries: NONE). The abscissa is written even (minimum and increment in record 7) when
 * every step agrees with the mean step to 1e-9 of it, else uneven (stored per point). */
lv_status lv_uff58_write_table(const char *path, const char *const names[],
                               const double *const cols[], const char *const units[],
                               size_t n_cols, size_t n_rows, int func_type, const char *id2,
                               int binary, lv_error *err);

/* A waterfall (spectrogram) as datasets 58: one dataset per row i of the nz x nf row-major
 * values, all with ID line 1 `name`, the abscissa f (Hz, even), the z-axis value (record 7)
 * z[i] labelled z_label / z_unit in record 11 (e.g. "t", "s": the block time). */
lv_status lv_uff58_write_waterfall(const char *path, const double *f, size_t nf,
                                   const double *z, size_t nz, const double *values,
                                   const char *name, const char *unit, const char *z_label,
                                   const char *z_unit, int func_type, const char *id2,
                                   int binary, lv_error *err);

#ifdef __cplusplus
}
#endif
#endif
