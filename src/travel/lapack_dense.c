/* A dense direct SUNLinearSolver on LAPACK (driver.h): dgetrf / dgetrs of
 * the optimised LAPACK the project links, in place on the SUNDIALS dense
 * matrix (column-major, as LAPACK). Debian's SUNDIALS ships no LAPACK
 * linear solver, and its own dense LU (SUNLinSol_Dense) is compiled without
 * optimisation: on the 2:1 lab travel with N = 1 (24 states, BDF with dense
 * Newton) its back-substitution and factorisation were 39 % of all
 * instructions (docs/benchmarks.md, travel_network). Same algorithm (LU
 * with partial pivoting), so the same Newton iterates to rounding. */
#include <stdlib.h>

#include <lapacke.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "driver.h"

typedef struct {
  lapack_int *piv;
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
  c->last_flag = info;
  /* a zero pivot: recoverable, the integrator retries with a smaller step */
  return info == 0 ? SUNLS_SUCCESS : (info > 0 ? SUNLS_LUFACT_FAIL : SUNLS_PACKAGE_FAIL_UNREC);
}

static int lud_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, double tol) {
  (void)tol;
  lud_content *c = S->content;
  const lapack_int n = (lapack_int)SUNDenseMatrix_Rows(A);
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
  if (S->content) free(((lud_content *)S->content)->piv);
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
  if (c) {
    c->piv = malloc((size_t)SUNDenseMatrix_Rows(A) * sizeof *c->piv);
  }
  if (!c || !c->piv) {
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
