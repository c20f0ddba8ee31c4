/* Dynamic stiffness of rope networks (exact distributed-parameter model).
 *
 * A uniform rod mu u_tt = EA u_xx vibrating at omega has u = A cos(g x) +
 * B sin(g x), g = omega sqrt(mu/EA). Eliminating A, B in favour of the end
 * displacements gives the end forces through the 2x2 dynamic stiffness
 * (docs/model-dpm.md). Bodies add -omega^2 m on the diagonal. Assembled over a
 * network, K(omega) has a natural frequency wherever it is singular, and by the
 * Wittrick-Williams theorem the number of natural frequencies below omega is
 *   J(omega) = J0(omega) + s{K(omega)},
 * with s{K} the number of negative eigenvalues of K (its inertia, read off a
 * Bunch-Kaufman LDL^T factorisation) and J0 the number of natural frequencies
 * below omega of the spans with both ends clamped, floor(g l / pi) each. */
#include "dynstiff.h"

#include <lapack.h>
#include <math.h>
#include <string.h>

void lv_span_dynamic_stiffness(const lv_network_span *s, double omega, double *d, double *o,
                               double *sin_gl, double *gl) {
  const double ea = s->axial_stiffness, l = s->length;
  const double g = omega * sqrt(s->linear_density / ea);
  const double a = g * l;
  *gl = a;
  if (a < 1e-4) {
    /* Series of a cot a and a / sin a: relative error below 1e-17 here. */
    const double a2 = a * a;
    *d = ea / l * (1.0 - a2 / 3.0 - a2 * a2 / 45.0);
    *o = -ea / l * (1.0 + a2 / 6.0 + 7.0 * a2 * a2 / 360.0);
    *sin_gl = a > 0.0 ? sin(a) : 0.0;
    if (a == 0.0) *sin_gl = 0.0;
    return;
  }
  const double sa = sin(a), ca = cos(a);
  *d = ea * g * ca / sa;
  *o = -ea * g / sa;
  *sin_gl = sa;
}

double lv_network_stiffness_scale(const lv_network *net) {
  double k = 0.0;
  for (size_t i = 0; i < net->n_spans; i++) {
    double ks = net->spans[i].axial_stiffness / net->spans[i].length;
    if (ks > k) k = ks;
  }
  return k;
}

/* K += T^T D T for one span, T mapping coordinates to the two end displacements. */
static void add_span(const lv_network_span *s, double d, double o, double scale, double *K,
                     size_t n) {
  const double D[2][2] = {{d * scale, o * scale}, {o * scale, d * scale}};
  for (int ea = 0; ea < 2; ea++)
    for (int ta = 0; ta < s->end[ea].n_terms; ta++)
      for (int eb = 0; eb < 2; eb++)
        for (int tb = 0; tb < s->end[eb].n_terms; tb++) {
          size_t i = (size_t)s->end[ea].coord[ta], j = (size_t)s->end[eb].coord[tb];
          K[i + j * n] += s->end[ea].coef[ta] * D[ea][eb] * s->end[eb].coef[tb];
        }
}

void lv_network_dynamic_stiffness(const lv_network *net, double omega, double kscale,
                                  double *K, double *pole_product) {
  const size_t n = net->n_coords;
  memset(K, 0, n * n * sizeof *K);
  double prod = 1.0;
  for (size_t k = 0; k < net->n_spans; k++) {
    double d, o, sg, a;
    lv_span_dynamic_stiffness(&net->spans[k], omega, &d, &o, &sg, &a);
    /* The pole factor of a span is sin(gl)/(gl) times gl; using sin(gl)/gl keeps
     * the product O(1) at low frequency (it is 1 in the static limit). */
    prod *= a > 1e-8 ? sg / a : 1.0;
    add_span(&net->spans[k], d, o, 1.0 / kscale, K, n);
  }
  for (size_t i = 0; i < n; i++) K[i + i * n] -= omega * omega * net->coords[i].mass / kscale;
  if (pole_product) *pole_product = prod;
}

void lv_network_static_stiffness(const lv_network *net, double kscale, double *K) {
  lv_network_dynamic_stiffness(net, 0.0, kscale, K, NULL);
}

double lv_network_omega_tiny(const lv_network *net) {
  /* The lowest elastic frequency is at least sqrt(k_min / m_total) / (number of
   * springs in series), so 1e-6 of that is safely below it. */
  double kmin = INFINITY, mtot = 0.0;
  for (size_t k = 0; k < net->n_spans; k++) {
    const lv_network_span *s = &net->spans[k];
    double ks = s->axial_stiffness / s->length;
    if (ks < kmin) kmin = ks;
    mtot += s->linear_density * s->length;
  }
  double cmax = 1.0;
  for (size_t k = 0; k < net->n_spans; k++)
    for (int e = 0; e < 2; e++)
      for (int t = 0; t < net->spans[k].end[e].n_terms; t++) {
        double c = fabs(net->spans[k].end[e].coef[t]);
        if (c > cmax) cmax = c;
      }
  for (size_t i = 0; i < net->n_coords; i++) {
    /* A rotation's inertia acts like I / c^2 at the rope; bound it with cmax
     * and with the smallest attaching coefficient through the span loop below. */
    double m = net->coords[i].mass;
    double cmin = INFINITY;
    for (size_t k = 0; k < net->n_spans; k++)
      for (int e = 0; e < 2; e++)
        for (int t = 0; t < net->spans[k].end[e].n_terms; t++)
          if ((size_t)net->spans[k].end[e].coord[t] == i) {
            double c = fabs(net->spans[k].end[e].coef[t]);
            if (c > 0.0 && c < cmin) cmin = c;
          }
    if (isfinite(cmin)) m /= cmin * cmin;
    mtot += m;
  }
  return 1e-6 * sqrt(kmin / mtot) / (double)(net->n_spans + net->n_coords);
}

size_t lv_network_rigid_count(const lv_network *net) {
  /* A rigid-body mode strains no span: T q = 0 with T the span elongations
   * u(end 1) - u(end 0) in the coordinates. Counting it from T (columns scaled
   * to unit length: radii and unit translations compare) needs neither the
   * masses nor the stiffnesses, whose spread (a 1 um span next to 100 m ones)
   * would put the rigid eigenvalue of K(omega_tiny) under rounding. */
  const size_t ns = net->n_spans, nc = net->n_coords;
  if (nc == 0) return 0;
  double T[LV_NETWORK_MAX_SPANS * LV_NETWORK_MAX_COORDS];
  memset(T, 0, sizeof T);
  for (size_t k = 0; k < ns; k++)
    for (int e = 0; e < 2; e++)
      for (int t = 0; t < net->spans[k].end[e].n_terms; t++)
        T[k + (size_t)net->spans[k].end[e].coord[t] * ns] +=
            (e ? 1.0 : -1.0) * net->spans[k].end[e].coef[t];
  for (size_t c = 0; c < nc; c++) {
    double norm = 0.0;
    for (size_t k = 0; k < ns; k++) norm += T[k + c * ns] * T[k + c * ns];
    if (norm > 0.0)
      for (size_t k = 0; k < ns; k++) T[k + c * ns] /= sqrt(norm);
  }
  if (ns == 0) return nc;
  lapack_int m = (lapack_int)ns, n = (lapack_int)nc, ld = m, one = 1, info = 0;
  lapack_int lwork = 8 * (LV_NETWORK_MAX_SPANS + LV_NETWORK_MAX_COORDS);
  double S[LV_NETWORK_MAX_COORDS], work[8 * (LV_NETWORK_MAX_SPANS + LV_NETWORK_MAX_COORDS)], dummy;
  char job = 'N';
  LAPACK_dgesvd(&job, &job, &m, &n, T, &ld, S, &dummy, &one, &dummy, &one, work, &lwork, &info);
  size_t rank = 0, nsv = ns < nc ? ns : nc;
  if (info != 0) return (size_t)-1;
  for (size_t i = 0; i < nsv; i++)
    if (S[i] > 1e-10 * S[0]) rank++;
  return nc - rank;
}

int lv_network_count_and_char(const lv_network *net, double omega, double kscale, size_t *count,
                              double *charfun) {
  const lapack_int n = (lapack_int)net->n_coords;
  double K[LV_NETWORK_MAX_COORDS * LV_NETWORK_MAX_COORDS];
  double pole = 1.0;
  lv_network_dynamic_stiffness(net, omega, kscale, K, &pole);
  size_t j0 = 0;
  for (size_t k = 0; k < net->n_spans; k++) {
    const lv_network_span *s = &net->spans[k];
    double a = omega * sqrt(s->linear_density / s->axial_stiffness) * s->length;
    j0 += (size_t)floor(a / M_PI);
  }
  lapack_int ipiv[LV_NETWORK_MAX_COORDS], info = 0, lwork = 64 * LV_NETWORK_MAX_COORDS;
  double work[64 * LV_NETWORK_MAX_COORDS];
  char uplo = 'L';
  LAPACK_dsytrf(&uplo, &n, K, &n, ipiv, work, &lwork, &info);
  if (info < 0) return -1;
  /* Inertia and determinant of the block-diagonal factor D. */
  size_t neg = 0;
  double det = 1.0;
  for (lapack_int i = 0; i < n; i++) {
    if (ipiv[i] > 0) {
      double dii = K[i + i * n];
      if (dii < 0.0) neg++;
      det *= dii;
    } else {
      /* 2x2 block in rows i, i+1 (lower storage). */
      double a = K[i + i * n], b = K[(i + 1) + i * n], c = K[(i + 1) + (i + 1) * n];
      double dd = a * c - b * b;
      if (dd < 0.0) neg += 1;
      else if (a + c < 0.0) neg += 2;
      det *= dd;
      i++;
    }
  }
  if (count) *count = j0 + neg;
  if (charfun) *charfun = det * pole;
  return 0;
}
