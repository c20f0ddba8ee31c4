/* Pairing the modes of two models by shape (modal assurance criterion) and the rim
 * displacement of a rotation coordinate: what the mode-shape figures and modal tables use so
 * that a mode is compared with the mode of the other model that has its shape, not its index,
 * and a sheave's rotation is shown in metres like the translations beside it. */
#include <math.h>
#include <stdlib.h>

#include "liftvib/modal.h"

double lv_modal_mac(const double *a, const double *b, size_t n) {
  double ab = 0.0, aa = 0.0, bb = 0.0;
  for (size_t k = 0; k < n; k++) {
    ab += a[k] * b[k];
    aa += a[k] * a[k];
    bb += b[k] * b[k];
  }
  if (!(aa > 0.0) || !(bb > 0.0)) return 0.0;
  return ab * ab / (aa * bb);
}

void lv_modal_mac_pair(const double *a, size_t na, const double *b, size_t nb, size_t len,
                       size_t *pair, double *mac) {
  /* Greedy on the whole MAC matrix: the best remaining (i, j) pair first, so that each mode of
   * b is used once and a clear match is never displaced by a weaker one. */
  double *m = malloc(na * nb * sizeof *m + 1);
  unsigned char *used_a = calloc(na + 1, 1), *used_b = calloc(nb + 1, 1);
  for (size_t i = 0; i < na; i++) {
    pair[i] = (size_t)-1;
    mac[i] = 0.0;
  }
  if (!m || !used_a || !used_b) {
    /* no memory: pair by index, MAC computed (never a wrong claim of a match) */
    for (size_t i = 0; i < na && i < nb; i++) {
      pair[i] = i;
      mac[i] = lv_modal_mac(a + i * len, b + i * len, len);
    }
    free(m), free(used_a), free(used_b);
    return;
  }
  for (size_t i = 0; i < na; i++)
    for (size_t j = 0; j < nb; j++) m[i * nb + j] = lv_modal_mac(a + i * len, b + j * len, len);
  size_t rounds = na < nb ? na : nb;
  for (size_t r = 0; r < rounds; r++) {
    double best = -1.0;
    size_t bi = 0, bj = 0;
    for (size_t i = 0; i < na; i++)
      for (size_t j = 0; !used_a[i] && j < nb; j++)
        if (!used_b[j] && m[i * nb + j] > best) {
          best = m[i * nb + j];
          bi = i;
          bj = j;
        }
    used_a[bi] = used_b[bj] = 1;
    pair[bi] = bj;
    mac[bi] = best;
  }
  free(m), free(used_a), free(used_b);
}

double lv_modal_rim_radius(const lv_network *net, size_t coord) {
  if (coord >= net->n_coords || net->coords[coord].kind != LV_COORD_ROTATION) return 1.0;
  /* The rope leaves a pulley at its rim: a span end's coefficient on the rotation is the
   * radius (m/rad), signed by the side. */
  double r = 0.0;
  for (size_t s = 0; s < net->n_spans; s++)
    for (int e = 0; e < 2; e++) {
      const lv_span_end *end = &net->spans[s].end[e];
      for (int t = 0; t < end->n_terms; t++)
        if ((size_t)end->coord[t] == coord && fabs(end->coef[t]) > r) r = fabs(end->coef[t]);
    }
  return r > 0.0 ? r : 1.0;
}
