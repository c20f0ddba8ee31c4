/* Measurement import: unit factors, command-line mapping specs, the YAML description, the
 * mapped SI table, and the error cases (unknown unit, missing column, bad description). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "liftvib/identify.h"
#include "test_support.h"

static void write_file(const char *path, const char *text) {
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  fputs(text, fp);
  fclose(fp);
}

static void test_units(void **state) {
  (void)state;
  double f;
  /* definitions: standard gravity 9.80665 m/s^2 (CGPM 1901), 1 rpm = 2 pi / 60 rad/s */
  assert_int_equal(lv_identify_unit_factor("g", &f, NULL), LV_OK);
  assert_close(f, 9.80665, 1e-15, 0);
  assert_int_equal(lv_identify_unit_factor("rpm", &f, NULL), LV_OK);
  assert_close(f, 2 * M_PI / 60, 1e-15, 0);
  assert_int_equal(lv_identify_unit_factor("deg", &f, NULL), LV_OK);
  assert_close(f, M_PI / 180, 1e-15, 0);
  assert_int_equal(lv_identify_unit_factor("mA", &f, NULL), LV_OK);
  assert_close(f, 1e-3, 1e-15, 0);
  assert_int_equal(lv_identify_unit_factor("N m", &f, NULL), LV_OK);
  assert_close(f, 1.0, 0, 0);
  lv_error e;
  assert_int_equal(lv_identify_unit_factor("furlong", &f, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "furlong"));
}

static void test_spec_and_apply(void **state) {
  (void)state;
  lv_identify_map m;
  lv_identify_map_init(&m);
  lv_error e;
  assert_int_equal(lv_identify_map_add_spec(&m, "a_car=Acc 1:g", &e), LV_OK);
  assert_int_equal(lv_identify_map_add_spec(&m, "omega_m=Enc:rpm*-1", &e), LV_OK);
  assert_int_equal(lv_identify_map_add_spec(&m, "i_a=Ia", &e), LV_OK);
  assert_int_equal(lv_identify_map_add_spec(&m, "i_a=Ib", &e), LV_ERR_INPUT); /* twice */
  assert_int_equal(lv_identify_map_add_spec(&m, "bad", &e), LV_ERR_INPUT);
  assert_int_equal(lv_identify_map_add_spec(&m, "x=Y:parsec", &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "parsec"));
  m.fs = 16384.0;
  const char *csv = "Acc 1,Enc,Ia,Other\n0.5,60,2,7\n-1,30,3,8\n";
  lv_table *raw, *t;
  assert_int_equal(lv_csv_parse(csv, strlen(csv), "rec", NULL, &raw, &e), LV_OK);
  assert_int_equal(lv_identify_map_apply(&m, raw, "rec", &t, &e), LV_OK);
  assert_int_equal(t->n_rows, 2);
  assert_close(lv_table_column(t, "t")[1], 1.0 / 16384, 1e-15, 0);
  assert_close(lv_table_column(t, "a_car")[0], 0.5 * 9.80665, 1e-15, 0);
  assert_close(lv_table_column(t, "omega_m")[0], -2 * M_PI, 1e-15, 0); /* 60 rpm, sign flipped */
  assert_close(lv_table_column(t, "i_a")[1], 3.0, 0, 0);
  assert_close(lv_table_column(t, "Other")[1], 8.0, 0, 0); /* passed through */
  lv_table_free(t);
  /* a mapped column that the recording lacks */
  assert_int_equal(lv_identify_map_add_spec(&m, "i_b=Ib", &e), LV_OK);
  assert_int_equal(lv_identify_map_apply(&m, raw, "rec", &t, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "Ib"));
  lv_table_free(raw);
}

static void test_yaml(void **state) {
  (void)state;
  const char *y = test_scratch_path("map.yaml");
  write_file(test_scratch_path("rec_ms.csv"), "time_ms,acc,cur\n0,1,1000\n0.5,2,2000\n1.0,3,3000\n");
  write_file(y, "file: rec_ms.csv\n"
                "time_column: time_ms\n"
                "time_unit: ms\n"
                "columns:\n"
                "  a_cw: {column: acc, unit: mm/s2, scale: 2, offset: 1}\n"
                "  i_c: {column: cur, unit: mA}\n"
                "  raw: acc\n");
  lv_identify_map m;
  lv_error e;
  assert_int_equal(lv_identify_map_load(y, &m, &e), LV_OK);
  assert_int_equal(m.n, 3);
  assert_non_null(strstr(m.file, "rec_ms.csv"));
  lv_table *raw, *t;
  assert_int_equal(lv_csv_read(m.file, NULL, &raw, &e), LV_OK);
  assert_int_equal(lv_identify_map_apply(&m, raw, m.file, &t, &e), LV_OK);
  assert_close(lv_table_column(t, "t")[2], 1e-3, 1e-15, 0);
  assert_close(lv_table_column(t, "a_cw")[2], 2e-3 * (3 - 1), 1e-15, 0);
  assert_close(lv_table_column(t, "i_c")[1], 2.0, 1e-15, 0);
  assert_close(lv_table_column(t, "raw")[0], 1.0, 0, 0);
  lv_table_free(t);
  lv_table_free(raw);

  write_file(y, "sampling_rate: 100\ntime_column: t\ncolumns: {a: b}\n");
  assert_int_equal(lv_identify_map_load(y, &m, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "not both"));
  write_file(y, "columns:\n  a: {column: b, unit: furlong}\nsampling_rate: 10\n");
  assert_int_equal(lv_identify_map_load(y, &m, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "furlong"));
  write_file(y, "columns: [1, 2\n");
  assert_int_equal(lv_identify_map_load(y, &m, &e), LV_ERR_INPUT);
  write_file(y, "colums: {a: b}\nsampling_rate: 10\n");
  assert_int_equal(lv_identify_map_load(y, &m, &e), LV_ERR_INPUT);
  assert_non_null(strstr(e.message, "colums"));
  assert_int_equal(lv_identify_map_load(test_scratch_path("nonexistent.yaml"), &m, &e), LV_ERR_IO);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_units),
      cmocka_unit_test(test_spec_and_apply),
      cmocka_unit_test(test_yaml),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
