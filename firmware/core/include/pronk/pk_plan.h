/* pk_plan.h - the jump planner: for a command, the action (the policy for the possibly
 * shortened target, or the commanded one), the stance frame from the measured state, the
 * thrust trajectory and its immediate feasibility (lift-off speed, ballistic flight); the
 * plan's joint reference at thrust time t (flown by the thrust phase, sampled by the predictive
 * check, pk_check.h); and the shortening of a refused flat jump.  All state in pk_plan_t. */
#ifndef PK_PLAN_H
#define PK_PLAN_H

#include "pk_robot.h"
#include "pk_traj.h"
#include "pk_ballistic.h"
#include "pk_policy.h"
#include "pk_kin.h"
#include "pk_codes.h"

/* Shortening (pk_jump_cmd_t.max_shorten): when the plan of a flat policy jump is refused,
 * the firmware plans again for s x target (dx, dy, droll, dpitch, dyaw; dz kept) with s
 * = 1 - PK_SHORTEN_STEP, 1 - 2 PK_SHORTEN_STEP, ... down to 1 - max_shorten, one plan per
 * tick, and flies the first one the whole predictive check accepts.  A step jump (|dz| > PK_FLAT_DZ) is never shortened: it would land on
 * the step's edge. */
#define PK_SHORTEN_STEP 0.05f
#define PK_SHORTEN_MAX  0.75f  /* largest max_shorten accepted */
#define PK_FLAT_DZ      0.02f  /* |dz| up to this is a flat jump [m] */

/* The flight as pk_jump_tick flies it (the platform-clearance replay of pk_check.c flies the
 * same): legs blend (Hermite) to the retract pose from lift-off and to the stand pose from the
 * apex, each over pk_flight_blend_t (PK_BLEND_T, longer for a long move); the apex is where the estimated vz falls below -PK_APEX_VZ_MARGIN
 * (or the predicted apex tick, whichever comes first). */
#define PK_BLEND_T        0.1f   /* Hermite blend duration [s] (thesis 3.2.1) */
#define PK_APEX_VZ_MARGIN 0.2f   /* [m/s] */
#define PK_BLEND_DQ_FRAC  0.7f   /* flight blends: peak joint speed at most this x dq_max */

typedef struct {
    int64_t id;
    pk_target_t target;
    int use_action;                   /* 1: fly `action` (physical values) instead of the policy */
    float action[PK_ACTION_DIM];
    float max_shorten;                /* [0, PK_SHORTEN_MAX]: how much shorter than commanded a
                                       * flat policy jump may be flown (0: exactly or refused) */
} pk_jump_cmd_t;

typedef struct {
    pk_jump_cmd_t cmd;                /* the command being planned */
    int shorten_k;                    /* plan being made: s = 1 - shorten_k x PK_SHORTEN_STEP */
    int retime;                       /* 1 (pk_plan_begin): a crouch dipping below the base-height
                                       * floor is retimed (pk_thrust_retime); 0: the action as given */
    /* the last pk_plan_make: */
    float scale;                      /* s */
    float excess;                     /* refused: how far past its limit (pk_jump_status_t) */
    float action[PK_ACTION_DIM];      /* its action (not set when the policy call failed) */
    pk_thrust_t thrust;
    pk_ballistic_t ball;
    float yaw0;                       /* heading at command time [rad] */
    float R_heading[3][3];            /* stance frame -> world (yaw only) */
    float foot_stance[PK_NUM_LEGS][3];/* feet in the stance frame at thrust start [m] */
    float com0[3];                    /* start CoM in the stance frame [m] */
    float z_land;                     /* planned CoM height at touchdown, stance frame [m] */
    /* shortening: the full-length plan's refusal, reported if no shorter plan flies */
    pk_reason_t reason_full;
    float excess_full;
    float action_full[PK_ACTION_DIM];
    pk_mlp_scratch_t scratch;
} pk_plan_t;

/* Duration [s] of a flight blend from joint angles `from` to `to`: PK_BLEND_T, or longer where a
 * joint's Hermite peak speed 1.5 |to - from| / T would pass PK_BLEND_DQ_FRAC x dq_max (an
 * unloaded leg driven past its no-load speed by the blend and the other joints). */
float pk_flight_blend_t(const pk_robot_t *rb, const float from[PK_NUM_JOINTS], const float to[PK_NUM_JOINTS]);

/* A new command to plan, at full length (shorten_k = 0). */
void pk_plan_begin(pk_plan_t *p, const pk_jump_cmd_t *cmd);

/* Plan p->cmd at s = 1 - shorten_k x PK_SHORTEN_STEP from the measured state st with the
 * policy net (may be NULL: only use_action commands plan).  Returns PK_REASON_NONE or why the
 * plan is infeasible already (POLICY, NOT_FINITE, BALLISTIC; excess in
 * p->excess).  The fields after `scale` hold what was reached: the action unless POLICY, the
 * trajectory and ballistic prediction unless POLICY or NOT_FINITE. */
pk_reason_t pk_plan_make(pk_plan_t *p, const pk_robot_t *rb, const pk_mlp_t *net, const pk_low_state_t *st);

/* The plan at shorten_k was refused for `why` by `excess` (its action `action`).  The full-length
 * refusal (shorten_k 0) is kept in reason_full / excess_full / action_full.  Returns 1 (and
 * shorten_k + 1) when a shorter plan may be made: flat policy jump, a feasibility reason
 * (BALLISTIC .. TORQUE_LIMIT), within cmd.max_shorten; else 0. */
int pk_plan_shorten(pk_plan_t *p, pk_reason_t why, float excess, const float action[PK_ACTION_DIM]);

/* Desired joint state at thrust time t [s] (eq. 2.7 - 2.9): q, dq (damped least squares), the
 * desired R (B -> S) and each leg's Jacobian at q (base frame); acc_c (may be NULL): the CoM
 * acceleration by central difference of the trajectory velocity.  Returns the worst IK status. */
pk_kin_status_t pk_plan_joint_ref(const pk_plan_t *p, const pk_robot_t *rb, float t, float q[PK_NUM_JOINTS],
                                  float dq[PK_NUM_JOINTS], float R_d[3][3], float acc_c[3],
                                  float J[PK_NUM_LEGS][3][3]);

#endif
