/* CSV reader and writer (include/liftvib/csv.h).
 *
 * Independent references: the number formatter is compared character by character with glibc's
 * snprintf("%.*g"), the parser bit by bit with strtod; round trips compare the value read back
 * with strtod of the text written. Error messages are checked exactly. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "liftvib/csv.h"
#include "test_support.h"

/* xorshift64*: reproducible pseudo-random bits without global state. */
static uint64_t rnd(uint64_t *s) {
  *s ^= *s >> 12;
  *s ^= *s << 25;
  *s ^= *s >> 27;
  return *s * 2685821657736338717ull;
}

static double rnd_double(uint64_t *s) {
  /* Mix of random bit patterns (any magnitude) and signal-like values. */
  uint64_t r = rnd(s);
  double v;
  switch (r % 4) {
  case 0: {
    uint64_t bits = rnd(s);
    memcpy(&v, &bits, sizeof v);
    if (!isfinite(v)) v = 1.0;
    break;
  }
  case 1: v = ((double)(rnd(s) >> 11) / 9007199254740992.0 - 0.5) * 20; break;
  case 2: v = (double)(int64_t)(rnd(s) % 2000001) / 1000.0 - 1000; break; /* short decimals */
  default: v = ldexp((double)(rnd(s) >> 11), (int)(rnd(s) % 120) - 110); break;
  }
  return v;
}

static void check_format(double x, int digits) {
  char mine[40], ref[64];
  lv_csv_format_double(mine, x, digits);
  snprintf(ref, sizeof ref, "%.*g", digits, x);
  if (strcmp(mine, ref) != 0)
    fail_msg("format %.17g with %d digits: got '%s', snprintf gives '%s'", x, digits, mine, ref);
}

static void test_format_matches_snprintf(void **state) {
  (void)state;
  static const double edge[] = {0.5, 1.5, 2.5, 0.125, 0.375, 9.5, 10.5, 0.25, 1e-5, 1e-4,
                                9.9999999999, 99999.5, 0.000123456789, 123456789012345.0,
                                1e15, 1e16, 1e21, 1e22, 1e23, 1e-300, 5e-324, DBL_MAX,
                                DBL_MIN, 1.0 / 3, 2.0 / 3, 0.1, 0.2, 0.3, 1234.5, 8.5, 9.995,
                                1.0, 10.0, 100.0, 999999999.5, 9.999999999e-5, 0.0, -0.0};
  for (size_t i = 0; i < sizeof edge / sizeof edge[0]; i++)
    for (int d = 1; d <= 17; d++) {
      check_format(edge[i], d);
      check_format(-edge[i], d);
    }
  uint64_t s = 0x9e3779b97f4a7c15ull;
  for (int i = 0; i < 300000; i++) {
    double x = rnd_double(&s);
    check_format(x, 1 + (int)(rnd(&s) % 17));
    check_format(x, LV_CSV_DEFAULT_DIGITS);
  }
  /* Either side of every decade and binade the fast path handles: the
   * decade is first guessed from the binary exponent (one too small at most). */
  for (int k = -25; k <= 40; k++) {
    const double p10 = pow(10.0, k), p2 = ldexp(1.0, k);
    const double around[] = {p10, nextafter(p10, 0.0), nextafter(p10, INFINITY), p2,
                             nextafter(p2, 0.0), nextafter(p2, INFINITY)};
    for (size_t i = 0; i < sizeof around / sizeof around[0]; i++)
      for (int d = 1; d <= 17; d++) check_format(around[i], d);
  }
  /* Exact ties at every digit count: k + 0.5 scaled by powers of two stay exact. */
  for (int k = 0; k < 2000; k++)
    for (int d = 1; d <= 6; d++) check_format((k + 0.5) * pow(10, d - 4), d);
  char b[40];
  lv_csv_format_double(b, NAN, 10);
  assert_string_equal(b, "nan");
  lv_csv_format_double(b, -HUGE_VAL, 10);
  assert_string_equal(b, "-inf");
  lv_csv_format_double(b, HUGE_VAL, 10);
  assert_string_equal(b, "inf");
}

static lv_table *parse_ok(const char *text, const lv_csv_read_options *opt) {
  lv_table *t = NULL;
  lv_error err;
  lv_status st = lv_csv_parse(text, strlen(text), "t.csv", opt, &t, &err);
  if (st != LV_OK) fail_msg("unexpected error: %s", err.message);
  return t;
}

/* The fast path must agree with strtod to the last bit; slow-path strings too. */
static void test_parse_matches_strtod(void **state) {
  (void)state;
  uint64_t s = 12345;
  char *text = malloc(64 * 20001);
  size_t n = 0;
  n += (size_t)sprintf(text, "v\n");
  static const char *fixed[] = {"0", "-0", "1", "+1", "0.1", ".5", "5.", "1e5", "1E-5",
                                "123456789012345678901234567890", "0.000000000000000000001234",
                                "9007199254740993", "1.7976931348623157e308", "4.9e-324",
                                "2.2250738585072014e-308", "1e22", "1e23", "12345678901234567890",
                                "0.30000000000000004", "-3.14159265358979323846"};
  size_t nfixed = sizeof fixed / sizeof fixed[0];
  for (size_t i = 0; i < nfixed; i++) n += (size_t)sprintf(text + n, "%s\n", fixed[i]);
  for (int i = 0; i < 20000 - (int)nfixed; i++) {
    char num[40];
    double x = rnd_double(&s);
    lv_csv_format_double(num, x, 1 + (int)(rnd(&s) % 17));
    n += (size_t)sprintf(text + n, "%s\n", num);
  }
  lv_table *t = parse_ok(text, NULL);
  assert_int_equal(t->n_rows, 20000);
  const char *p = strchr(text, '\n') + 1;
  for (size_t i = 0; i < t->n_rows; i++) {
    char *end;
    double ref = strtod(p, &end);
    if (memcmp(&ref, &t->cols[0][i], sizeof ref) != 0)
      fail_msg("row %zu '%.*s': parsed %.17g, strtod %.17g", i, (int)(end - p), p,
               t->cols[0][i], ref);
    p = end + 1;
  }
  lv_table_free(t);
  free(text);
}

static void test_round_trip(void **state) {
  (void)state;
  enum { N = 5000 };
  double *a = malloc(N * sizeof *a), *b = malloc(N * sizeof *b), *c = malloc(N * sizeof *c);
  uint64_t s = 777;
  for (int i = 0; i < N; i++) {
    a[i] = i / 16384.0;
    b[i] = rnd_double(&s);
    c[i] = sin(0.01 * i) * 1e-3;
  }
  const char *names[3] = {"t", "a_car", "weird, \"name\""};
  const double *cols[3] = {a, b, c};
  const char *path = test_scratch_path("csv_round_trip.csv");
  lv_error err;
  for (int digits = 1; digits <= 17; digits += 8) { /* 1, 9, 17 */
    lv_status st = lv_csv_write_digits(path, names, cols, 3, N, digits, &err);
    if (st != LV_OK) fail_msg("%s", err.message);
    lv_table *t = NULL;
    st = lv_csv_read(path, NULL, &t, &err);
    if (st != LV_OK) fail_msg("%s", err.message);
    assert_int_equal(t->n_rows, N);
    assert_int_equal(t->n_cols, 3);
    assert_string_equal(t->names[2], "weird, \"name\"");
    for (int j = 0; j < 3; j++)
      for (int i = 0; i < N; i++) {
        char num[40];
        lv_csv_format_double(num, cols[j][i], digits);
        double want = strtod(num, NULL); /* the value as printed */
        if (t->cols[j][i] != want)
          fail_msg("digits %d col %d row %d: read %.17g, printed %s", digits, j, i,
                   t->cols[j][i], num);
        if (digits == 17 && t->cols[j][i] != cols[j][i]) fail_msg("17 digits not exact");
      }
    lv_table_free(t);
  }
  /* Default precision: relative error below half a unit in the 10th digit. */
  assert_int_equal(lv_csv_write(path, names, cols, 3, N, &err), LV_OK);
  lv_table *t = NULL;
  assert_int_equal(lv_csv_read(path, NULL, &t, &err), LV_OK);
  for (int i = 0; i < N; i++) assert_close(t->cols[1][i], b[i], 5e-10, 0);
  lv_table_free(t);
  free(a);
  free(b);
  free(c);
}

static void test_formats(void **state) {
  (void)state;
  lv_table *t = parse_ok("# comment\n\n t , \"say \"\"hi\"\", a;b\" , x;y\n1,2,3\n", NULL);
  /* A comma in the header wins over ';'; quoted names keep separators and "" is a quote. */
  assert_int_equal(t->n_cols, 3);
  assert_string_equal(t->names[1], "say \"hi\", a;b");
  assert_string_equal(t->names[2], "x;y");
  lv_table_free(t);

  t = parse_ok("\xEF\xBB\xBF# exported\r\nt;a_car ; \"v\"\r\n0;1.5;-2\r\n# mid comment\r\n"
               "  \r\n1; 2.5 ;\"-3\"\r\n",
               NULL);
  assert_int_equal(t->n_cols, 3);
  assert_int_equal(t->n_rows, 2);
  assert_string_equal(t->names[0], "t");
  assert_string_equal(t->names[1], "a_car");
  assert_string_equal(t->names[2], "v");
  const double *v = lv_table_column(t, "v");
  assert_non_null(v);
  assert_true(v[0] == -2 && v[1] == -3);
  assert_true(lv_table_column(t, "a_car")[1] == 2.5);
  assert_null(lv_table_column(t, "nope"));
  assert_int_equal(lv_table_column_index(t, "a_car"), 1);
  lv_table_free(t);

  t = parse_ok("t\tx\n0\t1e-3\n1\t  2\n", NULL);
  assert_int_equal(t->n_cols, 2);
  assert_true(t->cols[1][0] == 1e-3 && t->cols[1][1] == 2);
  lv_table_free(t);

  t = parse_ok("only\n1\n2\n3", NULL); /* one column, no final newline */
  assert_int_equal(t->n_rows, 3);
  assert_true(t->cols[0][2] == 3);
  lv_table_free(t);

  t = parse_ok("a,b\n", NULL); /* header only */
  assert_int_equal(t->n_rows, 0);
  assert_int_equal(t->n_cols, 2);
  lv_table_free(t);

  lv_csv_read_options opt = {.allow_nonfinite = 1};
  t = parse_ok("a,b,c\n,nan,-inf\nNaN, ,Infinity\n", &opt);
  assert_true(isnan(t->cols[0][0]) && isnan(t->cols[1][0]) && t->cols[2][0] == -HUGE_VAL);
  assert_true(isnan(t->cols[0][1]) && isnan(t->cols[1][1]) && t->cols[2][1] == HUGE_VAL);
  lv_table_free(t);

  lv_csv_read_options semi = {.separator = ';'};
  t = parse_ok("a;b\n1;2\n", &semi);
  assert_int_equal(t->n_cols, 2);
  lv_table_free(t);
}

static void expect_error(const char *text, const lv_csv_read_options *opt, lv_status st,
                         const char *message) {
  lv_table *t = (lv_table *)1;
  lv_error err;
  lv_status got = lv_csv_parse(text, strlen(text), "rec.csv", opt, &t, &err);
  assert_null(t);
  assert_int_equal(got, st);
  assert_int_equal(err.status, st);
  if (strcmp(err.message, message) != 0)
    fail_msg("message '%s', expected '%s'", err.message, message);
}

static void test_errors(void **state) {
  (void)state;
  expect_error("t,a_car\n0,1\n1,abc\n", NULL, LV_ERR_INPUT,
               "rec.csv:3: column 'a_car': not a number 'abc'");
  lv_error err;
  lv_table *t;
  const char *txt = "# c\nt,a_car\n0,1\n\n1,1.2.3\n";
  assert_int_equal(lv_csv_parse(txt, strlen(txt), "rec.csv", NULL, &t, &err), LV_ERR_INPUT);
  assert_string_equal(err.message, "rec.csv:5: column 'a_car': not a number '1.2.3'");
  assert_string_equal(err.file, "rec.csv");
  assert_int_equal(err.line, 5);
  assert_string_equal(err.key, "a_car");

  expect_error("t,a\n0,\n", NULL, LV_ERR_INPUT, "rec.csv:2: column 'a': empty field");
  expect_error("t,a\n0, ,1\n", NULL, LV_ERR_INPUT, "rec.csv:2: column 'a': empty field");
  expect_error("t,a\n0,nan\n", NULL, LV_ERR_INPUT,
               "rec.csv:2: column 'a': not a finite number 'nan'");
  expect_error("t,a\n0,1e999\n", NULL, LV_ERR_INPUT,
               "rec.csv:2: column 'a': not a finite number '1e999'");
  expect_error("t,a,b\n0,1\n", NULL, LV_ERR_INPUT,
               "rec.csv:2: row has 2 fields, the header has 3 columns");
  expect_error("t,a\n0,1,2,3\n", NULL, LV_ERR_INPUT,
               "rec.csv:2: row has 4 fields, the header has 2 columns");
  expect_error("t,a\n1 2,3\n", NULL, LV_ERR_INPUT, "rec.csv:2: column 't': not a number '1 2'");
  expect_error("t,a\n1,2e\n", NULL, LV_ERR_INPUT, "rec.csv:2: column 'a': not a number '2e'");
  expect_error("t,a\n1,0x10\n", NULL, LV_ERR_INPUT, "rec.csv:2: column 'a': not a number '0x10'");
  expect_error("", NULL, LV_ERR_INPUT,
               "rec.csv: no header row (the file is empty or only comments)");
  expect_error("# only\n\n", NULL, LV_ERR_INPUT,
               "rec.csv: no header row (the file is empty or only comments)");
  expect_error("t,a,t\n", NULL, LV_ERR_INPUT,
               "rec.csv:1: header: column name 't' appears twice (columns 1 and 3)");
  expect_error("t,,a\n", NULL, LV_ERR_INPUT, "rec.csv:1: header: column 2 has an empty name");
  expect_error("t,\"a\n", NULL, LV_ERR_INPUT,
               "rec.csv:1: header: unterminated quoted column name");
  lv_csv_read_options bad = {.separator = '|'};
  expect_error("a|b\n", &bad, LV_ERR_INPUT, "rec.csv: unsupported CSV separator '|'");
  /* Long bad fields are shortened in the message. */
  expect_error("a\n1234567890123456789012345678901234567890xyz\n", NULL, LV_ERR_INPUT,
               "rec.csv:2: column 'a': not a number "
               "'1234567890123456789012345678901234567890...'");

  assert_int_equal(lv_csv_read("/nonexistent/rec.csv", NULL, &t, &err), LV_ERR_IO);
  assert_null(t);
  assert_non_null(strstr(err.message, "/nonexistent/rec.csv: cannot open"));
  assert_int_equal(lv_csv_read(test_scratch_path(""), NULL, &t, &err), LV_ERR_IO);

  t = parse_ok("t,v_car\n0,1\n", NULL);
  const double *col;
  assert_int_equal(lv_table_require(t, "a_car", "rec.csv", &col, &err), LV_ERR_INPUT);
  assert_null(col);
  assert_string_equal(err.message, "rec.csv: no column 'a_car' (columns: t, v_car)");
  assert_int_equal(lv_table_require(t, "v_car", "rec.csv", &col, &err), LV_OK);
  assert_true(col[0] == 1);
  lv_table_free(t);
  lv_table_free(NULL);
}

static void test_write_errors(void **state) {
  (void)state;
  double x[2] = {1, 2};
  const char *names[1] = {"x"};
  const double *cols[1] = {x};
  lv_error err;
  assert_int_equal(lv_csv_write("/dev/null/o.csv", names, cols, 1, 2, &err), LV_ERR_IO);
  assert_int_equal(lv_csv_write_digits(test_scratch_path("o.csv"), names, cols, 1, 2, 0, &err),
                   LV_ERR_INPUT);
  struct stat sb;
  const char *path = test_scratch_path("csv_never.csv");
  remove(path);
  const char *nonames[1] = {NULL};
  assert_int_equal(lv_csv_write(path, nonames, cols, 1, 2, &err), LV_ERR_INPUT);
  assert_int_not_equal(stat(path, &sb), 0); /* a refused write leaves no file */
}

/* 2e5 rows x 6 columns written and read back. */
static void test_large_file(void **state) {
  (void)state;
  enum { N = 200000, C = 6 };
  double *cols[C];
  const char *names[C] = {"t", "a_car", "a_cw", "v_car", "torque", "i_q"};
  uint64_t s = 99;
  for (int j = 0; j < C; j++) {
    cols[j] = malloc(N * sizeof(double));
    for (int i = 0; i < N; i++)
      cols[j][i] = j == 0 ? i / 16384.0 : (double)((int64_t)(rnd(&s) % 2000001) - 1000000) / 1e4;
  }
  const char *path = test_scratch_path("csv_large.csv");
  lv_error err;
  assert_int_equal(lv_csv_write(path, names, (const double *const *)cols, C, N, &err), LV_OK);
  lv_table *t = NULL;
  assert_int_equal(lv_csv_read(path, NULL, &t, &err), LV_OK);
  assert_int_equal(t->n_rows, N);
  assert_int_equal(t->n_cols, C);
  for (int j = 0; j < C; j++) {
    assert_string_equal(t->names[j], names[j]);
    /* k / 1e4 (|k| <= 1e6) is the double nearest to a decimal of at most 7 significant
     * digits, which 10 digits print exactly and the reader rounds back to the same double;
     * t = i/16384 needs up to 17 digits and is rounded to 10 (within 5e-10 relative). */
    for (int i = 0; i < N; i++) {
      if (j == 0)
        assert_close(t->cols[j][i], cols[j][i], 5e-10, 1e-300);
      else if (t->cols[j][i] != cols[j][i])
        fail_msg("column %d row %d: %.17g != %.17g", j, i, t->cols[j][i], cols[j][i]);
    }
  }
  lv_table_free(t);
  for (int j = 0; j < C; j++) free(cols[j]);
}

/* "-" reads standard input (mapped when it is a regular file, read as a stream when it is a
 * pipe); messages then name <stdin>. */
static void test_stdin(void **state) {
  (void)state;
  const char *path = test_scratch_path("csv_stdin.csv");
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs("t,x\n0,1\n1,oops\n", f);
  fclose(f);
  assert_non_null(freopen(path, "r", stdin));
  lv_table *t = NULL;
  lv_error err;
  assert_int_equal(lv_csv_read("-", NULL, &t, &err), LV_ERR_INPUT);
  assert_string_equal(err.message, "<stdin>:3: column 'x': not a number 'oops'");
  f = fopen(path, "w");
  fputs("t,x\n0,1\n1,2\n", f);
  fclose(f);
  assert_non_null(freopen(path, "r", stdin));
  assert_int_equal(lv_csv_read("-", NULL, &t, &err), LV_OK);
  assert_int_equal(t->n_rows, 2);
  assert_true(t->cols[1][1] == 2);
  lv_table_free(t);

  int fds[2];
  assert_int_equal(pipe(fds), 0);
  const char *text = "# from a pipe\na;b\n1;2\n3;4\n";
  assert_int_equal(write(fds[1], text, strlen(text)), (ssize_t)strlen(text));
  close(fds[1]);
  assert_int_not_equal(dup2(fds[0], STDIN_FILENO), -1);
  close(fds[0]);
  assert_int_equal(lv_csv_read("-", NULL, &t, &err), LV_OK);
  assert_int_equal(t->n_rows, 2);
  assert_true(t->cols[1][1] == 4);
  lv_table_free(t);
}

/* Issue 18: a valid number of 600 digits was "not a number" (a fixed 512-byte buffer). */
static void test_long_number(void **state) {
  (void)state;
  char num[700], text[800];
  size_t k = 0;
  num[k++] = '1';
  for (int i = 0; i < 300; i++) num[k++] = '0';
  num[k++] = '.';
  for (int i = 0; i < 298; i++) num[k++] = (char)('0' + i % 10);
  num[k] = '\0';
  assert_true(strlen(num) == 600);
  snprintf(text, sizeof text, "a\n%s\n", num);
  lv_table *t = parse_ok(text, NULL);
  assert_true(t->cols[0][0] == strtod(num, NULL));
  lv_table_free(t);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_format_matches_snprintf),
      cmocka_unit_test(test_parse_matches_strtod),
      cmocka_unit_test(test_round_trip),
      cmocka_unit_test(test_formats),
      cmocka_unit_test(test_errors),
      cmocka_unit_test(test_write_errors),
      cmocka_unit_test(test_large_file),
      cmocka_unit_test(test_stdin),
      cmocka_unit_test(test_long_number),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
