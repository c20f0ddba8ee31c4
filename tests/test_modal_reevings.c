/* The diverting-pulley and compensation networks (docs/model-reevings.md):
 * the builders' geometry (height0 + up * length = height of end 1 for every
 * span of every builder, path coordinate, dampers, masses), the rigid-body
 * mode in closed form (kinematic signs), the exact DPM against Richardson-
 * extrapolated FE and at O(h^2), Wittrick-Williams counts, exact limits
 * (massless diverter = plain 1:1 with a longer counterweight rope; massless
 * pulley with a fixed centre = one continuous compensation span; tension
 * pulley on light ropes between fixed bodies = a 2x2 closed form; vanishing
 * compensation = the network without it) and the builders' refusals. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "liftvib/liftvib.h"
#include "test_support.h"

/* ---- fixtures ------------------------------------------------------------ */

static lv_installation load_example(const char *rel) {
  lv_installation in;
  lv_error e;
  if (lv_installation_load(test_source_path(rel), &in, &e) != LV_OK) fail_msg("%s", e.message);
  return in;
}

static lv_installation lab11(void) {
  lv_installation in;
  lv_installation_default(&in);
  return in;
}

/* Lab-scale compensation: the hoist rope's own rope, a 20 kg tension pulley. */
static void add_compensation(lv_installation *in, double length) {
  in->has_compensation = true;
  in->compensation.linear_density = 0.095;
  in->compensation.axial_stiffness = 1.0e6;
  in->compensation.length = length;
  in->compensation.pulley.mass = 20.0;
  in->compensation.pulley.radius = 0.065;
  in->compensation.pulley.inertia = 0.02;
}

/* Distinct dampers, so that a damper put on the wrong coordinate shows. */
static void set_dampers(lv_installation *in) {
  in->damping.car_guides = 11.0;
  in->damping.counterweight_guides = 13.0;
  in->damping.sheave = 17.0;
  in->damping.diverting_pulley = in->has_diverting_pulley ? 19.0 : 0.0;
  in->damping.compensation_pulley = in->has_compensation ? 23.0 : 0.0;
}

static lv_network build_at(const lv_installation *in, double car_rope, lv_position *pos_out) {
  lv_position p;
  lv_error e;
  if (lv_position_from_car_rope(in, car_rope, &p, &e) != LV_OK) fail_msg("%s", e.message);
  lv_network net;
  if (lv_network_build(in, &p, &net, &e) != LV_OK) fail_msg("%s", e.message);
  if (pos_out) *pos_out = p;
  return net;
}

enum { N_VARIANTS = 8 };

/* Every builder: plain 1:1 and 2:1, the diverter, compensation on all three,
 * and the two new examples. */
static lv_installation variant(int k, const char **name) {
  static const char *names[N_VARIANTS] = {"1:1",          "2:1",          "1:1 diverter",
                                          "1:1 comp",     "diverter comp", "2:1 comp",
                                          "highrise",     "mr diverter"};
  lv_installation in;
  switch (k) {
  case 0: in = lab11(); break;
  case 1: in = load_example("examples/lab-2to1.yaml"); break;
  case 2: in = load_example("examples/lab-1to1-as-built.yaml"); break;
  case 3: in = lab11(), add_compensation(&in, 9.0); break; /* > hoist sum: every position */
  case 4: in = load_example("examples/lab-1to1-as-built.yaml"), add_compensation(&in, 8.0); break;
  case 5: in = load_example("examples/lab-2to1.yaml"), add_compensation(&in, 10.0); break;
  case 6: in = load_example("examples/highrise-1to1-comp.yaml"); break;
  default: in = load_example("examples/mr-1to1-diverter.yaml"); break;
  }
  if (name) *name = names[k];
  return in;
}

/* A car_rope at fraction t of the valid positions. */
static double at_fraction(const lv_installation *in, double t) {
  double lo, hi;
  lv_installation_position_range(in, &lo, &hi);
  return lo + t * (hi - lo);
}

/* ---- geometry, dampers --------------------------------------------------- */

/* Height of the body a span end is attached to, from the installation and
 * the position only (docs/model-reevings.md): sheave and diverter contacts
 * at 0, 2:1 anchors at -h, the car and counterweight at minus their rope
 * lengths (2:1: their pulley centres, -h - l), the tension pulley centre
 * halfway between them less half the compensation length. */
static double body_height(const lv_installation *in, const lv_position *p, const lv_network *net,
                          const lv_span_end *end) {
  double h = in->roping == LV_ROPING_2TO1 ? in->sheave.height_above_anchors : 0.0;
  double z_car = -h - p->car_rope, z_cw = -h - p->counterweight_rope;
  if (end->n_terms == 0) return -h;
  for (int t = 0; t < end->n_terms; t++) {
    const char *name = net->coords[end->coord[t]].name;
    if (net->coords[end->coord[t]].kind != LV_COORD_TRANSLATION) continue;
    if (strcmp(name, "car") == 0) return z_car;
    if (strcmp(name, "counterweight") == 0) return z_cw;
    if (strcmp(name, "tension pulley") == 0) return (z_car + z_cw - in->compensation.length) / 2;
    fail_msg("unexpected translation '%s'", name);
  }
  return 0.0; /* a rotation only: the sheave or the diverting pulley */
}

static double expected_damper(const lv_installation *in, const char *name) {
  if (strcmp(name, "car") == 0) return in->damping.car_guides;
  if (strcmp(name, "counterweight") == 0) return in->damping.counterweight_guides;
  if (strcmp(name, "sheave") == 0) return in->damping.sheave * pow(in->sheave.radius, 2);
  if (strcmp(name, "diverting pulley") == 0)
    return in->damping.diverting_pulley * pow(in->diverting_pulley.radius, 2);
  if (strcmp(name, "tension pulley") == 0) return in->damping.compensation_pulley;
  return 0.0; /* car, counterweight and tension pulley rotations */
}

static double expected_mass(const lv_installation *in, const char *name) {
  if (strcmp(name, "car") == 0) return in->car.mass;
  if (strcmp(name, "counterweight") == 0) return in->counterweight.mass;
  if (strcmp(name, "sheave") == 0) return in->sheave.inertia;
  if (strcmp(name, "car pulley") == 0) return in->car.pulley.inertia;
  if (strcmp(name, "counterweight pulley") == 0) return in->counterweight.pulley.inertia;
  if (strcmp(name, "diverting pulley") == 0) return in->diverting_pulley.inertia;
  if (strcmp(name, "tension pulley") == 0) return in->compensation.pulley.mass;
  if (strcmp(name, "tension pulley rotation") == 0) return in->compensation.pulley.inertia;
  fail_msg("unexpected coordinate '%s'", name);
  return 0.0;
}

/* For every builder at several positions: each span's end heights match the
 * bodies (height0 at end 0, height0 + up * length at end 1), vertical spans
 * have up = +-1 and only the diverter span is horizontal; the path coordinate
 * runs on without gaps over both ropes, whose lengths are rope.length and
 * compensation.length; masses and dampers sit on the right coordinates. */
static void test_heights_paths_dampers(void **state) {
  (void)state;
  const double fractions[] = {0.03, 0.31, 0.5, 0.77, 0.97};
  for (int k = 0; k < N_VARIANTS; k++) {
    const char *name;
    lv_installation in = variant(k, &name);
    set_dampers(&in);
    size_t n_spans = 0, n_coords = 0;
    for (size_t f = 0; f < sizeof fractions / sizeof fractions[0]; f++) {
      lv_position p;
      lv_network net = build_at(&in, at_fraction(&in, fractions[f]), &p);
      double scale = in.rope.length, hoist = 0.0, comp = 0.0;
      for (size_t s = 0; s < net.n_spans; s++) {
        const lv_network_span *sp = &net.spans[s];
        double z0 = body_height(&in, &p, &net, &sp->end[0]);
        double z1 = body_height(&in, &p, &net, &sp->end[1]);
        if (fabs(sp->height0 - z0) > 1e-13 * scale ||
            fabs(sp->height0 + sp->up * sp->length - z1) > 1e-13 * scale)
          fail_msg("%s, car rope %g: span '%s' height0 %.15g up %g length %.15g, ends at %.15g "
                   "and %.15g",
                   name, p.car_rope, sp->name, sp->height0, sp->up, sp->length, z0, z1);
        if (strcmp(sp->name, "diverter span") == 0) assert_true(sp->up == 0.0);
        else assert_true(sp->up == 1.0 || sp->up == -1.0);
        double start = s ? net.spans[s - 1].path_start + net.spans[s - 1].length : 0.0;
        assert_close(sp->path_start, start, 1e-14, 1.0);
        if (strncmp(sp->name, "compensation", 12) == 0) comp += sp->length;
        else hoist += sp->length;
      }
      assert_close(hoist, in.rope.length, 1e-14, 0.0);
      assert_close(comp, in.has_compensation ? in.compensation.length : 0.0, 1e-14, 1e-300);
      for (size_t c = 0; c < net.n_coords; c++) {
        assert_true(net.coords[c].mass == expected_mass(&in, net.coords[c].name));
        assert_close(net.coords[c].damper, expected_damper(&in, net.coords[c].name), 1e-15,
                     1e-300);
      }
      n_spans = net.n_spans, n_coords = net.n_coords;
    }
    /* the number of parts of each network */
    size_t base_spans = in.roping == LV_ROPING_2TO1 ? 4 : in.has_diverting_pulley ? 3 : 2;
    size_t base_coords = in.roping == LV_ROPING_2TO1 ? 5 : in.has_diverting_pulley ? 4 : 3;
    assert_int_equal(n_spans, base_spans + (in.has_compensation ? 2 : 0));
    assert_int_equal(n_coords, base_coords + (in.has_compensation ? 2 : 0));
  }
}

/* The coordinate and span names and order of the new networks (the contract
 * with the travel model, docs/model-reevings.md). */
static void test_names_and_order(void **state) {
  (void)state;
  lv_installation in = variant(4, NULL); /* diverter + compensation */
  lv_network net = build_at(&in, 4.0, NULL);
  const char *coords[] = {"counterweight", "diverting pulley", "sheave", "car", "tension pulley",
                          "tension pulley rotation"};
  const char *spans[] = {"counterweight side", "diverter span", "car side",
                         "compensation car side", "compensation counterweight side"};
  assert_int_equal(net.n_coords, 6);
  assert_int_equal(net.n_spans, 5);
  for (int c = 0; c < 6; c++) assert_string_equal(net.coords[c].name, coords[c]);
  for (int s = 0; s < 5; s++) assert_string_equal(net.spans[s].name, spans[s]);
  assert_int_equal(net.coords[1].kind, LV_COORD_ROTATION);
  assert_int_equal(net.coords[4].kind, LV_COORD_TRANSLATION);
  assert_int_equal(net.coords[5].kind, LV_COORD_ROTATION);
  in = variant(5, NULL); /* 2:1 + compensation: the 2:1 network, then the same two */
  net = build_at(&in, 4.0, NULL);
  assert_int_equal(net.n_coords, 7);
  assert_string_equal(net.coords[5].name, "tension pulley");
  assert_string_equal(net.spans[4].name, "compensation car side");
  assert_int_equal(net.spans[4].end[0].coord[0], lv_network_find_coord(&net, "car"));
  assert_int_equal(net.spans[5].end[1].coord[0], lv_network_find_coord(&net, "counterweight"));
}

/* ---- the rigid-body mode -------------------------------------------------- */

/* The transport motion: the car up by y, the counterweight down by y, every
 * rope running with the rim of every pulley (r phi = y for 1:1 pulleys and
 * the tension pulley, r theta = 2y for the 2:1 sheave, the tension pulley's
 * centre at rest). Its mass referred to the car, in closed form,
 *   M = m_car + m_cw + sum I/r^2 (x 4 for the 2:1 sheave) + rope mass moving
 * (1:1: mu L; 2:1: 4 mu (l1 + l2 + 2h)) + mu_c Lc,
 * gives the mass-normalised car value 1/sqrt(M). Every rotation turns the
 * same way as the car goes (the sign rule of every builder). */
static void test_rigid_body_mode(void **state) {
  (void)state;
  for (int k = 2; k < N_VARIANTS; k++) {
    const char *name;
    lv_installation in = variant(k, &name);
    const double fr[] = {0.2, 0.6};
    for (int f = 0; f < 2; f++) {
      lv_position p;
      lv_network net = build_at(&in, at_fraction(&in, fr[f]), &p);
      lv_modes m = test_solve_modes(&net, LV_MODAL_DPM, 0, 3, true);
      assert_int_equal(m.n_rigid, 1);
      double M = in.car.mass + in.counterweight.mass, ratio_sheave = 1.0;
      if (in.roping == LV_ROPING_2TO1) {
        double h = in.sheave.height_above_anchors;
        ratio_sheave = 2.0;
        M += in.car.pulley.inertia / pow(in.car.pulley.radius, 2) +
             in.counterweight.pulley.inertia / pow(in.counterweight.pulley.radius, 2) +
             4 * in.rope.linear_density * (p.car_rope + p.counterweight_rope + 2 * h);
      } else {
        M += in.rope.linear_density * in.rope.length;
      }
      M += ratio_sheave * ratio_sheave * lv_installation_sheave_mass(&in);
      if (in.has_diverting_pulley)
        M += in.diverting_pulley.inertia / pow(in.diverting_pulley.radius, 2);
      if (in.has_compensation)
        M += in.compensation.linear_density * in.compensation.length +
             in.compensation.pulley.inertia / pow(in.compensation.pulley.radius, 2);
      const double *q = m.coord_shape;
      double y = q[lv_network_find_coord(&net, "car")];
      /* rounding of the SVD null vector of a well-conditioned matrix */
      if (!test_close(fabs(y), 1.0 / sqrt(M), 1e-10, 0.0))
        fail_msg("%s: car %.15g, expected %.15g", name, fabs(y), 1.0 / sqrt(M));
      assert_close(q[lv_network_find_coord(&net, "counterweight")], -y, 1e-10, 0.0);
      assert_close(in.sheave.radius * q[lv_network_find_coord(&net, "sheave")], ratio_sheave * y,
                   1e-10, 0.0);
      if (in.has_diverting_pulley)
        assert_close(in.diverting_pulley.radius * q[lv_network_find_coord(&net, "diverting pulley")],
                     y, 1e-10, 0.0);
      if (in.has_compensation) {
        assert_close(q[lv_network_find_coord(&net, "tension pulley")], 0.0, 1e-10, 1.0 / sqrt(M));
        assert_close(in.compensation.pulley.radius *
                         q[lv_network_find_coord(&net, "tension pulley rotation")],
                     y, 1e-10, 0.0);
      }
      lv_modal_modes_free(&m);
    }
  }
}

/* ---- the DPM against FE ---------------------------------------------------- */

/* Richardson extrapolation R(n) = (4 f(2n) - f(n)) / 3 of FE removes the h^2
 * term; what is left is O((k h)^4), so R(n) - DPM must fall 16-fold from n to
 * 2n (checked in [10, 22] while above 1e-10: the DPM is the limit, to fourth
 * order) and R(2n) must agree with the DPM to 2e-9, as for the 1:1 and 2:1
 * rigs. Meshes: the lab rigs' lowest 5 modes (to ~300 Hz) with n = 50 (R(100)
 * rest ~1e-10; a 531 Hz 6th mode would leave 2e-9), the realistic lifts'
 * lowest 7 with n = 100 (long spans: R(200) rest up to 8e-10 for the
 * machine-room lift's 150 Hz mode, 3.3e-9 for its 8th at 160 Hz, left out).
 * FE cost grows as the cube of the DOFs (dsbgvx forms Q), hence no finer
 * meshes. */
static void richardson_fourth_order(const lv_network *net, size_t count, int n, double tol) {
  lv_modes d = test_solve_modes(net, LV_MODAL_DPM, 0, count, false);
  lv_modes f[3];
  for (int k = 0; k < 3; k++) f[k] = test_solve_modes(net, LV_MODAL_FE, n << k, count, false);
  for (size_t i = 1; i < count; i++) {
    double r1 = (4.0 * f[1].frequency_hz[i] - f[0].frequency_hz[i]) / 3.0;
    double r2 = (4.0 * f[2].frequency_hz[i] - f[1].frequency_hz[i]) / 3.0;
    double e1 = fabs(r1 / d.frequency_hz[i] - 1), e2 = fabs(r2 / d.frequency_hz[i] - 1);
    if (e2 > tol) fail_msg("mode %zu: Richardson %.15g against the DPM %.15g", i + 1, r2,
                           d.frequency_hz[i]);
    if (e1 > 1e-10 && (e1 / e2 < 10 || e1 / e2 > 22))
      fail_msg("mode %zu: Richardson rest falls %.2f-fold from n = %d to %d", i + 1, e1 / e2, n,
               2 * n);
  }
  for (int k = 0; k < 3; k++) lv_modal_modes_free(&f[k]);
  lv_modal_modes_free(&d);
}

static void test_dpm_against_richardson(void **state) {
  (void)state;
  for (int k = 2; k < N_VARIANTS; k++) {
    lv_installation in = variant(k, NULL);
    const double fr[] = {0.23, 0.71};
    for (int f = 0; f < (k < 6 ? 2 : 1); f++) {
      lv_network net = build_at(&in, at_fraction(&in, fr[f]), NULL);
      if (k < 6) richardson_fourth_order(&net, 5, 50, 2e-9);
      else richardson_fourth_order(&net, 7, 100, 2e-9);
    }
  }
}

/* FE bounds the DPM from above and converges at O(h^2) (observed order in
 * [1.95, 2.05] from N = 20 to 160) on the loop networks, numbered breadth
 * first (src/modal/discrete.c), and on the diverter. */
static void test_fe_converges(void **state) {
  (void)state;
  const int ks[] = {2, 3, 5};
  for (size_t v = 0; v < 3; v++) {
    lv_installation in = variant(ks[v], NULL);
    lv_network net = build_at(&in, at_fraction(&in, 0.37), NULL);
    test_fe_second_order(&net, 7, 20, 160, 0.05);
  }
}

/* Wittrick-Williams: just below the i-th frequency i modes lie lower, just
 * above i + 1: none is missed or counted twice. */
static void test_counts(void **state) {
  (void)state;
  for (int k = 2; k < N_VARIANTS; k++) {
    lv_installation in = variant(k, NULL);
    const double fr[] = {0.1, 0.5, 0.9};
    for (int f = 0; f < 3; f++) {
      lv_network net = build_at(&in, at_fraction(&in, fr[f]), NULL);
      test_counts_step_at_roots(&net, 16);
    }
  }
}

/* ---- limits ---------------------------------------------------------------- */

static void assert_same_spectrum(const lv_network *a, const lv_network *b, size_t count,
                                 double rel) {
  lv_modes ma = test_solve_modes(a, LV_MODAL_DPM, 0, count, false);
  lv_modes mb = test_solve_modes(b, LV_MODAL_DPM, 0, count, false);
  assert_int_equal(ma.n_rigid, mb.n_rigid);
  for (size_t i = ma.n_rigid; i < count; i++)
    if (!test_close(ma.frequency_hz[i], mb.frequency_hz[i], rel, 0.0))
      fail_msg("mode %zu: %.15g Hz against %.15g Hz", i + 1, ma.frequency_hz[i],
               mb.frequency_hz[i]);
  lv_modal_modes_free(&ma), lv_modal_modes_free(&mb);
}

/* A diverting pulley without inertia transmits the rope force unchanged
 * (moment balance), so the rope runs through it as one span: exactly the
 * plain 1:1 network with the counterweight rope lengthened by the span. With
 * I/r^2 = 2e-12 kg against ~100 kg the difference is below 1e-11; 1e-9 here.
 * A tiny span (1 um) as well gives the plain 1:1 network at the same car and
 * counterweight ropes: the span changes the counterweight rope's compliance by
 * 1e-6 / l_w (< 4e-7 here), which bounds the frequency change; 1e-6. */
static void test_massless_diverter(void **state) {
  (void)state;
  lv_installation in = variant(2, NULL);
  in.diverting_pulley.inertia = 1e-14;
  lv_installation plain = in;
  plain.has_diverting_pulley = false;
  const double lcs[] = {1.1, 4.3, 6.6};
  for (int k = 0; k < 3; k++) {
    lv_network a = build_at(&in, lcs[k], NULL), b = build_at(&plain, lcs[k], NULL);
    assert_close(b.spans[0].length, a.spans[0].length + in.diverting_pulley.span, 1e-15, 0.0);
    assert_same_spectrum(&a, &b, 12, 1e-9);
  }
  in.diverting_pulley.span = 1e-6;
  in.rope.length = 8.6 + 1e-6;
  plain = lab11();
  for (int k = 0; k < 3; k++) {
    lv_network a = build_at(&in, lcs[k], NULL), b = build_at(&plain, lcs[k], NULL);
    assert_same_spectrum(&a, &b, 12, 1e-6);
  }
}

/* Network of `in` without its compensation, plus the compensation as ONE span
 * from the car (x down, u = -y_car) to the counterweight (x up, u = +y_cw),
 * written here by hand. */
static lv_network with_one_span(lv_installation in, const lv_position *p) {
  in.has_compensation = false;
  lv_network net;
  lv_error e;
  if (lv_network_build(&in, p, &net, &e) != LV_OK) fail_msg("%s", e.message);
  int car = lv_network_find_coord(&net, "car"), cw = lv_network_find_coord(&net, "counterweight");
  lv_network_add_span(&net, "one", in.compensation.length, in.compensation.axial_stiffness,
                      in.compensation.linear_density, 0.0, lv_span_end_one(car, -1.0),
                      lv_span_end_one(cw, 1.0));
  return net;
}

/* A tension pulley that cannot move (1e12 kg) and has no inertia (1e-14 kg
 * m^2) passes the rope round unchanged: the compensation is then one span of
 * length Lc from the car to the counterweight, whatever the two span lengths.
 * The heavy centre adds one mode near 0 Hz (sqrt(2 EA / (Lc 1e12)) / 2 pi,
 * ~1e-4 Hz), skipped here; the differences are O(1e-12). 1:1, 1:1 with the
 * diverter, and 2:1. */
static void test_fixed_massless_tension_pulley(void **state) {
  (void)state;
  const int ks[] = {3, 4, 5};
  for (int v = 0; v < 3; v++) {
    lv_installation in = variant(ks[v], NULL);
    in.compensation.pulley.mass = 1e12;
    in.compensation.pulley.inertia = 1e-14;
    const double fr[] = {0.15, 0.5, 0.8};
    for (int f = 0; f < 3; f++) {
      lv_position p;
      lv_network a = build_at(&in, at_fraction(&in, fr[f]), &p);
      lv_network b = with_one_span(in, &p);
      lv_modes ma = test_solve_modes(&a, LV_MODAL_DPM, 0, 12, false);
      lv_modes mb = test_solve_modes(&b, LV_MODAL_DPM, 0, 11, false);
      assert_int_equal(ma.n_rigid, 1);
      assert_int_equal(mb.n_rigid, 1);
      assert_true(ma.frequency_hz[1] < 1e-3 && mb.frequency_hz[1] > 1.0);
      for (size_t i = 1; i < 11; i++)
        if (!test_close(ma.frequency_hz[i + 1], mb.frequency_hz[i], 1e-9, 0.0))
          fail_msg("variant %d mode %zu: %.15g against %.15g", ks[v], i + 1, ma.frequency_hz[i + 1],
                   mb.frequency_hz[i]);
      lv_modal_modes_free(&ma), lv_modal_modes_free(&mb);
    }
  }
}

/* The tension pulley on light compensation ropes (1e-12 kg/m) between a car
 * and a counterweight that do not move (1e12 kg): spans k_i = EA / L_i,
 * kinematics u = -y - r phi (car side), y - r phi (counterweight side), so
 *   K = [k1 + k2, r (k1 - k2); r (k1 - k2), r^2 (k1 + k2)], M = diag(m, I),
 *   m I w^4 - (k1 + k2)(m r^2 + I) w^2 + 4 r^2 k1 k2 = 0.
 * Both roots must be natural frequencies of the whole network (to 1e-8; the
 * neglected masses are 1e-12 of the pulley's), and the count must step by one
 * across each. At the level position (L1 = L2) the two decouple: 2k/m, 2k r^2/I. */
static void test_tension_pulley_closed_form(void **state) {
  (void)state;
  const int ks[] = {3, 5};
  for (int v = 0; v < 2; v++) {
    lv_installation in = variant(ks[v], NULL);
    in.compensation.linear_density = 1e-12;
    in.car.mass = in.counterweight.mass = 1e12;
    double lo, hi;
    lv_installation_position_range(&in, &lo, &hi);
    const double fr[] = {0.2, 0.5, 0.85};
    for (int f = 0; f < 3; f++) {
      lv_position p;
      lv_network net = build_at(&in, lo + fr[f] * (hi - lo), &p);
      double L1, L2;
      lv_installation_compensation_spans(&in, &p, &L1, &L2);
      double ea = in.compensation.axial_stiffness, k1 = ea / L1, k2 = ea / L2;
      double m = in.compensation.pulley.mass, I = in.compensation.pulley.inertia;
      double r = in.compensation.pulley.radius;
      double a = m * I, b = (k1 + k2) * (m * r * r + I), c = 4 * r * r * k1 * k2;
      double disc = sqrt(b * b - 4 * a * c);
      double w2[2] = {2 * c / (b + disc), (b + disc) / (2 * a)}; /* no cancellation */
      if (fr[f] == 0.5) { /* level: decoupled */
        assert_close(fmin(w2[0], w2[1]), fmin(2 * k1 / m, 2 * k1 * r * r / I), 1e-12, 0.0);
        assert_close(fmax(w2[0], w2[1]), fmax(2 * k1 / m, 2 * k1 * r * r / I), 1e-12, 0.0);
      }
      lv_modes md = test_solve_modes(&net, LV_MODAL_DPM, 0, 24, false);
      for (int j = 0; j < 2; j++) {
        double fx = sqrt(w2[j]) / (2 * M_PI), best = INFINITY;
        for (size_t i = 1; i < md.n_modes; i++) best = fmin(best, fabs(md.frequency_hz[i] - fx));
        if (best > 1e-8 * fx) fail_msg("variant %d: %.12g Hz not found (nearest off by %.3g)", ks[v], fx, best);
        size_t below, above;
        lv_error e;
        assert_int_equal(lv_modal_dpm_count_below(&net, 2 * M_PI * fx * (1 - 1e-6), &below, &e), LV_OK);
        assert_int_equal(lv_modal_dpm_count_below(&net, 2 * M_PI * fx * (1 + 1e-6), &above, &e), LV_OK);
        assert_int_equal(above, below + 1);
      }
      lv_modal_modes_free(&md);
    }
  }
}

/* Vanishing compensation (1e-12 kg/m ropes, a 1e-9 kg pulley of 1e-14 kg m^2):
 * the ropes end at a pulley that offers no force, so they carry none and the
 * network's modes are those without compensation, to the neglected masses'
 * share (< 1e-10 of the bodies'). The tension pulley's own modes lie far above
 * (sqrt(2 EA / (L m)) ~ 1e7 Hz), beyond the 12 compared. */
static void test_vanishing_compensation(void **state) {
  (void)state;
  const int ks[] = {3, 4, 5};
  for (int v = 0; v < 3; v++) {
    lv_installation in = variant(ks[v], NULL);
    in.compensation.linear_density = 1e-12;
    in.compensation.pulley.mass = 1e-9;
    in.compensation.pulley.inertia = 1e-14;
    lv_installation none = in;
    none.has_compensation = false;
    lv_position p;
    lv_network a = build_at(&in, at_fraction(&in, 0.35), &p);
    lv_network b;
    lv_error e;
    assert_int_equal(lv_network_build(&none, &p, &b, &e), LV_OK);
    assert_same_spectrum(&a, &b, 12, 1e-9);
  }
}

/* ---- refusals ---------------------------------------------------------------- */

static void expect_input(lv_status st, const lv_error *e, const char *key, const char *text) {
  if (st != LV_ERR_INPUT) fail_msg("expected LV_ERR_INPUT, got %d", (int)st);
  if (key) assert_string_equal(e->key, key);
  if (text && !strstr(e->message, text)) fail_msg("'%s' not in: %s", text, e->message);
}

static void test_refusals(void **state) {
  (void)state;
  lv_error e;
  lv_network net;
  /* a diverting pulley on a 2:1 installation (the loader refuses it too) */
  lv_installation in = variant(1, NULL);
  in.has_diverting_pulley = true;
  in.diverting_pulley.radius = 0.065, in.diverting_pulley.inertia = 0.01;
  in.diverting_pulley.span = 0.4;
  lv_position p = {5.5, 5.5};
  expect_input(lv_network_build(&in, &p, &net, &e), &e, "diverting_pulley", "1:1 roping only");
  /* a diverter position must add up to rope.length - span */
  in = variant(2, NULL);
  lv_position wrong = {4.3, 4.7};
  expect_input(lv_network_build(&in, &wrong, &net, &e), &e, NULL,
               "rope.length - diverting_pulley.span = 8.6 m");
  /* compensation: positions where a span would vanish */
  in = variant(4, NULL); /* S = 8.6, Lc = 8: car_rope in (0.3, 8.3) */
  double lo, hi;
  lv_installation_position_range(&in, &lo, &hi);
  assert_close(lo, 0.3, 1e-14, 0.0);
  assert_close(hi, 8.3, 1e-14, 0.0);
  const double bad[] = {0.2, 0.29, 8.31, 8.5};
  for (int k = 0; k < 4; k++) {
    expect_input(lv_position_from_car_rope(&in, bad[k], &p, &e), &e, "car_rope", "(0.3, 8.3) m");
    assert_non_null(strstr(e.message, "compensation.length = 8 m"));
    expect_input(lv_position_from_counterweight_rope(&in, bad[k], &p, &e), &e,
                 "counterweight_rope", "(0.3, 8.3) m");
  }
  assert_int_equal(lv_position_from_car_rope(&in, 0.31, &p, &e), LV_OK);
  lv_position edge = {0.2, 8.4};
  expect_input(lv_network_build(&in, &edge, &net, &e), &e, "compensation.length",
               "must exceed |car_rope - counterweight_rope| = 8.2 m");
  /* 2:1 likewise: l1 + l2 = 11, Lc = 10 */
  in = variant(5, NULL);
  lv_position edge21 = {10.6, 0.4};
  expect_input(lv_network_build(&in, &edge21, &net, &e), &e, "compensation.length", "10.2 m");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_heights_paths_dampers),
      cmocka_unit_test(test_names_and_order),
      cmocka_unit_test(test_rigid_body_mode),
      cmocka_unit_test(test_dpm_against_richardson),
      cmocka_unit_test(test_fe_converges),
      cmocka_unit_test(test_counts),
      cmocka_unit_test(test_massless_diverter),
      cmocka_unit_test(test_fixed_massless_tension_pulley),
      cmocka_unit_test(test_tension_pulley_closed_form),
      cmocka_unit_test(test_vanishing_compensation),
      cmocka_unit_test(test_refusals),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
