/* Universal File Format dataset 58 and 58b, reading and writing (include/liftvib/uff.h).
 *
 * Reading is by the published record layout: records 6 and 8-11 by their fixed columns
 * (labels may hold blanks), record 7 and the ASCII values as a sequence of numbers (the
 * fixed widths touch for wide exponents, and some writers widen them; a Fortran 'D'
 * exponent is accepted). Binary values are decoded in the byte order the 58b header gives. */
#include "liftvib/uff.h"

#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/io.h"

void lv_uff58_init(lv_uff58 *d) {
  memset(d, 0, sizeof *d);
  snprintf(d->rsp_entity, sizeof d->rsp_entity, "NONE");
  snprintf(d->ref_entity, sizeof d->ref_entity, "NONE");
  for (int k = 0; k < 4; k++) {
    snprintf(d->axis[k].label, sizeof d->axis[k].label, "NONE");
    snprintf(d->axis[k].unit, sizeof d->axis[k].unit, "NONE");
  }
  d->func_type = LV_UFF_TIME;
  d->ord_type = 4;
  d->even = 1;
}

void lv_uff58_free(lv_uff58 *ds, size_t n) {
  for (size_t i = 0; ds && i < n; i++) {
    free(ds[i].x);
    free(ds[i].re);
    free(ds[i].im);
  }
  free(ds);
}

/* ------------------------------------------------------------------ reading */

typedef struct {
  const char *p, *end;
  int line;             /* line number of the line last returned */
  const char *path;
  lv_error *err;
  locale_t c_locale;
} cursor;

/* The next line [*s, *s + *len) without its "\n" / "\r\n"; 0 at the end of the file. */
static int next_line(cursor *c, const char **s, size_t *len) {
  if (c->p >= c->end) return 0;
  const char *nl = memchr(c->p, '\n', (size_t)(c->end - c->p));
  const char *e = nl ? nl : c->end;
  *s = c->p;
  *len = (size_t)(e - c->p);
  if (*len && (*s)[*len - 1] == '\r') (*len)--;
  c->p = nl ? nl + 1 : c->end;
  c->line++;
  return 1;
}

static int is_delimiter(const char *s, size_t len) {
  size_t i = 0;
  while (i < len && s[i] == ' ') i++;
  if (i + 2 > len || s[i] != '-' || s[i + 1] != '1') return 0;
  for (i += 2; i < len; i++)
    if (s[i] != ' ') return 0;
  return 1;
}

/* Field [a, b) of a fixed-column record, blanks trimmed, into buf. */
static void field(const char *s, size_t len, size_t a, size_t b, char *buf, size_t size) {
  size_t k = 0;
  if (a < len) {
    if (b > len) b = len;
    while (a < b && s[a] == ' ') a++;
    while (b > a && s[b - 1] == ' ') b--;
    for (; a < b && k + 1 < size; a++) buf[k++] = s[a];
  }
  buf[k] = '\0';
}

static int int_field(const char *s, size_t len, size_t a, size_t b, long *v) {
  char buf[32];
  field(s, len, a, b, buf, sizeof buf);
  if (!buf[0]) {
    *v = 0;
    return 1;
  }
  char *e;
  errno = 0;
  *v = strtol(buf, &e, 10);
  return *e == '\0' && errno == 0;
}

/* Parses numbers from [s, s + len) one after another; returns how many were stored (up to
 * max), -1 on text that is not a number. */
static long numbers(cursor *c, const char *s, size_t len, double *out, size_t max, size_t *count) {
  char small[512], *buf = len < sizeof small ? small : malloc(len + 1);
  if (!buf) return -1;
  for (size_t i = 0; i < len; i++) buf[i] = (s[i] == 'D' || s[i] == 'd') ? 'E' : s[i];
  buf[len] = '\0';
  if (!c->c_locale) c->c_locale = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
  locale_t old = c->c_locale ? uselocale(c->c_locale) : (locale_t)0;
  char *p = buf;
  long rc = 0;
  for (;;) {
    while (*p == ' ' || *p == '\t') p++;
    if (!*p) break;
    char *e;
    double v = strtod(p, &e);
    if (e == p) {
      rc = -1;
      break;
    }
    if (*count < max) out[*count] = v;
    (*count)++;
    p = e;
  }
  if (c->c_locale) uselocale(old);
  if (buf != small) free(buf);
  return rc;
}

static lv_status bad(cursor *c, const char *what) {
  return lv_error_at(c->err, LV_ERR_INPUT, c->path, c->line, NULL, "dataset 58: %s", what);
}

static lv_status read_axis(cursor *c, lv_uff_axis *a) {
  const char *s;
  size_t len;
  if (!next_line(c, &s, &len)) return bad(c, "the file ends inside records 8-11");
  long t, e1, e2, e3;
  if (!int_field(s, len, 0, 10, &t) || !int_field(s, len, 10, 15, &e1) ||
      !int_field(s, len, 15, 20, &e2) || !int_field(s, len, 20, 25, &e3))
    return bad(c, "axis record: expected Format(I10,3I5,2(1X,20A1))");
  a->data_type = (int)t;
  a->len_exp = (int)e1;
  a->force_exp = (int)e2;
  a->temp_exp = (int)e3;
  field(s, len, 26, 46, a->label, sizeof a->label);
  field(s, len, 47, 67, a->unit, sizeof a->unit);
  return LV_OK;
}

static double decode(const unsigned char *b, int size, int little) {
  uint64_t u = 0;
  for (int k = 0; k < size; k++) u = (u << 8) | b[little ? size - 1 - k : k];
  if (size == 4) {
    uint32_t w = (uint32_t)u;
    float f;
    memcpy(&f, &w, 4);
    return (double)f;
  }
  double d;
  memcpy(&d, &u, 8);
  return d;
}

/* Parses one dataset 58 after its number line `hdr` (the cursor is on that line). */
static lv_status read_dataset(cursor *c, const char *hdr, size_t hlen, lv_uff58 *d) {
  lv_uff58_init(d);
  d->line = c->line;
  long nbytes = 0;
  if (hlen > 6 && (hdr[6] == 'b' || hdr[6] == 'B')) {
    long bo, fp, nasc;
    if (!int_field(hdr, hlen, 7, 13, &bo) || !int_field(hdr, hlen, 13, 19, &fp) ||
        !int_field(hdr, hlen, 19, 31, &nasc) || !int_field(hdr, hlen, 31, 43, &nbytes))
      return bad(c, "58b header: expected Format(I6,1A1,I6,I6,I12,I12,...)");
    if (bo != 1 && bo != 2) return bad(c, "58b header: byte order must be 1 (little) or 2 (big endian)");
    if (fp != 2) return bad(c, "58b header: only IEEE 754 floating point (format 2) is supported");
    if (nasc != 11) return bad(c, "58b header: expected 11 ASCII lines before the binary data");
    d->binary = 1;
    d->byte_order = (int)bo;
  }
  const char *s;
  size_t len;
  for (int k = 0; k < 5; k++) {
    if (!next_line(c, &s, &len)) return bad(c, "the file ends inside the ID lines");
    field(s, len, 0, 80, d->id[k], sizeof d->id[k]);
  }
  if (!next_line(c, &s, &len)) return bad(c, "the file ends before record 6");
  long v[6];
  if (!int_field(s, len, 0, 5, &v[0]) || !int_field(s, len, 5, 15, &v[1]) ||
      !int_field(s, len, 15, 20, &v[2]) || !int_field(s, len, 20, 30, &v[3]) ||
      !int_field(s, len, 41, 51, &v[4]) || !int_field(s, len, 51, 55, &v[5]))
    return bad(c, "record 6: expected Format(2(I5,I10),2(1X,10A1,I10,I4))");
  d->func_type = (int)v[0];
  d->func_id = (int)v[1];
  d->version = (int)v[2];
  d->load_case = (int)v[3];
  field(s, len, 31, 41, d->rsp_entity, sizeof d->rsp_entity);
  d->rsp_node = (int)v[4];
  d->rsp_dir = (int)v[5];
  field(s, len, 56, 66, d->ref_entity, sizeof d->ref_entity);
  if (!int_field(s, len, 66, 76, &v[0]) || !int_field(s, len, 76, 80, &v[1]))
    return bad(c, "record 6: expected Format(2(I5,I10),2(1X,10A1,I10,I4))");
  d->ref_node = (int)v[0];
  d->ref_dir = (int)v[1];
  if (!next_line(c, &s, &len)) return bad(c, "the file ends before record 7");
  double r7[6];
  size_t n7 = 0;
  if (numbers(c, s, len, r7, 6, &n7) < 0 || n7 != 6)
    return bad(c, "record 7: expected 6 numbers, Format(3I10,3E13.5)");
  if (r7[0] != 2 && r7[0] != 4 && r7[0] != 5 && r7[0] != 6)
    return bad(c, "record 7: ordinate data type must be 2, 4 (real) or 5, 6 (complex)");
  d->ord_type = (int)r7[0]; /* after the check: a huge value does not fit an int */
  if (!(r7[1] >= 1 && r7[1] <= 1e10 && r7[1] == floor(r7[1])))
    return bad(c, "record 7: number of points must be a whole number >= 1");
  if (r7[2] != 0 && r7[2] != 1) return bad(c, "record 7: abscissa spacing must be 0 (uneven) or 1 (even)");
  d->n = (size_t)r7[1];
  d->even = (int)r7[2];
  d->x0 = r7[3];
  d->dx = r7[4];
  d->z = r7[5];
  if (d->even && !(d->dx > 0) && d->n > 1) return bad(c, "record 7: even abscissa needs an increment > 0");
  for (int k = 0; k < 4; k++) {
    lv_status st = read_axis(c, &d->axis[k]);
    if (st != LV_OK) return st;
  }
  int cplx = d->ord_type >= 5, per = (cplx ? 2 : 1) + (d->even ? 0 : 1);
  size_t nv = d->n * (size_t)per;
  double *val = malloc(nv * sizeof *val);
  d->x = malloc(d->n * sizeof *d->x);
  d->re = malloc(d->n * sizeof *d->re);
  d->im = cplx ? malloc(d->n * sizeof *d->im) : NULL;
  if (!val || !d->x || !d->re || (cplx && !d->im)) {
    free(val);
    return lv_error_set(c->err, LV_ERR_NOMEM, "%s: out of memory for %zu values", c->path, nv);
  }
  size_t got = 0;
  if (d->binary) {
    int size = (d->ord_type == 2 || d->ord_type == 5) ? 4 : 8;
    size_t need = nv * (size_t)size;
    if (nbytes != 0 && (size_t)nbytes != need) {
      free(val);
      return bad(c, "58b header: the byte count does not match the points and data type");
    }
    if ((size_t)(c->end - c->p) < need) {
      free(val);
      return bad(c, "the file ends inside the binary data");
    }
    const unsigned char *b = (const unsigned char *)c->p;
    for (size_t i = 0; i < nv; i++) val[i] = decode(b + i * (size_t)size, size, d->byte_order == 1);
    c->p += need;
    got = nv;
    /* the end record may follow at once or on the next line */
    while (c->p < c->end && (*c->p == '\r' || *c->p == '\n')) {
      if (*c->p == '\n') c->line++;
      c->p++;
    }
    if (!next_line(c, &s, &len) || !is_delimiter(s, len)) {
      free(val);
      return bad(c, "expected the end record '    -1' after the binary data");
    }
  } else {
    int closed = 0;
    while (next_line(c, &s, &len)) {
      if (is_delimiter(s, len)) {
        closed = 1;
        break;
      }
      if (numbers(c, s, len, val, nv, &got) < 0) {
        free(val);
        return bad(c, "record 12: not a number");
      }
    }
    if (!closed) {
      free(val);
      return bad(c, "the file ends before the end record '    -1'");
    }
  }
  if (got != nv) {
    free(val);
    char msg[160];
    snprintf(msg, sizeof msg, "record 12: %zu values for %zu points (expected %zu)", got, d->n, nv);
    return lv_error_at(c->err, LV_ERR_INPUT, c->path, d->line, NULL, "dataset 58: %s", msg);
  }
  /* An even increment is rounded to 6 digits in record 7: snap it to a whole sampling rate
   * when its reciprocal is one within that rounding. */
  double rate = d->even && d->dx > 0 ? round(1.0 / d->dx) : 0.0;
  int snapped = rate >= 1.0 && fabs(1.0 / d->dx - rate) <= 6e-6 / d->dx;
  if (snapped) d->dx = 1.0 / rate;
  for (size_t i = 0; i < d->n; i++) {
    const double *q = val + i * (size_t)per;
    if (d->even) d->x[i] = snapped ? d->x0 + (double)i / rate : d->x0 + (double)i * d->dx;
    else d->x[i] = *q++;
    d->re[i] = q[0];
    if (cplx) d->im[i] = q[1];
    /* NaN or infinity in the data, or an even abscissa x0 + i dx that overflows */
    if (!isfinite(d->x[i]) || !isfinite(d->re[i]) || (cplx && !isfinite(d->im[i]))) {
      free(val);
      char msg[160];
      snprintf(msg, sizeof msg, "point %zu: %s is not finite", i + 1,
               isfinite(d->x[i]) ? "the value" : "the abscissa (record 7's start + point x increment)");
      return lv_error_at(c->err, LV_ERR_INPUT, c->path, d->line, NULL, "dataset 58: %s", msg);
    }
  }
  free(val);
  return LV_OK;
}

static lv_status read_buffer(cursor *c, lv_uff58 **ds, size_t *n, size_t *skipped) {
  size_t cap = 0, other = 0;
  lv_uff58 *out = NULL;
  const char *s;
  size_t len;
  lv_status st = LV_OK;
  int inside = 0;
  while (st == LV_OK && next_line(c, &s, &len)) {
    if (!is_delimiter(s, len)) {
      int blank = 1;
      for (size_t i = 0; i < len; i++) blank &= s[i] == ' ' || s[i] == '\t';
      if (!blank && !inside) st = bad(c, "expected '    -1' before a dataset (not a universal file?)");
      continue;
    }
    if (inside) { /* the end of a skipped dataset */
      inside = 0;
      continue;
    }
    if (!next_line(c, &s, &len)) break;
    long num;
    if (!int_field(s, len, 0, 6, &num)) {
      st = bad(c, "expected a dataset number (I6) after '    -1'");
      break;
    }
    if (num != 58) {
      other++;
      inside = 1;
      continue;
    }
    if (*n == cap) {
      size_t nc = cap ? 2 * cap : 8;
      lv_uff58 *o = realloc(out, nc * sizeof *o);
      if (!o) {
        st = lv_error_set(c->err, LV_ERR_NOMEM, "out of memory");
        break;
      }
      out = o;
      cap = nc;
    }
    st = read_dataset(c, s, len, &out[*n]);
    (*n)++;
  }
  if (st == LV_OK && inside) st = bad(c, "the file ends inside a dataset (no closing '    -1')");
  if (st != LV_OK) {
    lv_uff58_free(out, *n);
    *n = 0;
    return st;
  }
  *ds = out;
  if (skipped) *skipped = other;
  return LV_OK;
}

lv_status lv_uff58_read(const char *path, lv_uff58 **ds, size_t *n, size_t *skipped,
                        lv_error *err) {
  *ds = NULL;
  *n = 0;
  if (skipped) *skipped = 0;
  FILE *fp = fopen(path, "rb");
  if (!fp) return lv_error_at(err, LV_ERR_IO, path, 0, NULL, "cannot open: %s", strerror(errno));
  size_t cap = 1 << 16, len = 0;
  char *buf = malloc(cap);
  while (buf) {
    if (len == cap) {
      char *nb = cap > ((size_t)1 << 34) ? NULL : realloc(buf, 2 * cap);
      if (!nb) {
        free(buf);
        buf = NULL;
        break;
      }
      buf = nb;
      cap *= 2;
    }
    size_t r = fread(buf + len, 1, cap - len, fp);
    len += r;
    if (r == 0) break;
  }
  int rerr = ferror(fp);
  fclose(fp);
  if (!buf) return lv_error_set(err, LV_ERR_NOMEM, "%s: out of memory reading the file", path);
  if (rerr) {
    free(buf);
    return lv_error_at(err, LV_ERR_IO, path, 0, NULL, "read error");
  }
  cursor c = {buf, buf + len, 0, path, err, (locale_t)0};
  lv_status st = read_buffer(&c, ds, n, skipped);
  if (c.c_locale) freelocale(c.c_locale);
  free(buf);
  if (st == LV_OK && *n == 0)
    st = lv_error_at(err, LV_ERR_INPUT, path, 0, NULL, "no dataset 58 in the file");
  return st;
}

/* ------------------------------------------------------------------ writing */

static int host_little(void) {
  const uint16_t one = 1;
  unsigned char b;
  memcpy(&b, &one, 1);
  return b == 1;
}

static void put_double(FILE *fp, double v, int little) {
  uint64_t u;
  unsigned char b[8];
  memcpy(&u, &v, 8);
  for (int k = 0; k < 8; k++) b[little ? k : 7 - k] = (unsigned char)(u >> (8 * k));
  fwrite(b, 1, 8, fp);
}

static const char *or_none(const char *s) { return s && s[0] ? s : "NONE"; }

static lv_status write_one(FILE *fp, const lv_uff58 *d, int binary, int little, lv_error *err) {
  if (d->n == 0 || !d->re || (!d->even && !d->x))
    return lv_error_set(err, LV_ERR_INPUT, "UFF 58 '%s': no values to write", d->id[0]);
  int cplx = d->im != NULL, per = (cplx ? 2 : 1) + (d->even ? 0 : 1);
  size_t nv = d->n * (size_t)per;
  fprintf(fp, "%6d\n%6d", -1, 58);
  if (binary)
    fprintf(fp, "b%6d%6d%12d%12zu%6d%6d%12d%12d\n", little ? 1 : 2, 2, 11, nv * 8, 0, 0, 0, 0);
  else
    fputc('\n', fp);
  for (int k = 0; k < 5; k++) fprintf(fp, "%-80.80s\n", or_none(d->id[k]));
  fprintf(fp, "%5d%10d%5d%10d %-10.10s%10d%4d %-10.10s%10d%4d\n", d->func_type, d->func_id,
          d->version, d->load_case, or_none(d->rsp_entity), d->rsp_node, d->rsp_dir,
          or_none(d->ref_entity), d->ref_node, d->ref_dir);
  fprintf(fp, "%10d%10zu%10d%13.5E%13.5E%13.5E\n", cplx ? 6 : 4, d->n, d->even,
          d->even ? d->x0 : 0.0, d->even ? d->dx : 0.0, d->z);
  for (int k = 0; k < 4; k++)
    fprintf(fp, "%10d%5d%5d%5d %-20.20s %-20.20s\n", d->axis[k].data_type, d->axis[k].len_exp,
            d->axis[k].force_exp, d->axis[k].temp_exp, or_none(d->axis[k].label),
            or_none(d->axis[k].unit));
  if (binary) {
    for (size_t i = 0; i < d->n; i++) {
      if (!d->even) put_double(fp, d->x[i], little);
      put_double(fp, d->re[i], little);
      if (cplx) put_double(fp, d->im[i], little);
    }
  } else if (d->even) { /* 4E20.12: y... or re, im ... */
    size_t k = 0;
    for (size_t i = 0; i < d->n; i++) {
      fprintf(fp, "%20.12E", d->re[i]);
      if (++k % 4 == 0) fputc('\n', fp);
      if (cplx) {
        fprintf(fp, "%20.12E", d->im[i]);
        if (++k % 4 == 0) fputc('\n', fp);
      }
    }
    if (k % 4) fputc('\n', fp);
  } else if (!cplx) { /* 2(E13.5,E20.12) */
    for (size_t i = 0; i < d->n; i++)
      fprintf(fp, "%13.5E%20.12E%s", d->x[i], d->re[i], (i % 2 || i + 1 == d->n) ? "\n" : "");
  } else { /* E13.5,2E20.12 */
    for (size_t i = 0; i < d->n; i++) fprintf(fp, "%13.5E%20.12E%20.12E\n", d->x[i], d->re[i], d->im[i]);
  }
  fprintf(fp, "%6d\n", -1);
  return LV_OK;
}

lv_status lv_uff58_write(const char *path, const lv_uff58 *ds, size_t n, int binary,
                         int byte_order, lv_error *err) {
  if (binary && strcmp(path, "-") == 0)
    return lv_error_set(err, LV_ERR_INPUT, "a binary UFF 58b file cannot go to standard output");
  for (size_t i = 0; i < n; i++)
    for (size_t k = 0; k < ds[i].n; k++)
      if (!isfinite(ds[i].re[k]) || (ds[i].im && !isfinite(ds[i].im[k])) ||
          (!ds[i].even && !isfinite(ds[i].x[k])))
        return lv_error_set(err, LV_ERR_NUMERIC, "UFF 58 '%s': value %zu is not finite", ds[i].id[0], k + 1);
  int little = byte_order == 1 || (byte_order == 0 && host_little());
  lv_outfile out;
  lv_status st = lv_outfile_open(&out, path, err);
  if (st != LV_OK) return st;
  FILE *fp = out.fp ? out.fp : stdout;
  /* The C locale's '.' in the numbers, whatever the caller's locale. */
  locale_t c_loc = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
  locale_t old = c_loc ? uselocale(c_loc) : (locale_t)0;
  for (size_t i = 0; st == LV_OK && i < n; i++) st = write_one(fp, &ds[i], binary, little, err);
  if (c_loc) {
    uselocale(old);
    freelocale(c_loc);
  }
  if (st != LV_OK) {
    lv_outfile_abort(&out);
    return st;
  }
  return lv_outfile_commit(&out, err);
}
