/* Installation model: the validated, SI-unit description of one lift, loaded
 * from an installation file (YAML, keys fixed by docs/interfaces.md) or taken
 * from the built-in default (the 1:1 laboratory rig of the reference thesis).
 *
 * Everything here is plain data. Loading validates completely: once
 * lv_installation_load returns LV_OK every field is finite and physical, so
 * the solvers need not check again. */
#ifndef LIFTVIB_MODEL_H
#define LIFTVIB_MODEL_H

#include <stdbool.h>
#include <stddef.h>

#include "liftvib/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { LV_ROPING_1TO1 = 1, LV_ROPING_2TO1 = 2 } lv_roping;

typedef struct {
  double radius;  /* m */
  double inertia; /* kg m^2 */
} lv_pulley;

typedef struct {
  double mass;      /* kg */
  bool has_pulley;  /* 2:1 only (required there) */
  lv_pulley pulley;
} lv_suspended;

typedef enum { LV_RIPPLE_ELECTRICAL, LV_RIPPLE_MECHANICAL } lv_ripple_reference;

/* One torque harmonic: tau = A * sin(order * theta_ref + phase), with
 * A = amplitude (N m) or A = per_ampere * i_q (N m/A), theta_ref the
 * electrical angle (p * theta_m) or the shaft angle theta_m. */
typedef struct {
  double order;
  lv_ripple_reference reference;
  bool proportional_to_iq; /* true: per_ampere given; false: amplitude given */
  double amplitude;        /* N m, when !proportional_to_iq */
  double per_ampere;       /* N m/A, when proportional_to_iq */
  double phase;            /* rad */
} lv_ripple_term;

#define LV_RIDE_LIMIT_COUNT 12 /* ride_limits: lv_ride_limit_names */
#define LV_RIPPLE_MAX 64

/* Defaults of optional keys (docs/installation-file.md). */
#define LV_GRAVITY_DEFAULT 9.81     /* m/s^2 */
#define LV_TRAVEL_DWELL_DEFAULT 0.5 /* s */
/* damping.modal_modes: the lowest elastic modes that carry the modal ratio
 * (docs/model-damping.md). 4: all elastic modes of the 5-DOF LPM (N = 1) and
 * of the DPM with up to 5 modes. */
#define LV_DAMPING_MODAL_MODES_DEFAULT 4
#define LV_DAMPING_MODAL_MODES_MAX 10000

typedef struct {
  char name[256];
  lv_roping roping;
  double gravity; /* m/s^2, default 9.81 */

  struct {
    double linear_density;  /* kg/m, all parallel ropes together */
    double axial_stiffness; /* EA, N, all parallel ropes together */
    double length;          /* m, total between the two terminations */
  } rope;

  lv_suspended car;
  lv_suspended counterweight;

  struct {
    double radius;               /* m */
    double inertia;              /* kg m^2, all that turns with the sheave */
    double height_above_anchors; /* m, 2:1 only */
  } sheave;

  /* Diverting (deflector) pulley between the traction sheave and the
   * counterweight, 1:1 only (docs/model-reevings.md). */
  bool has_diverting_pulley;
  struct {
    double radius;  /* m */
    double inertia; /* kg m^2 */
    double span;    /* m, rope span from the traction sheave to the diverting pulley */
  } diverting_pulley;

  /* Compensation ropes hanging from the car and the counterweight round a
   * tension pulley in the pit, 1:1 or 2:1 (docs/model-reevings.md). */
  bool has_compensation;
  struct {
    double linear_density;  /* kg/m, all parallel compensation ropes together */
    double axial_stiffness; /* EA, N, all parallel compensation ropes together */
    double length;          /* m, between the car and counterweight terminations */
    struct {
      double mass;    /* kg, pulley and its guided frame */
      double radius;  /* m */
      double inertia; /* kg m^2 */
    } pulley;
  } compensation;

  struct {
    double modal_ratio;          /* DPM modal damping ratio, - */
    double car_guides;           /* kg/s */
    double counterweight_guides; /* kg/s */
    double sheave;               /* kg/s at the sheave rim */
    double diverting_pulley;     /* kg/s at the diverting pulley's rim */
    double compensation_pulley;  /* kg/s on the tension pulley's vertical motion */
    /* constant (Coulomb) running resistance of the guide shoes or rollers, N, smoothed near
     * zero speed: lv_guide_friction_force (docs/model-damping.md, "Guide friction") */
    double car_guide_friction;           /* N */
    double counterweight_guide_friction; /* N */
    int modal_modes;             /* lowest elastic modes that carry modal_ratio (both travel
                                    models, docs/model-damping.md); 0 = the default */
  } damping;

  bool has_motor;
  struct {
    int pole_pairs;
    int slots;              /* 0 when not given */
    double resistance;      /* ohm */
    double inductance_d;    /* H */
    double inductance_q;    /* H */
    double torque_constant; /* N m/A (derived from flux when only that is given) */
    double flux_linkage_rms;/* Wb rms (derived from torque constant when only that is given) */
    bool torque_constant_given;
    bool flux_linkage_given;
    double dc_link_voltage; /* V; 0 = no voltage limit */
  } motor;

  bool has_control;
  struct {
    double speed_bandwidth;   /* Hz; used when explicit gains absent */
    double current_bandwidth; /* Hz */
    bool speed_gains_given, current_gains_given;
    double speed_kp, speed_ki;     /* N m s/rad, N m/rad */
    double current_kp, current_ki; /* V/A, V/(A s) */
    double sample_rate;            /* Hz; 0 = continuous-time */
  } control;

  size_t n_ripple;
  lv_ripple_term ripple[LV_RIPPLE_MAX];

  bool has_travel;
  struct {
    double from_car_rope; /* m */
    double to_car_rope;   /* m */
    double speed;         /* m/s, car speed at the constant-speed stage */
    double acceleration;  /* m/s^2 */
    double jerk;          /* m/s^3 */
    double dwell;         /* s */
  } travel;

  /* Ride-quality limits (the optional ride_limits block), indexed as lv_ride_limit_names;
   * 0: no limit (a limit must be > 0). SI units of the ride JSON field (m/s^2, m/s^3, m/s, s). */
  double ride_limits[LV_RIDE_LIMIT_COUNT];

  /* Warnings found while loading (e.g. torque constant and flux disagree).
   * Not errors: the CLI prints them to stderr. */
  size_t n_warnings;
  char warnings[8][512];
} lv_installation;

/* Fills inst with the built-in default: the 1:1 laboratory rig of the
 * reference thesis (car 70.5 kg; values of docs/model-notes section 2). */
void lv_installation_default(lv_installation *inst);

/* Loads and validates an installation file. On failure err names the file,
 * line, key and valid range and LV_ERR_INPUT (or LV_ERR_IO when the file
 * cannot be opened or read) is returned; *inst is then left unchanged. */
/* The ride-quality values a limit can be set on: the fields of the ride JSON
 * (lv_ride_result_json), in this order. */
extern const char *const lv_ride_limit_names[LV_RIDE_LIMIT_COUNT];
/* Index of a limit name: the JSON field name, or for the vibration fields the name without
 * "vibration_" (a95_pk_pk = vibration_a95_pk_pk); -1 when unknown. */
int lv_ride_limit_index(const char *name);

/* Speed below which the guide friction is smoothed (m/s): F(v) = F0 tanh(v / v_s). Small
 * against any travel speed (at 0.1 m/s the force is within 1e-4 of F0), large enough that the
 * slope F0 / v_s at rest stays a mild damper (300 N: 3e4 kg/s, c / m ~ 25 1/s on a 1.2 t car). */
#define LV_GUIDE_FRICTION_SPEED 0.01

/* The guide friction force of a body moving at v (m/s) with constant running resistance f0 (N):
 * f0 tanh(v / LV_GUIDE_FRICTION_SPEED), opposing the motion (the caller subtracts it). Its power
 * F(v) v >= 0 is dissipated. The one definition used by every travel model. */
double lv_guide_friction_force(double f0, double v);

/* Viscous guide drag (c_car + c_cw) v at the travel block's rated speed over the static
 * out-of-balance force |m_car - m_cw| g of the bodies (rope weight left out: it changes along
 * the travel). NaN without a travel block, infinite for balanced bodies. `check` warns above
 * LV_GUIDE_DRAG_WARN_FRACTION: real guide shoes and rollers resist with a roughly constant force
 * (damping.*_guide_friction), and a large viscous guide damper then stands for friction it
 * overstates at speed. The lab rig's identified dampers give 0.32. */
#define LV_GUIDE_DRAG_WARN_FRACTION 0.5
double lv_installation_guide_drag_ratio(const lv_installation *inst);

lv_status lv_installation_load(const char *path, lv_installation *inst, lv_error *err);

/* Same, from a YAML text in memory; `name` is used as the file name in messages. */
lv_status lv_installation_load_string(const char *yaml, size_t len, const char *name,
                                      lv_installation *inst, lv_error *err);

/* The installation as YAML text (malloc'ed, NUL-terminated) in the keys of the
 * installation file, numbers with 17 digits: loading it gives back the same
 * values. lv_installation_default_yaml: that of the built-in default. */
lv_status lv_installation_write_yaml(const lv_installation *inst, char **text, size_t *len,
                                     lv_error *err);
lv_status lv_installation_default_yaml(char **text, size_t *len, lv_error *err);

/* Rope lengths at a position. For 1:1: car_rope = l_c, counterweight_rope =
 * l_w = rope.length - l_c (with a diverting pulley: l_w = rope.length -
 * diverting_pulley.span - l_c, the vertical counterweight span). For 2:1:
 * car_rope = l1, counterweight_rope = l2 with l1 + l2 given by
 * lv_installation_hoist_sum. */
typedef struct {
  double car_rope;
  double counterweight_rope;
} lv_position;

/* Sum of the two position-defining rope lengths. 1:1: rope.length (minus
 * diverting_pulley.span with a diverting pulley). 2:1:
 * (rope.length - 2 * sheave.height_above_anchors) / 2, from the rope path
 * anchor -l1- car pulley -(l1+h)- sheave -(l2+h)- cw pulley -l2- anchor with
 * wrap arcs neglected (docs/installation-file.md). */
double lv_installation_hoist_sum(const lv_installation *inst);

/* The open interval (*lo, *hi) of valid car_rope (and, symmetrically,
 * counterweight_rope) values: (0, hoist sum), narrowed with compensation ropes
 * to where both compensation spans are > 0, |car_rope - counterweight_rope| <
 * compensation.length, i.e. ((S - Lc) / 2, (S + Lc) / 2) with S the hoist sum. */
void lv_installation_position_range(const lv_installation *inst, double *lo, double *hi);

/* Lengths of the two compensation spans at a position (car to tension pulley,
 * tension pulley to counterweight), m: (Lc + counterweight_rope - car_rope) / 2
 * and (Lc + car_rope - counterweight_rope) / 2. Meaningful only with
 * has_compensation. */
void lv_installation_compensation_spans(const lv_installation *inst, const lv_position *pos,
                                        double *car_side, double *counterweight_side);

/* Builds a position from the car-side or the counterweight-side length,
 * rejecting lengths outside the open interval lv_installation_position_range
 * ((0, hoist sum) without compensation) with LV_ERR_INPUT; err->key is
 * "car_rope" or "counterweight_rope". */
lv_status lv_position_from_car_rope(const lv_installation *inst, double car_rope,
                                    lv_position *pos, lv_error *err);
lv_status lv_position_from_counterweight_rope(const lv_installation *inst, double cw_rope,
                                              lv_position *pos, lv_error *err);

/* 1:1 roping with the hoist rope alone (no diverting pulley, no compensation
 * ropes): the reeving the DPM travel covers. */
bool lv_installation_is_plain_1to1(const lv_installation *inst);

/* Equivalent translational mass of the sheave, I / r^2 (kg). */
double lv_installation_sheave_mass(const lv_installation *inst);

/* "1:1" / "2:1", and "electrical" / "mechanical": the file spellings. */
const char *lv_installation_roping_str(lv_roping roping);
const char *lv_installation_ripple_reference_str(lv_ripple_reference ref);

#ifdef __cplusplus
}
#endif
#endif
