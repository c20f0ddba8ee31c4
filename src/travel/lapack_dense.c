/* A dense direct SUNLinearSolver on LAPACK (driver.h): dgetrf / dgetrs of
 * the optimised LAPACK the project links, in place on the SUNDIALS dense
 * matrix (column-major, as LAPACK). Debian's SUNDIALS ships no LAPACK
 * linear solver, and its own dense LU (SUNLinSol_Dense) is compiled without
 * optimisation: on the 2:1 lab travel with N = 1 (24 states, BDF with dense
 * Newton) its back-substitution and factorisation were 39 % of all
 * instructions (docs/benchmarks.md, travel_network). Same algorithm (LU
 * with partial pivoting), so the same Newton iterates to rounding.
 *
 * Small systems (n <= SMALL_N) are solved by the inverse instead: dgetri
 * after dgetrf at each set-up, one dgemv per solve. OpenBLAS's dgetrs costs
 * ~3.5 k instructions on a 13 x 13 system (its pivoting and triangular
 * kernels are blocked for large n), 8 % of the lab DPM n = 5 travel, and a
 * Newton matrix is solved ~60 times per set-up there; dgemv takes ~0.9 k.
 * Solving by the inverse is less accurate than by the factors by about the
 * condition of I - gamma J times the rounding, which the Newton iteration
 * (it needs its corrections to a few digits, and iterates) does not see:
 * the lab DPM n = 5 changes by 5e-8 of its vibration RMS at rtol 1e-11, the
 * 2:1 lab LPM with dense BDF by 2e-6. Above SMALL_N the O(n^3) of dgetri at
 * each set-up would outweigh what the solves save. */
#include <stdlib.h>
#include <stdbool.h>
#include <string.h>

#include <cblas.h>
#include <lapacke.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "driver.h"

#define SMALL_N 32

typedef struct {
  lapack_int *piv;
  double *inv, *work, *tmp; /* n <= SMALL_N: the inverse (n x n), dgetri's workspace, a vector */
  lapack_int lwork;
  sunindextype last_flag;
} lud_content;

static SUNLinearSolver_Type lud_type(SUNLinearSolver S) {
  (void)S;
  return SUNLINEARSOLVER_DIRECT;
}

static int lud_setup(SUNLinearSolver S, SUNMatrix A) {
  lud_content *c = S->content;
  const lapack_int n = (lapack_int)SUNDenseMatrix_Rows(A);
  const lapack_int info =
      LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, n, n, SUNDenseMatrix_Data(A), n, c->piv);
  if (info == 0 && c->inv) {
    memcpy(c->inv, SUNDenseMatrix_Data(A), (size_t)n * (size_t)n * sizeof *c->inv);
    c->last_flag = LAPACKE_dgetri_work(LAPACK_COL_MAJOR, n, c->inv, n, c->piv, c->work, c->lwork);
  } else {
    c->last_flag = info;
  }
  /* a zero pivot: recoverable, the integrator retries with a smaller step */
  const sunindextype f = c->last_flag;
  return f == 0 ? SUNLS_SUCCESS : (f > 0 ? SUNLS_LUFACT_FAIL : SUNLS_PACKAGE_FAIL_UNREC);
}

static int lud_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, double tol) {
  (void)tol;
  lud_content *c = S->content;
  const lapack_int n = (lapack_int)SUNDenseMatrix_Rows(A);
  if (c->inv) { /* x = inv b (through tmp: x may be b) */
    cblas_dgemv(CblasColMajor, CblasNoTrans, n, n, 1.0, c->inv, n, N_VGetArrayPointer(b), 1, 0.0,
                c->tmp, 1);
    memcpy(N_VGetArrayPointer(x), c->tmp, (size_t)n * sizeof *c->tmp);
    c->last_flag = 0;
    return SUNLS_SUCCESS;
  }
  N_VScale(1.0, b, x);
  const lapack_int info = LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', n, 1, SUNDenseMatrix_Data(A),
                                              n, c->piv, N_VGetArrayPointer(x), n);
  c->last_flag = info;
  return info == 0 ? SUNLS_SUCCESS : SUNLS_PACKAGE_FAIL_UNREC;
}

static sunindextype lud_last_flag(SUNLinearSolver S) {
  return ((lud_content *)S->content)->last_flag;
}

static int lud_free(SUNLinearSolver S) {
  if (!S) return 0;
  if (S->content) {
    lud_content *c = S->content;
    free(c->piv);
    free(c->inv);
  }
  free(S->content);
  S->content = NULL;
  SUNLinSolFreeEmpty(S);
  return 0;
}

SUNLinearSolver trv_lapack_dense(SUNMatrix A, SUNContext sctx) {
  if (!A || SUNMatGetID(A) != SUNMATRIX_DENSE ||
      SUNDenseMatrix_Rows(A) != SUNDenseMatrix_Columns(A))
    return NULL;
  SUNLinearSolver S = SUNLinSolNewEmpty(sctx);
  if (!S) return NULL;
  lud_content *c = calloc(1, sizeof *c);
  S->content = c;
  const size_t n = (size_t)SUNDenseMatrix_Rows(A);
  bool ok = c && (c->piv = malloc(n * sizeof *c->piv)) != NULL;
  if (ok && n <= SMALL_N) {
    c->lwork = (lapack_int)(64 * n); /* room for dgetri's block size up to 64 (less: unblocked) */
    c->inv = malloc((n * n + (size_t)c->lwork + n) * sizeof *c->inv);
    ok = c->inv != NULL;
    if (ok) c->work = c->inv + n * n, c->tmp = c->work + c->lwork;
  }
  if (!ok) {
    lud_free(S);
    return NULL;
  }
  S->ops->gettype = lud_type;
  S->ops->setup = lud_setup;
  S->ops->solve = lud_solve;
  S->ops->lastflag = lud_last_flag;
  S->ops->free = lud_free;
  return S;
}
