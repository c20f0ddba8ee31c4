/* Discrete rope models of a network: the thesis's lumped-parameter model (LPM)
 * and consistent-mass finite elements (FE), solved as the generalised
 * symmetric-definite banded eigenproblem K x = w^2 M x by LAPACK dsbgvx.
 *
 * LPM (thesis section 4.2, generalised to N masses): each span of length l
 * carries N interior point masses mu l / N joined by N+1 equal springs of
 * stiffness (N+1) EA / l; N = 1 gives k = 2EA/l (eqs 4.36, 4.37) and, for 1:1,
 * the 5-DOF matrices of eqs 4.40-4.41 with the (3,2) entry of K corrected to
 * -k_w. N = 0 is the massless-rope (three-mass spring) model.
 * FE: N linear rod elements per span, element stiffness EA/h [1 -1; -1 1] and
 * consistent mass mu h / 6 [2 1; 1 2], converging to the DPM as O(h^2).
 *
 * Degrees of freedom are numbered along the rope path (coordinates as they are
 * first met, then each span's interior nodes), so that K and M are banded with
 * a small bandwidth for path-like networks such as 1:1 and 2:1 roping. Span
 * ends are not degrees of freedom of their own: their displacement is the
 * kinematic combination of coordinates (lv_span_end). */
#include <lapack.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dynstiff.h"
#include "modal_internal.h"

typedef struct {
  int n_terms;
  int dof[2];
  double coef[2];
} node_expr;

typedef struct {
  size_t n;           /* number of degrees of freedom */
  int coord_dof[LV_NETWORK_MAX_COORDS];
  size_t first_interior[LV_NETWORK_MAX_SPANS]; /* dof of the first interior node */
  size_t n_interior[LV_NETWORK_MAX_SPANS];
} dof_map;

static size_t interior_nodes(lv_modal_model model, int elements) {
  return model == LV_MODAL_LPM ? (size_t)elements : (size_t)(elements - 1);
}

static void number_dofs(const lv_network *net, lv_modal_model model, int elements, dof_map *map) {
  size_t next = 0;
  for (size_t k = 0; k < net->n_coords; k++) map->coord_dof[k] = -1;
  for (size_t s = 0; s < net->n_spans; s++) {
    const lv_network_span *sp = &net->spans[s];
    for (int t = 0; t < sp->end[0].n_terms; t++)
      if (map->coord_dof[sp->end[0].coord[t]] < 0) map->coord_dof[sp->end[0].coord[t]] = (int)next++;
    map->first_interior[s] = next;
    map->n_interior[s] = interior_nodes(model, elements);
    next += map->n_interior[s];
    for (int t = 0; t < sp->end[1].n_terms; t++)
      if (map->coord_dof[sp->end[1].coord[t]] < 0) map->coord_dof[sp->end[1].coord[t]] = (int)next++;
  }
  for (size_t k = 0; k < net->n_coords; k++)
    if (map->coord_dof[k] < 0) map->coord_dof[k] = (int)next++;
  map->n = next;
}

/* Expression of node j (0..n_interior+1) of span s in terms of dofs. */
static node_expr span_node(const lv_network *net, const dof_map *map, size_t s, size_t j) {
  node_expr e = {0, {0, 0}, {0.0, 0.0}};
  size_t last = map->n_interior[s] + 1;
  if (j == 0 || j == last) {
    const lv_span_end *end = &net->spans[s].end[j == 0 ? 0 : 1];
    e.n_terms = end->n_terms;
    for (int t = 0; t < end->n_terms; t++) {
      e.dof[t] = map->coord_dof[end->coord[t]];
      e.coef[t] = end->coef[t];
    }
  } else {
    e.n_terms = 1;
    e.dof[0] = (int)(map->first_interior[s] + j - 1);
    e.coef[0] = 1.0;
  }
  return e;
}

typedef struct {
  size_t n, kd, ld;
  double *K, *M; /* upper band storage, column-major: (i, j), i <= j at [kd + i - j + j ld] */
} band_pair;

static void band_add(band_pair *b, double *A, int i, int j, double v) {
  if (i > j) {
    int t = i;
    i = j;
    j = t;
  }
  A[b->kd + (size_t)i - (size_t)j + (size_t)j * b->ld] += v;
}

/* Adds a 2-node element (ke, me 2x2) between node expressions a and b. Diagonal
 * contributions of cross terms appear twice in the full matrix; on the upper
 * band each unordered pair (i < j) is added once and (i == i) once. */
static void add_element(band_pair *b, node_expr na, node_expr nb, double ke[2][2],
                        double me[2][2]) {
  const node_expr *nodes[2] = {&na, &nb};
  for (int p = 0; p < 2; p++)
    for (int tp = 0; tp < nodes[p]->n_terms; tp++)
      for (int q = 0; q < 2; q++)
        for (int tq = 0; tq < nodes[q]->n_terms; tq++) {
          int i = nodes[p]->dof[tp], j = nodes[q]->dof[tq];
          if (i > j) continue; /* the (j, i) visit adds it */
          double c = nodes[p]->coef[tp] * nodes[q]->coef[tq];
          band_add(b, b->K, i, j, c * ke[p][q]);
          band_add(b, b->M, i, j, c * me[p][q]);
        }
}

static size_t bandwidth(const lv_network *net, const dof_map *map) {
  size_t kd = 0;
  for (size_t s = 0; s < net->n_spans; s++) {
    size_t last = map->n_interior[s] + 1;
    for (size_t j = 0; j < last; j++) {
      node_expr a = span_node(net, map, s, j), c = span_node(net, map, s, j + 1);
      int d[4], nd = 0;
      for (int t = 0; t < a.n_terms; t++) d[nd++] = a.dof[t];
      for (int t = 0; t < c.n_terms; t++) d[nd++] = c.dof[t];
      for (int x = 0; x < nd; x++)
        for (int y = 0; y < nd; y++) {
          size_t w = (size_t)abs(d[x] - d[y]);
          if (w > kd) kd = w;
        }
    }
  }
  return kd;
}

static lv_status assemble(const lv_network *net, const lv_modal_options *opt, const dof_map *map,
                          band_pair *b, lv_error *err) {
  b->n = map->n;
  b->kd = bandwidth(net, map);
  b->ld = b->kd + 1;
  b->K = calloc(b->ld * b->n, sizeof(double));
  b->M = calloc(b->ld * b->n, sizeof(double));
  if (!b->K || !b->M) return lv_error_set(err, LV_ERR_NOMEM, "out of memory for %zu DOFs", b->n);
  for (size_t k = 0; k < net->n_coords; k++)
    band_add(b, b->M, map->coord_dof[k], map->coord_dof[k], net->coords[k].mass);
  for (size_t s = 0; s < net->n_spans; s++) {
    const lv_network_span *sp = &net->spans[s];
    size_t n_seg = map->n_interior[s] + 1;
    double h = sp->length / (double)n_seg, k = sp->axial_stiffness / h;
    double ke[2][2] = {{k, -k}, {-k, k}};
    double me[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
    if (opt->model == LV_MODAL_FE) {
      double m = sp->linear_density * h / 6.0;
      me[0][0] = me[1][1] = 2.0 * m;
      me[0][1] = me[1][0] = m;
    }
    for (size_t j = 0; j < n_seg; j++)
      add_element(b, span_node(net, map, s, j), span_node(net, map, s, j + 1), ke, me);
    if (opt->model == LV_MODAL_LPM && opt->elements > 0) {
      double m = sp->linear_density * sp->length / (double)opt->elements;
      for (size_t j = 0; j < map->n_interior[s]; j++) {
        int d = (int)(map->first_interior[s] + j);
        band_add(b, b->M, d, d, m);
      }
    }
  }
  return LV_OK;
}

static double node_value(const double *z, node_expr e) {
  double v = 0.0;
  for (int t = 0; t < e.n_terms; t++) v += e.coef[t] * z[e.dof[t]];
  return v;
}

/* Rayleigh quotient U / T of a computed eigenvector, with the strain energy
 * summed element by element from end-displacement differences. dsbgvx's
 * eigenvalues carry an absolute error of about eps * lambda_max, which for
 * fine meshes (lambda_max ~ N^2) swamps the discretisation error of the low
 * modes; the quotient's error is quadratic in the eigenvector error and so
 * restores the discrete model's own eigenvalue to near machine precision. */
static double rayleigh_quotient(const lv_network *net, const lv_modal_options *opt,
                                const dof_map *map, const double *z) {
  double U = 0.0, T = 0.0;
  for (size_t k = 0; k < net->n_coords; k++) {
    double q = z[map->coord_dof[k]];
    T += net->coords[k].mass * q * q;
  }
  for (size_t s = 0; s < net->n_spans; s++) {
    const lv_network_span *sp = &net->spans[s];
    size_t n_seg = map->n_interior[s] + 1;
    double h = sp->length / (double)n_seg;
    double prev = node_value(z, span_node(net, map, s, 0));
    for (size_t j = 1; j <= n_seg; j++) {
      double cur = node_value(z, span_node(net, map, s, j));
      double du = cur - prev;
      U += sp->axial_stiffness / h * du * du;
      if (opt->model == LV_MODAL_FE)
        T += sp->linear_density * h / 3.0 * (prev * prev + prev * cur + cur * cur);
      else if (j < n_seg)
        T += sp->linear_density * sp->length / (double)opt->elements * cur * cur;
      prev = cur;
    }
  }
  return U / T;
}

lv_status lv_discrete_solve(const lv_network *net, const lv_modal_options *opt, lv_modes *out,
                            lv_error *err) {
  dof_map map;
  number_dofs(net, opt->model, opt->elements, &map);
  band_pair b = {0};
  lv_status st = assemble(net, opt, &map, &b, err);
  if (st != LV_OK) {
    free(b.K), free(b.M);
    return st;
  }
  const lapack_int n = (lapack_int)b.n, kd = (lapack_int)b.kd, ld = (lapack_int)b.ld;
  /* Eigenvectors are always computed: each eigenvalue is refined by its
   * Rayleigh quotient (see rayleigh_quotient), which needs them. */
  char jobz = 'V', range, uplo = 'U';
  lapack_int il = 1, iu = 1, m = 0, info = 0;
  double vl = 0.0, vu = 0.0, abstol = 0.0;
  if (opt->count > 0) {
    range = 'I';
    iu = (lapack_int)(opt->count < b.n ? opt->count : b.n);
  } else {
    range = 'V';
    vu = pow(2.0 * M_PI * opt->fmax_hz, 2.0);
    vl = -vu; /* rigid-body eigenvalues are zero up to rounding, of either sign */
  }
  size_t ncols = opt->count > 0 ? (size_t)iu : b.n;
  double *W = malloc(b.n * sizeof *W);
  double *Z = malloc(b.n * ncols * sizeof *Z);
  double *Q = malloc(b.n * b.n * sizeof *Q);
  double *work = malloc(7 * b.n * sizeof *work);
  lapack_int *iwork = malloc(5 * b.n * sizeof *iwork), *ifail = malloc(b.n * sizeof *ifail);
  if (!W || !Z || !Q || !work || !iwork || !ifail) {
    st = lv_error_set(err, LV_ERR_NOMEM, "out of memory for the %zu-DOF eigenproblem", b.n);
    goto done;
  }
  lapack_int ldq = n, ldz = n;
  LAPACK_dsbgvx(&jobz, &range, &uplo, &n, &kd, &kd, b.K, &ld, b.M, &ld, Q, &ldq, &vl, &vu, &il,
                &iu, &abstol, &m, W, Z, &ldz, work, iwork, ifail, &info);
  if (info != 0) {
    st = lv_error_set(err, LV_ERR_NUMERIC, "LAPACK dsbgvx failed (info %d) for %zu DOFs",
                      (int)info, b.n);
    goto done;
  }
  {
    size_t n_modes = (size_t)m;
    size_t pts[LV_NETWORK_MAX_SPANS];
    for (size_t s = 0; s < net->n_spans; s++) pts[s] = map.n_interior[s] + 2;
    st = lv_modes_alloc(out, net, n_modes, false, opt->shapes ? pts : NULL, err);
    if (st != LV_OK) goto done;
    /* The rigid-body modes are those of the network (kinematics), not of the
     * discretisation: count them exactly and report them as 0 Hz. */
    lv_dynstiff ds;
    if (lv_dynstiff_init(&ds, net) != 0) {
      lv_modal_modes_free(out);
      st = lv_error_set(err, LV_ERR_NUMERIC, "SVD of the network's strain matrix failed");
      goto done;
    }
    size_t n_rigid = ds.n_rigid;
    out->n_rigid = n_rigid < n_modes ? n_rigid : n_modes;
    const size_t nc = net->n_coords;
    size_t order[n_modes ? n_modes : 1];
    for (size_t i = 0; i < n_modes; i++) {
      if (i >= n_rigid) W[i] = rayleigh_quotient(net, opt, &map, Z + i * b.n);
      order[i] = i;
    }
    for (size_t i = n_rigid; i < n_modes; i++) /* refinement may swap near-equal pairs */
      for (size_t j = i; j > n_rigid && W[order[j]] < W[order[j - 1]]; j--) {
        size_t t = order[j];
        order[j] = order[j - 1];
        order[j - 1] = t;
      }
    for (size_t i = 0; i < n_modes; i++) {
      out->frequency_hz[i] = i < n_rigid ? 0.0 : sqrt(fmax(W[order[i]], 0.0)) / (2.0 * M_PI);
      if (!opt->shapes) continue;
      double *z = Z + order[i] * b.n;
      double qtmp[LV_NETWORK_MAX_COORDS];
      for (size_t k = 0; k < nc; k++) qtmp[k] = z[map.coord_dof[k]];
      double sgn = lv_modal_sign_factor(net, qtmp);
      double umax = 0.0;
      for (size_t k = 0; k < nc; k++) out->coord_shape[i * nc + k] = sgn * qtmp[k];
      for (size_t s = 0; s < net->n_spans; s++) {
        lv_span_shape *sh = &out->spans[s];
        double seg = net->spans[s].length / (double)(map.n_interior[s] + 1);
        for (size_t j = 0; j < sh->n_points; j++) {
          sh->x[j] = seg * (double)j;
          double u = sgn * node_value(z, span_node(net, &map, s, j));
          sh->u[i * sh->n_points + j] = u;
          umax = fmax(umax, fabs(u));
        }
      }
      out->modal_mass[i] = umax > 0.0 ? 1.0 / (umax * umax) : 0.0;
    }
  }
done:
  free(b.K), free(b.M), free(W), free(Z), free(Q), free(work), free(iwork), free(ifail);
  return st;
}
