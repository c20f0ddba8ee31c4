/* CSV time-series reader: header of names, then rows of numbers, into column-major arrays.
 *
 * Speed matters (measured files are tens of MB): the file is mapped (or read whole), rows are
 * counted once with memchr to size the columns, and numbers go through a locale-independent
 * parser whose fast path is exact: a decimal significand of at most 19 digits that is <= 2^53,
 * scaled by 10^k with |k| <= 22, is one correctly rounded multiplication or division (both
 * operands exact). Anything else falls back to strtod under a "C" locale. */
#include "liftvib/csv.h"
#include "liftvib/limits.h"

#include <errno.h>
#include <fcntl.h>
#include <locale.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct {
  const char *name;   /* for messages */
  lv_error *err;
  int allow_nonfinite;
  locale_t c_locale;  /* created on first slow-path number */
  int decimal_comma;  /* ',' is the decimal point */
} parse_ctx;

static const double k_exact_pow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                         1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                         1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

static int lower(int c) { return (c >= 'A' && c <= 'Z') ? c + ('a' - 'A') : c; }

static int match_word(const char *p, const char *end, const char *word) {
  size_t n = strlen(word);
  if ((size_t)(end - p) != n) return 0;
  for (size_t i = 0; i < n; i++)
    if (lower((unsigned char)p[i]) != word[i]) return 0;
  return 1;
}

static double slow_strtod(parse_ctx *c, const char *p, const char *end, int *ok) {
  char small[512];
  size_t n = (size_t)(end - p);
  /* A valid number may have hundreds of digits (600 were "not a number"): the syntax is
   * already checked, so a longer token only needs a longer buffer. */
  char *buf = n < sizeof small ? small : malloc(n + 1);
  if (!buf) {
    *ok = 0;
    return 0;
  }
  memcpy(buf, p, n);
  buf[n] = '\0';
  if (!c->c_locale) c->c_locale = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
  locale_t old = c->c_locale ? uselocale(c->c_locale) : (locale_t)0;
  char *q;
  double v = strtod(buf, &q);
  if (c->c_locale) uselocale(old);
  *ok = (q == buf + n);
  if (buf != small) free(buf);
  return v;
}

/* Parses the whole token [p, end) as a number; returns 0 if it is not one. Non-finite words
 * give NaN/Inf with *nonfinite = 1. */
static int parse_token(parse_ctx *c, const char *p, const char *end, double *out,
                       int *nonfinite) {
  const char *s = p;
  *nonfinite = 0;
  int neg = 0;
  if (s < end && (*s == '-' || *s == '+')) neg = (*s++ == '-');
  uint64_t mant = 0;
  int sig = 0;       /* significant digits kept in mant */
  int dropped = 0;   /* nonzero digits beyond 19 */
  int exp10 = 0;
  int ndig = 0;
  while (s < end && (unsigned)(*s - '0') < 10u) {
    int d = *s - '0';
    if (sig < 19) {
      if (mant || d) {
        mant = mant * 10 + (uint64_t)d;
        sig++;
      }
    } else {
      exp10++;
      if (d) dropped = 1;
    }
    ndig++;
    s++;
  }
  if (s < end && *s == '.') {
    s++;
    while (s < end && (unsigned)(*s - '0') < 10u) {
      int d = *s - '0';
      if (sig < 19) {
        if (mant || d) {
          mant = mant * 10 + (uint64_t)d;
          sig++;
        }
        exp10--;
      } else if (d) {
        dropped = 1;
      }
      ndig++;
      s++;
    }
  }
  if (ndig == 0) {
    const char *w = (p < end && (*p == '-' || *p == '+')) ? p + 1 : p;
    if (match_word(w, end, "nan") || match_word(w, end, "inf") ||
        match_word(w, end, "infinity")) {
      *nonfinite = 1;
      *out = (lower((unsigned char)*w) == 'n') ? (double)NAN : (neg ? -HUGE_VAL : HUGE_VAL);
      return 1;
    }
    return 0;
  }
  if (s < end && (*s == 'e' || *s == 'E')) {
    s++;
    int eneg = 0;
    if (s < end && (*s == '-' || *s == '+')) eneg = (*s++ == '-');
    if (s == end || (unsigned)(*s - '0') >= 10u) return 0;
    int ev = 0;
    while (s < end && (unsigned)(*s - '0') < 10u) {
      if (ev < 100000) ev = ev * 10 + (*s - '0');
      s++;
    }
    exp10 += eneg ? -ev : ev;
  }
  if (s != end) return 0;
  if (!dropped && mant <= (UINT64_C(1) << 53) && exp10 >= -22 && exp10 <= 22) {
    double v = (double)mant;
    v = exp10 >= 0 ? v * k_exact_pow10[exp10] : v / k_exact_pow10[-exp10];
    *out = neg ? -v : v;
    return 1;
  }
  int ok;
  double v = slow_strtod(c, p, end, &ok);
  if (!ok) return 0;
  *out = v;
  if (!isfinite(v)) *nonfinite = 1; /* overflow such as 1e999 */
  return 1;
}

static int is_blank(char ch, char sep) { return (ch == ' ' || ch == '\t') && ch != sep; }

/* End of the line starting at p (pointer to '\n' or end). */
static const char *line_end(const char *p, const char *end) {
  const char *nl = memchr(p, '\n', (size_t)(end - p));
  return nl ? nl : end;
}

/* A line to skip: only blanks, or a comment. */
static int skip_line(const char *p, const char *e) {
  while (p < e && (*p == ' ' || *p == '\t' || *p == '\r')) p++;
  return p == e || *p == '#';
}

static void free_partial(lv_table *t) {
  if (!t) return;
  for (size_t j = 0; j < t->n_cols; j++) {
    if (t->names) free(t->names[j]);
    if (t->cols) free(t->cols[j]);
  }
  free(t->names);
  free(t->cols);
  free(t);
}

void lv_table_free(lv_table *t) { free_partial(t); }

typedef struct {
  const char *name;
  size_t idx;
} name_idx;

static int cmp_name_idx(const void *a, const void *b) {
  const name_idx *x = a, *y = b;
  int c = strcmp(x->name, y->name);
  return c ? c : (x->idx > y->idx) - (x->idx < y->idx);
}

/* Names must be distinct: sorted, so that the check is n log n (pairwise comparison of an
 * 80 000-column header took 7.5 s). Reports the repeat that comes first in the header. */
static lv_status check_distinct(parse_ctx *c, int line, const lv_table *t) {
  if (t->n_cols < 2) return LV_OK;
  name_idx *v = malloc(t->n_cols * sizeof *v);
  if (!v) return lv_error_set(c->err, LV_ERR_NOMEM, "out of memory reading %s", c->name);
  for (size_t j = 0; j < t->n_cols; j++) v[j] = (name_idx){t->names[j], j};
  qsort(v, t->n_cols, sizeof *v, cmp_name_idx);
  size_t best = (size_t)-1, first = 0;
  for (size_t j = 1; j < t->n_cols; j++)
    if (strcmp(v[j].name, v[j - 1].name) == 0 && (j < 2 || strcmp(v[j].name, v[j - 2].name) != 0) &&
        v[j].idx < best) {
      best = v[j].idx;
      first = v[j - 1].idx;
    }
  free(v);
  if (best == (size_t)-1) return LV_OK;
  return lv_error_at(c->err, LV_ERR_INPUT, c->name, line, NULL,
                     "header: column name '%s' appears twice (columns %zu and %zu)",
                     t->names[best], first + 1, best + 1);
}

/* Splits the header [p, e) into names; handles quoted names with "" escapes. */
static lv_status parse_header(parse_ctx *c, const char *p, const char *e, char sep, int line,
                              lv_table *t) {
  size_t cap = 8;
  t->names = calloc(cap, sizeof *t->names);
  if (!t->names) return lv_error_set(c->err, LV_ERR_NOMEM, "out of memory reading %s", c->name);
  for (;;) {
    while (p < e && is_blank(*p, sep)) p++;
    const char *fs = p;
    char *name;
    size_t len = 0;
    if (p < e && *p == '"') {
      name = malloc((size_t)(e - p) + 1);
      if (!name) return lv_error_set(c->err, LV_ERR_NOMEM, "out of memory reading %s", c->name);
      p++;
      while (p < e) {
        if (*p == '"') {
          if (p + 1 < e && p[1] == '"') {
            name[len++] = '"';
            p += 2;
            continue;
          }
          break;
        }
        name[len++] = *p++;
      }
      if (p == e) {
        free(name);
        return lv_error_at(c->err, LV_ERR_INPUT, c->name, line, NULL,
                           "header: unterminated quoted column name");
      }
      p++;
      while (p < e && is_blank(*p, sep)) p++;
      if (p < e && *p != sep && *p != '\r') {
        free(name);
        return lv_error_at(c->err, LV_ERR_INPUT, c->name, line, NULL,
                           "header: text after the quoted name of column %zu", t->n_cols + 1);
      }
    } else {
      while (p < e && *p != sep) p++;
      const char *fe = p;
      while (fe > fs && (is_blank(fe[-1], sep) || fe[-1] == '\r')) fe--;
      len = (size_t)(fe - fs);
      name = malloc(len + 1);
      if (!name) return lv_error_set(c->err, LV_ERR_NOMEM, "out of memory reading %s", c->name);
      memcpy(name, fs, len);
    }
    name[len] = '\0';
    if (t->n_cols == cap) {
      char **nn = realloc(t->names, 2 * cap * sizeof *nn);
      if (!nn) {
        free(name);
        return lv_error_set(c->err, LV_ERR_NOMEM, "out of memory reading %s", c->name);
      }
      t->names = nn;
      cap *= 2;
    }
    t->names[t->n_cols++] = name;
    if (len == 0)
      return lv_error_at(c->err, LV_ERR_INPUT, c->name, line, NULL,
                         "header: column %zu has an empty name", t->n_cols);
    if (memchr(name, '\0', len))
      return lv_error_at(c->err, LV_ERR_INPUT, c->name, line, NULL,
                         "header: the name of column %zu holds a NUL byte (not a text file?)",
                         t->n_cols);
    if (t->n_cols > LV_CSV_MAX_COLUMNS)
      return lv_error_at(c->err, LV_ERR_INPUT, c->name, line, NULL,
                         "header: more than %d columns", LV_CSV_MAX_COLUMNS);
    if (p >= e || *p == '\r') break;
    p++; /* separator */
  }
  return check_distinct(c, line, t);
}

static char detect_separator(const char *p, const char *e) {
  size_t comma = 0, semi = 0, tab = 0;
  int quoted = 0;
  for (; p < e; p++) {
    if (*p == '"') quoted = !quoted;
    if (quoted) continue;
    comma += (*p == ',');
    semi += (*p == ';');
    tab += (*p == '\t');
  }
  if (comma) return ',';
  if (semi) return ';';
  if (tab) return '\t';
  return ',';
}

static lv_status field_error(parse_ctx *c, lv_table *t, int line, size_t j, const char *fs,
                             const char *fe, const char *what) {
  int n = (int)(fe - fs);
  const char *dots = "";
  if (n > 40) {
    n = 40;
    dots = "...";
  }
  lv_status st =
      n == 0 ? lv_error_at(c->err, LV_ERR_INPUT, c->name, line, NULL, "column '%s': %s",
                           t->names[j], what)
             : lv_error_at(c->err, LV_ERR_INPUT, c->name, line, NULL,
                           "column '%s': %s '%.*s%s'", t->names[j], what, n, fs, dots);
  if (c->err) snprintf(c->err->key, sizeof c->err->key, "%s", t->names[j]);
  return st;
}

/* A number with a decimal comma: parsed as with '.' (a token has at most one decimal mark). */
static int comma_token(parse_ctx *c, const char *p, const char *e, double *out, int *nonfinite) {
  char buf[128];
  size_t n = (size_t)(e - p);
  if (n >= sizeof buf) return 0;
  for (size_t i = 0; i < n; i++) buf[i] = p[i] == ',' ? '.' : p[i] == '.' ? 'x' : p[i];
  return parse_token(c, buf, buf + n, out, nonfinite);
}

/* Parses one data row [p, e) into row i of t. */
static lv_status parse_row(parse_ctx *c, lv_table *t, const char *p, const char *e, char sep,
                           int line, size_t i) {
  if (e > p && e[-1] == '\r') e--;
  for (size_t j = 0; j < t->n_cols; j++) {
    while (p < e && is_blank(*p, sep)) p++;
    const char *fs = p;
    const char *sepp = p < e ? memchr(p, sep, (size_t)(e - p)) : NULL;
    const char *fe = sepp ? sepp : e;
    const char *te = fe;
    while (te > fs && is_blank(te[-1], sep)) te--;
    const char *ts = fs;
    if (te - ts >= 2 && *ts == '"' && te[-1] == '"') {
      ts++;
      te--;
    }
    double v;
    int nonfinite = 0;
    if (ts == te) {
      if (!c->allow_nonfinite) return field_error(c, t, line, j, fs, fe, "empty field");
      v = (double)NAN;
    } else if (c->decimal_comma && comma_token(c, ts, te, &v, &nonfinite) == 0) {
      return field_error(c, t, line, j, fs, fe, "not a number");
    } else if (!c->decimal_comma && !parse_token(c, ts, te, &v, &nonfinite)) {
      return field_error(c, t, line, j, fs, fe, "not a number");
    } else if (nonfinite && !c->allow_nonfinite) {
      return field_error(c, t, line, j, fs, fe, "not a finite number");
    }
    t->cols[j][i] = v;
    if (j + 1 < t->n_cols) {
      if (!sepp)
        return lv_error_at(c->err, LV_ERR_INPUT, c->name, line, NULL,
                           "row has %zu fields, the header has %zu columns", j + 1, t->n_cols);
      p = sepp + 1;
    } else if (sepp) {
      size_t nf = t->n_cols + 1;
      for (const char *q = sepp + 1; q < e && (q = memchr(q, sep, (size_t)(e - q))) != NULL; q++)
        nf++;
      return lv_error_at(c->err, LV_ERR_INPUT, c->name, line, NULL,
                         "row has %zu fields, the header has %zu columns", nf, t->n_cols);
    }
  }
  return LV_OK;
}

static lv_status parse_text(parse_ctx *c, const char *text, size_t len,
                            const lv_csv_read_options *opt, lv_table **out) {
  const char *p = text, *end = text + len;
  int line = 0;
  lv_table *t = calloc(1, sizeof *t);
  if (!t) return lv_error_set(c->err, LV_ERR_NOMEM, "out of memory reading %s", c->name);

  if (len >= 3 && (unsigned char)p[0] == 0xEF && (unsigned char)p[1] == 0xBB &&
      (unsigned char)p[2] == 0xBF)
    p += 3; /* UTF-8 byte-order mark written by spreadsheet programs */
  /* Header: the first line that is not blank or a comment. */
  const char *e = NULL;
  while (p < end) {
    e = line_end(p, end);
    line++;
    if (!skip_line(p, e)) break;
    p = e < end ? e + 1 : end;
  }
  if (p >= end) {
    free_partial(t);
    return lv_error_at(c->err, LV_ERR_INPUT, c->name, 0, NULL,
                       "no header row (the file is empty or only comments)");
  }
  char sep = (opt && opt->separator) ? opt->separator : detect_separator(p, e);
  lv_status st = parse_header(c, p, e, sep, line, t);
  if (st != LV_OK) {
    free_partial(t);
    return st;
  }
  p = e < end ? e + 1 : end;
  if (opt && opt->decimal) c->decimal_comma = opt->decimal == ',';
  else if (sep != ',') /* detect: a ',' in the first data row */
    for (const char *q = p; q < end;) {
      const char *qe = line_end(q, end);
      if (!skip_line(q, qe)) {
        c->decimal_comma = memchr(q, ',', (size_t)(qe - q)) != NULL;
        break;
      }
      q = qe < end ? qe + 1 : end;
    }
  if (c->decimal_comma && sep == ',')
    return free_partial(t), lv_error_set(c->err, LV_ERR_INPUT, "%s: a decimal comma needs ';' or tab separators", c->name);

  /* Upper bound on data rows: the remaining line count. */
  size_t cap = 1;
  for (const char *q = p; q < end; cap++) {
    const char *nl = memchr(q, '\n', (size_t)(end - q));
    if (!nl) break;
    q = nl + 1;
  }
  t->cols = calloc(t->n_cols, sizeof *t->cols);
  if (!t->cols) {
    free_partial(t);
    return lv_error_set(c->err, LV_ERR_NOMEM, "out of memory reading %s", c->name);
  }
  for (size_t j = 0; j < t->n_cols; j++) {
    t->cols[j] = malloc(cap * sizeof(double));
    if (!t->cols[j]) {
      free_partial(t);
      return lv_error_set(c->err, LV_ERR_NOMEM, "out of memory reading %s (%zu rows)", c->name,
                          cap);
    }
  }

  size_t i = 0;
  while (p < end) {
    e = line_end(p, end);
    line++;
    if (!skip_line(p, e)) {
      st = parse_row(c, t, p, e, sep, line, i);
      if (st != LV_OK) {
        free_partial(t);
        return st;
      }
      i++;
    }
    p = e < end ? e + 1 : end;
  }
  t->n_rows = i;
  if (i + 1024 < cap / 2) { /* many comment lines: give the memory back */
    for (size_t j = 0; j < t->n_cols; j++) {
      double *s = realloc(t->cols[j], (i ? i : 1) * sizeof(double));
      if (s) t->cols[j] = s;
    }
  }
  *out = t;
  return LV_OK;
}

lv_status lv_csv_parse(const char *text, size_t len, const char *name,
                       const lv_csv_read_options *opt, lv_table **out, lv_error *err) {
  *out = NULL;
  if (opt && opt->separator && opt->separator != ',' && opt->separator != ';' &&
      opt->separator != '\t')
    return lv_error_set(err, LV_ERR_INPUT, "%s: unsupported CSV separator '%c'",
                        name ? name : "CSV", opt->separator);
  parse_ctx c = {name ? name : "CSV", err, opt ? opt->allow_nonfinite : 0, (locale_t)0, 0};
  lv_status st = parse_text(&c, text, len, opt, out);
  if (c.c_locale) freelocale(c.c_locale);
  return st;
}

/* Reads a non-regular file (pipe, standard input) whole. */
static lv_status read_stream(int fd, const char *path, char **buf, size_t *len, lv_error *err) {
  size_t cap = 1 << 16, n = 0;
  char *b = malloc(cap);
  if (!b) return lv_error_set(err, LV_ERR_NOMEM, "out of memory reading %s", path);
  for (;;) {
    if (n == cap) {
      char *nb = realloc(b, 2 * cap);
      if (!nb) {
        free(b);
        return lv_error_set(err, LV_ERR_NOMEM, "out of memory reading %s", path);
      }
      b = nb;
      cap *= 2;
    }
    ssize_t r = read(fd, b + n, cap - n);
    if (r < 0) {
      if (errno == EINTR) continue;
      int e = errno;
      free(b);
      return lv_error_set(err, LV_ERR_IO, "cannot read %s: %s", path, strerror(e));
    }
    if (r == 0) break;
    n += (size_t)r;
  }
  *buf = b;
  *len = n;
  return LV_OK;
}

lv_status lv_csv_read(const char *path, const lv_csv_read_options *opt, lv_table **out,
                      lv_error *err) {
  *out = NULL;
  int use_stdin = strcmp(path, "-") == 0;
  const char *name = lv_csv_display_name(path);
  int fd = use_stdin ? STDIN_FILENO : open(path, O_RDONLY);
  if (fd < 0) {
    int e = errno;
    return lv_error_at(err, LV_ERR_IO, path, 0, NULL, "cannot open: %s", strerror(e));
  }
  struct stat sb;
  if (fstat(fd, &sb) != 0 || S_ISDIR(sb.st_mode)) {
    int e = S_ISDIR(sb.st_mode) ? EISDIR : errno;
    if (!use_stdin) close(fd);
    return lv_error_at(err, LV_ERR_IO, path, 0, NULL, "cannot read: %s", strerror(e));
  }
  lv_status st;
  if (S_ISREG(sb.st_mode) && sb.st_size > 0) {
    size_t len = (size_t)sb.st_size;
    void *m = mmap(NULL, len, PROT_READ, MAP_PRIVATE, fd, 0);
    if (m != MAP_FAILED) {
      if (!use_stdin) close(fd);
      st = lv_csv_parse(m, len, name, opt, out, err);
      munmap(m, len);
      return st;
    }
  }
  char *buf = NULL;
  size_t len = 0;
  st = read_stream(fd, name, &buf, &len, err);
  if (!use_stdin) close(fd);
  if (st != LV_OK) return st;
  st = lv_csv_parse(buf, len, name, opt, out, err);
  free(buf);
  return st;
}

int lv_table_column_index(const lv_table *t, const char *name) {
  if (!t || !name) return -1;
  for (size_t j = 0; j < t->n_cols; j++)
    if (strcmp(t->names[j], name) == 0) return (int)j;
  return -1;
}

const double *lv_table_column(const lv_table *t, const char *name) {
  int j = lv_table_column_index(t, name);
  return j < 0 ? NULL : t->cols[j];
}

const char *lv_csv_display_name(const char *path) {
  return !path ? "input" : strcmp(path, "-") == 0 ? "<stdin>" : path;
}

lv_status lv_table_require(const lv_table *t, const char *name, const char *file,
                           const double **col, lv_error *err) {
  if (file) file = lv_csv_display_name(file);
  *col = lv_table_column(t, name);
  if (*col) return LV_OK;
  char list[512];
  size_t n = 0;
  list[0] = '\0';
  for (size_t j = 0; t && j < t->n_cols && n + 4 < sizeof list; j++) {
    int w = snprintf(list + n, sizeof list - n, "%s%s", j ? ", " : "", t->names[j]);
    if (w < 0) break;
    n += (size_t)w;
    if (n >= sizeof list) {
      n = sizeof list - 1;
      memcpy(list + sizeof list - 4, "...", 4);
      break;
    }
  }
  lv_status st = lv_error_at(err, LV_ERR_INPUT, file, 0, NULL, "no column '%s' (columns: %s)",
                             name ? name : "(null)", list);
  if (err && name) snprintf(err->key, sizeof err->key, "%s", name);
  return st;
}
