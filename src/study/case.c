/* One case of a study: the base installation YAML with the case's values put
 * at their dotted paths (libyaml document: parse, replace or add the scalar,
 * emit), loaded and validated like any installation file; then the commands
 * asked for, their per-case objects written as one line of JSON. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "liftvib/json.h"
#include "liftvib/network.h"
#include "liftvib/resonance.h"
#include "liftvib/ride.h"
#include "liftvib/travel.h"
#include "study/study_internal.h"

/* ---- the case's YAML ---------------------------------------------------- */

static int key_is(const yaml_node_t *k, const char *name, size_t len) {
  return k->type == YAML_SCALAR_NODE && k->data.scalar.length == len &&
         memcmp(k->data.scalar.value, name, len) == 0;
}

/* Puts the number text at the dotted path under the root map: a missing map
 * on the way or the last key is added, a list item is addressed by its index.
 * Works with node indices: adding a node may move every node in memory. */
static lv_status set_path(yaml_document_t *doc, const char *path, const char *text,
                          lv_error *err) {
  int cur = 1; /* the root node */
  const char *p = path;
  for (;;) {
    const char *dot = strchr(p, '.');
    size_t len = dot ? (size_t)(dot - p) : strlen(p);
    yaml_node_t *node = yaml_document_get_node(doc, cur);
    int next = 0;
    if (node->type == YAML_MAPPING_NODE) {
      for (yaml_node_pair_t *q = node->data.mapping.pairs.start; q < node->data.mapping.pairs.top;
           q++)
        if (key_is(yaml_document_get_node(doc, q->key), p, len)) {
          if (!dot) { /* replace the value: a new scalar node, the old one unreferenced */
            int v = yaml_document_add_scalar(doc, NULL, (yaml_char_t *)text, (int)strlen(text),
                                             YAML_PLAIN_SCALAR_STYLE);
            if (!v) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
            node = yaml_document_get_node(doc, cur);
            node->data.mapping.pairs.start[q - node->data.mapping.pairs.start].value = v;
            return LV_OK;
          }
          next = q->value;
          break;
        }
      if (!next) { /* absent: add the key with a map (inside the path) or the value */
        int k = yaml_document_add_scalar(doc, NULL, (yaml_char_t *)p, (int)len,
                                         YAML_PLAIN_SCALAR_STYLE);
        int v = !k ? 0
                : dot ? yaml_document_add_mapping(doc, NULL, YAML_BLOCK_MAPPING_STYLE)
                      : yaml_document_add_scalar(doc, NULL, (yaml_char_t *)text,
                                                 (int)strlen(text), YAML_PLAIN_SCALAR_STYLE);
        if (!v || !yaml_document_append_mapping_pair(doc, cur, k, v))
          return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
        if (!dot) return LV_OK;
        next = v;
      }
    } else if (node->type == YAML_SEQUENCE_NODE) {
      char *end;
      char idx[32];
      snprintf(idx, sizeof idx, "%.*s", (int)(len < 31 ? len : 31), p);
      long i = strtol(idx, &end, 10);
      long n = (long)(node->data.sequence.items.top - node->data.sequence.items.start);
      if (*end || end == idx || i < 0 || i >= n)
        return lv_error_set(err, LV_ERR_INPUT, "%s: '%s' is not an item of the list (0 to %ld)",
                            path, idx, n - 1);
      if (!dot) {
        int v = yaml_document_add_scalar(doc, NULL, (yaml_char_t *)text, (int)strlen(text),
                                         YAML_PLAIN_SCALAR_STYLE);
        if (!v) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
        yaml_document_get_node(doc, cur)->data.sequence.items.start[i] = v;
        return LV_OK;
      }
      next = node->data.sequence.items.start[i];
    } else {
      return lv_error_set(err, LV_ERR_INPUT, "%s: %.*s holds a single value, not keys", path,
                          (int)(p - path - 1 > 0 ? p - path - 1 : 0), path);
    }
    cur = next;
    p = dot + 1;
  }
}

static int emit_to_buf(void *data, unsigned char *buffer, size_t size) {
  return st_buf_add(data, (const char *)buffer, size) == 0;
}

lv_status lv_study_case_yaml(const lv_study *s, size_t c, char **yaml, size_t *len,
                             lv_error *err) {
  yaml_parser_t parser;
  yaml_document_t doc;
  if (c >= s->n_cases) return lv_error_set(err, LV_ERR_INPUT, "no case %zu", c);
  if (!yaml_parser_initialize(&parser)) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  yaml_parser_set_input_string(&parser, (const unsigned char *)s->base_yaml, s->base_len);
  int ok = yaml_parser_load(&parser, &doc);
  yaml_parser_delete(&parser);
  const char *base = s->base_name[0] ? s->base_name : "the built-in installation";
  if (!ok) return lv_error_set(err, LV_ERR_INPUT, "%s: not valid YAML", base);
  yaml_node_t *root = yaml_document_get_root_node(&doc);
  if (!root || root->type != YAML_MAPPING_NODE) {
    yaml_document_delete(&doc);
    return lv_error_set(err, LV_ERR_INPUT, "%s: not a map of installation keys", base);
  }
  for (size_t v = 0; v < s->n_vars; v++) {
    char text[40];
    snprintf(text, sizeof text, "%.17g", s->values[c * s->n_vars + v]);
    lv_status st = set_path(&doc, s->vars[v].key, text, err);
    if (st != LV_OK) {
      yaml_document_delete(&doc);
      return st;
    }
  }
  yaml_emitter_t em;
  st_buf b = {0};
  if (!yaml_emitter_initialize(&em)) {
    yaml_document_delete(&doc);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  yaml_emitter_set_output(&em, emit_to_buf, &b);
  yaml_emitter_set_unicode(&em, 1);
  yaml_emitter_set_width(&em, -1);
  ok = yaml_emitter_open(&em) && yaml_emitter_dump(&em, &doc) && yaml_emitter_close(&em) &&
       yaml_emitter_flush(&em);
  yaml_emitter_delete(&em); /* yaml_emitter_dump deleted the document */
  if (!ok || !b.p) {
    free(b.p);
    return lv_error_set(err, LV_ERR_NOMEM, "YAML emitter failed (out of memory)");
  }
  *yaml = b.p;
  *len = b.n;
  return LV_OK;
}

/* "name:line: key: text" of the loader, without "name:line: ". */
static const char *strip_location(const lv_error *e, const char *name) {
  const char *m = e->message;
  size_t n = strlen(name);
  if (strncmp(m, name, n) == 0 && m[n] == ':') {
    m += n + 1;
    while (*m >= '0' && *m <= '9') m++;
    if (*m == ':') m++;
    while (*m == ' ') m++;
  }
  return m;
}

/* The case's values "car.mass = 70.5, travel.speed = 0.3". */
static void describe_values(const lv_study *s, size_t c, char *buf, size_t cap) {
  size_t n = 0;
  buf[0] = '\0';
  for (size_t v = 0; v < s->n_vars && n < cap; v++)
    n += (size_t)snprintf(buf + n, cap - n, "%s%s = %.10g", v ? ", " : "", s->vars[v].key,
                          s->values[c * s->n_vars + v]);
}

lv_status lv_study_case_installation(const lv_study *s, size_t c, lv_installation *inst,
                                     lv_error *err) {
  char *yaml = NULL;
  size_t len = 0;
  lv_error e = {0};
  lv_status st = lv_study_case_yaml(s, c, &yaml, &len, &e);
  static const char name[] = "case";
  if (st == LV_OK) st = lv_installation_load_string(yaml, len, name, inst, &e);
  free(yaml);
  if (st == LV_OK) return LV_OK;
  if (st == LV_ERR_NOMEM) return lv_error_set(err, st, "%s", e.message);
  /* name the variable the loader complains about (else every variable), the
   * case and its values; the line is that of the variable in the study file */
  const lv_study_var *var = NULL;
  for (size_t v = 0; v < s->n_vars; v++)
    if (strcmp(s->vars[v].key, e.key) == 0 ||
        strncmp(e.message, s->vars[v].key, strlen(s->vars[v].key)) == 0)
      var = &s->vars[v];
  char vals[512];
  describe_values(s, c, vals, sizeof vals);
  char key[160];
  snprintf(key, sizeof key, "vary.%s", var ? var->key : "");
  return lv_error_at(err, LV_ERR_INPUT, s->file, var ? var->line : 0, var ? key : "vary",
                     "case %zu (%s): %s%s%s", c, vals, s->base_name[0] ? s->base_name : "",
                     s->base_name[0] ? ": " : "", strip_location(&e, name));
}

lv_status st_validate_cases(const lv_study *s, lv_error *err) {
  lv_installation *inst = malloc(sizeof *inst);
  if (!inst) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  lv_status st = LV_OK;
  for (size_t c = 0; c < s->n_cases && st == LV_OK; c++)
    st = lv_study_case_installation(s, c, inst, err);
  free(inst);
  return st;
}

/* ---- running a case ------------------------------------------------------ */

typedef struct {
  double *freq; /* [position * count + i] */
  lv_resonance_map map;
  lv_resonance_closest *closest;
  bool have_map;
  lv_travel_result travel;
  bool have_travel;
  lv_ride_result ride;
  bool have_ride;
  lv_error ride_err;
  double ride_limits[LV_RIDE_LIMIT_COUNT]; /* the case installation's, for simulate --json's check */
  double profile_jerk;
} case_results;

static lv_status run_modes(const lv_study *s, const lv_installation *inst, case_results *r,
                           lv_error *err) {
  size_t nc = s->modes.count;
  r->freq = calloc(s->modes.n_positions * nc, sizeof *r->freq);
  if (!r->freq) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  lv_modal_options o = lv_modal_options_default();
  o.model = s->modes.model;
  o.elements = s->modes.elements;
  o.count = nc;
  o.shapes = false;
  for (size_t p = 0; p < s->modes.n_positions; p++) {
    lv_position pos;
    lv_network net;
    lv_modes m;
    lv_status st = lv_position_from_car_rope(inst, s->modes.car_rope[p], &pos, err);
    if (st == LV_OK) st = lv_network_build(inst, &pos, &net, err);
    if (st == LV_OK) st = lv_modal_solve(&net, &o, &m, err);
    if (st != LV_OK) return st;
    if (m.n_modes < nc) {
      lv_modal_modes_free(&m);
      return lv_error_set(err, LV_ERR_NUMERIC, "modes at car rope %s m: %zu of %zu modes found",
                          s->modes.label[p], m.n_modes, nc);
    }
    memcpy(r->freq + p * nc, m.frequency_hz, nc * sizeof *r->freq);
    lv_modal_modes_free(&m);
  }
  return LV_OK;
}

static lv_status run_resonance(const lv_study *s, const lv_installation *inst, case_results *r,
                               lv_error *err) {
  lv_status st = lv_resonance_map_compute(inst, s->resonance.points, s->resonance.fmax_hz,
                                          s->resonance.margin, &r->map, err);
  if (st != LV_OK) return st;
  r->have_map = true;
  size_t n = r->map.freq.n_orders * s->resonance.closest_modes;
  r->closest = calloc(2 * n + 1, sizeof *r->closest); /* whole travel, then cruise */
  if (!r->closest) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  st = lv_resonance_closest_compute(inst, &r->map, s->resonance.closest_modes, false, r->closest,
                                    err);
  if (st != LV_OK) return st;
  return lv_resonance_closest_compute(inst, &r->map, s->resonance.closest_modes, true,
                                      r->closest + n, err);
}

/* The travel of the study's simulate block: one options type for both models. */
static lv_status run_simulate(const lv_study *s, const lv_installation *inst, case_results *r,
                              lv_error *err) {
  lv_travel_options o = lv_travel_options_for(s->simulate.dpm ? LV_TRAVEL_MODEL_DPM
                                                              : LV_TRAVEL_MODEL_LPM);
  o.masses = s->simulate.lpm_masses;
  o.modes = s->simulate.dpm_modes;
  o.rate = s->simulate.rate;
  o.ripple = s->simulate.ripple;
  o.modal_damping = s->simulate.modal_damping;
  lv_status st = lv_travel_simulate(inst, &o, &r->travel, err);
  r->have_travel = true;
  if (st != LV_OK) return st;
  r->have_ride = lv_travel_ride(&r->travel, &r->ride, &r->ride_err) == LV_OK;
  memcpy(r->ride_limits, inst->ride_limits, sizeof r->ride_limits);
  r->profile_jerk = inst->travel.jerk;
  return LV_OK;
}

static void results_free(case_results *r) {
  free(r->freq);
  if (r->have_map) lv_resonance_map_free(&r->map);
  free(r->closest);
  if (r->have_travel) lv_travel_result_free(&r->travel);
  if (r->have_ride) lv_ride_result_free(&r->ride);
}

static void write_line(lv_json *j, const lv_study *s, size_t c, const char *status,
                       const case_results *r) {
  lv_json_begin_object(j);
  lv_json_kv_int(j, "case", (long long)c);
  for (size_t v = 0; v < s->n_vars; v++)
    lv_json_kv_number(j, s->vars[v].key, s->values[c * s->n_vars + v]);
  lv_json_kv_string(j, "status", status);
  if (r && s->do_modes) {
    lv_json_key(j, "modes");
    lv_json_begin_object(j);
    for (size_t p = 0; p < s->modes.n_positions; p++) {
      lv_json_key(j, s->modes.label[p]);
      lv_json_begin_object(j);
      for (size_t i = 0; i < s->modes.count; i++) {
        char k[32];
        snprintf(k, sizeof k, "f%zu", i + 1);
        lv_json_kv_number(j, k, r->freq[p * s->modes.count + i]);
      }
      lv_json_end_object(j);
    }
    lv_json_end_object(j);
  }
  if (r && s->do_resonance) {
    lv_json_key(j, "resonance");
    lv_json_begin_object(j);
    lv_resonance_map_json(j, &r->map);
    size_t n = r->map.freq.n_orders * s->resonance.closest_modes;
    lv_resonance_closest_json(j, r->closest, r->map.freq.n_orders, s->resonance.closest_modes, "");
    lv_resonance_closest_json(j, r->closest + n, r->map.freq.n_orders, s->resonance.closest_modes,
                              "_cruise");
    lv_json_end_object(j);
  }
  if (r && s->do_simulate) {
    lv_json_key(j, "simulate");
    lv_json_begin_object(j);
    /* what simulate --json prints for this case: with its ride limits and verdict */
    lv_travel_result_json_checked(j, &r->travel, r->have_ride ? &r->ride : NULL,
                                  r->ride_err.message, r->ride_limits, r->profile_jerk);
    lv_json_end_object(j);
  }
  lv_json_end_object(j);
}

/* One line of compact JSON into a malloc'ed string; LV_ERR_INPUT from the
 * writer means a non-finite number (JSON has none). */
static lv_status render(const lv_study *s, size_t c, const char *status, const case_results *r,
                        char **line, lv_error *err) {
  char *buf = NULL;
  size_t len = 0;
  FILE *fp = open_memstream(&buf, &len);
  if (!fp) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  lv_json j;
  lv_json_init(&j, fp, 0);
  write_line(&j, s, c, status, r);
  lv_status st = lv_json_finish(&j, err);
  if (fclose(fp) != 0 && st == LV_OK) st = lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  if (st != LV_OK) {
    free(buf);
    return st;
  }
  *line = buf;
  return LV_OK;
}

lv_status lv_study_case_run(const lv_study *s, size_t c, char **line, bool *ok, lv_error *err) {
  lv_installation *inst = malloc(sizeof *inst);
  case_results r;
  memset(&r, 0, sizeof r);
  lv_error e = {0};
  lv_status st = inst ? lv_study_case_installation(s, c, inst, &e)
                      : lv_error_set(&e, LV_ERR_NOMEM, "out of memory");
  if (st == LV_OK && s->do_modes) st = run_modes(s, inst, &r, &e);
  if (st == LV_OK && s->do_resonance) st = run_resonance(s, inst, &r, &e);
  if (st == LV_OK && s->do_simulate) st = run_simulate(s, inst, &r, &e);
  free(inst);
  if (st == LV_ERR_NOMEM) {
    results_free(&r);
    return lv_error_set(err, st, "case %zu: %s", c, e.message);
  }
  if (st == LV_OK) {
    st = render(s, c, "ok", &r, line, &e);
    if (st == LV_OK) {
      results_free(&r);
      if (ok) *ok = true;
      return LV_OK;
    }
    if (st == LV_ERR_NOMEM) {
      results_free(&r);
      return lv_error_set(err, st, "out of memory");
    }
    /* a non-finite value: never written out, the case fails */
    char msg[LV_ERROR_MSG_MAX + 64];
    snprintf(msg, sizeof msg, "non-finite result (%s)", e.message);
    results_free(&r);
    if (ok) *ok = false;
    return render(s, c, msg, NULL, line, err);
  }
  results_free(&r);
  if (ok) *ok = false;
  return render(s, c, e.message[0] ? e.message : lv_status_str(st), NULL, line, err);
}

lv_status st_case_prefix(const lv_study *s, size_t c, char **prefix, size_t *len, lv_error *err) {
  char *line = NULL;
  lv_status st = render(s, c, "", NULL, &line, err);
  if (st != LV_OK) return st;
  char *q = strstr(line, "\"status\":");
  if (!q) {
    free(line);
    return lv_error_set(err, LV_ERR_NUMERIC, "internal: no status in a result line");
  }
  *len = (size_t)(q - line) + strlen("\"status\":");
  line[*len] = '\0';
  *prefix = line;
  return LV_OK;
}
