/* The non-stationary network mechanics (src/travel/netmech.c): Lagrange's
 * velocity terms against differences of the mass matrix, the energy
 * identity at random states for every reeving, the static equilibrium, the
 * linearisation against the stationary FE and the DPM, and the structured
 * Newton solve. (Until issue 13 removed it, the 1:1 moving-rope model was a
 * second reference: the accelerations agreed to 1e-10 at random states,
 * docs/model-travel-network.md section 11.) */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "test_support.h"

#include "liftvib/network.h"
#include "travel/netmech.h"

static double urand(unsigned *seed) {
  *seed = *seed * 1103515245u + 12345u;
  return ((*seed >> 8) & 0xffff) / 65535.0 * 2.0 - 1.0;
}

static void load_example(const char *name, lv_installation *inst) {
  char path[512];
  snprintf(path, sizeof path, "%s/examples/%s", LIFTVIB_SOURCE_DIR, name);
  lv_error err = {0};
  assert_int_equal(lv_installation_load(path, inst, &err), LV_OK);
}

/* The installation's network at its travel's start. */
static void network_of(const lv_installation *inst, double car_rope, lv_network *net) {
  lv_position pos;
  lv_error err = {0};
  assert_int_equal(lv_position_from_car_rope(inst, car_rope, &pos, &err), LV_OK);
  assert_int_equal(lv_network_build(inst, &pos, net, &err), LV_OK);
}

/* The model of that network with `masses` nodes per span and gravity g. */
static void build_g(const lv_installation *inst, double car_rope, int masses, double g,
                    nm_mech *m) {
  lv_network net;
  lv_error err = {0};
  network_of(inst, car_rope, &net);
  assert_int_equal(nm_init(m, &net, masses, g, &err), LV_OK);
  nm_set_guide_friction(m, inst);
}

static void build(const lv_installation *inst, double car_rope, int masses, nm_mech *m) {
  build_g(inst, car_rope, masses, inst->gravity, m);
}

/* Lagrange's equations checked term by term at random travelled states:
 * with T = qd' M(q) qd / 2 the velocity terms of M qdd are
 * -dM/dt qd + (1/2) d(qd' M qd)/dq, here by central differences of the
 * model's mass matrix alone (nm_mass_matrix), against nm_accel's closed-form
 * span terms: qdd(q, qd) - qdd(q, 0) = M^-1 (-Mdot qd + grad T). Dampers,
 * friction and modal damping are off (they are linear in qd and checked by
 * the energy identity and test_travel_damping). */
static void check_velocity_terms(nm_mech *m, unsigned seed) {
  const size_t nd = m->ndof, nc = m->nc;
  double *buf = calloc(8 * nd + 3 * nd * nd, sizeof *buf);
  double *q = buf, *qd = q + nd, *a1 = qd + nd, *a0 = a1 + nd, *g = a0 + nd, *r = g + nd;
  double *zero = r + nd, *R = zero + nd, *M = R + nd, *Mp = M + nd * nd, *Mm = Mp + nd * nd;
  double qf[NM_MAXC] = {0}, hold;
  lv_error err = {0};
  for (size_t c = 0; c < nc; c++) m->damper[c] = m->friction[c] = 0.0;
  assert_int_equal(nm_static(m, q, &hold, &err), LV_OK);
  assert_int_equal(nm_rigid_mode(m, R, &err), LV_OK);
  for (int trial = 0; trial < 5; trial++) {
    const double shift = 0.5 * urand(&seed), v = 2.0 * urand(&seed);
    for (size_t i = 0; i < nd; i++) {
      const double rigid = i < nc ? R[i] : 0.0;
      q[i] += (i < nc ? shift * rigid : 1e-4 * urand(&seed));
      qd[i] = v * rigid + 0.3 * urand(&seed);
    }
    for (size_t c = 0; c < nc; c++) qf[c] = 100.0 * urand(&seed);
    assert_int_equal(nm_accel(m, q, qd, qf, a1, NULL), 0);
    assert_int_equal(nm_accel(m, q, zero, qf, a0, NULL), 0);
    /* r = -Mdot qd + grad_q (qd' M qd / 2); steps of 0.1 mm (coordinates)
     * and 1 um (the interior elongations): M is at most quadratic in the
     * elongations and smooth in the lengths, so rounding sets the error */
    memset(r, 0, nd * sizeof *r);
    for (size_t k = 0; k < nd; k++) {
      const double h = 1e-4 * (k < nc ? 1.0 : 1e-2), qk = q[k];
      q[k] = qk + h;
      nm_mass_matrix(m, q, Mp);
      q[k] = qk - h;
      nm_mass_matrix(m, q, Mm);
      q[k] = qk;
      double tq = 0.0;
      for (size_t i = 0; i < nd; i++)
        for (size_t j = 0; j < nd; j++) {
          const double dm = (Mp[i * nd + j] - Mm[i * nd + j]) / (2.0 * h);
          r[i] -= dm * qd[k] * qd[j];
          tq += 0.5 * qd[i] * dm * qd[j];
        }
      r[k] += tq;
    }
    nm_mass_matrix(m, q, M);
    lapack_int piv[256];
    assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)nd, 1, M, (lapack_int)nd, piv, r,
                                   1), 0);
    double rmax = 0.0, dmax = 0.0;
    for (size_t i = 0; i < nd; i++) {
      rmax = fmax(rmax, fabs(r[i]));
      dmax = fmax(dmax, fabs((a1[i] - a0[i]) - r[i]));
    }
    /* measured: at most 5e-7 of rmax over these cases (halving the steps
     * doubles it: rounding); a wrong or missing velocity term is O(1) */
    assert_true(rmax > 0.0);
    assert_true(dmax <= 1e-5 * rmax);
  }
  free(buf);
}

static void test_lagrange_velocity_terms(void **state) {
  (void)state;
  const char *files[4] = {"lab-1to1.yaml", "passenger-1to1.yaml", "mrl-2to1.yaml",
                          "highrise-1to1-comp.yaml"};
  for (int f = 0; f < 4; f++) {
    lv_installation inst;
    load_example(files[f], &inst);
    for (int masses = 0; masses <= 5; masses += 5) {
      nm_mech m;
      build(&inst, inst.travel.from_car_rope, masses, &m);
      check_velocity_terms(&m, 7u + (unsigned)f);
      nm_free(&m);
    }
  }
}

/* Static state: no residual force with the holding force on the sheave, and
 * for 1:1 the holding torque of the rigid out-of-balance (eq 5.47: car and
 * counterweight with their rope, the sheave's rim at rest) to the strain
 * order (the stretched ropes' lengths move the rope's weight by ~1e-3). */
static void test_static_equilibrium(void **state) {
  (void)state;
  lv_installation inst;
  load_example("passenger-1to1.yaml", &inst);
  for (int masses = 0; masses <= 8; masses += 4) {
    nm_mech m;
    lv_error err = {0};
    const double lc0 = inst.travel.from_car_rope;
    build(&inst, lc0, masses, &m);
    const size_t nd = m.ndof;
    double *q = calloc(2 * nd, sizeof *q), *f = q + nd, qf[NM_MAXC] = {0}, force;
    assert_int_equal(nm_static(&m, q, &force, &err), LV_OK);
    qf[m.sheave] = force;
    nm_force_at_rest(&m, q, qf, f);
    const double w = (inst.car.mass + inst.counterweight.mass) * inst.gravity;
    for (size_t i = 0; i < nd; i++) assert_true(fabs(f[i]) <= 1e-9 * w);
    const double lw = inst.rope.length - lc0, mu = inst.rope.linear_density;
    const double oob = (inst.car.mass + mu * lc0 - inst.counterweight.mass - mu * lw) *
                       inst.gravity * inst.sheave.radius;
    assert_close(force * inst.sheave.radius, oob, 2e-3, 0.0);
    free(q);
    nm_free(&m);
  }
}

/* d(T + V)/dt = Q.qd - D at random states, by central differences of T + V
 * along the motion (q + s qd + s^2/2 qdd, qd + s qdd): an independent check
 * of every velocity-dependent term of nm_accel. */
static void check_energy_identity(nm_mech *m, unsigned seed, double strain, double speed) {
  const size_t nd = m->ndof, nc = m->nc;
  double *q = calloc(6 * nd, sizeof *q), *qd = q + nd, *qa = q + 2 * nd, *q2 = q + 3 * nd,
         *qd2 = q + 4 * nd, *qs = q + 5 * nd;
  double qf[NM_MAXC] = {0};
  lv_error err = {0};
  double hold;
  assert_int_equal(nm_static(m, q, &hold, &err), LV_OK);
  for (int trial = 0; trial < 10; trial++) {
    for (size_t i = 0; i < nd; i++) {
      q2[i] = q[i] + strain * urand(&seed);
      qd[i] = speed * (i < nc ? 1.0 : 0.02) * urand(&seed);
    }
    for (size_t c = 0; c < nc; c++) qf[c] = 100.0 * urand(&seed);
    nm_energy en;
    assert_int_equal(nm_accel(m, q2, qd, qf, qa, &en), 0);
    double power = -en.dissipation;
    for (size_t c = 0; c < nc; c++) power += qf[c] * qd[c];
    /* central differences at ds and ds / 2, Richardson-combined: the rope
     * modes' large accelerations make the O(ds^2) error visible otherwise */
    double d[2], emag = 0.0;
    /* steps well below the period of the fastest element mode */
    double wmax = 0.0;
    for (size_t k = 0; k < m->ns; k++) {
      const nm_span *sp = &m->span[k];
      wmax = fmax(wmax, 2.0 * sqrt(sp->ea / sp->mu) / (sp->h * sp->l0));
    }
    const double ds0 = 2e-3 / wmax;
    for (int r = 0; r < 2; r++) {
      const double ds = r ? 0.5 * ds0 : ds0;
      double e[2];
      for (int side = 0; side < 2; side++) {
        const double s = side ? ds : -ds;
        for (size_t i = 0; i < nd; i++) {
          qs[i] = q2[i] + s * qd[i] + 0.5 * s * s * qa[i];
          qd2[i] = qd[i] + s * qa[i];
        }
        nm_energy ee;
        nm_energy_at(m, qs, qd2, &ee);
        e[side] = ee.kinetic + ee.gravity + ee.strain;
        emag = fmax(emag, fabs(ee.kinetic) + fabs(ee.gravity) + fabs(ee.strain));
      }
      d[r] = (e[1] - e[0]) / (2.0 * ds);
    }
    const double dedt = (4.0 * d[1] - d[0]) / 3.0;
    /* the powers themselves, and the rounding of the energies over the step
     * (a few eps |E| / ds) */
    const double scale = fabs(power) + en.dissipation + 1e-16 * emag / ds0 * 1e6;
    assert_true(fabs(dedt - power) <= 1e-6 * scale);
  }
  free(q);
}

static void test_energy_identity(void **state) {
  (void)state;
  const char *files[5] = {"lab-1to1.yaml", "lab-2to1.yaml", "mrl-2to1.yaml",
                          "mr-1to1-diverter.yaml", "highrise-1to1-comp.yaml"};
  for (int f = 0; f < 5; f++) {
    lv_installation inst;
    load_example(files[f], &inst);
    for (int masses = 0; masses <= 3; masses += 3) {
      nm_mech m;
      build(&inst, inst.travel.from_car_rope, masses, &m);
      check_energy_identity(&m, 11u + (unsigned)f, 1e-3, 1.5);
      nm_free(&m);
    }
  }
}

/* Frequencies of the linearisation at rest with the sheave torque held. */
static void linear_freqs(nm_mech *m, double *f) {
  double *q = calloc(m->ndof, sizeof *q), qf[NM_MAXC] = {0}, hold;
  lv_error err = {0};
  assert_int_equal(nm_static(m, q, &hold, &err), LV_OK);
  qf[m->sheave] = hold;
  assert_int_equal(nm_linear_frequencies(m, q, qf, f, &err), LV_OK);
  free(q);
}

/* Without gravity the state at rest is unstretched and the linearisation is
 * the consistent-mass FE model of the same network with N + 1 elements per
 * span (lv_modal_solve, LV_MODAL_FE): the same frequencies. */
static void test_linear_is_fe(void **state) {
  (void)state;
  const char *files[6] = {"lab-1to1.yaml",         "lab-2to1.yaml",
                          "mrl-2to1.yaml",         "mr-1to1-diverter.yaml",
                          "lab-1to1-as-built.yaml", "highrise-1to1-comp.yaml"};
  for (int f = 0; f < 6; f++) {
    lv_installation inst;
    load_example(files[f], &inst);
    inst.gravity = 0.0;
    for (int masses = 0; masses <= 6; masses += 3) {
      nm_mech m;
      lv_network net;
      network_of(&inst, inst.travel.from_car_rope, &net);
      build_g(&inst, inst.travel.from_car_rope, masses, 0.0, &m);
      double *fr = calloc(m.ndof, sizeof *fr);
      linear_freqs(&m, fr);
      const size_t count = m.ndof < 12 ? m.ndof : 12;
      lv_modes fe = test_solve_modes(&net, LV_MODAL_FE, masses + 1, count, false);
      assert_true(fabs(fr[0]) < 1e-3); /* the free rigid-body mode */
      for (size_t k = 1; k < count; k++) assert_close(fr[k], fe.frequency_hz[k], 1e-6, 0.0);
      lv_modal_modes_free(&fe);
      free(fr);
      nm_free(&m);
    }
  }
}

/* The elastic frequencies converge to the exact DPM of the network at O(h^2)
 * (error ratio ~4 per doubling of the elements) without gravity (the DPM's
 * setting); gravity (static stretch, the rope's out-of-balance) moves them
 * by the strain order only. */
static void test_linear_converges_to_dpm(void **state) {
  (void)state;
  const char *files[2] = {"lab-1to1.yaml", "lab-2to1.yaml"};
  for (int f = 0; f < 2; f++) {
    lv_installation inst;
    load_example(files[f], &inst);
    lv_network net;
    lv_error err = {0};
    network_of(&inst, inst.travel.from_car_rope, &net);
    lv_modes dpm = test_solve_modes(&net, LV_MODAL_DPM, 0, 4, false);
    double e_prev[4] = {0};
    for (int ne = 4; ne <= 16; ne *= 2) {
      nm_mech m, mg;
      assert_int_equal(nm_init(&m, &net, ne - 1, 0.0, &err), LV_OK);
      assert_int_equal(nm_init(&mg, &net, ne - 1, inst.gravity, &err), LV_OK);
      double *fr = calloc(2 * m.ndof, sizeof *fr), *frg = fr + m.ndof;
      linear_freqs(&m, fr);
      linear_freqs(&mg, frg);
      for (size_t k = 2; k < 4; k++) assert_close(frg[k], fr[k], 1e-3, 0.0);
      nm_free(&mg);
      for (size_t k = 2; k < 4; k++) {
        const double e = fabs(fr[k] - dpm.frequency_hz[k]) / dpm.frequency_hz[k];
        if (ne > 4) {
          const double ratio = e_prev[k] / e;
          assert_true(ratio > 3.5 && ratio < 4.5);
        }
        e_prev[k] = e;
      }
      free(fr);
      nm_free(&m);
    }
    lv_modal_modes_free(&dpm);
  }
}

/* The structured Newton solve against the dense matrix
 * M + gamma C + gamma^2 K built from the model's mass matrix and its
 * stiffness by differences (without gravity, at a travelled unstretched state:
 * there the Hessian of V is the strain stiffness the solve uses). */
static void test_newton_solve_dense(void **state) {
  (void)state;
  const char *files[2] = {"lab-1to1.yaml", "mrl-2to1.yaml"};
  for (int f = 0; f < 2; f++) {
    lv_installation inst;
    load_example(files[f], &inst);
    for (int masses = 0; masses <= 4; masses += 4) {
      nm_mech m;
      lv_network net;
      lv_error err = {0};
      network_of(&inst, inst.travel.from_car_rope, &net);
      build_g(&inst, inst.travel.from_car_rope, masses, 0.0, &m);
      const size_t nd = m.ndof;
      double *buf = calloc(8 * nd + 3 * nd * nd, sizeof *buf);
      double *q = buf, *fp = q + nd, *fm = fp + nd, *rq = fm + nd, *rv = rq + nd, *b = rv + nd,
             *z = b + nd, *R = z + nd, *K = R + nd, *M = K + nd * nd, *S = M + nd * nd;
      assert_int_equal(nm_rigid_mode(&m, R, &err), LV_OK);
      for (size_t c = 0; c < m.nc; c++) q[c] = 0.3 * R[c];
      for (size_t j = 0; j < nd; j++) {
        const double h = 1e-6, qj = q[j];
        q[j] = qj + h;
        nm_force_at_rest(&m, q, NULL, fp);
        q[j] = qj - h;
        nm_force_at_rest(&m, q, NULL, fm);
        q[j] = qj;
        for (size_t i = 0; i < nd; i++) K[i * nd + j] = -(fp[i] - fm[i]) / (2.0 * h);
      }
      nm_mass_matrix(&m, q, M);
      const double gamma = 3e-4;
      unsigned seed = 9u;
      for (size_t i = 0; i < nd; i++) {
        rq[i] = 1e-3 * urand(&seed);
        rv[i] = urand(&seed);
      }
      for (size_t i = 0; i < nd; i++) {
        b[i] = 0.0;
        for (size_t j = 0; j < nd; j++) {
          S[i * nd + j] = M[i * nd + j] + gamma * gamma * K[i * nd + j];
          b[i] += M[i * nd + j] * rv[j] - gamma * K[i * nd + j] * rq[j];
        }
        if (i < m.nc) S[i * nd + i] += gamma * m.damper[i];
      }
      lapack_int piv[256];
      assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)nd, 1, S, (lapack_int)nd, piv,
                                     b, 1), 0);
      nm_newton *nw = nm_newton_create(&m);
      assert_non_null(nw);
      nm_newton_setup(nw, &m, q);
      assert_int_equal(nm_newton_solve(nw, gamma, rq, rv, 0.0, 0.0, z), 0);
      double zmax = 0.0, dmax = 0.0;
      for (size_t i = 0; i < nd; i++) {
        zmax = fmax(zmax, fabs(b[i]));
        dmax = fmax(dmax, fabs(z[i] - b[i]));
      }
      /* the difference stiffness carries ~1e-8 relative error */
      assert_true(dmax <= 1e-6 * zmax);
      nm_newton_free(nw);
      free(buf);
      nm_free(&m);
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_lagrange_velocity_terms),
      cmocka_unit_test(test_static_equilibrium),
      cmocka_unit_test(test_energy_identity),
      cmocka_unit_test(test_linear_is_fe),
      cmocka_unit_test(test_linear_converges_to_dpm),
      cmocka_unit_test(test_newton_solve_dense),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
