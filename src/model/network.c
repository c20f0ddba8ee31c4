/* Rope-network construction helpers and checks (see include/liftvib/network.h). */
#include "liftvib/network.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void lv_network_init(lv_network *net) { memset(net, 0, sizeof *net); }

int lv_network_add_coord(lv_network *net, const char *name, lv_coord_kind kind, double mass) {
  if (net->n_coords >= LV_NETWORK_MAX_COORDS) return -1;
  lv_network_coord *c = &net->coords[net->n_coords];
  snprintf(c->name, sizeof c->name, "%s", name);
  c->kind = kind;
  c->mass = mass;
  return (int)net->n_coords++;
}

int lv_network_add_span(lv_network *net, const char *name, double length, double ea, double mu,
                        double path_start, lv_span_end end0, lv_span_end end1) {
  if (net->n_spans >= LV_NETWORK_MAX_SPANS) return -1;
  lv_network_span *s = &net->spans[net->n_spans];
  snprintf(s->name, sizeof s->name, "%s", name);
  s->length = length;
  s->axial_stiffness = ea;
  s->linear_density = mu;
  s->path_start = path_start;
  s->end[0] = end0;
  s->end[1] = end1;
  return (int)net->n_spans++;
}

void lv_network_place_span(lv_network *net, int k, double up, double height0) {
  net->spans[k].up = up;
  net->spans[k].height0 = height0;
}

void lv_network_damp_coord(lv_network *net, int c, double damper) {
  net->coords[c].damper = damper;
}

lv_span_end lv_span_end_fixed(void) {
  lv_span_end e = {0, {-1, -1}, {0.0, 0.0}};
  return e;
}

lv_span_end lv_span_end_one(int coord, double coef) {
  lv_span_end e = {1, {coord, -1}, {coef, 0.0}};
  return e;
}

lv_span_end lv_span_end_two(int coord0, double coef0, int coord1, double coef1) {
  lv_span_end e = {2, {coord0, coord1}, {coef0, coef1}};
  return e;
}

int lv_network_find_coord(const lv_network *net, const char *name) {
  for (size_t i = 0; i < net->n_coords; i++)
    if (strcmp(net->coords[i].name, name) == 0) return (int)i;
  return -1;
}

lv_status lv_network_check(const lv_network *net, lv_error *err) {
  if (net->n_spans == 0) return lv_error_set(err, LV_ERR_INPUT, "rope network has no span");
  for (size_t i = 0; i < net->n_coords; i++) {
    const lv_network_coord *c = &net->coords[i];
    if (!(c->mass > 0.0) || !isfinite(c->mass))
      return lv_error_set(err, LV_ERR_INPUT, "coordinate '%s': mass must be > 0 (got %g)", c->name,
                          c->mass);
  }
  for (size_t k = 0; k < net->n_spans; k++) {
    const lv_network_span *s = &net->spans[k];
    if (!(s->length > 0.0) || !isfinite(s->length))
      return lv_error_set(err, LV_ERR_INPUT, "span '%s': length must be > 0 m (got %g)", s->name,
                          s->length);
    if (!(s->axial_stiffness > 0.0) || !(s->linear_density > 0.0) ||
        !isfinite(s->axial_stiffness) || !isfinite(s->linear_density))
      return lv_error_set(err, LV_ERR_INPUT, "span '%s': EA and linear density must be > 0",
                          s->name);
    for (int e = 0; e < 2; e++) {
      const lv_span_end *end = &s->end[e];
      if (end->n_terms < 0 || end->n_terms > 2)
        return lv_error_set(err, LV_ERR_INPUT, "span '%s': bad attachment", s->name);
      for (int t = 0; t < end->n_terms; t++)
        if (end->coord[t] < 0 || (size_t)end->coord[t] >= net->n_coords ||
            !isfinite(end->coef[t]))
          return lv_error_set(err, LV_ERR_INPUT, "span '%s': attachment to unknown coordinate",
                              s->name);
    }
  }
  return LV_OK;
}

double lv_network_path_length(const lv_network *net) {
  double total = 0.0;
  for (size_t k = 0; k < net->n_spans; k++) total += net->spans[k].length;
  return total;
}

lv_status lv_network_build(const lv_installation *inst, const lv_position *pos, lv_network *net,
                           lv_error *err) {
  switch (inst->roping) {
  case LV_ROPING_1TO1: return lv_network_build_1to1(inst, pos, net, err);
  case LV_ROPING_2TO1: return lv_network_build_2to1(inst, pos, net, err);
  }
  return lv_error_set(err, LV_ERR_INPUT, "unknown roping");
}
