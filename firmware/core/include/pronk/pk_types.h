/* pk_types.h - plain I/O structs of the firmware core (no LCM dependency).
 * They mirror msgs/low_state_t.lcm and msgs/low_cmd_t.lcm field for field (tables:
 * msgs/pronk_fields.h); msgs/pronk_wire.c copies between them.  Joint order and units:
 * msgs/pronk_channels.h. */
#ifndef PK_TYPES_H
#define PK_TYPES_H

#include <stdint.h>
#include "pronk_channels.h"          /* msgs/ is an include root (FW_INC) */

#define PK_NUM_LEGS   PRONK_NUM_LEGS
#define PK_NUM_JOINTS PRONK_NUM_JOINTS
#define PK_DT         0.001f            /* controller period [s] = 1 tick */
#define PK_G          9.81f             /* gravity [m/s^2] */
#define PK_PI         3.14159265358979f /* M_PI is not strict C99 */

typedef struct {
    int64_t tick;
    float q[PK_NUM_JOINTS];       /* [rad] */
    float dq[PK_NUM_JOINTS];      /* [rad/s] */
    float tau_est[PK_NUM_JOINTS]; /* [N m] */
    float foot_force[PK_NUM_LEGS];/* normal force [N] */
    float quat[4];                /* w x y z, body -> world */
    float gyro[3];                /* body frame [rad/s] */
    float accel[3];               /* specific force, body frame [m/s^2] */
} pk_low_state_t;

typedef struct {
    int64_t tick;
    float q_des[PK_NUM_JOINTS];
    float dq_des[PK_NUM_JOINTS];
    float kp[PK_NUM_JOINTS];
    float kd[PK_NUM_JOINTS];
    float tau_ff[PK_NUM_JOINTS];
} pk_low_cmd_t;

/* Jump target: displacement relative to the current stance, heading frame; as a vector
 * (dx, dy, dz, droll, dpitch, dyaw) of PK_TARGET_DIM values.  X(name, unit): the fields in
 * vector order (the environment library exports the names, enum "target"). */
#define PK_TARGET_DIM 6
#define PK_TARGET_FIELDS(X) \
    X(dx, "m") \
    X(dy, "m") \
    X(dz, "m") \
    X(droll, "rad") \
    X(dpitch, "rad") \
    X(dyaw, "rad")
#define PK_TARGET_MEMBER_(name, unit) float name;
typedef struct {
    PK_TARGET_FIELDS(PK_TARGET_MEMBER_)
} pk_target_t;

/* The 13 physical action values (thesis 3.4.2; ranges in pk_robot_t), after clipping and scaling.
 * X(ENUM_SUFFIX, name) in vector order: the enum PK_A_<SUFFIX> below and the names the
 * environment library exports (enum "action"); PK_ACTION_DIM is the list's length (checked at
 * compile time in train/env/pke_contracts.c). */
#define PK_ACTION_DIM 13
#define PK_ACTION_LIST(X) \
    X(T_TH, T_th)       /* Bezier thrust duration T_th_b [s] */ \
    X(R, r)             /* lift-off position radius r [m] (from the stance support point below the CoM) */ \
    X(THETA, theta)     /* lift-off position elevation theta [rad] */ \
    X(RV, r_v)          /* lift-off velocity magnitude r_v [m/s] */ \
    X(THETA_V, theta_v) /* lift-off velocity elevation theta_v [rad] */ \
    X(ROLL, roll)       /* lift-off roll  [rad] */ \
    X(PITCH, pitch)     /* lift-off pitch [rad] */ \
    X(YAW, yaw)         /* lift-off yaw   [rad] */ \
    X(DROLL, droll)     /* lift-off roll rate  [rad/s] */ \
    X(DPITCH, dpitch)   /* lift-off pitch rate [rad/s] */ \
    X(DYAW, dyaw)       /* lift-off yaw rate   [rad/s] */ \
    X(K, k)             /* explosive velocity multiplier k [-] */ \
    X(D, d)             /* explosive displacement d [m] */
#define PK_ACTION_ENUM_(suffix, name) PK_A_##suffix,
typedef enum { PK_ACTION_LIST(PK_ACTION_ENUM_) } pk_action_index_t;

#endif
