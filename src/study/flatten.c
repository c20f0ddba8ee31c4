/* A result line flattened to its scalars for results.csv: nested keys joined
 * by dots, values as the JSON writer printed them. JSON is YAML, so libyaml
 * reads it; arrays are left out (their length varies from case to case; the
 * fixed-size summaries such as resonance.closest stand for them). */
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "study/study_internal.h"

static int push(lv_study_flat *f, size_t *cap, const char *key, const char *val, size_t vlen) {
  if (f->n == *cap) {
    size_t nc = *cap ? 2 * *cap : 64;
    char **k = realloc(f->keys, nc * sizeof *k);
    if (!k) return -1;
    f->keys = k;
    char **v = realloc(f->vals, nc * sizeof *v);
    if (!v) return -1;
    f->vals = v;
    *cap = nc;
  }
  char *kc = strdup(key), *vc = malloc(vlen + 1);
  if (!kc || !vc) {
    free(kc), free(vc);
    return -1;
  }
  memcpy(vc, val, vlen);
  vc[vlen] = '\0';
  f->keys[f->n] = kc;
  f->vals[f->n] = vc;
  f->n++;
  return 0;
}

static int walk(yaml_document_t *doc, const yaml_node_t *node, char *prefix, size_t plen,
                size_t pcap, lv_study_flat *f, size_t *cap) {
  if (node->type == YAML_SCALAR_NODE) {
    const char *v = (const char *)node->data.scalar.value;
    size_t n = node->data.scalar.length;
    /* null (plain) is an empty cell; a quoted "null" stays a string */
    if (node->data.scalar.style == YAML_PLAIN_SCALAR_STYLE && n == 4 && memcmp(v, "null", 4) == 0)
      n = 0;
    return push(f, cap, prefix, v, n);
  }
  if (node->type != YAML_MAPPING_NODE) return 0; /* arrays left out */
  for (yaml_node_pair_t *p = node->data.mapping.pairs.start; p < node->data.mapping.pairs.top;
       p++) {
    const yaml_node_t *k = yaml_document_get_node(doc, p->key);
    if (k->type != YAML_SCALAR_NODE) continue;
    size_t kl = k->data.scalar.length, nl = plen + (plen ? 1 : 0) + kl;
    if (nl + 1 > pcap) return -2;
    if (plen) prefix[plen] = '.';
    memcpy(prefix + plen + (plen ? 1 : 0), k->data.scalar.value, kl);
    prefix[nl] = '\0';
    int rc = walk(doc, yaml_document_get_node(doc, p->value), prefix, nl, pcap, f, cap);
    prefix[plen] = '\0';
    if (rc) return rc;
  }
  return 0;
}

lv_status lv_study_flatten(const char *json, size_t len, lv_study_flat *out, lv_error *err) {
  memset(out, 0, sizeof *out);
  yaml_parser_t parser;
  yaml_document_t doc;
  if (!yaml_parser_initialize(&parser)) return lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  yaml_parser_set_input_string(&parser, (const unsigned char *)json, len);
  int ok = yaml_parser_load(&parser, &doc);
  yaml_parser_delete(&parser);
  if (!ok) return lv_error_set(err, LV_ERR_INPUT, "result line: not valid JSON");
  yaml_node_t *root = yaml_document_get_root_node(&doc);
  if (!root || root->type != YAML_MAPPING_NODE) {
    yaml_document_delete(&doc);
    return lv_error_set(err, LV_ERR_INPUT, "result line: not a JSON object");
  }
  char prefix[1024] = "";
  size_t cap = 0;
  int rc = walk(&doc, root, prefix, 0, sizeof prefix, out, &cap);
  yaml_document_delete(&doc);
  if (rc) {
    lv_study_flat_free(out);
    return rc == -2 ? lv_error_set(err, LV_ERR_INPUT, "result line: key longer than 1023 bytes")
                    : lv_error_set(err, LV_ERR_NOMEM, "out of memory");
  }
  return LV_OK;
}

void lv_study_flat_free(lv_study_flat *f) {
  if (!f) return;
  for (size_t i = 0; i < f->n; i++) {
    free(f->keys[i]);
    free(f->vals[i]);
  }
  free(f->keys);
  free(f->vals);
  memset(f, 0, sizeof *f);
}
