/* psd and spectrogram as library calls on a table (a read recording or the caller's
 * columns): the CSV's columns and a JSON object of the analysis settings. */
#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api_internal.h"
#include "liftvib/limits.h"

lv_status api_series(const lv_api_result *in, const char *file, const char *column,
                     const char *time_column, double fs_given, double fmax, const double **x,
                     size_t *n, double *fs, double *t0, lv_error *err) {
  const char *name = lv_csv_display_name(file);
  if (!column) return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "column", "a column is required");
  const double *t = NULL;
  lv_status st = lv_table_require(in->table, column, file ? name : NULL, x, err);
  if (st == LV_OK && fs_given <= 0.0)
    st = lv_table_require(in->table, time_column, file ? name : NULL, &t, err);
  *n = in->table->n_rows;
  if (st == LV_OK)
    st = lv_signal_sampling(t, *n, fs_given, name, fs_given > 0.0 ? column : time_column, fs, t0,
                            err);
  if (st == LV_OK && fmax > 0.5 * *fs)
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "fmax", "%g Hz is above fs/2 = %g Hz", fmax,
                       0.5 * *fs);
  return st;
}

static lv_status window_option(const char *name, lv_signal_window *w, lv_error *err) {
  lv_status st = lv_signal_window_parse(api_or(name, "hann"), w, err);
  if (st != LV_OK && err) snprintf(err->key, sizeof err->key, "window");
  return st;
}

lv_status lv_api_psd(const lv_api_result *in, const char *file, const char *column,
                     const char *time_column, double fs, const char *method, long order,
                     long segment, double overlap, const char *window, long nfft, double fmax,
                     lv_api_result **out, lv_error *err) {
  *out = NULL;
  time_column = api_or(time_column, "t");
  method = api_or(method, "welch");
  lv_signal_psd_opts o;
  lv_signal_psd_opts_default(&o);
  o.burg = strcmp(method, "burg") == 0;
  if (!o.burg && strcmp(method, "welch") != 0)
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "method", "expected welch or burg, got '%s'",
                       method);
  lv_status st = window_option(window, &o.window, err);
  if (st != LV_OK) return st;
  if (order > 0) o.order = (int)(order > 100000 ? 100001 : order);
  if (overlap >= 0.0) o.overlap = overlap;
  if (overlap > 0.95)
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "overlap", "%g is out of range [0, 0.95]", overlap);
  if (nfft < 0 || segment < 0 || order > 100000)
    return lv_error_set(err, LV_ERR_INPUT, "order, segment and nfft must be positive (0: default)");
  o.nfft = (size_t)nfft;
  o.fmax = fmax > 0.0 ? fmax : 0.0;
  const double *x;
  size_t n;
  double rate, t0;
  st = api_series(in, file, column, time_column, fs, o.fmax, &x, &n, &rate, &t0, err);
  if (st != LV_OK) return st;
  size_t seg = (size_t)segment;
  if (!seg) st = lv_signal_psd_segment(n, rate, o.fmax, &seg, err);
  lv_signal_psd p = {0};
  if (st == LV_OK) st = lv_signal_psd_compute(x, n, rate, &o, seg, column, &p, err);
  lv_api_result *r = st == LV_OK ? api_result_new(3, p.nf, err) : NULL;
  if (st == LV_OK && !r) st = LV_ERR_NOMEM;
  static const char *const names[3] = {"f", "psd", "psd_db"};
  const double *cols[3] = {p.f, p.psd, p.db};
  if (st == LV_OK) st = api_result_columns(r, names, cols, 3, err);
  api_json a;
  if (st == LV_OK) st = api_json_begin(&a, err);
  if (st == LV_OK) {
    lv_json *j = &a.j;
    lv_json_begin_object(j);
    lv_json_kv_string(j, "column", column);
    lv_json_kv_string(j, "method", o.burg ? "burg" : "welch");
    if (o.burg) lv_json_kv_int(j, "order", o.order);
    else {
      lv_json_kv_int(j, "segment", (long long)p.segment);
      lv_json_kv_number(j, "overlap", o.overlap);
      lv_json_kv_string(j, "window", api_or(window, "hann"));
    }
    lv_json_kv_int(j, "samples", (long long)p.n);
    lv_json_kv_number(j, "sampling_rate_hz", p.fs);
    lv_json_kv_int(j, "decimation", p.decimation);
    lv_json_kv_int(j, "bins", (long long)p.nf);
    lv_json_kv_number(j, "resolution_hz", p.resolution);
    lv_json_end_object(j);
    st = api_json_end(&a, r, err);
  }
  lv_signal_psd_free(&p);
  return api_result_return(r, st, out);
}

lv_status lv_api_spectrogram_columns(const lv_signal_spectrogram *s, const char *what,
                                     size_t max_bytes, lv_api_result **out, lv_error *err) {
  size_t m = s->nt * s->nf;
  int nonzero = 0;
  for (size_t k = 0; k < m && !nonzero; k++) nonzero = s->psd[k] != 0.0;
  if (!nonzero)
    return lv_error_set(err, LV_ERR_INPUT,
                        "%s is constant (after removing the mean of each block): its "
                        "spectrogram is zero everywhere",
                        what);
  if (!out) return LV_OK;
  *out = NULL;
  lv_status st = lv_mem_check(8.0 * (double)m * 4.0, max_bytes ? max_bytes : LV_MAX_MEMORY_DEFAULT,
                              "spectrogram output", err);
  lv_api_result *r = st == LV_OK ? api_result_new(4, m, err) : NULL;
  if (st == LV_OK && !r) st = LV_ERR_NOMEM;
  static const char *const names[4] = {"t", "f", "psd", "psd_db"};
  for (size_t c = 0; st == LV_OK && c < 4; c++) {
    double *v = malloc((m ? m : 1) * sizeof *v);
    char *nm = strdup(names[c]);
    if (!v || !nm) {
      free(v), free(nm);
      st = lv_error_set(err, LV_ERR_NOMEM, "out of memory (%zu cells)", m);
      break;
    }
    /* An exactly zero density (a block of exact zeros, simulated data before the start) has
     * no dB value: it is written as the dB of the smallest normal double, -3077 dB. */
    for (size_t i = 0; i < s->nt; i++)
      for (size_t j = 0; j < s->nf; j++) {
        size_t k = i * s->nf + j;
        v[k] = c == 0 ? s->t[i] : c == 1 ? s->f[j] : c == 2 ? s->psd[k]
               : lv_signal_db(s->psd[k] > DBL_MIN ? s->psd[k] : DBL_MIN);
      }
    r->table->names[c] = nm;
    r->table->cols[c] = v;
    r->table->n_cols++;
  }
  return api_result_return(r, st, out);
}

lv_status lv_api_spectrogram(const lv_api_result *in, const char *file, const char *column,
                             const char *time_column, double fs, const char *method, long block,
                             double overlap, long order, double fmax, const char *window,
                             long nfft, lv_api_result **out, lv_error *err) {
  *out = NULL;
  time_column = api_or(time_column, "t");
  method = api_or(method, "burg");
  lv_signal_spec_opts o;
  lv_signal_spec_opts_default(&o);
  if (strcmp(method, "burg") == 0) o.method = LV_SIGNAL_SPEC_BURG;
  else if (strcmp(method, "stft") == 0) o.method = LV_SIGNAL_SPEC_STFT;
  else
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "method", "expected burg or stft, got '%s'",
                       method);
  lv_status st = window_option(window, &o.window, err);
  if (st != LV_OK) return st;
  o.block = (size_t)(block > 0 ? block : 200);
  o.overlap = overlap >= 0.0 ? overlap : 0.9;
  o.order = (int)(order > 0 && order <= 100000 ? order : order > 0 ? 100001 : 150);
  o.fmax = fmax > 0.0 ? fmax : 0.0;
  o.nfft = (size_t)(nfft > 0 ? nfft : 0);
  if (o.method == LV_SIGNAL_SPEC_BURG && (size_t)o.order >= o.block)
    return lv_error_at(err, LV_ERR_INPUT, NULL, 0, "order", "%d must be below the block length %zu",
                       o.order, o.block);
  const double *x;
  size_t n;
  double rate, t0;
  st = api_series(in, file, column, time_column, fs, o.fmax, &x, &n, &rate, &t0, err);
  if (st != LV_OK) return st;
  lv_signal_spectrogram s;
  st = lv_signal_spectrogram_compute(x, n, rate, &o, &s, err);
  if (st != LV_OK) return st;
  for (size_t i = 0; i < s.nt; i++) s.t[i] += t0; /* times on the input's clock */
  char what[400];
  snprintf(what, sizeof what, "%s: column '%s'", lv_csv_display_name(file), column);
  lv_api_result *r = NULL;
  st = lv_api_spectrogram_columns(&s, what, 0, &r, err);
  api_json a;
  if (st == LV_OK) st = api_json_begin(&a, err);
  if (st == LV_OK) {
    lv_json *j = &a.j;
    lv_json_begin_object(j);
    lv_json_kv_string(j, "column", column);
    lv_json_kv_string(j, "method", o.method == LV_SIGNAL_SPEC_BURG ? "burg" : "stft");
    lv_json_kv_int(j, "block", (long long)o.block);
    lv_json_kv_number(j, "overlap", o.overlap);
    if (o.method == LV_SIGNAL_SPEC_BURG) lv_json_kv_int(j, "order", o.order);
    else lv_json_kv_string(j, "window", api_or(window, "hann"));
    lv_json_kv_int(j, "decimation", s.decimation);
    lv_json_kv_number(j, "analysis_rate_hz", s.fs_analysis);
    lv_json_kv_int(j, "step", (long long)s.step);
    lv_json_kv_int(j, "nfft", (long long)s.nfft);
    lv_json_kv_int(j, "n_times", (long long)s.nt);
    lv_json_kv_int(j, "n_frequencies", (long long)s.nf);
    lv_json_end_object(j);
    st = api_json_end(&a, r, err);
  }
  lv_signal_spectrogram_free(&s);
  return api_result_return(r, st, out);
}
