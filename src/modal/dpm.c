/* Exact natural frequencies and mode shapes of a rope network (DPM).
 *
 * Completeness: the Wittrick-Williams count J(omega) (dynstiff.c) tells how
 * many natural frequencies lie below any trial frequency, so bisection on J
 * isolates every frequency in an interval holding exactly one (or proves a
 * multiple one when the interval shrinks to rounding size). Each isolated
 * frequency is then refined by Brent's method (GSL) on the pole-free
 * characteristic function, which changes sign there; if it does not (never
 * seen, but cheap to guard), bisection on J finishes the job. No root can be
 * missed or counted twice, close pairs included.
 *
 * Mode shapes come from the null space (SVD, LAPACK) of the full boundary
 * matrix in the unknowns (coordinates, A_k, B_k of every span), which stays
 * regular where the thesis's closed-form shape collapses (sheave at a node). */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <lapack.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dynstiff.h"
#include "modal_internal.h"

static double char_fn(double omega, void *p) {
  double f = 0.0;
  lv_dynstiff_count_and_char(p, omega, NULL, &f);
  return f;
}

static size_t count_at(const lv_dynstiff *ds, double omega) {
  size_t c = 0;
  lv_dynstiff_count_and_char(ds, omega, &c, NULL);
  return c;
}

typedef struct {
  double *omega; /* found frequencies, rad/s */
  int *mult;     /* multiplicity of each (1 for simple) */
  size_t n, cap;
  size_t wanted; /* stop once this many (with multiplicity) are known; 0 = all */
} root_list;

static int push_root(root_list *r, double omega, int mult) {
  if (r->n == r->cap) {
    size_t cap = r->cap ? 2 * r->cap : 16;
    double *o = realloc(r->omega, cap * sizeof *o);
    if (!o) return -1;
    r->omega = o;
    int *m = realloc(r->mult, cap * sizeof *m);
    if (!m) return -1;
    r->mult = m;
    r->cap = cap;
  }
  r->omega[r->n] = omega;
  r->mult[r->n] = mult;
  r->n++;
  return 0;
}

/* Refines the single natural frequency in (lo, hi). */
static double refine(const lv_dynstiff *ds, double lo, double hi, size_t c_lo,
                     gsl_root_fsolver *solver) {
  gsl_function F = {char_fn, (void *)ds};
  double flo = char_fn(lo, F.params), fhi = char_fn(hi, F.params);
  if (flo == 0.0) return lo;
  if (fhi == 0.0) return hi;
  if (flo * fhi < 0.0 && gsl_root_fsolver_set(solver, &F, lo, hi) == GSL_SUCCESS) {
    for (int it = 0; it < 200; it++) {
      if (gsl_root_fsolver_iterate(solver) != GSL_SUCCESS) break;
      double a = gsl_root_fsolver_x_lower(solver), b = gsl_root_fsolver_x_upper(solver);
      if (gsl_root_test_interval(a, b, 0.0, 4e-16) == GSL_SUCCESS)
        return gsl_root_fsolver_root(solver);
    }
  }
  /* Fallback: bisection on the count, exact to rounding. */
  while (hi - lo > 4e-16 * hi) {
    double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (count_at(ds, mid) > c_lo) hi = mid;
    else lo = mid;
  }
  return 0.5 * (lo + hi);
}

/* Finds every natural frequency in (lo, hi) given the counts at both ends,
 * in ascending order. */
static int isolate(const lv_dynstiff *ds, double lo, size_t c_lo, double hi, size_t c_hi,
                   root_list *roots, gsl_root_fsolver *solver) {
  if (c_hi <= c_lo) return 0;
  if (roots->wanted && c_lo >= roots->wanted) return 0;
  if (c_hi - c_lo == 1) return push_root(roots, refine(ds, lo, hi, c_lo, solver), 1);
  double mid = 0.5 * (lo + hi);
  if (hi - lo <= 1e-13 * hi || mid <= lo || mid >= hi)
    return push_root(roots, mid, (int)(c_hi - c_lo)); /* a multiple frequency */
  size_t c_mid = count_at(ds, mid);
  if (isolate(ds, lo, c_lo, mid, c_mid, roots, solver)) return -1;
  return isolate(ds, mid, c_mid, hi, c_hi, roots, solver);
}

lv_status lv_modal_dpm_count_below(const lv_network *net, double omega, size_t *count, lv_error *err) {
  lv_status st = lv_network_check(net, err);
  if (st != LV_OK) return st;
  if (!(omega >= 0.0) || !isfinite(omega))
    return lv_error_set(err, LV_ERR_INPUT, "trial frequency must be finite and >= 0");
  if (omega == 0.0) {
    *count = 0;
    return LV_OK;
  }
  lv_dynstiff ds;
  if (lv_dynstiff_init(&ds, net) != 0 || lv_dynstiff_count_and_char(&ds, omega, count, NULL) != 0)
    return lv_error_set(err, LV_ERR_NUMERIC, "LAPACK SVD or LDL^T factorisation failed");
  return LV_OK;
}

double lv_modal_dpm_characteristic(const lv_network *net, double omega) {
  lv_dynstiff ds;
  if (lv_dynstiff_init(&ds, net) != 0) return NAN;
  return char_fn(omega, &ds);
}

/* ---- mode shapes ------------------------------------------------------- */

/* Mass-weighted squared norm (and inner product) of DPM shapes given by
 * coordinate values and span coefficients at frequency omega. */
static double span_integral(double A1, double B1, double A2, double B2, double g, double l) {
  if (g * l < 1e-8) {
    /* rigid: u = A + B x */
    return A1 * A2 * l + (A1 * B2 + A2 * B1) * l * l / 2.0 + B1 * B2 * l * l * l / 3.0;
  }
  double a = g * l, s2 = sin(2.0 * a), c2 = cos(2.0 * a);
  double icc = l / 2.0 + s2 / (4.0 * g), iss = l / 2.0 - s2 / (4.0 * g);
  double ics = (1.0 - c2) / (4.0 * g); /* int cos sin */
  return A1 * A2 * icc + B1 * B2 * iss + (A1 * B2 + A2 * B1) * ics;
}

static double mass_product(const lv_network *net, double omega, const double *q1,
                           const double *c1, const double *q2, const double *c2) {
  double m = 0.0;
  for (size_t k = 0; k < net->n_coords; k++) m += net->coords[k].mass * q1[k] * q2[k];
  for (size_t s = 0; s < net->n_spans; s++) {
    const lv_network_span *sp = &net->spans[s];
    double g = omega * sqrt(sp->linear_density / sp->axial_stiffness);
    m += sp->linear_density *
         span_integral(c1[2 * s], c1[2 * s + 1], c2[2 * s], c2[2 * s + 1], g, sp->length);
  }
  return m;
}

static double span_u(double A, double B, double g, double x) {
  return g == 0.0 ? A + B * x : A * cos(g * x) + B * sin(g * x);
}

/* Null space of the boundary matrix at omega: `mult` vectors into q (n_c each)
 * and coef (2 n_s each). Returns 0 on success. */
static int boundary_null_space(const lv_network *net, double omega, int mult, double *q,
                               double *coef) {
  const size_t nc = net->n_coords, ns = net->n_spans, n = nc + 2 * ns;
  double *B = calloc(n * n, sizeof *B);
  double *S = malloc(n * sizeof *S), *VT = malloc(n * n * sizeof *VT);
  double *colscale = malloc(n * sizeof *colscale);
  if (!B || !S || !VT || !colscale) {
    free(B), free(S), free(VT), free(colscale);
    return -1;
  }
#define BM(r, c) B[(r) + (c) * n]
  size_t row = 0;
  /* End compatibility: u_s(end) - sum coef q = 0. */
  for (size_t s = 0; s < ns; s++) {
    const lv_network_span *sp = &net->spans[s];
    double g = omega * sqrt(sp->linear_density / sp->axial_stiffness), a = g * sp->length;
    size_t cA = nc + 2 * s, cB = cA + 1;
    for (int e = 0; e < 2; e++, row++) {
      if (e == 0) BM(row, cA) = 1.0;
      else if (omega == 0.0) BM(row, cA) = 1.0, BM(row, cB) = sp->length;
      else BM(row, cA) = cos(a), BM(row, cB) = sin(a);
      for (int t = 0; t < sp->end[e].n_terms; t++)
        BM(row, (size_t)sp->end[e].coord[t]) -= sp->end[e].coef[t];
    }
  }
  /* Coordinate equations: -omega^2 m_k q_k - sum coef * (end force along +x) = 0,
   * end forces EA u'(0) at end 0 and -EA u'(l) at end 1. */
  for (size_t k = 0; k < nc; k++, row++) {
    BM(row, k) = -omega * omega * net->coords[k].mass;
    for (size_t s = 0; s < ns; s++) {
      const lv_network_span *sp = &net->spans[s];
      double ea = sp->axial_stiffness;
      double g = omega * sqrt(sp->linear_density / ea), a = g * sp->length;
      size_t cA = nc + 2 * s, cB = cA + 1;
      for (int e = 0; e < 2; e++)
        for (int t = 0; t < sp->end[e].n_terms; t++) {
          if ((size_t)sp->end[e].coord[t] != k) continue;
          double c = sp->end[e].coef[t];
          if (omega == 0.0) {
            /* u = A + B x: u' = B at both ends */
            BM(row, cB) -= c * (e == 0 ? ea : -ea);
          } else if (e == 0) {
            BM(row, cB) -= c * ea * g;
          } else {
            BM(row, cA) -= c * (-ea) * (-g * sin(a));
            BM(row, cB) -= c * (-ea) * (g * cos(a));
          }
        }
    }
  }
  /* Balance: scale rows and columns to unit max magnitude. */
  for (size_t c = 0; c < n; c++) colscale[c] = 0.0;
  for (size_t r = 0; r < n; r++) {
    double mx = 0.0;
    for (size_t c = 0; c < n; c++) mx = fmax(mx, fabs(BM(r, c)));
    if (mx > 0.0)
      for (size_t c = 0; c < n; c++) BM(r, c) /= mx;
  }
  for (size_t c = 0; c < n; c++) {
    double mx = 0.0;
    for (size_t r = 0; r < n; r++) mx = fmax(mx, fabs(BM(r, c)));
    colscale[c] = mx > 0.0 ? mx : 1.0;
    for (size_t r = 0; r < n; r++) BM(r, c) /= colscale[c];
  }
#undef BM
  lapack_int N = (lapack_int)n, info = 0, lwork = -1, ldu = 1;
  double wq, dummy;
  char jobu = 'N', jobvt = 'A';
  LAPACK_dgesvd(&jobu, &jobvt, &N, &N, B, &N, S, &dummy, &ldu, VT, &N, &wq, &lwork, &info);
  lwork = (lapack_int)wq;
  double *work = malloc((size_t)lwork * sizeof *work);
  if (!work) info = -1;
  else LAPACK_dgesvd(&jobu, &jobvt, &N, &N, B, &N, S, &dummy, &ldu, VT, &N, work, &lwork, &info);
  free(work);
  if (info == 0) {
    for (int m = 0; m < mult; m++) {
      size_t r = n - 1 - (size_t)m; /* rows of V^T, smallest singular values last */
      for (size_t c = 0; c < n; c++) {
        double v = VT[r + c * n] / colscale[c];
        if (c < nc) q[(size_t)m * nc + c] = v;
        else coef[(size_t)m * 2 * ns + (c - nc)] = v;
      }
    }
  }
  free(B), free(S), free(VT), free(colscale);
  return info == 0 ? 0 : -1;
}

/* Mass-orthonormalises `mult` shapes of one frequency (Gram-Schmidt). */
static void mass_orthonormalise(const lv_network *net, double omega, int mult, double *q,
                                double *coef) {
  const size_t nc = net->n_coords, nc2 = 2 * net->n_spans;
  for (int i = 0; i < mult; i++) {
    double *qi = q + (size_t)i * nc, *ci = coef + (size_t)i * nc2;
    for (int j = 0; j < i; j++) {
      double *qj = q + (size_t)j * nc, *cj = coef + (size_t)j * nc2;
      double p = mass_product(net, omega, qi, ci, qj, cj);
      for (size_t k = 0; k < nc; k++) qi[k] -= p * qj[k];
      for (size_t k = 0; k < nc2; k++) ci[k] -= p * cj[k];
    }
    double nn = sqrt(mass_product(net, omega, qi, ci, qi, ci));
    for (size_t k = 0; k < nc; k++) qi[k] /= nn;
    for (size_t k = 0; k < nc2; k++) ci[k] /= nn;
  }
}

double lv_modal_sign_factor(const lv_network *net, const double *coord_shape) {
  size_t best = 0;
  double wbest = -1.0;
  for (size_t k = 0; k < net->n_coords; k++) {
    double w = net->coords[k].mass * coord_shape[k] * coord_shape[k];
    if (w > wbest * (1.0 + 1e-9)) wbest = w, best = k;
  }
  return coord_shape[best] < 0.0 ? -1.0 : 1.0;
}

static double max_rope_displacement(const lv_network *net, double omega, const double *coef) {
  double mx = 0.0;
  for (size_t s = 0; s < net->n_spans; s++) {
    const lv_network_span *sp = &net->spans[s];
    double g = omega * sqrt(sp->linear_density / sp->axial_stiffness);
    for (int j = 0; j <= 200; j++) {
      double x = sp->length * j / 200.0;
      mx = fmax(mx, fabs(span_u(coef[2 * s], coef[2 * s + 1], g, x)));
    }
  }
  return mx;
}

lv_status lv_dpm_solve(const lv_network *net, const lv_modal_options *opt, lv_modes *out,
                       lv_error *err) {
  lv_dynstiff ds;
  if (lv_dynstiff_init(&ds, net) != 0)
    return lv_error_set(err, LV_ERR_NUMERIC, "SVD of the network's strain matrix failed");
  /* The rigid-body modes by the kinematics (dynstiff.h), the same number
   * whether shapes are wanted or not; the search for the elastic ones starts
   * where J is exactly that number: lv_network_omega_tiny is meant to be six
   * orders of magnitude below the first elastic frequency, and is lowered
   * should an elastic frequency ever lie below it. */
  const size_t n_rigid = ds.n_rigid;
  double w_lo = lv_network_omega_tiny(net);
  size_t c_lo = count_at(&ds, w_lo);
  for (int it = 0; c_lo > n_rigid && it < 20; it++) c_lo = count_at(&ds, w_lo *= 1e-3);
  if (c_lo != n_rigid)
    return lv_error_set(err, LV_ERR_NUMERIC,
                        "%zu natural frequencies below %g Hz, but the network has %zu rigid-body "
                        "modes",
                        c_lo, w_lo / (2.0 * M_PI), n_rigid);
  root_list roots = {0};
  roots.wanted = opt->count;
  double w_hi;
  size_t c_hi;
  if (opt->count > 0) {
    /* Grow the upper bound until it holds the wanted number of frequencies. */
    w_hi = 2.0 * M_PI * 10.0;
    c_hi = count_at(&ds, w_hi);
    for (int it = 0; c_hi < opt->count && it < 200; it++) {
      w_hi *= 2.0;
      c_hi = count_at(&ds, w_hi);
    }
    if (c_hi < opt->count)
      return lv_error_set(err, LV_ERR_NUMERIC, "could not bracket %zu natural frequencies",
                          opt->count);
  } else {
    w_hi = 2.0 * M_PI * opt->fmax_hz;
    c_hi = count_at(&ds, w_hi);
  }
  gsl_error_handler_t *old = gsl_set_error_handler_off();
  gsl_root_fsolver *solver = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  int bad = !solver;
  for (size_t i = 0; !bad && i < n_rigid; i++) bad = push_root(&roots, 0.0, 1);
  if (!bad) bad = isolate(&ds, w_lo, n_rigid, w_hi, c_hi, &roots, solver);
  gsl_root_fsolver_free(solver);
  gsl_set_error_handler(old);
  if (bad) {
    free(roots.omega), free(roots.mult);
    return lv_error_set(err, LV_ERR_NOMEM, "out of memory while isolating frequencies");
  }
  /* Expand multiplicities and cut to the wanted number. */
  size_t total = 0;
  for (size_t i = 0; i < roots.n; i++) total += (size_t)roots.mult[i];
  size_t n_modes = opt->count > 0 ? opt->count : total;
  if (n_modes > total) n_modes = total;

  const size_t nc = net->n_coords, ns = net->n_spans;
  size_t pts[LV_NETWORK_MAX_SPANS];
  for (size_t s = 0; s < ns; s++) pts[s] = (size_t)opt->shape_points;
  lv_status st = lv_modes_alloc(out, net, n_modes, true, opt->shapes ? pts : NULL, err);
  if (st != LV_OK) {
    free(roots.omega), free(roots.mult);
    return st;
  }
  out->n_rigid = n_rigid < n_modes ? n_rigid : n_modes;
  double q[LV_NETWORK_MAX_COORDS * LV_NETWORK_MAX_COORDS];
  double coef[LV_NETWORK_MAX_COORDS * 2 * LV_NETWORK_MAX_SPANS];
  size_t mode = 0;
  if (!opt->shapes) {
    for (size_t i = 0; i < roots.n && mode < n_modes; i++)
      for (int k = 0; k < roots.mult[i] && mode < n_modes; k++)
        out->frequency_hz[mode++] = roots.omega[i] / (2.0 * M_PI);
  }
  for (size_t i = 0; opt->shapes && i < roots.n && mode < n_modes; i++) {
    double w = roots.omega[i];
    int mult = roots.mult[i];
    if (w == 0.0) mult = (int)n_rigid, i += n_rigid - 1; /* all rigid modes at once */
    if (mult > LV_NETWORK_MAX_COORDS) mult = LV_NETWORK_MAX_COORDS;
    if (boundary_null_space(net, w, mult, q, coef) != 0) {
      lv_modal_modes_free(out);
      free(roots.omega), free(roots.mult);
      return lv_error_set(err, LV_ERR_NUMERIC, "SVD of the boundary matrix failed at %g Hz",
                          w / (2.0 * M_PI));
    }
    mass_orthonormalise(net, w, mult, q, coef);
    for (int m = 0; m < mult && mode < n_modes; m++, mode++) {
      double *qm = q + (size_t)m * nc, *cm = coef + (size_t)m * 2 * ns;
      double sgn = lv_modal_sign_factor(net, qm);
      out->frequency_hz[mode] = w / (2.0 * M_PI);
      for (size_t k = 0; k < nc; k++) out->coord_shape[mode * nc + k] = sgn * qm[k];
      for (size_t k = 0; k < 2 * ns; k++) out->dpm_coef[mode * 2 * ns + k] = sgn * cm[k];
      if (!opt->no_modal_mass) {
        double umax = max_rope_displacement(net, w, cm);
        out->modal_mass[mode] = umax > 0.0 ? 1.0 / (umax * umax) : 0.0;
      }
    }
  }
  if (opt->shapes) {
    for (size_t s = 0; s < ns; s++) {
      lv_span_shape *sh = &out->spans[s];
      const lv_network_span *sp = &net->spans[s];
      for (size_t j = 0; j < sh->n_points; j++)
        sh->x[j] = sp->length * (double)j / (double)(sh->n_points - 1);
      for (size_t m = 0; m < n_modes; m++) {
        double g = 2.0 * M_PI * out->frequency_hz[m] * sqrt(sp->linear_density / sp->axial_stiffness);
        const double *cm = out->dpm_coef + m * 2 * ns;
        for (size_t j = 0; j < sh->n_points; j++)
          sh->u[m * sh->n_points + j] = span_u(cm[2 * s], cm[2 * s + 1], g, sh->x[j]);
      }
    }
  }
  free(roots.omega), free(roots.mult);
  return LV_OK;
}

double lv_modal_dpm_displacement(const lv_modes *modes, const lv_network *net, size_t mode,
                                 size_t span, double x) {
  if (!modes->dpm_coef || mode >= modes->n_modes || span >= net->n_spans) return NAN;
  const lv_network_span *sp = &net->spans[span];
  double g = 2.0 * M_PI * modes->frequency_hz[mode] * sqrt(sp->linear_density / sp->axial_stiffness);
  const double *c = modes->dpm_coef + mode * 2 * net->n_spans;
  return span_u(c[2 * span], c[2 * span + 1], g, x);
}
