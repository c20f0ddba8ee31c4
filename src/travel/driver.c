/* The travel loop of the runner (driver.h): runs an integrator of integrator.c from rest to the end of the
 * travel, stopping at the profile's segment boundaries and at the discrete
 * controller's samples, and samples the outputs on a uniform grid by dense
 * output, so the output rate never shrinks the step (docs/model-travel.md,
 * section 9). */
#include <math.h>
#include <string.h>

#include "driver.h"

/* Step cap of the explicit method: inside its stability region for the
 * fastest undamped mode (on the imaginary axis) and for the current loop
 * (real pole -kp / L = -2 pi f_c, plus 20 %). Without the cap the error test
 * alone holds the step near the limit, but at rest the step grows past it
 * and the undamped mode grows from rounding until the test notices:
 * observed as bursts of 2e-4 m/s^2 in the final dwell.
 *
 * hw <= 2 on the fastest mode (half the table's limit on the imaginary
 * axis): at the computed boundary (4.0 for this table) rounding noise at
 * rest grew to 5e-5 m/s^2 (the error estimator of the embedded pair loses
 * control there); at hw <= 2 rest stays at 1e-14 and no step is rejected. */
#define ERK_MARGIN 2.0
#define ERK_CURRENT_MARGIN 1.2
double trv_erk_step_cap(double w_max, const lv_drive_params *par) {
  double lam = 0.0;
  if (par->inductance_d > 0.0) lam = fmax(lam, par->current_kp_d / par->inductance_d);
  if (par->inductance_q > 0.0) lam = fmax(lam, par->current_kp_q / par->inductance_q);
  double yi, xr;
  trv_erk_stability(&yi, &xr);
  double h = LV_TRAVEL_MAX_STEP;
  if (w_max > 0.0 && yi > 0.0) h = fmin(h, yi / (ERK_MARGIN * w_max));
  if (lam > 0.0 && xr > 0.0) h = fmin(h, xr / (ERK_CURRENT_MARGIN * lam));
  return h;
}

lv_status trv_output_grid(const char *name, double t_total, double rate, trv_grid *g,
                          lv_error *err) {
  const size_t n = (size_t)floor(t_total * rate + 1e-9) + 1;
  if (n < 2 || n > (size_t)1 << 31)
    return lv_error_set(err, LV_ERR_INPUT, "%s: %g s at %g Hz gives %zu samples", name, t_total,
                        rate, n);
  g->rate = rate;
  g->n = n;
  g->t_end = (double)(n - 1) / rate;
  return LV_OK;
}

void trv_drive_inputs(const trv_drive_link *d, double t, const double *y, lv_drive_input *in,
                      lv_drive_car_motion *mo) {
  lv_drive_state_from_array(d->par, y + 2 * d->nd, d->st);
  lv_drive_profile_car(d->prof, t, mo);
  *in = (lv_drive_input){0};
  in->t = t;
  in->theta_m = y[d->sheave] / d->radius;
  in->omega_m = y[d->nd + d->sheave] / d->radius;
  in->omega_ref = mo->speed * d->spc;
}

/* Discrete controller sample at (t, y): new holds from the measured
 * rotation and the reference, written back into y's drive states. */
static void controller_sample(const trv_drive_link *d, double t, double *y) {
  lv_drive_car_motion mo;
  lv_drive_input in;
  trv_drive_inputs(d, t, y, &in, &mo);
  lv_drive_sample(d->par, d->st, &in);
  lv_drive_state_to_array(d->par, d->st, y + 2 * d->nd);
}

lv_status trv_run_integrate(const trv_run *r, lv_travel_result *res, lv_error *err) {
  const char *name = r->ode.name;
  const trv_drive_link *d = &r->drive;
  const double ts = d->par->sample_period, t_end = r->grid.t_end;
  const size_t n_out = r->grid.n;
  if (ts > 0.0) {
    /* the first controller sample, at rest: the held outputs at t = 0 */
    lv_drive_input in = {0};
    lv_drive_sample(d->par, d->st, &in);
    lv_drive_state_to_array(d->par, d->st, r->y0 + 2 * d->nd);
  }
  trv_integ ig;
  lv_status st = trv_integ_create(&ig, r->kind, r->max_order, r->h_max, &r->ode, r->y0, 0.0,
                                  r->rtol, r->atol, err);
  if (st != LV_OK) {
    trv_integ_free(&ig);
    return st;
  }
  trv_energy_track et;
  memset(&et, 0, sizeof et);
  size_t k_out = 0, k_samp = ts > 0.0 ? 1 : 0, k_seg = 0, k_told = 0;
  double t = 0.0;
  r->record(r->ode.user, 0.0, r->y0, NULL, res, k_out++, &et);
  /* The integration stops at the profile's segment boundaries, where the
   * jerk of the reference jumps, and at the discrete controller's sample
   * instants, where the held outputs jump. Stopping at the start of motion
   * also keeps the step, grown huge while the lift rests in exact
   * equilibrium, from jumping over it. The multistep BDF restarts at every
   * stop (its history straddles the jump); the one-step ERK only where the
   * right-hand side itself jumps (controller samples): at a jerk jump the
   * right-hand side is continuous, and a step that ends there is exact. The
   * one-step DIRK likewise (its "restart" at a sample only refreshes the
   * dense output's slope, integrator.c). */
  const bool restart_at_segments =
      r->kind != LV_TRAVEL_INTEGRATOR_ERK && r->kind != LV_TRAVEL_INTEGRATOR_DIRK_STRUCT &&
      r->kind != LV_TRAVEL_INTEGRATOR_DIRK;
  const double *t_seg = d->prof->t_seg;
  for (;;) {
    /* next stop: segment boundary, sample instant or the end */
    while (k_seg < 8 && t_seg[k_seg] <= t * (1.0 + 1e-14) + 1e-12) k_seg++;
    double t_stop = t_end;
    bool is_sample = false;
    if (k_seg < 8 && t_seg[k_seg] < t_stop) t_stop = t_seg[k_seg];
    if (ts > 0.0 && ts * (double)k_samp <= t_stop) {
      t_stop = ts * (double)k_samp;
      is_sample = true;
    }
    int at_stop = 0;
    while (!at_stop) {
      int flag = trv_integ_step(&ig, t_stop, &t, &at_stop);
      if (flag < 0) {
        st = lv_error_set(err, LV_ERR_NUMERIC, "%s: %s failed (flag %d: %s) at t = %.9g s", name,
                          lv_travel_integrator_name((lv_travel_integrator)r->kind), flag,
                          trv_integ_flag_name(&ig, flag), t);
        goto done;
      }
      while (k_out < n_out) {
        const double tk = (k_out + 1 == n_out) ? t_end : (double)k_out / r->grid.rate;
        if (tk > t) break;
        if (trv_integ_dky(&ig, tk, 0) != 0 ||
            (r->dense_derivative && trv_integ_dky(&ig, tk, 1) != 0)) {
          st = lv_error_set(err, LV_ERR_NUMERIC, "%s: dense output failed at t = %g", name, tk);
          goto done;
        }
        r->record(r->ode.user, tk, N_VGetArrayPointer(ig.yout),
                  r->dense_derivative ? N_VGetArrayPointer(ig.ydout) : NULL, res, k_out++, &et);
      }
      if (r->progress && k_out != k_told) { /* the caller throttles what it shows */
        k_told = k_out;
        r->progress(r->progress_ctx, (double)k_out / (double)n_out);
      }
    }
    if (k_out >= n_out || t >= t_end) break;
    if (is_sample) {
      /* discrete controller sample: new holds, integrators step */
      controller_sample(d, t, N_VGetArrayPointer(ig.y));
      k_samp++;
    }
    if (is_sample || restart_at_segments) {
      trv_integ_stats(&ig, &res->summary);
      if (trv_integ_restart(&ig, t) != 0) {
        st = lv_error_set(err, LV_ERR_NUMERIC, "%s: integrator restart failed at t = %g", name, t);
        goto done;
      }
    }
  }
  if (k_out < n_out) {
    st = lv_error_set(err, LV_ERR_NUMERIC, "%s: %zu of %zu samples written", name, k_out, n_out);
    goto done;
  }
  trv_summarise(res, &et);
  trv_integ_stats(&ig, &res->summary);
  res->summary.n_states = r->ode.ny;
  res->restarts = (size_t)ig.n_restarts;
done:
  trv_integ_free(&ig);
  return st;
}
