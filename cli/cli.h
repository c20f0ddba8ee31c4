/* Shared pieces of the liftvib command line: the command table, option value
 * parsing with clear messages, and loading the installation (file or default).
 * Commands only parse arguments, call the library and write outputs. */
#ifndef LIFTVIB_CLI_H
#define LIFTVIB_CLI_H

#include <stdbool.h>
#include <stddef.h>

#include "liftvib/liftvib.h"

/* Exit codes: 0 success, 1 numerical failure or output error, 2 bad input (128 + signal
 * when interrupted, set by main). */
enum { CLI_OK = 0, CLI_FAIL = 1, CLI_BAD_INPUT = 2 };

/* Memory budget of large computations (--max-memory, taken out of argv by main before the
 * command parses its options; LV_MAX_MEMORY_DEFAULT otherwise). */
extern size_t cli_max_memory;

typedef struct {
  const char *name;
  const char *summary;
  int (*run)(int argc, char **argv); /* argv[0] is the command name */
} cli_command;

/* Prints "liftvib CMD: message" to stderr. */
void cli_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void cli_warn(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Reports an lv_error for command cmd and returns its exit code. */
int cli_report(const char *cmd, lv_status st, const lv_error *err);

/* Parses a finite double in [lo, hi] for option opt; prints an error naming the
 * option and the range and returns false on failure. */
bool cli_parse_double(const char *cmd, const char *opt, const char *text, double lo, double hi,
                      double *out);
bool cli_parse_int(const char *cmd, const char *opt, const char *text, long lo, long hi,
                   long *out);

/* Loads FILE, or the built-in default when path is NULL, printing warnings.
 * Returns CLI_OK or the exit code to use. */
int cli_load_installation(const char *cmd, const char *path, lv_installation *inst);

/* "%.4g" of v, or "n/a" when v is NaN or infinite (text summaries then say what the JSON
 * says with null). Returns one of 8 rotating buffers: up to 8 per printf. */
const char *cli_num(double v);

/* True when path ends in a figure extension (.png, .svg, .pdf); else prints an error naming
 * option opt and the valid extensions and returns false (the command exits 2). */
bool cli_check_plot(const char *cmd, const char *opt, const char *path);

/* True when argv[i] asks for help. */
bool cli_wants_help(int argc, char **argv);

#endif
