/* pk_robot.h - one const parameter struct per robot (Go1, Aliengo).
 * Every geometric, limit and gain number the firmware uses lives here; values come from
 * ../shared/facts/go1_aliengo_facts.md (see firmware/core/robots/). */
#ifndef PK_ROBOT_H
#define PK_ROBOT_H

#include "pk_types.h"

typedef struct { float kp, kd; } pk_gain_t;

typedef struct {
    const char *name;
    /* --- mass and geometry (base frame: x forward, y left, z up) --- */
    float mass;                        /* total mass used for gravity compensation [kg] */
    float com_offset[3];               /* whole-body CoM in the base frame at the stand pose [m] */
    float hip_pos[PK_NUM_LEGS][3];     /* abduction joint origin in the base frame [m] */
    float hip_offset;                  /* abduction -> thigh lateral offset, magnitude [m] (sign: +y left legs) */
    float thigh_len;                   /* hip pitch axis -> knee [m] */
    float calf_len;                    /* knee -> foot centre [m] */
    float foot_radius;                 /* [m] */
    /* --- joint limits per joint type (hip, thigh, calf) --- */
    float q_min[3], q_max[3];          /* [rad] */
    float dq_max[3];                   /* [rad/s] */
    float tau_max[3];                  /* [N m] */
    /* --- poses (12-arrays, joint order FR FL RR RL x hip thigh calf) --- */
    float q_stand[PK_NUM_JOINTS];      /* standing = touchdown pose */
    float q_retract[PK_NUM_JOINTS];    /* flight retraction pose */
    float stand_height;                /* base origin height above the support at q_stand [m] */
    /* --- gains per phase --- */
    pk_gain_t gain_stand, gain_thrust, gain_flight, gain_landing, gain_damping;
    /* --- detection --- */
    float touchdown_force;             /* per-foot normal force threshold [N] */
    int   touchdown_debounce;          /* consecutive ticks above threshold */
    float liftoff_force;               /* per-foot force below which a foot is unloaded [N] */
    /* --- workspace: "singularity box" of the CoM during thrust, relative to the start support --- */
    float ws_xy_max;                   /* |x|, |y| of the base from its start [m] */
    float ws_z_min, ws_z_max;          /* base height above the start support [m] */
    float leg_reach_min, leg_reach_max;/* hip(thigh axis) -> foot distance [m] */
    /* --- action ranges, physical (SPEC 5) --- */
    float action_min[PK_ACTION_DIM], action_max[PK_ACTION_DIM];
    /* --- jump envelope accepted by command validation (heading frame) --- */
    float target_min[6], target_max[6];
    float max_liftoff_speed;           /* feasibility: planned |v_lo| above this is rejected [m/s] */
    int   touchdown_min_feet;          /* touchdown = this many feet loaded (debounced) after apex */
    float knee_clearance;              /* predictive check: knee centre above the support by this [m] */
    float torque_margin;               /* predictive check: reject above margin x torque envelope */
    float check_q_margin;              /* predictive check: planned joints this far inside their limits [rad] */
    float check_dq_frac;               /* predictive check: planned joint speeds <= this x dq_max */
    float shorten_dq_frac;             /* ... the same for a shortened plan (pk_jump_cmd_t.max_shorten) */
    float step_margin;                 /* down jumps: the start platform may reach this far beyond the
                                        * start feet [m] ... */
    float step_clear;                  /* ... and no foot may come closer than this to its top [m] */
    /* --- landing balance: the stance feed-forward also damps the trunk after touchdown --- */
    float land_kv;                     /* CoM velocity gain: F += -m kv v [1/s] */
    float land_kw;                     /* angular rate gain: M += -kw w [N m s/rad] */
    /* --- predictive check at the planned lift-off: each joint's stopping point
     * q + dq |dq| / (2 stop_acc) must lie check_q_margin inside its limits --- */
    float stop_acc[3];                 /* braking of an unloaded joint under the flight gains,
                                        * per joint type (hip, thigh, calf) [rad/s^2] */
    int   land_min_feet;               /* landing balance split on this many loaded feet: 3, or 2
                                        * for the least-squares two-foot split (docs/training.md) */
    float housing_radius;              /* thigh motor housing (cylinder about y at the thigh joint)
                                        * radius: step-up check during thrust [m] */
} pk_robot_t;

extern const pk_robot_t pk_robot_go1;
extern const pk_robot_t pk_robot_aliengo;

#endif
