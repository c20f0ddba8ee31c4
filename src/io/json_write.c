/* Streaming JSON writer (see include/liftvib/json.h): tracks nesting to place commas, newlines
 * and indentation, and remembers the first error instead of failing call by call. */
#include "liftvib/json.h"

#include <langinfo.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

static void fail(lv_json *j, lv_status st, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static void fail(lv_json *j, lv_status st, const char *fmt, ...) {
  if (j->status != LV_OK) return;
  j->status = st;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(j->message, sizeof j->message, fmt, ap);
  va_end(ap);
}

void lv_json_init(lv_json *j, FILE *fp, int indent) {
  memset(j, 0, sizeof *j);
  j->fp = fp;
  j->indent = indent < 0 ? 0 : (indent > 16 ? 16 : indent);
  if (!fp) fail(j, LV_ERR_IO, "JSON output has no stream");
}

static void newline(lv_json *j) {
  if (!j->indent) return;
  fputc('\n', j->fp);
  for (int i = 0; i < j->depth * j->indent; i++) fputc(' ', j->fp);
}

static int in_compact(const lv_json *j) { return j->depth > 0 && j->compact[j->depth - 1]; }

/* Separator and position before a value (or a key, when is_key). Returns 0 on misuse. */
static int before(lv_json *j, int is_key, const char *what) {
  if (j->status != LV_OK) return 0;
  if (j->done) {
    fail(j, LV_ERR_INPUT, "JSON: %s after the end of the top-level value", what);
    return 0;
  }
  if (j->depth == 0) {
    if (is_key) fail(j, LV_ERR_INPUT, "JSON: key outside an object");
    return !is_key;
  }
  char kind = j->kind[j->depth - 1];
  if (kind == '{') {
    if (!is_key && !j->after_key) {
      fail(j, LV_ERR_INPUT, "JSON: %s inside an object without a key", what);
      return 0;
    }
    if (is_key && j->after_key) {
      fail(j, LV_ERR_INPUT, "JSON: key without a value");
      return 0;
    }
    if (!is_key) return 1; /* the key already placed the separator */
  } else if (is_key) {
    fail(j, LV_ERR_INPUT, "JSON: key inside an array");
    return 0;
  }
  if (j->count[j->depth - 1]++ > 0) fputc(',', j->fp);
  if (in_compact(j)) {
    if (j->count[j->depth - 1] > 1 && j->indent) fputc(' ', j->fp);
  } else {
    newline(j);
  }
  return 1;
}

static void after_value(lv_json *j) {
  j->after_key = 0;
  if (j->depth == 0) j->done = 1;
}

static void begin(lv_json *j, char kind, int compact) {
  if (!before(j, 0, kind == '{' ? "object" : "array")) return;
  if (j->depth >= LV_JSON_MAX_DEPTH) {
    fail(j, LV_ERR_INPUT, "JSON: nesting deeper than %d", LV_JSON_MAX_DEPTH);
    return;
  }
  fputc(kind, j->fp);
  j->after_key = 0;
  j->kind[j->depth] = kind;
  j->count[j->depth] = 0;
  j->compact[j->depth] = (char)(compact || in_compact(j));
  j->depth++;
}

static void end(lv_json *j, char kind) {
  if (j->status != LV_OK) return;
  if (j->depth == 0 || j->kind[j->depth - 1] != kind) {
    fail(j, LV_ERR_INPUT, "JSON: '%c' without a matching '%c'", kind == '{' ? '}' : ']', kind);
    return;
  }
  if (j->after_key) {
    fail(j, LV_ERR_INPUT, "JSON: key without a value at the end of an object");
    return;
  }
  int had = j->count[j->depth - 1] > 0;
  int compact = in_compact(j);
  j->depth--;
  if (had && !compact) newline(j);
  fputc(kind == '{' ? '}' : ']', j->fp);
  after_value(j);
}

void lv_json_begin_object(lv_json *j) { begin(j, '{', 0); }
void lv_json_end_object(lv_json *j) { end(j, '{'); }
void lv_json_begin_array(lv_json *j) { begin(j, '[', 0); }
void lv_json_begin_array_compact(lv_json *j) { begin(j, '[', 1); }
void lv_json_end_array(lv_json *j) { end(j, '['); }

static void write_string(FILE *fp, const char *s) {
  static const char hex[] = "0123456789abcdef";
  fputc('"', fp);
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    unsigned char ch = *p;
    switch (ch) {
    case '"': fputs("\\\"", fp); break;
    case '\\': fputs("\\\\", fp); break;
    case '\n': fputs("\\n", fp); break;
    case '\r': fputs("\\r", fp); break;
    case '\t': fputs("\\t", fp); break;
    case '\b': fputs("\\b", fp); break;
    case '\f': fputs("\\f", fp); break;
    default:
      if (ch < 0x20 || ch == 0x7f) {
        fputs("\\u00", fp);
        fputc(hex[ch >> 4], fp);
        fputc(hex[ch & 15], fp);
      } else {
        fputc(ch, fp);
      }
    }
  }
  fputc('"', fp);
}

void lv_json_key(lv_json *j, const char *key) {
  if (!key) {
    fail(j, LV_ERR_INPUT, "JSON: NULL key");
    return;
  }
  if (!before(j, 1, "key")) return;
  write_string(j->fp, key);
  fputs(j->indent ? ": " : ":", j->fp);
  j->after_key = 1;
}

void lv_json_string(lv_json *j, const char *s) {
  if (!before(j, 0, "string")) return;
  if (s)
    write_string(j->fp, s);
  else
    fputs("null", j->fp);
  after_value(j);
}

/* Shortest of %.15g..%.17g that reads back to x; "." whatever the locale. */
static void format_number(char *buf, size_t n, double x) {
  /* Switching locales costs about a microsecond: only when the decimal point is not '.'. */
  const char *radix = nl_langinfo(RADIXCHAR);
  int dot = radix && radix[0] == '.' && radix[1] == '\0';
  locale_t c = dot ? (locale_t)0 : newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
  locale_t old = c ? uselocale(c) : (locale_t)0;
  for (int p = 15; p <= 17; p++) {
    snprintf(buf, n, "%.*g", p, x);
    if (strtod(buf, NULL) == x) break;
  }
  if (c) {
    uselocale(old);
    freelocale(c);
  }
}

void lv_json_number(lv_json *j, double x) {
  if (j->status != LV_OK) return;
  if (!isfinite(x)) {
    fail(j, LV_ERR_NUMERIC, "JSON: a result is %s (numerical failure; JSON has no NaN or infinity)",
         isnan(x) ? "NaN" : "infinite");
    return;
  }
  if (!before(j, 0, "number")) return;
  char buf[40];
  format_number(buf, sizeof buf, x);
  fputs(buf, j->fp);
  after_value(j);
}

void lv_json_number_or_null(lv_json *j, double x) {
  if (isfinite(x))
    lv_json_number(j, x);
  else
    lv_json_null(j);
}

void lv_json_int(lv_json *j, long long v) {
  if (!before(j, 0, "number")) return;
  fprintf(j->fp, "%lld", v);
  after_value(j);
}

void lv_json_bool(lv_json *j, int b) {
  if (!before(j, 0, "boolean")) return;
  fputs(b ? "true" : "false", j->fp);
  after_value(j);
}

void lv_json_null(lv_json *j) {
  if (!before(j, 0, "null")) return;
  fputs("null", j->fp);
  after_value(j);
}

void lv_json_number_array(lv_json *j, const double *x, size_t n) {
  lv_json_begin_array_compact(j);
  for (size_t i = 0; i < n && j->status == LV_OK; i++) lv_json_number(j, x[i]);
  lv_json_end_array(j);
}

void lv_json_kv_string(lv_json *j, const char *key, const char *s) {
  lv_json_key(j, key);
  lv_json_string(j, s);
}

void lv_json_kv_number(lv_json *j, const char *key, double x) {
  lv_json_key(j, key);
  if (j->status == LV_OK && !isfinite(x)) {
    fail(j, LV_ERR_NUMERIC, "JSON: '%s' is %s (numerical failure; JSON has no NaN or infinity)",
         key, isnan(x) ? "NaN" : "infinite");
    return;
  }
  lv_json_number(j, x);
}

void lv_json_kv_int(lv_json *j, const char *key, long long v) {
  lv_json_key(j, key);
  lv_json_int(j, v);
}

void lv_json_kv_bool(lv_json *j, const char *key, int b) {
  lv_json_key(j, key);
  lv_json_bool(j, b);
}

int lv_json_failed(const lv_json *j) { return j->status != LV_OK; }

lv_status lv_json_finish(lv_json *j, lv_error *err) {
  if (j->status == LV_OK) {
    if (j->depth > 0)
      fail(j, LV_ERR_INPUT, "JSON: %d unclosed %s", j->depth,
           j->kind[j->depth - 1] == '{' ? "object(s)" : "array(s)");
    else if (!j->done)
      fail(j, LV_ERR_INPUT, "JSON: nothing was written");
  }
  if (j->status == LV_OK) {
    fputc('\n', j->fp);
    if (fflush(j->fp) != 0 || ferror(j->fp)) fail(j, LV_ERR_IO, "JSON: write error");
  }
  if (j->status != LV_OK) return lv_error_set(err, j->status, "%s", j->message);
  return LV_OK;
}
