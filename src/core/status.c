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

lv_status lv_error_set(lv_error *err, lv_status status, const char *fmt, ...) {
  if (!err) return status;
  lv_error_clear(err);
  err->status = status;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->message, sizeof err->message, fmt, ap);
  va_end(ap);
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
  return status;
}

int lv_status_exit_code(lv_status status) {
  switch (status) {
  case LV_OK: return 0;
  case LV_ERR_INPUT: return 2;
  default: return 1;
  }
}
