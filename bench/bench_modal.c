/* Stationary modal analysis: the DPM sweep (1000 positions x 8 modes) and the FE
 * model (2000 DOFs, all modes below 1 kHz), each against a simple baseline. */
#include <lapack.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench.h"
#include "liftvib/liftvib.h"
#include "modal/dynstiff.h"

/* See bench.h: what a naive root finder would do, shared by the 1:1 and 2:1 benches. */
size_t bench_sign_change_scan(const lv_network *net, double fmax, double df) {
  size_t roots = 0;
  double prev = lv_modal_dpm_characteristic(net, 2 * M_PI * df * 0.5);
  for (double f = df * 1.5; f < fmax; f += df) {
    double v = lv_modal_dpm_characteristic(net, 2 * M_PI * f);
    if (v * prev < 0) roots++;
    prev = v;
  }
  return roots;
}

static void bench_sweep(void) {
  lv_installation in;
  lv_installation_default(&in);
  lv_modal_options o = lv_modal_options_default();
  o.count = 8;
  lv_sweep s;
  lv_error e;
  double t0 = bench_cpu();
  lv_status st = lv_modal_sweep(&in, LV_SWEEP_BY_COUNTERWEIGHT_ROPE, 0.05, 8.55, 1000, &o, &s, &e);
  double t = bench_cpu() - t0;
  if (st != LV_OK) {
    printf("sweep failed: %s\n", e.message);
    return;
  }
  double fmax = 0;
  for (size_t p = 0; p < s.n_points; p++) fmax = fmax > s.frequency_hz[p * 8 + 7] ? fmax : s.frequency_hz[p * 8 + 7];
  lv_modal_sweep_free(&s);
  /* baseline on 50 positions, scaled to 1000 */
  t0 = bench_cpu();
  size_t found = 0;
  for (int p = 0; p < 50; p++) {
    lv_position pos;
    lv_position_from_counterweight_rope(&in, 0.05 + 8.5 * p / 49.0, &pos, &e);
    lv_network net;
    lv_network_build(&in, &pos, &net, &e);
    found += bench_sign_change_scan(&net, fmax, 0.05);
  }
  double tb = (bench_cpu() - t0) * 1000.0 / 50.0;
  printf("DPM sweep, 1000 positions x 8 modes (lab rig): %.4f s (target < 0.1 s)\n", t);
  printf("  baseline (sign-change scan, 0.05 Hz grid to %.0f Hz): %.3f s, %.0fx slower;\n"
         "  it gives no accuracy beyond the grid and misses close pairs\n",
         fmax, tb, tb / t);
}

static void bench_fe(void) {
  lv_installation in;
  lv_installation_default(&in);
  lv_position pos;
  lv_error e;
  lv_position_from_counterweight_rope(&in, 2.0, &pos, &e);
  lv_network net;
  lv_network_build(&in, &pos, &net, &e);
  lv_modal_options o = lv_modal_options_default();
  o.model = LV_MODAL_FE;
  o.elements = 1000; /* 3 bodies + 2 x 999 interior nodes = 2001 DOFs */
  o.count = 0;
  o.fmax_hz = 1000.0;
  o.shapes = true;
  lv_modes m;
  double t0 = bench_cpu();
  lv_status st = lv_modal_solve(&net, &o, &m, &e);
  double t = bench_cpu() - t0;
  if (st != LV_OK) {
    printf("FE failed: %s\n", e.message);
    return;
  }
  size_t ndof = 3 + 2 * (size_t)(o.elements - 1);
  printf("FE, %zu DOFs, all %zu modes below 1 kHz with shapes: %.3f s (target < 1 s)\n", ndof,
         m.n_modes, t);
  lv_modal_modes_free(&m);
  /* baseline: the same problem as a dense generalised eigenproblem (dsygvd, all modes) */
  lapack_int n = (lapack_int)ndof, info = 0, itype = 1, lwork = -1, liwork = -1, iwq;
  double *K = calloc(ndof * ndof, sizeof *K), *M = calloc(ndof * ndof, sizeof *M);
  double *W = malloc(ndof * sizeof *W), wq;
  /* tridiagonal rod chain with the same element sizes (structure is what counts here) */
  for (size_t i = 0; i < ndof; i++) {
    K[i + i * ndof] = 2.0, M[i + i * ndof] = 4.0;
    if (i + 1 < ndof) K[i + (i + 1) * ndof] = K[i + 1 + i * ndof] = -1.0, M[i + (i + 1) * ndof] = M[i + 1 + i * ndof] = 1.0;
  }
  char jobz = 'V', uplo = 'U';
  LAPACK_dsygvd(&itype, &jobz, &uplo, &n, K, &n, M, &n, W, &wq, &lwork, &iwq, &liwork, &info);
  lwork = (lapack_int)wq, liwork = iwq;
  double *work = malloc((size_t)lwork * sizeof *work);
  lapack_int *iwork = malloc((size_t)liwork * sizeof *iwork);
  t0 = bench_cpu();
  LAPACK_dsygvd(&itype, &jobz, &uplo, &n, K, &n, M, &n, W, work, &lwork, iwork, &liwork, &info);
  double tb = bench_cpu() - t0;
  printf("  baseline (dense dsygvd, all %zu modes): %.3f s, %.1fx slower\n", ndof, tb, tb / t);
  free(K), free(M), free(W), free(work), free(iwork);
}

void bench_modal(void) {
  bench_sweep();
  bench_fe();
}
