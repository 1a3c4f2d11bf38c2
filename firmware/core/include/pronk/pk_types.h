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
 * (dx, dy, dz, droll, dpitch, dyaw) of PK_TARGET_DIM values. */
#define PK_TARGET_DIM 6
typedef struct {
    float dx, dy, dz;            /* [m] */
    float droll, dpitch, dyaw;   /* [rad] */
} pk_target_t;

/* The 13 physical action values (thesis 3.4.2; ranges in pk_robot_t), after clipping and scaling. */
#define PK_ACTION_DIM 13
typedef enum {
    PK_A_T_TH = 0,   /* Bezier thrust duration T_th_b [s] */
    PK_A_R,          /* lift-off position radius r [m] (from the stance support point below the CoM) */
    PK_A_THETA,      /* lift-off position elevation theta [rad] */
    PK_A_RV,         /* lift-off velocity magnitude r_v [m/s] */
    PK_A_THETA_V,    /* lift-off velocity elevation theta_v [rad] */
    PK_A_ROLL,       /* lift-off roll  [rad] */
    PK_A_PITCH,      /* lift-off pitch [rad] */
    PK_A_YAW,        /* lift-off yaw   [rad] */
    PK_A_DROLL,      /* lift-off roll rate  [rad/s] */
    PK_A_DPITCH,     /* lift-off pitch rate [rad/s] */
    PK_A_DYAW,       /* lift-off yaw rate   [rad/s] */
    PK_A_K,          /* explosive velocity multiplier k [-] */
    PK_A_D           /* explosive displacement d [m] */
} pk_action_index_t;

#endif
