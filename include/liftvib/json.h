/* A tiny streaming JSON writer onto a FILE*, with a sticky error state.
 *
 *   lv_json j;
 *   lv_json_init(&j, fp, 2);                 // 2-space indentation; 0 writes one line
 *   lv_json_begin_object(&j);
 *   lv_json_kv_string(&j, "roping", "1:1");
 *   lv_json_key(&j, "modes");
 *   lv_json_begin_array(&j);
 *   lv_json_number(&j, 9.2499);
 *   lv_json_end_array(&j);
 *   lv_json_end_object(&j);
 *   if (lv_json_finish(&j, err) != LV_OK) ...   // LV_ERR_INPUT or LV_ERR_IO
 *
 * Calls never fail individually: the first misuse (a value without a key inside an object, a
 * key inside an array, an unbalanced end, a NaN or infinite number, nesting deeper than
 * LV_JSON_MAX_DEPTH, a second top-level value) or write error is remembered, later calls are
 * ignored, and lv_json_finish reports it. Misuse is LV_ERR_INPUT, a non-finite number
 * LV_ERR_NUMERIC (a result that is NaN or infinite is a numerical failure; JSON has no NaN:
 * write lv_json_number_or_null for values that may be missing), write failures LV_ERR_IO. lv_json_finish also checks that every object and array was closed and ends the
 * output with a newline. Strings must be UTF-8; '"', '\\' and control characters are escaped.
 * Numbers are written in the shortest form that reads back to the same double ("%.15g" ..
 * "%.17g"), integers exactly. */
#ifndef LIFTVIB_JSON_H
#define LIFTVIB_JSON_H

#include <stdio.h>

#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LV_JSON_MAX_DEPTH 64

typedef struct {
  FILE *fp;
  int indent;                         /* spaces per level; 0: compact, one line */
  int depth;                          /* open containers */
  char kind[LV_JSON_MAX_DEPTH];       /* '{' or '[' per level */
  int count[LV_JSON_MAX_DEPTH];       /* items written per level */
  char compact[LV_JSON_MAX_DEPTH];    /* array written on one line */
  int after_key;                      /* a key was written, its value is due */
  int done;                           /* the top-level value is complete */
  lv_status status;                   /* first error, LV_OK when none */
  char message[256];                  /* its description */
} lv_json;

void lv_json_init(lv_json *j, FILE *fp, int indent);

void lv_json_begin_object(lv_json *j);
void lv_json_end_object(lv_json *j);
void lv_json_begin_array(lv_json *j);
/* An array whose items (numbers, strings) are written on one line even when indenting. */
void lv_json_begin_array_compact(lv_json *j);
void lv_json_end_array(lv_json *j);

/* The key of the next value; only inside an object. */
void lv_json_key(lv_json *j, const char *key);

void lv_json_string(lv_json *j, const char *s); /* NULL writes null */
void lv_json_number(lv_json *j, double x);      /* NaN/Inf: error */
void lv_json_number_or_null(lv_json *j, double x); /* NaN/Inf: null */
void lv_json_int(lv_json *j, long long v);
void lv_json_bool(lv_json *j, int b);
void lv_json_null(lv_json *j);
/* An array of n numbers on one line. */
void lv_json_number_array(lv_json *j, const double *x, size_t n);

/* Key + value in one call. */
void lv_json_kv_string(lv_json *j, const char *key, const char *s);
void lv_json_kv_number(lv_json *j, const char *key, double x);
void lv_json_kv_int(lv_json *j, const char *key, long long v);
void lv_json_kv_bool(lv_json *j, const char *key, int b);

/* Nonzero once an error has occurred. */
int lv_json_failed(const lv_json *j);
/* Checks completeness and the stream, writes the final newline and reports the first error.
 * Does not close fp. */
lv_status lv_json_finish(lv_json *j, lv_error *err);

#ifdef __cplusplus
}
#endif
#endif
