/* The structured Newton matrix of the network model for bdf-gmres,
 * bdf-structured and dirk-structured (runner.h's optional operations): the
 * mechanics' bordered solve (netmech_newton.c) and the drive's block with its
 * coupling to the sheave (drive_coupling.c; docs/model-travel.md
 * section 9). */
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "drive_coupling.h"
#include "network_model.h"
#include "runner.h"

typedef struct {
  trv_network *model;
  nm_newton *nw;
  trv_drive_coupling dc;
  double *zv;
  bool setup_done;
} net_prec;

void *trv_network_prec_create(void *model, const trv_system *sys);
void trv_network_prec_free(void *prec);
int trv_network_prec_setup(double t, N_Vector y, N_Vector fy, sunbooleantype jok,
                           sunbooleantype *jcur, double gamma, void *prec);
int trv_network_prec_solve(double t, N_Vector y, N_Vector fy, N_Vector r, N_Vector z,
                           double gamma, double delta, int lr, void *prec);

void trv_network_prec_free(void *pv) {
  net_prec *p = pv;
  if (!p) return;
  nm_newton_free(p->nw);
  trv_drive_coupling_free(&p->dc);
  free(p->zv);
  free(p);
}

void *trv_network_prec_create(void *model, const trv_system *sys) {
  trv_network *m = model;
  net_prec *p = calloc(1, sizeof *p);
  if (!p) return NULL;
  p->model = m;
  p->nw = nm_newton_create(&m->mech);
  p->zv = malloc(sys->nd * sizeof *p->zv);
  if (trv_drive_coupling_init(&p->dc, sys, (size_t)m->mech.sheave) != 0 || !p->nw || !p->zv) {
    trv_network_prec_free(p);
    return NULL;
  }
  return p;
}

int trv_network_prec_setup(double t, N_Vector yv, N_Vector fy, sunbooleantype jok,
                           sunbooleantype *jcur, double gamma, void *prec) {
  (void)gamma; /* the solve factors with its own gamma (O(nodes)) */
  net_prec *p = prec;
  /* The integrator allows reuse (jok): the set-up holds no gamma, so the
   * matrix of the last set-up serves as it is, the Newton iteration
   * converging more slowly where the state moved (then it asks again with
   * jok false). */
  if (jok && p->setup_done) {
    *jcur = SUNFALSE;
    return 0;
  }
  nm_newton_setup(p->nw, &p->model->mech, N_VGetArrayPointer(yv));
  const int ret = trv_drive_coupling_setup(&p->dc, t, yv, fy, nm_newton_sheave_row(p->nw));
  if (ret != 0) return ret; /* 1: recoverable, CVODE or ARKODE retries with a smaller step */
  p->setup_done = true;
  *jcur = SUNTRUE;
  return 0;
}

int trv_network_prec_solve(double t, N_Vector yv, N_Vector fy, N_Vector rv, N_Vector zv,
                           double gamma, double delta, int lr, void *prec) {
  (void)t;
  (void)yv;
  (void)fy;
  (void)delta;
  (void)lr;
  net_prec *p = prec;
  const size_t nd = p->dc.sys.nd;
  const double *r = N_VGetArrayPointer(rv);
  double *z = N_VGetArrayPointer(zv), diag, rhs;
  trv_drive_coupling_begin(&p->dc, gamma, r, z, &diag, &rhs);
  if (nm_newton_solve(p->nw, gamma, r, r + nd, diag, rhs, p->zv) != 0) return 1;
  memcpy(z + nd, p->zv, nd * sizeof *z);
  for (size_t i = 0; i < nd; i++) z[i] = r[i] + gamma * p->zv[i];
  trv_drive_coupling_end(&p->dc, p->zv[p->dc.sheave], z);
  return 0;
}
