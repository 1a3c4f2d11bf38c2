/* pk_robot.h - one const parameter struct per robot (Go1, Aliengo).
 * Every geometric, limit and gain number the firmware uses lives here; values and their sources are
 * in firmware/core/robots/<robot>.c.
 *
 * The struct is generated from one field list, PK_ROBOT_FIELDS, which also lets the
 * environment library export every field by name to Python (pke_robot_field_*), so the two
 * never disagree on names, sizes or values. */
#ifndef PK_ROBOT_H
#define PK_ROBOT_H

#include "pk_types.h"

typedef struct {
    float kp, kd;
} pk_gain_t;

/* Element kinds of a field: the C type of one element and how it is exported. */
#define PK_ROBOT_CTYPE_str  const char *
#define PK_ROBOT_CTYPE_f32  float
#define PK_ROBOT_CTYPE_i32  int
#define PK_ROBOT_CTYPE_gain pk_gain_t      /* exported as 2 floats: kp, kd */

/* X(kind, name, dims, count, unit): one member `kind name dims;` of pk_robot_t, in declaration
 * order; count = number of exported scalars (floats for f32 and gain, ints for i32, 1 string
 * for str); unit: SI unit of the values ("-" dimensionless).  Joint-type triples are
 * (hip, thigh, calf); 12-arrays are FR FL RR RL x hip thigh calf; base frame: x forward,
 * y left, z up. */
#define PK_ROBOT_FIELDS(X) \
    X(str, name, , 1, "-") \
    /* --- mass and geometry --- */ \
    X(f32, mass, , 1, "kg")   /* total mass for gravity compensation */ \
    X(f32, com_offset, [3], 3, "m")    /* whole-body CoM in the base frame at the stand pose */ \
    X(f32, hip_pos, [PK_NUM_LEGS][3], 12, "m")    /* abduction joint origin in the base frame */ \
    X(f32, hip_offset, , 1, "m")    /* abduction -> thigh lateral offset, magnitude (sign: +y left legs) */ \
    X(f32, thigh_len, , 1, "m")    /* hip pitch axis -> knee */ \
    X(f32, calf_len, , 1, "m")    /* knee -> foot centre */ \
    X(f32, foot_radius, , 1, "m") \
    /* --- joint limits per joint type (hip, thigh, calf) --- */ \
    X(f32, q_min, [3], 3, "rad") \
    X(f32, q_max, [3], 3, "rad") \
    X(f32, dq_max, [3], 3, "rad/s") \
    X(f32, tau_max, [3], 3, "N m") \
    /* --- poses (12-arrays) --- */ \
    X(f32, q_stand, [PK_NUM_JOINTS], 12, "rad")  /* standing = touchdown pose */ \
    X(f32, q_retract, [PK_NUM_JOINTS], 12, "rad")  /* flight retraction pose */ \
    X(f32, stand_height, , 1, "m")    /* base origin height above the support at q_stand */ \
    /* --- gains per phase (kp [N m/rad], kd [N m s/rad]) --- */ \
    X(gain, gain_stand, , 2, "N m/rad, N m s/rad") \
    X(gain, gain_thrust, , 2, "N m/rad, N m s/rad") \
    X(gain, gain_flight, , 2, "N m/rad, N m s/rad") \
    X(gain, gain_liftoff, , 2, "N m/rad, N m s/rad") /* the first PK_LIFTOFF_BRAKE_T of the flight */ \
    X(gain, gain_landing, , 2, "N m/rad, N m s/rad") \
    X(gain, gain_damping, , 2, "N m/rad, N m s/rad") \
    /* --- detection --- */ \
    X(f32, touchdown_force, , 1, "N")    /* per-foot normal force threshold */ \
    X(i32, touchdown_debounce, , 1, "tick") /* consecutive ticks above threshold */ \
    X(f32, liftoff_force, , 1, "N")    /* per-foot force below which a foot is unloaded */ \
    /* --- workspace: "singularity box" of the CoM during thrust, relative to the start support --- */ \
    X(f32, ws_xy_max, , 1, "m")    /* |x|, |y| of the base from its start */ \
    X(f32, ws_z_min, , 1, "m")    /* base height above the start support */ \
    X(f32, ws_z_max, , 1, "m") \
    X(f32, leg_reach_min, , 1, "m")    /* hip(thigh axis) -> foot distance */ \
    X(f32, leg_reach_max, , 1, "m") \
    /* --- action ranges, physical (pk_action_index_t order) --- */ \
    X(f32, action_min, [PK_ACTION_DIM], 13, "SI") \
    X(f32, action_max, [PK_ACTION_DIM], 13, "SI") \
    /* --- jump envelope accepted by command validation (heading frame: dx dy dz [m], angles [rad]) --- */ \
    X(f32, target_min, [6], 6, "m, rad") \
    X(f32, target_max, [6], 6, "m, rad") \
    X(f32, max_liftoff_speed, , 1, "m/s") /* feasibility: planned |v_lo| above this is rejected */ \
    X(i32, touchdown_min_feet, , 1, "-") /* touchdown = this many feet loaded (debounced) after apex */ \
    X(f32, knee_clearance, , 1, "m") /* predictive check: knee centre above the support by this */ \
    X(f32, torque_margin, , 1, "-") /* predictive check: reject above margin x torque envelope */ \
    X(f32, check_q_margin, [3], 3, \
      "rad") /* predictive check: planned joints this far inside their limits, per joint type */ \
    X(f32, check_dq_frac, , 1, "-") /* predictive check: saturated motors reach this x dq_max */ \
    X(f32, plan_dq_frac, , 1, \
      "-") /* predictive check: a plan faster than this x dq_max is flown stretched to it */ \
    X(f32, step_margin, , 1, \
      "m") /* down jumps: the start platform may reach this far beyond the start feet ... */ \
    X(f32, step_clear, , 1, "m") /* ... and no foot may come closer than this to its top */ \
    /* --- landing balance: the stance feed-forward also damps the trunk after touchdown --- */ \
    X(f32, land_kv, , 1, "1/s") /* CoM velocity gain: F += -m kv v */ \
    X(f32, land_kw, , 1, "N m s/rad") /* angular rate gain: M += -kw w */ \
    /* --- predictive check at the planned lift-off: each joint's stopping point                 \
     * q + dq |dq| / (2 stop_acc) must lie check_q_margin inside its limits --- */ \
    X(f32, stop_acc, [3], 3, \
      "rad/s^2") /* braking of an unloaded joint under the flight gains, per joint type */ \
    X(i32, land_min_feet, , 1, \
      "-") /* landing balance split on this many loaded feet: 3, or 2 for the least-squares two-foot split (docs/controller.md) */ \
    X(f32, housing_radius, , 1, \
      "m") /* thigh motor housing (cylinder about y at the thigh joint) radius: step-up check during thrust */ \
    X(f32, trunk_half, [3], 3, \
      "m") /* trunk box half extents (x, y, z) about the base origin: check clearance */ \
    X(f32, retime_t_min, , 1, \
      "s") /* planning: a crouch below the base-height floor is retimed, its Bezier down to this long (0: never; docs/check.md) */

#define PK_ROBOT_MEMBER_(kind, name, dims, count, unit) PK_ROBOT_CTYPE_##kind name dims;

typedef struct {
    PK_ROBOT_FIELDS(PK_ROBOT_MEMBER_)
} pk_robot_t;

extern const pk_robot_t pk_robot_go1;
extern const pk_robot_t pk_robot_aliengo;

#endif
