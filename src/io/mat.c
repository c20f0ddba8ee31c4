/* MAT files through matio (include/liftvib/mat.h): one struct of named column vectors out,
 * every numeric vector (variable or struct field) in. */
#include "liftvib/mat.h"

#include <matio.h>
#include <zlib.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "liftvib/io.h"

void lv_mat_field_name(const char *name, char *buf, size_t size) {
  size_t k = 0, cap = size < 64 ? size : 64; /* MATLAB names: at most 63 characters */
  if (cap == 0) return;
  if (!((name[0] >= 'A' && name[0] <= 'Z') || (name[0] >= 'a' && name[0] <= 'z')) && k + 1 < cap)
    buf[k++] = 'x';
  for (const char *p = name; *p && k + 1 < cap; p++) {
    char c = *p;
    int ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    buf[k++] = ok ? c : '_';
  }
  buf[k] = '\0';
}

static int name_taken(char (*names)[64], size_t n, const char *s) {
  for (size_t i = 0; i < n; i++)
    if (strcmp(names[i], s) == 0) return 1;
  return 0;
}

static matvar_t *char_var(const char *s) {
  size_t dims[2] = {1, strlen(s)};
  return Mat_VarCreate(NULL, MAT_C_CHAR, MAT_T_UTF8, 2, dims, (void *)s, MAT_F_DONT_COPY_DATA);
}

/* The struct of columns (and units, summary); fields borrow the caller's data. */
static lv_status build_struct(const lv_mat_struct *s, char (*fields)[64], matvar_t **out,
                              lv_error *err) {
  size_t nf = s->n_cols;
  const char **fp = malloc((nf + 3) * sizeof *fp);
  if (!fp) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  /* reserved names first so that a column called "units" becomes units_2 */
  size_t nres = 0;
  if (s->units) snprintf(fields[nf + nres++], 64, "units");
  if (s->summary_json) snprintf(fields[nf + nres++], 64, "summary");
  for (size_t j = 0; j < nf; j++) {
    char base[64];
    lv_mat_field_name(s->names[j], base, sizeof base);
    snprintf(fields[j], 64, "%s", base);
    for (int k = 2; name_taken(fields, j, fields[j]) || name_taken(fields + nf, nres, fields[j]); k++) {
      char suffix[16];
      int ls = snprintf(suffix, sizeof suffix, "_%d", k);
      snprintf(fields[j], 64, "%.*s%s", 63 - ls, base, suffix);
    }
  }
  for (size_t j = 0; j < nf + nres; j++) fp[j] = fields[j];
  size_t one[2] = {1, 1};
  matvar_t *st = Mat_VarCreateStruct(s->name, 2, one, fp, (unsigned)(nf + nres));
  matvar_t *ust = s->units ? Mat_VarCreateStruct(NULL, 2, one, fp, (unsigned)nf) : NULL;
  free(fp);
  if (!st || (s->units && !ust)) {
    Mat_VarFree(st);
    Mat_VarFree(ust);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory building the MAT struct");
  }
  size_t dims[2] = {s->n_rows, 1};
  int bad = 0;
  for (size_t j = 0; j < nf && !bad; j++) {
    matvar_t *v = Mat_VarCreate(NULL, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, (void *)s->cols[j],
                                MAT_F_DONT_COPY_DATA);
    bad = !v || Mat_VarSetStructFieldByName(st, fields[j], 0, v) != NULL;
    if (ust && !bad) {
      matvar_t *u = char_var(s->units[j] && s->units[j][0] ? s->units[j] : "1");
      bad = !u || Mat_VarSetStructFieldByName(ust, fields[j], 0, u) != NULL;
    }
  }
  if (ust && !bad) {
    bad = Mat_VarSetStructFieldByName(st, "units", 0, ust) != NULL;
    ust = NULL; /* owned by st now (or freed with it on failure below) */
  }
  if (s->summary_json && !bad) {
    matvar_t *j = char_var(s->summary_json);
    bad = !j || Mat_VarSetStructFieldByName(st, "summary", 0, j) != NULL;
  }
  if (bad) {
    Mat_VarFree(st);
    Mat_VarFree(ust);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory building the MAT struct");
  }
  *out = st;
  return LV_OK;
}

lv_status lv_mat_write(const char *path, const lv_mat_struct *s, lv_error *err) {
  if (strcmp(path, "-") == 0)
    return lv_error_set(err, LV_ERR_INPUT, "a MAT file cannot go to standard output: give a file name");
  char check[64];
  lv_mat_field_name(s->name, check, sizeof check);
  if (strcmp(check, s->name) != 0)
    return lv_error_set(err, LV_ERR_INPUT, "MAT struct name '%s' is not a MATLAB name", s->name);
  lv_mat_version ver = s->version;
  if (ver == LV_MAT_AUTO)
    ver = s->n_cols && s->n_rows > LV_MAT_V73_THRESHOLD / 8 / s->n_cols ? LV_MAT_V73 : LV_MAT_V5;
  char (*fields)[64] = calloc(s->n_cols + 3, sizeof *fields);
  if (!fields) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  matvar_t *st = NULL;
  lv_status rc = build_struct(s, fields, &st, err);
  free(fields);
  if (rc != LV_OK) return rc;
  char tmp[4200];
  rc = lv_tmp_path_for(path, tmp, sizeof tmp, err);
  mat_t *mat = rc == LV_OK ? Mat_CreateVer(tmp, NULL, ver == LV_MAT_V73 ? MAT_FT_MAT73 : MAT_FT_MAT5)
                           : NULL;
  if (rc == LV_OK && !mat)
    rc = lv_error_set(err, LV_ERR_IO, "cannot write %s (MAT %s)", path, ver == LV_MAT_V73 ? "7.3" : "5");
  if (rc == LV_OK) {
    int w = Mat_VarWrite(mat, st, MAT_COMPRESSION_ZLIB);
    int c = Mat_Close(mat);
    if (w != 0 || c != 0) rc = lv_error_set(err, LV_ERR_IO, "cannot write %s (disk full?)", path);
    if (rc != LV_OK) remove(tmp);
  }
  Mat_VarFree(st);
  if (rc == LV_OK) rc = lv_file_commit_tmp(tmp, path, err);
  return rc;
}

/* ---------------------------------------------------------------- reading */

static int numeric_class(enum matio_classes c) {
  switch (c) {
  case MAT_C_DOUBLE: case MAT_C_SINGLE: case MAT_C_INT8: case MAT_C_UINT8: case MAT_C_INT16:
  case MAT_C_UINT16: case MAT_C_INT32: case MAT_C_UINT32: case MAT_C_INT64: case MAT_C_UINT64:
    return 1;
  default: return 0;
  }
}

static size_t numel(const matvar_t *v) {
  if (!v->dims || v->rank < 1) return 0; /* a damaged header (found by fuzzing) */
  size_t n = 1;
  for (int d = 0; d < v->rank; d++) n *= v->dims[d];
  return n;
}

/* Converts the n elements of a real numeric variable to double (matio stores them in the
 * variable's class). */
static double *to_double(const matvar_t *v, size_t n) {
  double *x = malloc((n ? n : 1) * sizeof *x);
  if (!x || !v->data) {
    free(x);
    return NULL;
  }
  for (size_t i = 0; i < n; i++) {
    switch (v->class_type) {
    case MAT_C_DOUBLE: x[i] = ((const double *)v->data)[i]; break;
    case MAT_C_SINGLE: x[i] = (double)((const float *)v->data)[i]; break;
    case MAT_C_INT8: x[i] = ((const int8_t *)v->data)[i]; break;
    case MAT_C_UINT8: x[i] = ((const uint8_t *)v->data)[i]; break;
    case MAT_C_INT16: x[i] = ((const int16_t *)v->data)[i]; break;
    case MAT_C_UINT16: x[i] = ((const uint16_t *)v->data)[i]; break;
    case MAT_C_INT32: x[i] = ((const int32_t *)v->data)[i]; break;
    case MAT_C_UINT32: x[i] = ((const uint32_t *)v->data)[i]; break;
    case MAT_C_INT64: x[i] = (double)((const int64_t *)v->data)[i]; break;
    case MAT_C_UINT64: x[i] = (double)((const uint64_t *)v->data)[i]; break;
    default: x[i] = 0.0;
    }
  }
  return x;
}

typedef struct {
  lv_mat_column *c;
  size_t n, cap;
} col_list;

static lv_mat_column *push(col_list *l) {
  if (l->n == l->cap) {
    size_t cap = l->cap ? 2 * l->cap : 16;
    lv_mat_column *c = realloc(l->c, cap * sizeof *c);
    if (!c) return NULL;
    l->c = c;
    l->cap = cap;
  }
  lv_mat_column *c = &l->c[l->n++];
  memset(c, 0, sizeof *c);
  return c;
}

/* A char row vector as a C string (8-bit, or 16-bit code units below 128). */
static void char_value(const matvar_t *v, char *buf, size_t size) {
  buf[0] = '\0';
  if (!v || v->class_type != MAT_C_CHAR || !v->data || size == 0) return;
  size_t n = numel(v), k = 0;
  /* no further than the data matio holds (a damaged header's dimensions may claim more) */
  if (v->data_size <= 0 || v->nbytes / (size_t)v->data_size < n) n = v->data_size > 0 ? v->nbytes / (size_t)v->data_size : 0;
  for (size_t i = 0; i < n && k + 1 < size; i++) {
    unsigned c = v->data_size == 2 ? ((const uint16_t *)v->data)[i]
                 : v->data_size == 4 ? (unsigned)((const uint32_t *)v->data)[i]
                                     : ((const uint8_t *)v->data)[i];
    buf[k++] = c < 128 ? (char)c : '?';
  }
  buf[k] = '\0';
}

/* Field `name` of a 1 x 1 struct, or NULL. Matio's own lookup by name dereferences the field
 * names and the data of a damaged struct without a check (a crash found by fuzzing). */
static matvar_t *field_named(matvar_t *s, const char *name) {
  if (!s || s->class_type != MAT_C_STRUCT || !s->data || numel(s) != 1) return NULL;
  unsigned nf = Mat_VarGetNumberOfFields(s);
  char *const *fn = Mat_VarGetStructFieldnames(s);
  for (unsigned k = 0; fn && k < nf; k++)
    if (fn[k] && strcmp(fn[k], name) == 0) return Mat_VarGetStructFieldByIndex(s, k, 0);
  return NULL;
}

/* One variable or field: a column when it is a real numeric vector. */
static lv_status add_vector(col_list *l, const matvar_t *v, const char *name, const char *source,
                            const char *unit, lv_error *err) {
  lv_mat_column *c = push(l);
  if (!c) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  snprintf(c->name, sizeof c->name, "%s", name);
  snprintf(c->source, sizeof c->source, "%s", source);
  snprintf(c->unit, sizeof c->unit, "%s", unit ? unit : "");
  c->n = numel(v);
  int vector = v->rank == 2 && (v->dims[0] == 1 || v->dims[1] == 1);
  if (!v->dims || v->rank < 1)
    snprintf(c->note, sizeof c->note, "no dimensions");
  else if (!numeric_class(v->class_type))
    snprintf(c->note, sizeof c->note, "not numeric");
  else if (v->isComplex)
    snprintf(c->note, sizeof c->note, "complex");
  else if (!vector)
    snprintf(c->note, sizeof c->note, "not a vector (%zu x %zu%s)", v->dims[0],
             v->rank > 1 ? v->dims[1] : (size_t)1, v->rank > 2 ? " x ..." : "");
  else if (!v->data || v->data_size <= 0 || v->nbytes / (size_t)v->data_size < c->n ||
           (size_t)v->data_size != Mat_SizeOfClass(v->class_type))
    snprintf(c->note, sizeof c->note, "values missing (a damaged file)"); /* found by fuzzing */
  else if (!(c->data = to_double(v, c->n)))
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  return LV_OK;
}

/* Bytes a variable's header declares (in double: the dimensions of a corrupt file overflow a
 * size_t): 8 per element (16 complex), struct fields added up where matio read them. */
static double declared_bytes(const matvar_t *v) {
  double n = 1.0;
  for (int d = 0; v->dims && d < v->rank; d++) n *= (double)v->dims[d];
  if (v->class_type == MAT_C_STRUCT) {
    if (!v->data) return n * 8.0;
    size_t nf = Mat_VarGetNumberOfFields((matvar_t *)v), ne = numel(v);
    double b = 0.0;
    for (size_t e = 0; e < ne && e < 1024; e++) /* the fields of 1024 elements at most */
      for (size_t k = 0; k < nf; k++) {
        const matvar_t *f = Mat_VarGetStructFieldByIndex((matvar_t *)v, k, e);
        if (f) b += declared_bytes(f);
      }
    return b + n * 8.0;
  }
  return n * (v->isComplex ? 16.0 : 8.0);
}

/* A file without the 128-byte header of MAT 5 / 7.3 is read by matio as MAT 4: a sequence
 * of 20-byte headers (type MOPT, rows, columns, imaginary flag, name length), each followed by
 * its name and values. matio believes the lengths (a damaged header declaring a 1 GB name took
 * 15 s in matio before it gave up: found by fuzzing), so they are walked here first: every
 * header must be a MAT 4 one and its name and values must fit in the rest of the file. */
static lv_status check_v4(const char *path, lv_error *err) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return lv_error_at(err, LV_ERR_IO, path, 0, NULL, "cannot open the MAT file");
  unsigned char h[128];
  size_t got = fread(h, 1, sizeof h, fp);
  lv_status st = LV_OK;
  if (got == sizeof h && ((h[126] == 'I' && h[127] == 'M') || (h[126] == 'M' && h[127] == 'I'))) {
    fclose(fp);
    return LV_OK; /* MAT 5 or 7.3 */
  }
  double size = fseek(fp, 0, SEEK_END) == 0 ? (double)ftell(fp) : 0.0, pos = 0.0;
  static const double elem[6] = {8, 4, 4, 2, 2, 1}; /* bytes of precision P = 0..5 */
  while (st == LV_OK && pos < size) {
    unsigned char b[20];
    if (fseek(fp, (long)pos, SEEK_SET) != 0 || fread(b, 1, 20, fp) != 20) {
      st = lv_error_at(err, LV_ERR_INPUT, path, 0, NULL,
                       "MAT 4: the file ends inside a variable header at byte %.0f", pos);
      break;
    }
    int32_t f[5];
    int big = 0;
    for (int pass = 0; pass < 2; pass++) { /* little endian first, else big endian */
      for (int k = 0; k < 5; k++) {
        const unsigned char *q = b + 4 * k;
        uint32_t u = pass ? (uint32_t)q[0] << 24 | (uint32_t)q[1] << 16 | (uint32_t)q[2] << 8 | q[3]
                          : (uint32_t)q[3] << 24 | (uint32_t)q[2] << 16 | (uint32_t)q[1] << 8 | q[0];
        f[k] = (int32_t)u;
      }
      big = pass;
      if (f[0] >= 0 && f[0] < 10000) break;
    }
    int m = f[0] / 1000, o = f[0] / 100 % 10, p = f[0] / 10 % 10, t = f[0] % 10;
    if (f[0] < 0 || f[0] >= 10000 || m != big || o != 0 || p > 5 || t > 2 || f[1] < 0 || f[2] < 0 ||
        (f[3] != 0 && f[3] != 1) || f[4] < 1) {
      st = lv_error_at(err, LV_ERR_INPUT, path, 0, NULL,
                       "not a MAT file (version 4, 5 or 7.3): no valid MAT 4 header at byte %.0f",
                       pos);
      break;
    }
    double need = 20.0 + f[4] + (double)f[1] * f[2] * elem[p] * (f[3] ? 2.0 : 1.0);
    if (need > size - pos)
      st = lv_error_at(err, LV_ERR_INPUT, path, 0, NULL,
                       "MAT 4: the variable at byte %.0f declares %.0f bytes, but only %.0f are "
                       "left in the file (a damaged file)", pos, need, size - pos);
    pos += need;
  }
  fclose(fp);
  return st;
}

/* ---- MAT 5 structure, walked before matio reads it: matio allocates what a tag declares
 * (a dimensions element claiming 1.9 GB inside a 1 kB file was found by fuzzing), so every
 * element must fit in its parent and a struct or cell must have room for the tags of its
 * elements. Compressed variables are checked by their outer length only (their contents
 * would need inflating; docs/limits.md). */
typedef struct {
  const unsigned char *b;
  size_t size;
  int big;
} v5_file;

static uint32_t v5_u32(const v5_file *f, size_t p) {
  const unsigned char *q = f->b + p;
  return f->big ? (uint32_t)q[0] << 24 | (uint32_t)q[1] << 16 | (uint32_t)q[2] << 8 | q[3]
                : (uint32_t)q[3] << 24 | (uint32_t)q[2] << 16 | (uint32_t)q[1] << 8 | q[0];
}

/* The element at p (< e): its type, data offset and length, and the offset after it; 0 when
 * it does not fit in [p, e). */
static int v5_elem(const v5_file *f, size_t p, size_t e, uint32_t *type, size_t *data,
                   size_t *len, size_t *next) {
  if (e - p < 8) return 0;
  uint32_t w = v5_u32(f, p);
  if (w >> 16) { /* small element: 4 bytes of data in the tag */
    *type = w & 0xffff;
    *len = w >> 16;
    *data = p + 4;
    *next = p + 8;
    return *len <= 4;
  }
  *type = w;
  *len = v5_u32(f, p + 4);
  *data = p + 8;
  size_t padded = w == 15 ? *len : (*len + 7) / 8 * 8; /* compressed data is not padded */
  if (padded > e - p - 8) return 0;
  *next = p + 8 + padded;
  return 1;
}

static int v5_matrix(const v5_file *f, size_t a, size_t e, int depth) {
  if (a == e) return 1; /* an empty array */
  if (depth > 32) return 0;
  uint32_t type;
  size_t d, len, p;
  /* array flags: always two miUINT32 (8 bytes); matio reads them as that whatever the tag
   * says, so a longer tag would make this walk and matio disagree on the layout (found by
   * fuzzing: a flags tag of 520 bytes hid a struct of 1e9 fields from the check) */
  if (!v5_elem(f, a, e, &type, &d, &len, &p) || len != 8) return 0;
  unsigned cls = v5_u32(f, d) & 0xff;
  size_t dd, dlen;
  if (!v5_elem(f, p, e, &type, &dd, &dlen, &p)) return 0; /* dimensions */
  double nmemb = 1.0;
  for (size_t k = 0; k + 4 <= dlen; k += 4) nmemb *= (double)v5_u32(f, dd + k);
  if (!v5_elem(f, p, e, &type, &d, &len, &p)) return 0; /* name */
  double nsub = 0.0; /* nested matrices that follow */
  if (cls == 2) { /* struct: field name length, names */
    size_t ld, ll, nd, nl;
    if (!v5_elem(f, p, e, &type, &ld, &ll, &p) || ll < 4) return 0;
    uint32_t flen = v5_u32(f, ld);
    if (!v5_elem(f, p, e, &type, &nd, &nl, &p)) return 0;
    nsub = flen ? nmemb * (double)(nl / flen) : 0.0;
  } else if (cls == 1) {
    nsub = nmemb;
  }
  if (nsub * 8.0 > (double)(e - p)) return 0;
  while (p < e) { /* the rest: data parts, or the nested matrices */
    size_t next;
    if (!v5_elem(f, p, e, &type, &d, &len, &next)) return 0;
    if ((cls == 1 || cls == 2) && type == 14 && !v5_matrix(f, d, d + len, depth + 1)) return 0;
    p = next;
  }
  return 1;
}

/* A compressed variable (miCOMPRESSED): inflated (to at most zlib's 1032:1 of its length),
 * it must be one sound miMATRIX element; a damaged stream made matio spin for minutes (found
 * by fuzzing). Beyond 64 MiB inflated only the element's tag is checked (the whole check
 * would double the memory a large recording takes). */
static int v5_compressed(const v5_file *f, size_t d, size_t len) {
  /* at most 64 MiB: a larger variable is checked by the start of its element only */
  size_t cap = len > ((size_t)1 << 16) ? (size_t)64 << 20 : 1032 * len + 4096, have = 0;
  size_t alloc = len * 4 + 4096 < cap ? len * 4 + 4096 : cap;
  unsigned char *out = malloc(alloc);
  z_stream z;
  memset(&z, 0, sizeof z);
  if (!out || inflateInit(&z) != Z_OK) {
    free(out);
    return 0;
  }
  z.next_in = (unsigned char *)f->b + d;
  z.avail_in = (uInt)len;
  int rc = Z_OK;
  while (rc == Z_OK) {
    if (have == alloc) {
      size_t na = alloc * 2 < cap ? alloc * 2 : cap;
      unsigned char *o = na > alloc ? realloc(out, na) : NULL;
      if (!o) break;
      out = o;
      alloc = na;
    }
    z.next_out = out + have;
    z.avail_out = (uInt)(alloc - have);
    rc = inflate(&z, Z_NO_FLUSH);
    have = alloc - z.avail_out;
    if (rc == Z_BUF_ERROR && z.avail_in == 0) break; /* the stream stops short */
  }
  inflateEnd(&z);
  v5_file in = {out, have, f->big};
  uint32_t type;
  size_t dd, dl, next;
  int ok;
  if (rc != Z_STREAM_END && have == cap && cap == (size_t)64 << 20) /* large: its tag */
    ok = have >= 8 && v5_u32(&in, 0) == 14 && v5_u32(&in, 4) <= 1032.0 * (double)len + 4096.0;
  else
    ok = rc == Z_STREAM_END && v5_elem(&in, 0, have, &type, &dd, &dl, &next) &&
         (type != 14 || v5_matrix(&in, dd, dd + dl, 0));
  free(out);
  return ok;
}

static lv_status check_v5(const char *path, lv_error *err) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return lv_error_at(err, LV_ERR_IO, path, 0, NULL, "cannot open the MAT file");
  unsigned char h[128];
  /* version 0x0100 in either byte order, then the endian indicator "IM" or "MI" */
  int v5 = fread(h, 1, sizeof h, fp) == sizeof h && (h[126] == 'I' || h[126] == 'M') &&
           ((h[124] == 0x00 && h[125] == 0x01) || (h[124] == 0x01 && h[125] == 0x00));
  long size = v5 && fseek(fp, 0, SEEK_END) == 0 ? ftell(fp) : -1;
  if (!v5 || size < 128 || size > ((long)1 << 30)) { /* not MAT 5 (or too large to walk) */
    fclose(fp);
    return LV_OK;
  }
  v5_file f = {malloc((size_t)size), (size_t)size, h[126] == 'M'};
  int ok = f.b && fseek(fp, 0, SEEK_SET) == 0 && fread((void *)f.b, 1, f.size, fp) == f.size;
  fclose(fp);
  if (!ok) {
    free((void *)f.b);
    return lv_error_at(err, LV_ERR_IO, path, 0, NULL, "cannot read the MAT file");
  }
  size_t p = 128;
  lv_status st = LV_OK;
  while (p < f.size && st == LV_OK) {
    uint32_t type;
    size_t d, len, next;
    if (!v5_elem(&f, p, f.size, &type, &d, &len, &next) ||
        (type == 14 && !v5_matrix(&f, d, d + len, 0)) ||
        (type == 15 && !v5_compressed(&f, d, len)))
      st = lv_error_at(err, LV_ERR_INPUT, path, 0, NULL,
                       "MAT 5: the variable at byte %zu declares more than the file holds (a "
                       "damaged file)", p);
    p = next;
  }
  free((void *)f.b);
  return st;
}

/* Before any data is read: every variable's declared size must fit what the file can hold.
 * zlib's compression ratio is at most 1032:1, so a MAT 5 file of S bytes holds at most about
 * 1032 S bytes of values (version 4 and 7.3 values are stored uncompressed or
 * chunk-compressed as well); a header claiming more is corrupt, and reading it would
 * allocate and clear gigabytes first (found by fuzzing: 278 bytes declaring 960 MB).
 * *count: the variables whose headers are sound; reading stops after them, since matio's
 * reading of a variable after a damaged header can take minutes before it gives up. */
static lv_status check_sizes(mat_t *mat, const char *path, size_t *count, lv_error *err) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return lv_error_at(err, LV_ERR_IO, path, 0, NULL, "cannot open the MAT file");
  double size = fseek(fp, 0, SEEK_END) == 0 ? (double)ftell(fp) : 0.0;
  fclose(fp);
  double cap = 1032.0 * size + 65536.0;
  lv_status st = LV_OK;
  matvar_t *v;
  *count = 0;
  while (st == LV_OK && (v = Mat_VarReadNextInfo(mat)) != NULL) {
    ++*count;
    double b = declared_bytes(v);
    if (!(b <= cap))
      st = lv_error_at(err, LV_ERR_INPUT, path, 0, v->name ? v->name : "",
                       "the variable declares %.3g bytes of values, more than a MAT file of "
                       "%.0f bytes can hold (a corrupt file)", b, size);
    Mat_VarFree(v);
  }
  if (st == LV_OK && Mat_Rewind(mat) != 0)
    st = lv_error_at(err, LV_ERR_IO, path, 0, NULL, "cannot read the MAT file again");
  return st;
}

lv_status lv_mat_read(const char *path, lv_mat_column **cols, size_t *n, lv_error *err) {
  *cols = NULL;
  *n = 0;
  lv_status st4 = check_v4(path, err);
  if (st4 == LV_OK) st4 = check_v5(path, err);
  if (st4 != LV_OK) return st4;
  mat_t *mat = Mat_Open(path, MAT_ACC_RDONLY);
  if (!mat) return lv_error_at(err, LV_ERR_INPUT, path, 0, NULL, "not a MAT file (version 4, 5 or 7.3)");
  size_t count = 0;
  lv_status st = check_sizes(mat, path, &count, err);
  if (st != LV_OK) {
    Mat_Close(mat);
    return st;
  }
  col_list l = {0};
  matvar_t *v;
  for (size_t i = 0; st == LV_OK && i < count && (v = Mat_VarReadNext(mat)) != NULL; i++) {
    char src[192];
    char *const *fn = v->class_type == MAT_C_STRUCT && v->data ? Mat_VarGetStructFieldnames(v) : NULL;
    if (fn && numel(v) == 1) {
      unsigned nf = Mat_VarGetNumberOfFields(v);
      matvar_t *units = field_named(v, "units");
      if (units && (units->class_type != MAT_C_STRUCT || numel(units) != 1)) units = NULL;
      for (unsigned k = 0; st == LV_OK && k < nf; k++) {
        matvar_t *f = fn[k] ? Mat_VarGetStructFieldByIndex(v, k, 0) : NULL;
        if (!f || (units && f == units)) continue;
        char unit[64] = "";
        if (units) char_value(field_named(units, fn[k]), unit, sizeof unit);
        snprintf(src, sizeof src, "field %.80s.%.80s", v->name ? v->name : "?", fn[k]);
        st = add_vector(&l, f, fn[k], src, unit, err);
      }
    } else {
      snprintf(src, sizeof src, "variable %.160s", v->name ? v->name : "?");
      st = add_vector(&l, v, v->name ? v->name : "?", src, NULL, err);
    }
    Mat_VarFree(v);
  }
  Mat_Close(mat);
  if (st != LV_OK) {
    lv_mat_columns_free(l.c, l.n);
    return st;
  }
  *cols = l.c;
  *n = l.n;
  return LV_OK;
}

void lv_mat_columns_free(lv_mat_column *cols, size_t n) {
  for (size_t i = 0; cols && i < n; i++) free(cols[i].data);
  free(cols);
}
