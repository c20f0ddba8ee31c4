/* Streaming JSON writer (include/liftvib/json.h): exact output for small documents, escaping,
 * shortest round-trip numbers, and the sticky error state for misuse and NaN/Inf. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/json.h"
#include "test_support.h"

typedef struct {
  char *buf;
  size_t len;
  FILE *fp;
  lv_json j;
} sink;

static void sink_open(sink *s, int indent) {
  s->buf = NULL;
  s->len = 0;
  s->fp = open_memstream(&s->buf, &s->len);
  assert_non_null(s->fp);
  lv_json_init(&s->j, s->fp, indent);
}

/* Finishes the document and returns its status; the text is in s->buf. */
static lv_status sink_close(sink *s, lv_error *err) {
  lv_status st = lv_json_finish(&s->j, err);
  fclose(s->fp);
  return st;
}

static void test_compact_and_pretty(void **state) {
  (void)state;
  for (int indent = 0; indent <= 2; indent += 2) {
    sink s;
    sink_open(&s, indent);
    lv_json *j = &s.j;
    lv_json_begin_object(j);
    lv_json_kv_string(j, "roping", "1:1");
    lv_json_kv_number(j, "car_rope", 6.6);
    lv_json_kv_int(j, "count", -3);
    lv_json_kv_bool(j, "ok", 1);
    lv_json_key(j, "none");
    lv_json_null(j);
    lv_json_key(j, "modes");
    lv_json_begin_array(j);
    lv_json_begin_object(j);
    lv_json_kv_int(j, "index", 1);
    lv_json_kv_number(j, "frequency_hz", 0.0);
    lv_json_end_object(j);
    lv_json_end_array(j);
    lv_json_key(j, "empty");
    lv_json_begin_object(j);
    lv_json_end_object(j);
    lv_json_key(j, "v");
    double v[3] = {0.1, -2.5, 1e-20};
    lv_json_number_array(j, v, 3);
    lv_json_end_object(j);
    lv_error err;
    assert_int_equal(sink_close(&s, &err), LV_OK);
    if (indent == 0) {
      assert_string_equal(s.buf,
                          "{\"roping\":\"1:1\",\"car_rope\":6.6,\"count\":-3,\"ok\":true,"
                          "\"none\":null,\"modes\":[{\"index\":1,\"frequency_hz\":0}],"
                          "\"empty\":{},\"v\":[0.1,-2.5,1e-20]}\n");
    } else {
      assert_string_equal(s.buf, "{\n"
                                 "  \"roping\": \"1:1\",\n"
                                 "  \"car_rope\": 6.6,\n"
                                 "  \"count\": -3,\n"
                                 "  \"ok\": true,\n"
                                 "  \"none\": null,\n"
                                 "  \"modes\": [\n"
                                 "    {\n"
                                 "      \"index\": 1,\n"
                                 "      \"frequency_hz\": 0\n"
                                 "    }\n"
                                 "  ],\n"
                                 "  \"empty\": {},\n"
                                 "  \"v\": [0.1, -2.5, 1e-20]\n"
                                 "}\n");
    }
    free(s.buf);
  }
}

static void test_escaping(void **state) {
  (void)state;
  sink s;
  sink_open(&s, 0);
  lv_json_begin_array(&s.j);
  lv_json_string(&s.j, "quote \" backslash \\ slash / tab\t nl\n cr\r bs\b ff\f \x01\x1f\x7f");
  lv_json_string(&s.j, "UTF-8: m/s² µm →");
  lv_json_string(&s.j, NULL);
  lv_json_end_array(&s.j);
  assert_int_equal(sink_close(&s, NULL), LV_OK);
  assert_string_equal(s.buf, "[\"quote \\\" backslash \\\\ slash / tab\\t nl\\n cr\\r bs\\b "
                             "ff\\f \\u0001\\u001f\\u007f\",\"UTF-8: m/s² µm →\",null]\n");
  free(s.buf);
}

/* Numbers: the shortest text that reads back to the same double (checked with strtod). */
static void test_numbers(void **state) {
  (void)state;
  const double xs[] = {0.1, 1.0 / 3, 9.2499, 1e300, -5e-324, 123456789012345678.0, 0.3, 2.0 / 3};
  const char *want[] = {"0.1", "0.3333333333333333", "9.2499", "1e+300", NULL, NULL, "0.3", NULL};
  for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++) {
    sink s;
    sink_open(&s, 0);
    lv_json_number(&s.j, xs[i]);
    assert_int_equal(sink_close(&s, NULL), LV_OK);
    assert_true(strtod(s.buf, NULL) == xs[i]); /* exact round trip */
    s.buf[strlen(s.buf) - 1] = '\0';
    if (want[i]) assert_string_equal(s.buf, want[i]);
    free(s.buf);
  }
  sink s;
  sink_open(&s, 0);
  lv_json_begin_array(&s.j);
  lv_json_number(&s.j, 0.1);
  lv_json_number(&s.j, 1e300);
  lv_json_number(&s.j, -0.0);
  lv_json_number_or_null(&s.j, NAN);
  lv_json_int(&s.j, 9007199254740993LL);
  lv_json_end_array(&s.j);
  assert_int_equal(sink_close(&s, NULL), LV_OK);
  assert_string_equal(s.buf, "[0.1,1e+300,-0,null,9007199254740993]\n");
  free(s.buf);
}

static void expect_failure(void (*build)(lv_json *), lv_status st, const char *message) {
  sink s;
  sink_open(&s, 2);
  build(&s.j);
  lv_error err;
  assert_int_equal(sink_close(&s, &err), st);
  assert_int_equal(err.status, st);
  if (strcmp(err.message, message) != 0)
    fail_msg("message '%s', expected '%s'", err.message, message);
  free(s.buf);
}

static void nan_value(lv_json *j) {
  lv_json_begin_object(j);
  lv_json_kv_number(j, "damping_ratio", NAN);
  lv_json_kv_number(j, "later", 1.0); /* ignored after the error */
  lv_json_end_object(j);
}
static void inf_in_array(lv_json *j) {
  lv_json_begin_array(j);
  lv_json_number(j, -HUGE_VAL);
  lv_json_end_array(j);
}
static void value_without_key(lv_json *j) {
  lv_json_begin_object(j);
  lv_json_int(j, 1);
  lv_json_end_object(j);
}
static void key_in_array(lv_json *j) {
  lv_json_begin_array(j);
  lv_json_key(j, "k");
  lv_json_end_array(j);
}
static void unclosed(lv_json *j) {
  lv_json_begin_object(j);
  lv_json_key(j, "a");
  lv_json_begin_array(j);
}
static void mismatched(lv_json *j) {
  lv_json_begin_object(j);
  lv_json_end_array(j);
}
static void dangling_key(lv_json *j) {
  lv_json_begin_object(j);
  lv_json_key(j, "a");
  lv_json_end_object(j);
}
static void two_keys(lv_json *j) {
  lv_json_begin_object(j);
  lv_json_key(j, "a");
  lv_json_key(j, "b");
}
static void two_values(lv_json *j) {
  lv_json_int(j, 1);
  lv_json_int(j, 2);
}
static void nothing(lv_json *j) { (void)j; }
static void too_deep(lv_json *j) {
  for (int i = 0; i <= LV_JSON_MAX_DEPTH; i++) lv_json_begin_array(j);
}

static void test_errors(void **state) {
  (void)state;
  expect_failure(nan_value, LV_ERR_NUMERIC,
                 "JSON: 'damping_ratio' is NaN (numerical failure; JSON has no NaN or infinity)");
  expect_failure(inf_in_array, LV_ERR_NUMERIC,
                 "JSON: a result is infinite (numerical failure; JSON has no NaN or infinity)");
  expect_failure(value_without_key, LV_ERR_INPUT, "JSON: number inside an object without a key");
  expect_failure(key_in_array, LV_ERR_INPUT, "JSON: key inside an array");
  expect_failure(unclosed, LV_ERR_INPUT, "JSON: 2 unclosed array(s)");
  expect_failure(mismatched, LV_ERR_INPUT, "JSON: ']' without a matching '['");
  expect_failure(dangling_key, LV_ERR_INPUT, "JSON: key without a value at the end of an object");
  expect_failure(two_keys, LV_ERR_INPUT, "JSON: key without a value");
  expect_failure(two_values, LV_ERR_INPUT, "JSON: number after the end of the top-level value");
  expect_failure(nothing, LV_ERR_INPUT, "JSON: nothing was written");
  expect_failure(too_deep, LV_ERR_INPUT, "JSON: nesting deeper than 64");

  /* A stream that cannot be written: LV_ERR_IO. */
  FILE *ro = fopen(test_source_path("CMakeLists.txt"), "r");
  assert_non_null(ro);
  lv_json j;
  lv_json_init(&j, ro, 0);
  lv_json_begin_object(&j);
  lv_json_end_object(&j);
  lv_error err;
  assert_int_equal(lv_json_finish(&j, &err), LV_ERR_IO);
  fclose(ro);
  assert_true(lv_json_failed(&j));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_compact_and_pretty),
      cmocka_unit_test(test_escaping),
      cmocka_unit_test(test_numbers),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
