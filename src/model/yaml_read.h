/* Internal to src/model: typed, validated access to a libyaml document.
 *
 * The installation loader walks a libyaml document (document API, so every
 * node carries its line) and asks this layer for maps, numbers, integers and
 * strings. Each helper checks the type, finiteness and range of one value and,
 * on failure, writes ONE message "FILE:LINE: dotted.key: text" through
 * lv_error_at and returns LV_ERR_INPUT. The loader stays a readable schema. */
#ifndef LIFTVIB_MODEL_YAML_READ_H
#define LIFTVIB_MODEL_YAML_READ_H

#include <stdbool.h>
#include <stddef.h>
#include <yaml.h>

#include "liftvib/status.h"

typedef struct {
  yaml_document_t *doc;
  const char *file; /* name used in messages */
  lv_error *err;
} lv_yr;

/* Every nonzero number of an installation file has a magnitude in this range. */
#define LV_YR_MIN_MAGNITUDE 1e-12
#define LV_YR_MAX_MAGNITUDE 1e12

/* Valid ranges of numeric values; the message names the range. */
typedef enum {
  LV_YR_ANY,      /* any finite value */
  LV_YR_POSITIVE, /* > 0 */
  LV_YR_NONNEG,   /* >= 0 */
  LV_YR_UNIT,     /* [0, 1) */
  LV_YR_GRAVITY   /* (0, 100] */
} lv_yr_range;

/* Reads a whole YAML file of at most LV_YAML_MAX_BYTES into *buf (malloc'ed, NUL-terminated,
 * free it); `what` names the kind of file in messages ("installation file"). */
lv_status lv_yr_read_file(const char *path, const char *what, char **buf, size_t *len,
                          lv_error *err);

/* Bounds that keep libyaml linear in its input, checked before a document is loaded: at most
 * LV_YAML_MAX_BYTES, and maps and lists nested at most LV_YAML_MAX_DEPTH deep (found with
 * libyaml's event parser, which stops at the first level too deep; libyaml's own cost grows
 * with the square of the depth). Syntax errors are left to the loader. */
lv_status lv_yr_check_limits(const char *text, size_t len, const char *file, lv_error *err);

/* Checks the limits, loads the one document of text into *doc (delete it with
 * yaml_document_delete when LV_OK), and refuses a second document; `what` names the kind of
 * file ("an installation file"). Syntax errors give "FILE:LINE: YAML syntax error: ...". */
lv_status lv_yr_load_single(const char *text, size_t len, const char *file, const char *what,
                            yaml_document_t *doc, lv_error *err);

/* 1-based line of a node (libyaml marks are 0-based). */
int lv_yr_line(const yaml_node_t *n);

/* A short description of what a node is, for "expected X, got Y". */
const char *lv_yr_describe(const yaml_node_t *n);

/* Appends "parent.key" (or "key" when parent is empty) into buf. */
void lv_yr_path(char *buf, size_t cap, const char *parent, const char *key);

/* Requires node to be a map; `path` names it. */
lv_status lv_yr_expect_map(lv_yr *r, const yaml_node_t *node, const char *path);

/* Checks the keys of a map: every key a plain scalar, none repeated, each one
 * of `allowed` (NULL-terminated). An unknown key gets the nearest allowed name
 * suggested (Levenshtein distance) or, when none is close, the list of names. */
lv_status lv_yr_check_keys(lv_yr *r, const yaml_node_t *map, const char *path,
                           const char *const *allowed);

/* Value of key in map, NULL when absent; *key_line gets the key's line. */
yaml_node_t *lv_yr_get(lv_yr *r, const yaml_node_t *map, const char *key, int *key_line);

/* Error for a required key that is absent: reported at the line of the key
 * that owns the map ("car:"), or of the map itself at the top level. */
lv_status lv_yr_missing(lv_yr *r, const yaml_node_t *map, const char *path, const char *what);

/* A finite number in range; `unit` (may be "") is quoted in messages. */
lv_status lv_yr_number(lv_yr *r, const yaml_node_t *node, const char *path, lv_yr_range range,
                       const char *unit, double *out);

/* A whole number in [lo, hi]. */
lv_status lv_yr_integer(lv_yr *r, const yaml_node_t *node, const char *path, long lo, long hi,
                        long *out);

/* A scalar string (quoted or plain) copied into buf of size cap. */
lv_status lv_yr_string(lv_yr *r, const yaml_node_t *node, const char *path, char *buf,
                       size_t cap);

/* Convenience for map fields: looks up key under map (path `parent`), and if
 * present reads it as above; *present (may be NULL) tells whether it was
 * there, *line (may be NULL) its value's line. Absent and required gives the
 * missing-key error. */
lv_status lv_yr_field_number(lv_yr *r, const yaml_node_t *map, const char *parent,
                             const char *key, bool required, lv_yr_range range,
                             const char *unit, double *out, bool *present, int *line);
lv_status lv_yr_field_integer(lv_yr *r, const yaml_node_t *map, const char *parent,
                              const char *key, bool required, long lo, long hi, long *out,
                              bool *present, int *line);

/* Levenshtein edit distance (ASCII, case-sensitive), for the suggestions. */
size_t lv_yr_edit_distance(const char *a, const char *b);

#endif
