/* The built-in installation: the 1:1 laboratory rig of the reference thesis
 * (chapters 4-6; docs/model-notes section 2). examples/lab-1to1.yaml holds
 * exactly the same values with their sources; a test compares the two field
 * by field, so change both together. */
#include <string.h>

#include "liftvib/model.h"

void lv_installation_default(lv_installation *in) {
  memset(in, 0, sizeof *in);
  strcpy(in->name, "Laboratory rig, 1:1 roping");
  in->roping = LV_ROPING_1TO1;
  in->gravity = 9.81;

  in->rope.linear_density = 0.095;
  in->rope.axial_stiffness = 1.0e6;
  in->rope.length = 8.6;
  in->car.mass = 70.5;
  in->counterweight.mass = 33.0;
  in->sheave.radius = 0.065;
  in->sheave.inertia = 0.3385;

  in->damping.modal_ratio = 0.036;
  in->damping.car_guides = 148;
  in->damping.counterweight_guides = 148;
  in->damping.sheave = 3.0;
  in->damping.modal_modes = LV_DAMPING_MODAL_MODES_DEFAULT;

  in->has_motor = true;
  in->motor.pole_pairs = 6;
  in->motor.slots = 72;
  in->motor.resistance = 0.33;
  in->motor.inductance_d = 8.5e-3;
  in->motor.inductance_q = 11.7e-3;
  /* Both given in the thesis; they agree within 1.2 % (1.5*6*sqrt(2)*0.83 =
   * 10.56), below the 2 % warning threshold. The torque constant is used. */
  in->motor.torque_constant = 10.44;
  in->motor.flux_linkage_rms = 0.83;
  in->motor.torque_constant_given = true;
  in->motor.flux_linkage_given = true;
  in->motor.dc_link_voltage = 540;

  in->has_control = true;
  in->control.speed_bandwidth = 5.0;
  in->control.current_bandwidth = 500.0;
  in->control.sample_rate = 0;

  /* The ripple measured on the rig at constant speed (model-notes s. 2),
   * not the FEA constants: those are what the rig's car actually saw. */
  static const struct {
    double order;
    lv_ripple_reference ref;
    double amplitude;
  } measured[] = {
      {1, LV_RIPPLE_MECHANICAL, 2.0}, /* shaft imbalance */
      {1, LV_RIPPLE_ELECTRICAL, 0.3},
      {2, LV_RIPPLE_ELECTRICAL, 3.5}, /* radial force */
      {6, LV_RIPPLE_ELECTRICAL, 0.3},
      {12, LV_RIPPLE_ELECTRICAL, 0.5},
  };
  in->n_ripple = sizeof measured / sizeof measured[0];
  for (size_t i = 0; i < in->n_ripple; i++) {
    in->ripple[i].order = measured[i].order;
    in->ripple[i].reference = measured[i].ref;
    in->ripple[i].proportional_to_iq = false;
    in->ripple[i].amplitude = measured[i].amplitude;
    in->ripple[i].phase = 0;
  }

  in->has_travel = true;
  in->travel.from_car_rope = 6.6;
  in->travel.to_car_rope = 2.1;
  in->travel.speed = 0.4;
  in->travel.acceleration = 0.5;
  in->travel.jerk = 1.0;
  in->travel.dwell = 0.5;
}
