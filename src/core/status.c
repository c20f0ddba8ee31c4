/* Status strings and error-report formatting (see include/liftvib/status.h). */
#include "liftvib/status.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *lv_status_str(lv_status status) {
  switch (status) {
  case LV_OK: return "ok";
  case LV_ERR_INPUT: return "bad input";
  case LV_ERR_NUMERIC: return "numerical failure";
  case LV_ERR_NOMEM: return "out of memory";
  case LV_ERR_IO: return "input/output error";
  }
  return "unknown status";
}

void lv_error_clear(lv_error *err) {
  if (!err) return;
  memset(err, 0, sizeof *err);
}

/* Length of the valid UTF-8 sequence at p (at most n bytes), 0 when invalid. */
static size_t utf8_len(const unsigned char *p, size_t n) {
  size_t len = p[0] < 0x80 ? 1 : (p[0] & 0xE0) == 0xC0 ? 2 : (p[0] & 0xF0) == 0xE0 ? 3
             : (p[0] & 0xF8) == 0xF0 ? 4 : 0;
  if (len == 0 || len > n || (len == 2 && p[0] < 0xC2)) return 0;
  for (size_t i = 1; i < len; i++)
    if ((p[i] & 0xC0) != 0x80) return 0;
  return len;
}

/* Messages quote input (names, fields): control bytes and invalid UTF-8 from a binary file
 * are written as \xNN so that a message never prints raw garbage to the terminal. */
static void sanitize(char *m, size_t cap) {
  char out[LV_ERROR_MSG_MAX];
  size_t n = strlen(m), k = 0;
  for (size_t i = 0; i < n && k + 5 < sizeof out;) {
    const unsigned char *p = (const unsigned char *)m + i;
    size_t len = utf8_len(p, n - i);
    if (len == 1 && (p[0] >= 0x20 || p[0] == '\n' || p[0] == '\t') && p[0] != 0x7F) {
      out[k++] = (char)p[0];
    } else if (len > 1) {
      if (k + len >= sizeof out) break;
      memcpy(out + k, p, len);
      k += len;
    } else {
      k += (size_t)snprintf(out + k, sizeof out - k, "\\x%02X", p[0]);
      len = 1;
    }
    i += len;
  }
  out[k] = '\0';
  snprintf(m, cap, "%s", out);
}

lv_status lv_error_set(lv_error *err, lv_status status, const char *fmt, ...) {
  if (!err) return status;
  lv_error_clear(err);
  err->status = status;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->message, sizeof err->message, fmt, ap);
  va_end(ap);
  sanitize(err->message, sizeof err->message);
  return status;
}

lv_status lv_error_at(lv_error *err, lv_status status, const char *file, int line,
                      const char *key, const char *fmt, ...) {
  if (!err) return status;
  lv_error_clear(err);
  err->status = status;
  err->line = line;
  if (file) snprintf(err->file, sizeof err->file, "%s", file);
  if (key) snprintf(err->key, sizeof err->key, "%s", key);
  char text[LV_ERROR_MSG_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  size_t n = 0;
  char *m = err->message;
  size_t cap = sizeof err->message;
  if (err->file[0]) n += (size_t)snprintf(m + n, cap - n, "%s:", err->file);
  if (line > 0 && n < cap) n += (size_t)snprintf(m + n, cap - n, "%d:", line);
  if (n > 0 && n < cap) n += (size_t)snprintf(m + n, cap - n, " ");
  if (err->key[0] && n < cap) n += (size_t)snprintf(m + n, cap - n, "%s: ", err->key);
  if (n < cap) snprintf(m + n, cap - n, "%s", text);
  sanitize(err->message, sizeof err->message);
  return status;
}

int lv_status_exit_code(lv_status status) {
  switch (status) {
  case LV_OK: return 0;
  case LV_ERR_INPUT: return 2;
  default: return 1;
  }
}
