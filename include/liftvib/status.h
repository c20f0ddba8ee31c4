/* Status codes and error reports shared by every liftvib module.
 *
 * Every library function that can fail returns an lv_status and, when given a
 * non-NULL lv_error, fills it with one human-readable sentence. Input errors
 * name the file, line and key they concern, so the command line can print the
 * message as it is and exit with code 2 (bad input) or 1 (numerical failure). */
#ifndef LIFTVIB_STATUS_H
#define LIFTVIB_STATUS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  LV_OK = 0,
  LV_ERR_INPUT,   /* bad input: file, key, type, range; CLI exit code 2 */
  LV_ERR_NUMERIC, /* divergence, no convergence, singular system; exit 1 */
  LV_ERR_NOMEM,   /* allocation failed; exit 1 */
  LV_ERR_IO       /* a file could not be read or written; exit 2 for inputs, 1 for outputs */
} lv_status;

#define LV_ERROR_MSG_MAX 1024

typedef struct {
  lv_status status;
  char file[256]; /* file concerned, "" when none */
  int line;       /* 1-based line in that file, 0 when unknown */
  char key[128];  /* dotted key path such as "car.mass", "" when none */
  char message[LV_ERROR_MSG_MAX]; /* full sentence, ready to print */
} lv_error;

const char *lv_status_str(lv_status status);

/* Clears an error report (status LV_OK, empty strings). NULL is allowed. */
void lv_error_clear(lv_error *err);

/* Sets err (if not NULL) and returns status, so that callers can write
 * `return lv_error_set(err, LV_ERR_NUMERIC, "...", ...);`. */
lv_status lv_error_set(lv_error *err, lv_status status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* As lv_error_set, for an input error located in a file. The message becomes
 * "FILE:LINE: KEY: <text>" (parts omitted when empty or 0). */
lv_status lv_error_at(lv_error *err, lv_status status, const char *file, int line,
                      const char *key, const char *fmt, ...)
    __attribute__((format(printf, 6, 7)));

/* Exit code the command line uses for a status: 0, 2 for input, 1 otherwise. */
int lv_status_exit_code(lv_status status);

#ifdef __cplusplus
}
#endif
#endif
