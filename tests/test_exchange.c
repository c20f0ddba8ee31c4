/* Data exchange: UFF dataset 58/58b and MAT files, and the recording-reading path (CSV with
 * decimal commas and header units, UFF, MAT). The references are files written in this test
 * by hand after the published dataset 58 layout (ASCII text, and binary bytes assembled in
 * both byte orders), MAT variables written through matio directly, and GNU Octave's load. */
#include <math.h>
#include <matio.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "liftvib/mat.h"
#include "liftvib/recording.h"
#include "liftvib/uff.h"
#include "test_support.h"

static void write_text(const char *path, const char *text) {
  FILE *fp = fopen(path, "wb");
  assert_non_null(fp);
  fputs(text, fp);
  assert_int_equal(fclose(fp), 0);
}

/* Record lines after the published layout. */
static void put_header(FILE *fp, const char *id1, int ftype, int ord, size_t n, int even,
                       const char *x0dx, const char *xunit, const char *yunit) {
  fprintf(fp, "%-80s\nNONE\nNONE\nNONE\nNONE\n", id1);
  fprintf(fp, "%5d%10d%5d%10d %-10s%10d%4d %-10s%10d%4d\n", ftype, 1, 0, 0, "NONE", 1, 3, "NONE", 0, 0);
  fprintf(fp, "%10d%10zu%10d%s  0.00000E+00\n", ord, n, even, x0dx);
  fprintf(fp, "%10d%5d%5d%5d %-20s %-20s\n", 17, 0, 0, 0, "Time", xunit);
  fprintf(fp, "%10d%5d%5d%5d %-20s %-20s\n", 12, 1, 0, 0, "Acceleration", yunit);
  fprintf(fp, "%10d%5d%5d%5d %-20s %-20s\n", 0, 0, 0, 0, "NONE", "NONE");
  fprintf(fp, "%10d%5d%5d%5d %-20s %-20s\n", 0, 0, 0, 0, "NONE", "NONE");
}

/* A hand-written ASCII file: a dataset 151 (skipped), a real even time series in g, a real
 * uneven one, a complex even spectrum and a repeated name. */
static const char *ascii_file(void) {
  const char *path = test_scratch_path("hand.uff");
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  fprintf(fp, "    -1\n   151\nmodel\nNONE\nNONE\nNONE\nNONE\nNONE\nNONE\n    -1\n");
  fprintf(fp, "    -1\n    58\n");
  put_header(fp, "  Accel Z  ", 1, 4, 5, 1, "  0.00000E+00  1.00000E-03", "s", "g");
  fprintf(fp, "%20.12E%20.12E%20.12E%20.12E\n%20.12E\n    -1\n", 1.0, -0.5, 0.25, 2.0, -1.25e-3);
  fprintf(fp, "    -1\n    58\n");
  put_header(fp, "uneven", 1, 4, 3, 0, "  0.00000E+00  0.00000E+00", "s", "m/s2");
  fprintf(fp, "%13.5E%20.12E%13.5E%20.12E\n%13.5E%20.12E\n    -1\n", 0.0, 1.5, 0.1, 2.5, 0.25, 3.5);
  fprintf(fp, "    -1\n    58\n");
  put_header(fp, "spectrum", 12, 6, 3, 1, "  0.00000E+00  5.00000E-01", "Hz", "g");
  fprintf(fp, "%20.12E%20.12E%20.12E%20.12E\n%20.12E%20.12E\n    -1\n", 1.0, 0.0, 0.5, -0.5, 0.0, 2.0);
  fprintf(fp, "    -1\n    58\n");
  put_header(fp, "Accel Z", 1, 4, 5, 1, "  0.00000E+00  1.00000E-03", "s", "furlong/s2");
  fprintf(fp, "%20.12E%20.12E%20.12E%20.12E\n%20.12E\n    -1\n", 1.0, 2.0, 3.0, 4.0, 5.0);
  /* single precision: real even 6E13.5 (a Fortran D exponent), complex uneven 6E13.5 */
  fprintf(fp, "    -1\n    58\n");
  put_header(fp, "single", 1, 2, 5, 1, "  0.00000E+00  1.00000E-03", "s", "mm/s2");
  fprintf(fp, "  1.50000D+00 -2.50000E-01  1.25000E-01  0.00000E+00  3.00000E+03\n    -1\n");
  fprintf(fp, "    -1\n    58\n");
  put_header(fp, "frf", 4, 5, 2, 0, "  0.00000E+00  0.00000E+00", "Hz", "g");
  fprintf(fp, "  1.00000E+00  5.00000E-01 -5.00000E-01  2.00000E+00  1.00000E+00  0.00000E+00\n    -1\n");
  assert_int_equal(fclose(fp), 0);
  return path;
}

static void test_uff_hand_ascii(void **state) {
  (void)state;
  const char *path = ascii_file();
  lv_uff58 *ds = NULL;
  size_t n = 0, skipped = 0;
  lv_error err;
  assert_int_equal(lv_uff58_read(path, &ds, &n, &skipped, &err), LV_OK);
  assert_int_equal(n, 6);
  assert_int_equal(skipped, 1);
  assert_int_equal(ds[4].ord_type, 2);
  assert_true(ds[4].re[0] == 1.5 && ds[4].re[1] == -0.25 && ds[4].re[4] == 3000.0);
  assert_int_equal(ds[5].even, 0);
  assert_true(ds[5].x[1] == 2.0 && ds[5].re[0] == 0.5 && ds[5].im[0] == -0.5 && ds[5].re[1] == 1.0);
  assert_string_equal(ds[0].id[0], "Accel Z");
  assert_int_equal(ds[0].func_type, 1);
  assert_int_equal(ds[0].rsp_node, 1);
  assert_int_equal(ds[0].rsp_dir, 3);
  assert_string_equal(ds[0].axis[0].label, "Time");
  assert_string_equal(ds[0].axis[1].unit, "g");
  assert_int_equal(ds[0].axis[1].data_type, 12);
  assert_int_equal(ds[0].n, 5);
  const double y0[5] = {1.0, -0.5, 0.25, 2.0, -1.25e-3};
  for (size_t i = 0; i < 5; i++) {
    assert_true(ds[0].re[i] == y0[i]);
    assert_true(ds[0].x[i] == (double)i / 1000.0); /* 1.00000E-03 snapped to 1 kHz */
  }
  assert_int_equal(ds[1].even, 0);
  assert_true(ds[1].x[1] == 0.1 && ds[1].re[2] == 3.5);
  assert_non_null(ds[2].im);
  assert_true(ds[2].re[1] == 0.5 && ds[2].im[1] == -0.5 && ds[2].im[2] == 2.0);
  assert_true(ds[2].x[2] == 1.0);
  lv_uff58_free(ds, n);

  /* as a recording: the two time series on the first abscissa, SI by the unit label */
  lv_recording rec;
  assert_int_equal(lv_recording_read(path, NULL, &rec, &err), LV_OK);
  assert_int_equal(rec.table->n_cols, 4); /* t, Accel Z, Accel Z_2, single */
  assert_string_equal(rec.table->names[3], "single");
  assert_true(rec.factor[3] == 1e-3);
  assert_string_equal(rec.table->names[0], "t");
  assert_string_equal(rec.table->names[1], "Accel Z");
  assert_string_equal(rec.table->names[2], "Accel Z_2");
  assert_true(rec.factor[1] == 9.80665);
  assert_true(rec.factor[2] == 1.0); /* unknown unit: kept, with a warning */
  int warned_unit = 0, warned_spectrum = 0;
  for (size_t i = 0; i < rec.n_warnings; i++) {
    warned_unit |= strstr(rec.warnings[i], "furlong/s2") != NULL;
    warned_spectrum |= strstr(rec.warnings[i], "spectrum") != NULL;
  }
  assert_true(warned_unit && warned_spectrum);
  lv_table *si = NULL;
  assert_int_equal(lv_recording_si(&rec, &si, &err), LV_OK);
  assert_true(si->cols[1][1] == -0.5 * 9.80665);
  lv_table_free(si);
  assert_int_equal(rec.n_items, 6);
  assert_non_null(strstr(rec.items[5].note, "function type 4"));
  assert_true(strstr(rec.items[1].note, "abscissa") != NULL);
  lv_recording_free(&rec);
}

/* Binary 58b assembled byte by byte: IEEE doubles in the stated order. */
static void write_58b(const char *path, int big, int single) {
  const double v[4] = {1.0, -2.5, 3.141592653589793, 1e-300};
  FILE *fp = fopen(path, "wb");
  assert_non_null(fp);
  int size = single ? 4 : 8;
  fprintf(fp, "    -1\n    58b%6d%6d%12d%12d%6d%6d%12d%12d\n", big ? 2 : 1, 2, 11, 4 * size, 0, 0, 0, 0);
  put_header(fp, "bin", 1, single ? 2 : 4, 4, 1, "  5.00000E-01  2.50000E-01", "s", "m/s^2");
  for (int i = 0; i < 4; i++) {
    unsigned char b[8];
    if (single) {
      float f = (float)(i == 3 ? 0.125 : v[i]);
      uint32_t u;
      memcpy(&u, &f, 4);
      for (int k = 0; k < 4; k++) b[big ? k : 3 - k] = (unsigned char)(u >> (8 * (3 - k)));
    } else {
      uint64_t u;
      memcpy(&u, &v[i], 8);
      for (int k = 0; k < 8; k++) b[big ? k : 7 - k] = (unsigned char)(u >> (8 * (7 - k)));
    }
    fwrite(b, 1, (size_t)size, fp);
  }
  fprintf(fp, "    -1\n");
  assert_int_equal(fclose(fp), 0);
}

static void test_uff_hand_binary(void **state) {
  (void)state;
  const double v[4] = {1.0, -2.5, 3.141592653589793, 1e-300};
  for (int big = 0; big < 2; big++)
    for (int single = 0; single < 2; single++) {
      const char *path = test_scratch_path("hand58b.uff");
      write_58b(path, big, single);
      lv_uff58 *ds = NULL;
      size_t n = 0;
      lv_error err;
      assert_int_equal(lv_uff58_read(path, &ds, &n, NULL, &err), LV_OK);
      assert_int_equal(n, 1);
      assert_int_equal(ds[0].binary, 1);
      assert_int_equal(ds[0].byte_order, big ? 2 : 1);
      for (int i = 0; i < 4; i++) {
        double want = single ? (double)(float)(i == 3 ? 0.125 : v[i]) : v[i];
        assert_memory_equal(&ds[0].re[i], &want, sizeof want);
        assert_true(ds[0].x[i] == 0.5 + i / 4.0);
      }
      lv_uff58_free(ds, n);
    }
}

static double value(size_t i, int k) {
  /* a spread of magnitudes and signs, not representable in few digits */
  return (k % 2 ? -1.0 : 1.0) * pow(10.0, (double)((int)(i * 37 % 41) - 20)) * (1.0 + sqrt(2.0) * (double)(i + k)) /
         3.0;
}

/* liftvib's writer: real/complex, even/uneven, ASCII and binary in both orders. */
static void test_uff_roundtrip(void **state) {
  (void)state;
  enum { N = 203 };
  static double x[N], re[4][N], im[4][N];
  for (size_t i = 0; i < N; i++) {
    x[i] = 0.01 * (double)i * (double)i + 0.3;
    for (int k = 0; k < 4; k++) {
      re[k][i] = value(i, k);
      im[k][i] = value(i + 7, k + 1);
    }
  }
  lv_uff58 ds[4];
  for (int k = 0; k < 4; k++) {
    lv_uff58_init(&ds[k]);
    snprintf(ds[k].id[0], sizeof ds[k].id[0], "series %d", k);
    snprintf(ds[k].axis[1].unit, sizeof ds[k].axis[1].unit, "m/s^2");
    ds[k].func_type = k < 2 ? LV_UFF_TIME : LV_UFF_FRF;
    ds[k].n = N;
    ds[k].even = k % 2 == 0;
    ds[k].x0 = 0.0;
    ds[k].dx = 1.0 / 2048.0;
    ds[k].x = x;
    ds[k].re = re[k];
    ds[k].im = k >= 2 ? im[k] : NULL;
  }
  const char *path = test_scratch_path("roundtrip.uff");
  for (int mode = 0; mode < 3; mode++) { /* ASCII, binary little, binary big */
    lv_error err;
    assert_int_equal(lv_uff58_write(path, ds, 4, mode > 0, mode, &err), LV_OK);
    lv_uff58 *rd = NULL;
    size_t n = 0;
    assert_int_equal(lv_uff58_read(path, &rd, &n, NULL, &err), LV_OK);
    assert_int_equal(n, 4);
    for (int k = 0; k < 4; k++) {
      assert_string_equal(rd[k].id[0], ds[k].id[0]);
      assert_string_equal(rd[k].id[1], "NONE");
      assert_string_equal(rd[k].axis[1].unit, "m/s^2");
      assert_int_equal(rd[k].func_type, ds[k].func_type);
      assert_int_equal(rd[k].n, N);
      assert_int_equal(rd[k].ord_type, k >= 2 ? 6 : 4);
      for (size_t i = 0; i < N; i++) {
        /* even: 1/2048 printed as 4.88281E-04 comes back as 1/2048 exactly */
        double xe = ds[k].even ? (double)i / 2048.0 : x[i];
        if (mode > 0) {
          assert_memory_equal(&rd[k].re[i], &re[k][i], sizeof(double));
          if (ds[k].im) assert_memory_equal(&rd[k].im[i], &im[k][i], sizeof(double));
          assert_memory_equal(&rd[k].x[i], &xe, sizeof(double));
        } else {
          /* E20.12: 13 significant digits, rounding error <= 5e-13 relative (+ parsing) */
          assert_true(fabs(rd[k].re[i] - re[k][i]) <= 5.0001e-13 * fabs(re[k][i]));
          if (ds[k].im) assert_true(fabs(rd[k].im[i] - im[k][i]) <= 5.0001e-13 * fabs(im[k][i]));
          /* the uneven abscissa is E13.5: 6 digits */
          if (ds[k].even) assert_true(rd[k].x[i] == xe);
          else assert_true(fabs(rd[k].x[i] - xe) <= 5.0001e-6 * fabs(xe));
        }
      }
    }
    lv_uff58_free(rd, n);
  }
  /* not finite: a numerical failure, no file */
  remove(path);
  re[0][5] = NAN;
  lv_error err;
  assert_int_equal(lv_uff58_write(path, ds, 1, 1, 0, &err), LV_ERR_NUMERIC);
  FILE *fp = fopen(path, "r");
  assert_null(fp);
}

static void test_uff_errors(void **state) {
  (void)state;
  const char *path = test_scratch_path("bad.uff");
  lv_uff58 *ds = NULL;
  size_t n = 0;
  lv_error err;
  /* a value missing */
  FILE *fp = fopen(path, "w");
  fprintf(fp, "    -1\n    58\n");
  put_header(fp, "short", 1, 4, 3, 1, "  0.00000E+00  1.00000E-03", "s", "g");
  fprintf(fp, "%20.12E%20.12E\n    -1\n", 1.0, 2.0);
  fclose(fp);
  assert_int_equal(lv_uff58_read(path, &ds, &n, NULL, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "2 values for 3 points"));
  assert_non_null(strstr(err.message, "bad.uff:2"));
  /* truncated binary */
  write_58b(path, 1, 0);
  fp = fopen(path, "r+b");
  fseek(fp, 0, SEEK_END);
  long len = ftell(fp);
  fclose(fp);
  assert_int_equal(truncate(path, len - 20), 0);
  assert_int_equal(lv_uff58_read(path, &ds, &n, NULL, &err), LV_ERR_INPUT);
  write_text(path, "this is not a universal file\n");
  assert_int_equal(lv_uff58_read(path, &ds, &n, NULL, &err), LV_ERR_INPUT);
  assert_int_equal(lv_uff58_read(test_scratch_path("none.uff"), &ds, &n, NULL, &err), LV_ERR_IO);
}

/* Tables and waterfalls: the abscissa even when uniform, else stored; z values kept. */
static void test_uff_table_waterfall(void **state) {
  (void)state;
  double t[4] = {0.0, 0.25, 0.5, 0.75}, tu[4] = {0.0, 0.25, 0.5, 1.0}, y[4] = {1, 2, 3, 4};
  const char *names[2] = {"t", "a_car"}, *units[2] = {"s", "m/s^2"};
  const double *cols[2] = {t, y};
  const char *path = test_scratch_path("table.uff");
  lv_error err;
  lv_uff58 *ds = NULL;
  size_t n = 0;
  for (int uneven = 0; uneven < 2; uneven++) {
    cols[0] = uneven ? tu : t;
    assert_int_equal(lv_uff58_write_table(path, names, cols, units, 2, 4, LV_UFF_TIME, "liftvib x", 1, &err), LV_OK);
    assert_int_equal(lv_uff58_read(path, &ds, &n, NULL, &err), LV_OK);
    assert_int_equal(n, 1);
    assert_int_equal(ds[0].even, !uneven);
    assert_string_equal(ds[0].id[0], "a_car");
    assert_string_equal(ds[0].id[1], "liftvib x");
    assert_string_equal(ds[0].axis[0].unit, "s");
    assert_int_equal(ds[0].axis[1].data_type, LV_UFF_DATA_ACCELERATION);
    assert_memory_equal(ds[0].x, cols[0], sizeof t);
    lv_uff58_free(ds, n);
  }
  double f[3] = {0, 0.5, 1.0}, z[2] = {0.1, 0.35}, v[6] = {1, 2, 3, 4, 5, 6};
  assert_int_equal(lv_uff58_write_waterfall(path, f, 3, z, 2, v, "psd", "1/Hz", "t", "s", LV_UFF_PSD,
                                            NULL, 0, &err), LV_OK);
  assert_int_equal(lv_uff58_read(path, &ds, &n, NULL, &err), LV_OK);
  assert_int_equal(n, 2);
  for (size_t i = 0; i < 2; i++) {
    assert_true(fabs(ds[i].z - z[i]) <= 5e-6 * z[i]); /* record 7's E13.5 */
    assert_string_equal(ds[i].axis[3].label, "t");
    assert_int_equal(ds[i].func_type, LV_UFF_PSD);
    for (size_t j = 0; j < 3; j++) assert_true(ds[i].re[j] == v[i * 3 + j] && ds[i].x[j] == f[j]);
  }
  lv_uff58_free(ds, n);
}

/* ------------------------------------------------------------------- MAT */

static void test_mat_roundtrip(void **state) {
  (void)state;
  enum { N = 1001 };
  static double t[N], a[N], b[N];
  for (size_t i = 0; i < N; i++) {
    t[i] = (double)i / 512.0;
    a[i] = value(i, 0);
    b[i] = value(i, 1);
  }
  const char *names[4] = {"t", "a_car", "psd_db_rec.csv:a_car", "units"};
  const double *cols[4] = {t, a, b, a};
  const char *units[4] = {"s", "m/s^2", "dB", NULL};
  for (int v = 0; v < 2; v++) {
    const char *path = test_scratch_path(v ? "rt73.mat" : "rt5.mat");
    lv_mat_struct s = {"simulate", names, cols, units, 4, N, "{\"x\": 1}", v ? LV_MAT_V73 : LV_MAT_V5};
    lv_error err;
    assert_int_equal(lv_mat_write(path, &s, &err), LV_OK);
    lv_mat_column *mc = NULL;
    size_t n = 0;
    assert_int_equal(lv_mat_read(path, &mc, &n, &err), LV_OK);
    assert_int_equal(n, 5); /* the 4 columns and the summary (not numeric) */
    const char *want[4] = {"t", "a_car", "psd_db_rec_csv_a_car", "units_2"};
    int found = 0;
    for (size_t i = 0; i < n; i++) {
      if (strcmp(mc[i].name, "summary") == 0) {
        assert_null(mc[i].data);
        continue;
      }
      for (int k = 0; k < 4; k++)
        if (strcmp(mc[i].name, want[k]) == 0) {
          found++;
          assert_int_equal(mc[i].n, N);
          assert_memory_equal(mc[i].data, cols[k], N * sizeof(double));
          assert_string_equal(mc[i].unit, units[k] ? units[k] : "1");
        }
    }
    assert_int_equal(found, 4);
    lv_mat_columns_free(mc, n);
  }
  lv_error err;
  lv_mat_struct bad = {"not a name", names, cols, units, 2, N, NULL, LV_MAT_AUTO};
  assert_int_equal(lv_mat_write(test_scratch_path("bad.mat"), &bad, &err), LV_ERR_INPUT);
}

/* Octave's load reads both versions with the field names and units. */
static void test_mat_octave(void **state) {
  (void)state;
  const char *skip = getenv("LIFTVIB_NO_OCTAVE");
  if (skip && strcmp(skip, "1") == 0) {
    skip();
    return;
  }
  double t[3] = {0, 0.5, 1}, a[3] = {0.125, -2, 3e-7};
  const char *names[2] = {"t", "a_car"}, *units[2] = {"s", "m/s^2"};
  const double *cols[2] = {t, a};
  char cmd[2048];
  for (int v = 0; v < 2; v++) {
    const char *path = test_scratch_path(v ? "oct73.mat" : "oct5.mat");
    lv_mat_struct s = {"psd", names, cols, units, 2, 3, NULL, v ? LV_MAT_V73 : LV_MAT_V5};
    lv_error err;
    assert_int_equal(lv_mat_write(path, &s, &err), LV_OK);
    /* Octave 7 reads a 7.3 (HDF5) struct with its fields in alphabetical order and char
     * data as uint16 codes (MATLAB reads them as char): sorted names and char() there. */
    snprintf(cmd, sizeof cmd,
             "octave --no-gui --quiet --norc --eval \"load('%s'); f = fieldnames(psd); "
             "assert(isequal(%s, {'t'; 'a_car'; 'units'}%s)); "
             "assert(isequal(psd.a_car, [0.125; -2; 3e-7])); assert(strcmp(char(psd.units.a_car), 'm/s^2')); "
             "assert(strcmp(char(psd.units.t), 's'))%s\" >/dev/null 2>&1",
             path, v ? "sort(f)" : "f", v ? "([2; 1; 3])" : "",
             v ? "" : "; assert(ischar(psd.units.a_car))");
    if (system(cmd) != 0) fail_msg("Octave could not load %s as written (version %s)", path, v ? "7.3" : "5");
  }
}

/* Variables written by matio directly: classes converted, non-vectors and odd lengths noted. */
static void test_mat_variables(void **state) {
  (void)state;
  const char *path = test_scratch_path("vars.mat");
  mat_t *m = Mat_CreateVer(path, NULL, MAT_FT_MAT5);
  assert_non_null(m);
  double t[4] = {0, 0.001, 0.002, 0.003}, fs = 1000, grid[6] = {1, 2, 3, 4, 5, 6};
  float acc[4] = {0.5f, -0.25f, 1.0f, 2.0f};
  size_t d4[2] = {1, 4}, d1[2] = {1, 1}, d23[2] = {2, 3};
  matvar_t *v[4] = {Mat_VarCreate("t", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d4, t, 0),
                    Mat_VarCreate("acc", MAT_C_SINGLE, MAT_T_SINGLE, 2, d4, acc, 0),
                    Mat_VarCreate("fs", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d1, &fs, 0),
                    Mat_VarCreate("grid", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d23, grid, 0)};
  for (int k = 0; k < 4; k++) {
    assert_int_equal(Mat_VarWrite(m, v[k], MAT_COMPRESSION_NONE), 0);
    Mat_VarFree(v[k]);
  }
  Mat_Close(m);
  lv_recording rec;
  lv_error err;
  assert_int_equal(lv_recording_read(path, NULL, &rec, &err), LV_OK);
  assert_int_equal(rec.table->n_cols, 2);
  assert_int_equal(rec.table->n_rows, 4);
  assert_true(lv_table_column(rec.table, "acc")[1] == -0.25);
  assert_true(lv_table_column(rec.table, "t")[3] == 0.003);
  assert_int_equal(rec.n_items, 4);
  assert_non_null(strstr(rec.items[3].note, "not a vector"));
  assert_non_null(strstr(rec.items[2].note, "1 values"));
  lv_recording_free(&rec);
}

/* ------------------------------------------------------------------- CSV as exported */

static void test_csv_exported(void **state) {
  (void)state;
  const char *path = test_scratch_path("export.csv");
  write_text(path,
             "# Analyser export\n# channel 1: car\nTime (ms);Accel Z (g);Speed [mm/s];Temp (degC)\r\n"
             "0,0;1,5;100;20,5\r\n1,0;-0,25;-200,5;21\r\n2,0;1,0E-2;0;22\r\n");
  lv_recording rec;
  lv_recording_options o = {0};
  o.time_column = "Time";
  lv_error err;
  assert_int_equal(lv_recording_read(path, &o, &rec, &err), LV_OK);
  assert_string_equal(rec.table->names[0], "Time");
  assert_string_equal(rec.table->names[1], "Accel Z");
  assert_string_equal(rec.table->names[2], "Speed");
  assert_string_equal(rec.table->names[3], "Temp (degC)"); /* unknown unit: the name stays */
  assert_string_equal(rec.header[1], "Accel Z (g)");
  assert_true(rec.factor[0] == 1e-3 && rec.factor[1] == 9.80665 && rec.factor[2] == 1e-3);
  assert_true(rec.table->cols[1][1] == -0.25 && rec.table->cols[2][1] == -200.5);
  assert_true(rec.table->cols[1][2] == 1e-2 && rec.table->cols[3][0] == 20.5);
  /* a mapping by the header as in the file, its own unit overriding the file's */
  lv_identify_map m;
  lv_identify_map_init(&m);
  snprintf(m.time_column, sizeof m.time_column, "Time");
  assert_int_equal(lv_identify_map_add_spec(&m, "a_car=Accel Z (g)", &err), LV_OK);
  assert_int_equal(lv_identify_map_add_spec(&m, "v_car=Speed:m/s", &err), LV_OK);
  lv_table *out = NULL;
  assert_int_equal(lv_recording_map(&m, &rec, path, &out, &err), LV_OK);
  assert_true(lv_table_column(out, "t")[2] == 2.0 * 1e-3);
  assert_true(lv_table_column(out, "a_car")[0] == 1.5 * 9.80665);
  assert_true(lv_table_column(out, "v_car")[1] == -200.5);
  lv_table_free(out);
  lv_recording_free(&rec);
  /* --time-unit overrides the header */
  o.time_scale = 1.0;
  assert_int_equal(lv_recording_read(path, &o, &rec, &err), LV_OK);
  assert_true(rec.factor[0] == 1.0);
  lv_recording_free(&rec);
  /* decimal comma with ',' separators cannot be */
  lv_table *t = NULL;
  lv_csv_read_options co = {0, ',', ',' };
  write_text(path, "t,a\n1,2\n");
  assert_int_equal(lv_csv_read(path, &co, &t, &err), LV_ERR_INPUT);
  /* a '.' in decimal-comma data is an error, not a silently wrong number */
  write_text(path, "t;a\n0,5;1.5\n");
  assert_int_equal(lv_csv_read(path, NULL, &t, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "not a number"));
  /* plain files are unchanged */
  write_text(path, "t;a\n0.5;1.5\n");
  assert_int_equal(lv_csv_read(path, NULL, &t, &err), LV_OK);
  assert_true(t->cols[1][0] == 1.5);
  lv_table_free(t);
}

static void test_units(void **state) {
  (void)state;
  double f;
  const char *same[] = {"m/s2", "m/s^2", "m/s**2", "M/S2", "m/s\xc2\xb2"};
  for (size_t k = 0; k < sizeof same / sizeof same[0]; k++) {
    assert_int_equal(lv_identify_unit_factor(same[k], &f, NULL), LV_OK);
    assert_true(f == 1.0);
  }
  assert_int_equal(lv_identify_unit_factor("mm/s\xc2\xb2", &f, NULL), LV_OK);
  assert_true(f == 1e-3);
  assert_int_equal(lv_identify_unit_factor("G", &f, NULL), LV_OK);
  assert_true(f == 9.80665);
  assert_int_equal(lv_recording_time_unit("ms", &f, NULL), LV_OK);
  assert_true(f == 1e-3);
  assert_int_equal(lv_recording_time_unit("g", &f, NULL), LV_ERR_INPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_uff_hand_ascii), cmocka_unit_test(test_uff_hand_binary),
      cmocka_unit_test(test_uff_roundtrip),  cmocka_unit_test(test_uff_errors),
      cmocka_unit_test(test_uff_table_waterfall),
      cmocka_unit_test(test_mat_roundtrip),  cmocka_unit_test(test_mat_octave),
      cmocka_unit_test(test_mat_variables),  cmocka_unit_test(test_csv_exported),
      cmocka_unit_test(test_units),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
