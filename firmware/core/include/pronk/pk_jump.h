/* pk_jump.h - the jump controller: phase machine
 *   stand -> thrust -> flight_retract -> flight_extend -> landing -> stand
 * plus reject (command refused, keep standing), abort and damping.  Called once per tick
 * with the tick number; all state lives in pk_jump_t (no globals). */
#ifndef PK_JUMP_H
#define PK_JUMP_H

#include "pk_robot.h"
#include "pk_traj.h"
#include "pk_detect.h"
#include "pk_ballistic.h"
#include "pk_policy.h"
#include "pk_codes.h"            /* pk_phase_t, pk_result_t, pk_reason_t */


/* Predictive check samples evaluated per tick in PK_PHASE_CHECK: keeps every tick, the
 * command tick included, inside the timing budget (docs/timing.md). */
#define PK_CHECK_PER_TICK 2
#define PK_CHECK_DT       0.01f  /* thrust sampling of the predictive check [s] */

/* Shortening (pk_jump_cmd_t.max_shorten): when the plan of a flat policy jump is refused,
 * the firmware plans again for s x target (dx, dy, droll, dpitch, dyaw; dz kept) with s
 * = 1 - PK_SHORTEN_STEP, 1 - 2 PK_SHORTEN_STEP, ... down to 1 - max_shorten, one plan per
 * tick, and flies the first one the whole predictive check accepts, its joint speeds held to
 * rb->shorten_dq_frac.  A step jump (|dz| > PK_FLAT_DZ) is never shortened: it would land on
 * the step's edge. */
#define PK_SHORTEN_STEP    0.05f
#define PK_SHORTEN_MAX     0.75f  /* largest max_shorten accepted */
#define PK_FLAT_DZ         0.02f  /* |dz| up to this is a flat jump [m] */

/* Step clearance of a down jump (dz < -PK_FLAT_DZ), after the thrust samples of the check:
 * the flight is replayed every PK_CHECK_DT from the planned lift-off to the predicted
 * touchdown - CoM parabola, attitude at lift-off with its yaw rate, and the flight's own leg
 * references (retract until the predicted apex, then extend, Hermite blends as flown) - and
 * the plan is refused (PK_REASON_STEP_CLEARANCE) if a foot sphere comes within
 * rb->step_clear of the start support while over the start platform, taken as the start feet's
 * hull grown by rb->step_margin.  PK_STEP_PER_TICK samples per tick, on ticks without thrust
 * samples.  A step up (dz > PK_FLAT_DZ) is refused for the same reason during its thrust
 * samples if a thigh housing (rb->housing_radius) reaches over the possible platform (beyond
 * that grown hull) less than rb->step_clear above the platform top (the target's dz). */
#define PK_STEP_PER_TICK   4

/* |roll| or |pitch| of the trunk beyond this after touchdown is a fall [rad]: the firmware
 * aborts to damping (PK_REASON_FALL); the episode scoring counts the same angle as failed. */
#define PK_FALL_ANGLE      1.0f


typedef struct {
    int64_t id;
    pk_target_t target;
    int use_action;                   /* 1: fly `action` (physical values) instead of the policy */
    float action[PK_ACTION_DIM];
    float max_shorten;                /* [0, PK_SHORTEN_MAX]: how much shorter than commanded a
                                       * flat policy jump may be flown (0: exactly or refused) */
} pk_jump_cmd_t;

typedef struct {
    int64_t tick, id;
    pk_phase_t phase;
    pk_result_t result;
    pk_reason_t reason;
    float action[PK_ACTION_DIM];
    float liftoff_pos[3], liftoff_vel[3], landing_pos[3];
    float apex_height, t_liftoff;
    float scale;                      /* fraction of the commanded target planned (1: as
                                       * commanded; < 1: shortened, see PK_SHORTEN_STEP) */
    float excess;                     /* rejected: how far the violated quantity is past its
                                       * limit (torque / speed: fraction of the limit; joint: rad;
                                       * workspace / ballistic: m) - lets a search rank rejections */
    int64_t tick_liftoff, tick_apex, tick_touchdown, tick_stand;
    int changed;                      /* 1 on the tick the phase or result changed */
    int64_t rejected_id;              /* last refused command (any reason; BUSY refusals leave */
    pk_reason_t rejected_reason;      /* id/result/reason of the running jump untouched) */
} pk_jump_status_t;

typedef struct {
    const pk_robot_t *rb;
    const pk_mlp_t *net;              /* may be NULL: only use_action commands are accepted */
    pk_phase_t phase;
    int64_t tick;                     /* last tick processed */
    int64_t tick_phase;               /* tick the current phase began */
    pk_jump_status_t status;
    /* plan */
    pk_thrust_t thrust;
    pk_ballistic_t ball;
    float yaw0;                       /* heading at command time */
    float R_heading[3][3];            /* stance frame -> world (yaw only) */
    float foot_stance[PK_NUM_LEGS][3];/* feet in the stance frame at thrust start */
    float com0[3];                    /* start CoM in the stance frame */
    /* commanded outputs and blending */
    float q_des[PK_NUM_JOINTS];       /* last commanded q_des (blends start from it) */
    float q_blend_from[PK_NUM_JOINTS];
    int64_t tick_blend;
    /* detectors */
    pk_liftoff_t liftoff;
    pk_apex_t apex;
    pk_touchdown_t touchdown;
    float vz_est;                     /* vertical velocity estimate from the IMU in flight [m/s] */
    float z_land;                     /* planned CoM height at touchdown, stance frame [m] */
    int64_t tick_thrust;              /* first thrust tick */
    int64_t tick_lo_plan;             /* planned lift-off tick (end of thrust) */
    int have_q_des;                   /* 0 until the first command was produced */
    int check_i, check_n;             /* predictive check progress (samples) */
    int step_i, step_n;               /* step-clearance samples (step_n -1: none, flat or up) */
    float q_lo[PK_NUM_JOINTS];        /* step check: thrust reference at the planned lift-off, */
    float att_lo[3], dyaw_lo;         /* the attitude there (ZYX) and its yaw rate [rad, rad/s] */
    float hull_e[PK_NUM_LEGS][3];     /* step jumps: start-foot hull edges FR->FL->RL->RR (ex, ey,
                                       * length), set on the first check tick */
    int64_t tick_command;             /* tick of the accepted command (the check starts after it) */
    pk_jump_cmd_t cmd;                /* the command being planned */
    int shorten_k;                    /* plan being made: s = 1 - shorten_k x PK_SHORTEN_STEP */
    int replan;                       /* 1: plan again (one step shorter) on the next tick */
    pk_reason_t reason_full;          /* why the full-length plan was refused, by how much and */
    float excess_full;                /* its action: reported if no shorter plan flies */
    float action_full[PK_ACTION_DIM];
    pk_mlp_scratch_t scratch;
} pk_jump_t;

void pk_jump_init(pk_jump_t *j, const pk_robot_t *rb, const pk_mlp_t *net);

/* Offer a command at `tick` using the latest state. Returns the result
 * (PK_RESULT_ACCEPTED or PK_RESULT_REJECTED, reason in j->status). */
pk_result_t pk_jump_command(pk_jump_t *j, const pk_jump_cmd_t *cmd, const pk_low_state_t *st);

/* One controller tick: state in, command out. */
void pk_jump_step(pk_jump_t *j, const pk_low_state_t *st, pk_low_cmd_t *cmd);

/* Force damping (watchdog / operator). */
void pk_jump_damp(pk_jump_t *j, pk_reason_t why);

#endif
