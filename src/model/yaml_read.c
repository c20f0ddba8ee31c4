/* Typed access to a libyaml document with one clear message per bad value
 * (see yaml_read.h). libyaml does no type resolution, so the YAML 1.2 core
 * schema rules for numbers, booleans and null are applied here: a quoted
 * scalar is a string even when it looks like a number, `true`/`yes` are
 * booleans, `.nan`/`.inf` are numbers but not finite ones. */
#include "model/yaml_read.h"

#include "liftvib/limits.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

lv_status lv_yr_read_file(const char *path, const char *what, char **buf, size_t *len,
                          lv_error *err) {
  *buf = NULL;
  *len = 0;
  FILE *fp = fopen(path, "rb");
  if (!fp) return lv_error_at(err, LV_ERR_IO, path, 0, "", "cannot open the %s: %s", what, strerror(errno));
  char *b = NULL;
  size_t n = 0, cap = 0;
  lv_status st = LV_OK;
  for (;;) {
    if (n == cap) {
      /* one byte more than allowed tells a file that is too large */
      if (cap > LV_YAML_MAX_BYTES) {
        st = lv_error_at(err, LV_ERR_INPUT, path, 0, "", "larger than %zu bytes, the limit for %ss",
                         (size_t)LV_YAML_MAX_BYTES, what);
        break;
      }
      cap = cap ? 2 * cap : 8192;
      if (cap > LV_YAML_MAX_BYTES + 1) cap = LV_YAML_MAX_BYTES + 1;
      char *nb = realloc(b, cap + 1);
      if (!nb) {
        st = lv_error_set(err, LV_ERR_NOMEM, "out of memory reading %s", path);
        break;
      }
      b = nb;
    }
    size_t got = fread(b + n, 1, cap - n, fp);
    n += got;
    if (got == 0) {
      if (ferror(fp))
        st = lv_error_at(err, LV_ERR_IO, path, 0, "", "cannot read the %s: %s", what, strerror(errno));
      break;
    }
  }
  fclose(fp);
  if (st == LV_OK && n > LV_YAML_MAX_BYTES)
    st = lv_error_at(err, LV_ERR_INPUT, path, 0, "", "larger than %zu bytes, the limit for %ss",
                     (size_t)LV_YAML_MAX_BYTES, what);
  if (st != LV_OK) {
    free(b);
    return st;
  }
  if (!b && !(b = malloc(1))) return lv_error_set(err, LV_ERR_NOMEM, "out of memory reading %s", path);
  b[n] = '\0';
  *buf = b;
  *len = n;
  return LV_OK;
}

lv_status lv_yr_check_limits(const char *text, size_t len, const char *file, lv_error *err) {
  if (len > LV_YAML_MAX_BYTES)
    return lv_error_at(err, LV_ERR_INPUT, file, 0, "", "larger than %zu bytes: not accepted",
                       (size_t)LV_YAML_MAX_BYTES);
  yaml_parser_t p;
  if (!yaml_parser_initialize(&p)) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
  lv_status st = LV_OK;
  int depth = 0;
  for (;;) {
    yaml_event_t ev;
    if (!yaml_parser_parse(&p, &ev)) break; /* the loader reports syntax errors */
    yaml_event_type_t type = ev.type;
    int line = (int)ev.start_mark.line + 1;
    /* An explicit tag (mass: !!str 70.5) would be lost by the document API, which tags every
     * plain scalar as a string: refused rather than misread. */
    const yaml_char_t *tag = type == YAML_SCALAR_EVENT ? ev.data.scalar.tag
                             : type == YAML_MAPPING_START_EVENT ? ev.data.mapping_start.tag
                             : type == YAML_SEQUENCE_START_EVENT ? ev.data.sequence_start.tag
                                                                  : NULL;
    if (tag) {
      st = lv_error_at(err, LV_ERR_INPUT, file, line, "",
                       "explicit YAML tags such as '%.40s' are not accepted; write the value "
                       "plainly",
                       (const char *)tag);
      yaml_event_delete(&ev);
      break;
    }
    yaml_event_delete(&ev);
    if (type == YAML_MAPPING_START_EVENT || type == YAML_SEQUENCE_START_EVENT) {
      if (++depth > LV_YAML_MAX_DEPTH) {
        st = lv_error_at(err, LV_ERR_INPUT, file, line, "",
                         "maps and lists nested more than %d deep: not accepted",
                         LV_YAML_MAX_DEPTH);
        break;
      }
    } else if (type == YAML_MAPPING_END_EVENT || type == YAML_SEQUENCE_END_EVENT) {
      depth--;
    } else if (type == YAML_STREAM_END_EVENT) {
      break;
    }
  }
  yaml_parser_delete(&p);
  return st;
}

/* Line of a byte offset, for reader errors (bad encoding) that carry no mark. */
static int line_of_offset(const char *text, size_t len, size_t off) {
  int line = 1;
  for (size_t i = 0; i < off && i < len; i++)
    if (text[i] == '\n') line++;
  return line;
}

static lv_status parser_error(const yaml_parser_t *p, const char *yaml, size_t len,
                              const char *file, lv_error *err) {
  const char *problem = p->problem ? p->problem : "cannot parse";
  if (p->error == YAML_READER_ERROR)
    return lv_error_at(err, LV_ERR_INPUT, file, line_of_offset(yaml, len, p->problem_offset), "",
                       "not valid YAML text: %s", problem);
  int line = (int)p->problem_mark.line + 1;
  if (p->context)
    return lv_error_at(err, LV_ERR_INPUT, file, line, "",
                       "YAML syntax error: %s (%s, line %d)", problem, p->context,
                       (int)p->context_mark.line + 1);
  return lv_error_at(err, LV_ERR_INPUT, file, line, "", "YAML syntax error: %s", problem);
}

lv_status lv_yr_load_single(const char *text, size_t len, const char *file, const char *what,
                            yaml_document_t *doc, lv_error *err) {
  lv_status st = lv_yr_check_limits(text, len, file, err);
  if (st != LV_OK) return st;
  yaml_parser_t parser;
  if (!yaml_parser_initialize(&parser)) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);
  if (!yaml_parser_load(&parser, doc)) {
    st = parser_error(&parser, text, len, file, err);
    yaml_parser_delete(&parser);
    return st;
  }
  /* A second document would be silently ignored; say so instead. */
  if (yaml_document_get_root_node(doc)) {
    yaml_document_t extra;
    if (!yaml_parser_load(&parser, &extra)) {
      st = parser_error(&parser, text, len, file, err);
    } else {
      yaml_node_t *x = yaml_document_get_root_node(&extra);
      if (x)
        st = lv_error_at(err, LV_ERR_INPUT, file, lv_yr_line(x), "",
                         "a second YAML document starts here; %s holds one", what);
      yaml_document_delete(&extra);
    }
  }
  yaml_parser_delete(&parser);
  if (st != LV_OK) yaml_document_delete(doc);
  return st;
}

int lv_yr_line(const yaml_node_t *n) { return n ? (int)n->start_mark.line + 1 : 0; }

static const char *scalar_text(const yaml_node_t *n) { return (const char *)n->data.scalar.value; }

static bool is_plain(const yaml_node_t *n) {
  return n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE ||
         n->data.scalar.style == YAML_ANY_SCALAR_STYLE;
}

static bool text_in(const char *s, const char *const *words) {
  for (; *words; words++)
    if (strcmp(s, *words) == 0) return true;
  return false;
}

static bool is_null_scalar(const yaml_node_t *n) {
  static const char *const nulls[] = {"", "~", "null", "Null", "NULL", NULL};
  return n->type == YAML_SCALAR_NODE && is_plain(n) && text_in(scalar_text(n), nulls);
}

static bool is_bool_scalar(const yaml_node_t *n) {
  /* YAML 1.1 words as well: users write yes/no and expect a boolean. */
  static const char *const bools[] = {"true", "True", "TRUE", "false", "False", "FALSE",
                                      "yes",  "Yes",  "YES",  "no",    "No",    "NO",
                                      "on",   "On",   "ON",   "off",   "Off",   "OFF", NULL};
  return n->type == YAML_SCALAR_NODE && is_plain(n) && text_in(scalar_text(n), bools);
}

static bool is_nonfinite_scalar(const char *s) {
  static const char *const words[] = {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF",
                                      "-.inf", "-.Inf", "-.INF", ".nan", ".NaN", ".NAN",
                                      "inf", "-inf", "+inf", "nan", "NaN", "infinity",
                                      "Infinity", "-infinity", "-Infinity", NULL};
  return text_in(s, words);
}

/* YAML 1.2 core float/int: [-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)? */
static bool is_decimal_number(const char *s) {
  const char *p = s;
  if (*p == '+' || *p == '-') p++;
  size_t digits = 0;
  while (isdigit((unsigned char)*p)) p++, digits++;
  if (*p == '.') {
    p++;
    while (isdigit((unsigned char)*p)) p++, digits++;
  }
  if (digits == 0) return false;
  if (*p == 'e' || *p == 'E') {
    p++;
    if (*p == '+' || *p == '-') p++;
    if (!isdigit((unsigned char)*p)) return false;
    while (isdigit((unsigned char)*p)) p++;
  }
  return *p == '\0';
}

const char *lv_yr_describe(const yaml_node_t *n) {
  if (!n) return "nothing";
  switch (n->type) {
  case YAML_MAPPING_NODE: return "a map";
  case YAML_SEQUENCE_NODE: return "a list";
  case YAML_SCALAR_NODE:
    if (is_null_scalar(n)) return "an empty value";
    if (is_bool_scalar(n)) return "a boolean";
    if (!is_plain(n)) return "a quoted string";
    if (is_decimal_number(scalar_text(n))) return "a number";
    return "a string";
  default: return "nothing";
  }
}

void lv_yr_path(char *buf, size_t cap, const char *parent, const char *key) {
  if (parent && parent[0])
    snprintf(buf, cap, "%s.%s", parent, key);
  else
    snprintf(buf, cap, "%s", key);
}

lv_status lv_yr_expect_map(lv_yr *r, const yaml_node_t *node, const char *path) {
  if (node && node->type == YAML_MAPPING_NODE) return LV_OK;
  return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(node), path,
                     "expected a map of keys, got %s", lv_yr_describe(node));
}

size_t lv_yr_edit_distance(const char *a, const char *b) {
  /* Two-row dynamic programme; keys are short, so a fixed bound is fine. */
  enum { MAXLEN = 128 };
  size_t la = strlen(a), lb = strlen(b);
  if (la > MAXLEN || lb > MAXLEN) return la > lb ? la : lb;
  size_t prev[MAXLEN + 1], cur[MAXLEN + 1];
  for (size_t j = 0; j <= lb; j++) prev[j] = j;
  for (size_t i = 1; i <= la; i++) {
    cur[0] = i;
    for (size_t j = 1; j <= lb; j++) {
      size_t sub = prev[j - 1] + (a[i - 1] != b[j - 1]);
      size_t del = prev[j] + 1, ins = cur[j - 1] + 1;
      size_t m = sub < del ? sub : del;
      cur[j] = m < ins ? m : ins;
    }
    memcpy(prev, cur, (lb + 1) * sizeof prev[0]);
  }
  return prev[lb];
}

static lv_status unknown_key(lv_yr *r, const yaml_node_t *key, const char *path,
                             const char *const *allowed) {
  const char *name = scalar_text(key);
  char full[256];
  lv_yr_path(full, sizeof full, path, name);
  const char *best = NULL;
  size_t best_d = (size_t)-1;
  for (const char *const *a = allowed; *a; a++) {
    size_t d = lv_yr_edit_distance(name, *a);
    if (d < best_d) best_d = d, best = *a;
  }
  /* A suggestion is only useful when it is close: at most a third of the
   * longer name edited, and at least 2 edits allowed for short names. */
  size_t ln = strlen(name), lb = best ? strlen(best) : 0;
  size_t limit = (ln > lb ? ln : lb) / 3;
  if (limit < 2) limit = 2;
  if (best && best_d <= limit && best_d < ln) /* never "did you mean" a rewrite of all of it */
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(key), full,
                       "unknown key '%s' (did you mean '%s'?)", name, best);
  char list[512] = "";
  size_t n = 0;
  for (const char *const *a = allowed; *a && n < sizeof list; a++)
    n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", a == allowed ? "" : ", ", *a);
  return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(key), full,
                     "unknown key '%s'; valid keys here: %s", name, list);
}

lv_status lv_yr_check_keys(lv_yr *r, const yaml_node_t *map, const char *path,
                           const char *const *allowed) {
  for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
    yaml_node_t *k = yaml_document_get_node(r->doc, p->key);
    if (!k || k->type != YAML_SCALAR_NODE || is_null_scalar(k))
      return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(k), path,
                         "keys must be plain names, got %s as a key", lv_yr_describe(k));
    for (yaml_node_pair_t *q = map->data.mapping.pairs.start; q < p; q++) {
      yaml_node_t *k0 = yaml_document_get_node(r->doc, q->key);
      if (k0 && k0->type == YAML_SCALAR_NODE && strcmp(scalar_text(k0), scalar_text(k)) == 0) {
        char full[256];
        lv_yr_path(full, sizeof full, path, scalar_text(k));
        return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(k), full,
                           "duplicate key '%s' (first given on line %d)", scalar_text(k),
                           lv_yr_line(k0));
      }
    }
    if (!text_in(scalar_text(k), allowed)) return unknown_key(r, k, path, allowed);
  }
  return LV_OK;
}

yaml_node_t *lv_yr_get(lv_yr *r, const yaml_node_t *map, const char *key, int *key_line) {
  for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
    yaml_node_t *k = yaml_document_get_node(r->doc, p->key);
    if (k && k->type == YAML_SCALAR_NODE && strcmp(scalar_text(k), key) == 0) {
      if (key_line) *key_line = lv_yr_line(k);
      return yaml_document_get_node(r->doc, p->value);
    }
  }
  return NULL;
}

/* Line of the key that owns a map ("car:" for the car block), found by
 * scanning the document (error path only); the map's own line when it has no
 * owning key (the top level, list items). A block map starts at its first
 * key, which is not where a reader looks for the block. */
static int owner_line(lv_yr *r, const yaml_node_t *map) {
  for (yaml_node_t *n = r->doc->nodes.start; n < r->doc->nodes.top; n++) {
    if (n->type != YAML_MAPPING_NODE) continue;
    for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; p++)
      if (yaml_document_get_node(r->doc, p->value) == map)
        return lv_yr_line(yaml_document_get_node(r->doc, p->key));
  }
  return lv_yr_line(map);
}

lv_status lv_yr_missing(lv_yr *r, const yaml_node_t *map, const char *path, const char *what) {
  return lv_error_at(r->err, LV_ERR_INPUT, r->file, owner_line(r, map), path,
                     "missing required key%s%s", what && what[0] ? " " : "", what ? what : "");
}

/* Reads a finite number, or reports the type problem. */
static lv_status read_number(lv_yr *r, const yaml_node_t *node, const char *path, double *out) {
  int line = lv_yr_line(node);
  if (!node || node->type != YAML_SCALAR_NODE || is_null_scalar(node) || is_bool_scalar(node))
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, line, path, "expected a number, got %s",
                       lv_yr_describe(node));
  const char *s = scalar_text(node);
  if (!is_plain(node))
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, line, path,
                       "expected a number, got the quoted string '%s' (remove the quotes)", s);
  if (is_nonfinite_scalar(s))
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, line, path,
                       "must be a finite number, got '%s'", s);
  if (!is_decimal_number(s))
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, line, path,
                       "expected a number, got the string '%s'", s);
  errno = 0;
  double v = strtod(s, NULL);
  if (!isfinite(v))
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, line, path,
                       "must be a finite number, '%s' overflows", s);
  /* No parameter of a lift is anywhere near these in SI units; beyond them products of a few
   * parameters overflow (flux_linkage_rms: 1e308 gave a torque constant of inf). */
  if (v != 0.0 && !(fabs(v) >= LV_YR_MIN_MAGNITUDE && fabs(v) <= LV_YR_MAX_MAGNITUDE))
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, line, path,
                       "%g is out of the range of physical values (0 or a magnitude in [%g, %g])",
                       v, LV_YR_MIN_MAGNITUDE, LV_YR_MAX_MAGNITUDE);
  *out = v;
  return LV_OK;
}

/* "> 0 kg", "in [0, 1)", ...: the valid range as the messages quote it. */
static void range_text(lv_yr_range range, const char *unit, char *buf, size_t cap) {
  const char *u = unit ? unit : "";
  const char *sp = u[0] ? " " : "";
  switch (range) {
  case LV_YR_ANY: snprintf(buf, cap, "any finite value%s%s", u[0] ? ", in " : "", u); break;
  case LV_YR_POSITIVE: snprintf(buf, cap, "> 0%s%s", sp, u); break;
  case LV_YR_NONNEG: snprintf(buf, cap, ">= 0%s%s", sp, u); break;
  case LV_YR_UNIT: snprintf(buf, cap, "in [0, 1)"); break;
  case LV_YR_GRAVITY: snprintf(buf, cap, "in (0, 100]%s%s", sp, u); break;
  }
}

static bool in_range(lv_yr_range range, double v) {
  switch (range) {
  case LV_YR_ANY: return true;
  case LV_YR_POSITIVE: return v > 0;
  case LV_YR_NONNEG: return v >= 0;
  case LV_YR_UNIT: return v >= 0 && v < 1;
  case LV_YR_GRAVITY: return v > 0 && v <= 100;
  }
  return false;
}

lv_status lv_yr_number(lv_yr *r, const yaml_node_t *node, const char *path, lv_yr_range range,
                       const char *unit, double *out) {
  double v = 0.0; /* set by read_number on success; initialised for -O3's flow analysis */
  lv_status st = read_number(r, node, path, &v);
  if (st != LV_OK) return st;
  if (!in_range(range, v)) {
    char rule[64];
    range_text(range, unit, rule, sizeof rule);
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(node), path,
                       "must be %s, got %g", rule, v);
  }
  *out = v;
  return LV_OK;
}

lv_status lv_yr_integer(lv_yr *r, const yaml_node_t *node, const char *path, long lo, long hi,
                        long *out) {
  double v = 0.0; /* as in lv_yr_number */
  lv_status st = read_number(r, node, path, &v);
  if (st != LV_OK) return st;
  if (v != floor(v))
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(node), path,
                       "must be a whole number in [%ld, %ld], got %g", lo, hi, v);
  if (v < (double)lo || v > (double)hi)
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(node), path,
                       "must be a whole number in [%ld, %ld], got %g", lo, hi, v);
  *out = (long)v;
  return LV_OK;
}

lv_status lv_yr_string(lv_yr *r, const yaml_node_t *node, const char *path, char *buf,
                       size_t cap) {
  if (!node || node->type != YAML_SCALAR_NODE || is_null_scalar(node))
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(node), path,
                       "expected a text, got %s", lv_yr_describe(node));
  size_t n = node->data.scalar.length;
  if (n >= cap || memchr(scalar_text(node), '\0', n))
    return lv_error_at(r->err, LV_ERR_INPUT, r->file, lv_yr_line(node), path,
                       "text must be shorter than %zu bytes and contain no NUL, got %zu bytes",
                       cap, n);
  memcpy(buf, scalar_text(node), n);
  buf[n] = '\0';
  return LV_OK;
}

lv_status lv_yr_field_number(lv_yr *r, const yaml_node_t *map, const char *parent,
                             const char *key, bool required, lv_yr_range range,
                             const char *unit, double *out, bool *present, int *line) {
  char path[256];
  lv_yr_path(path, sizeof path, parent, key);
  yaml_node_t *v = lv_yr_get(r, map, key, NULL);
  if (present) *present = v != NULL;
  if (!v && required) {
    char rule[64], what[96];
    range_text(range, unit, rule, sizeof rule);
    snprintf(what, sizeof what, "(a number %s)", rule);
    return lv_yr_missing(r, map, path, what);
  }
  if (!v) return LV_OK;
  if (line) *line = lv_yr_line(v);
  return lv_yr_number(r, v, path, range, unit, out);
}

lv_status lv_yr_field_integer(lv_yr *r, const yaml_node_t *map, const char *parent,
                              const char *key, bool required, long lo, long hi, long *out,
                              bool *present, int *line) {
  char path[256];
  lv_yr_path(path, sizeof path, parent, key);
  yaml_node_t *v = lv_yr_get(r, map, key, NULL);
  if (present) *present = v != NULL;
  if (!v && required) {
    char what[96];
    snprintf(what, sizeof what, "(a whole number in [%ld, %ld])", lo, hi);
    return lv_yr_missing(r, map, path, what);
  }
  if (!v) return LV_OK;
  if (line) *line = lv_yr_line(v);
  return lv_yr_integer(r, v, path, lo, hi, out);
}
