/* pk_jump.h - the jump controller: phase machine
 *   stand -> check -> thrust -> flight_retract -> flight_extend -> landing -> stand
 * plus reject (command refused, keep standing), abort and damping.  Called once per tick
 * with the tick number; all state lives in pk_jump_t (no globals): the phase machine's own,
 * the plan (pk_plan.h) and its predictive check (pk_check.h). */
#ifndef PK_JUMP_H
#define PK_JUMP_H

#include "pk_robot.h"
#include "pk_detect.h"
#include "pk_plan.h"             /* pk_jump_cmd_t, the plan; shortening (PK_SHORTEN_*) */
#include "pk_check.h"            /* the predictive check (PK_CHECK_*, PK_PLATFORM_PER_TICK) */
#include "pk_codes.h"            /* pk_phase_t, pk_result_t, pk_reason_t */
#include "pk_sensor.h"           /* plausibility of the readings (PK_SENSOR_*) */


/* |roll| or |pitch| of the trunk beyond this during thrust, flight or landing is a fall [rad]:
 * the firmware aborts to damping (PK_REASON_FALL); the episode scoring counts the same angle as
 * failed.  Yaw is never checked (a twist jump turns in flight). */
#define PK_LIFTOFF_BRAKE_T 0.05f /* flight: lift-off gains (rb->gain_liftoff) this long [s] */
#define PK_FALL_ANGLE      1.0f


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
    int ready;                        /* 1: a command applied on the next tick is taken (standing,
                                       * boot blend done, readings plausible); 0: it is refused
                                       * (BUSY, NOT_READY or SENSOR) */
    int64_t tick_end;                 /* tick the command `id` got its final result (rejected,
                                       * landed, aborted); -1 while it is pending or flying */
    int64_t bad_states;               /* readings pk_sensor_check refused so far */
} pk_jump_status_t;

typedef struct {
    const pk_robot_t *rb;
    const pk_mlp_t *net;              /* may be NULL: only use_action commands are accepted */
    pk_phase_t phase;
    int64_t tick;                     /* last tick processed */
    int64_t tick_phase;               /* tick the current phase began */
    pk_jump_status_t status;
    /* commanded outputs and blending */
    float q_des[PK_NUM_JOINTS];       /* last commanded q_des (blends start from it) */
    float q_blend_from[PK_NUM_JOINTS];
    int64_t tick_blend;
    float blend_t;                    /* flight phases: the blend's duration (pk_flight_blend_t) [s] */
    int unloaded[PK_NUM_LEGS];        /* thrust: ticks each foot has been unloaded (late thrust) */
    float q_hold[PK_NUM_JOINTS];      /* thrust: where an unloaded leg is held */
    int have_q_des;                   /* 0 until the first command was produced */
    /* detectors */
    pk_liftoff_t liftoff;
    pk_apex_t apex;
    pk_touchdown_t touchdown;
    float vz_est;                     /* vertical velocity estimate from the IMU in flight [m/s] */
    int64_t tick_thrust;              /* first thrust tick */
    int64_t tick_lo_plan;             /* planned lift-off tick (end of thrust) */
    int64_t tick_command;             /* tick of the last plan (the check starts after it) */
    int replan;                       /* 1: plan again (one step shorter) on the next tick */
    pk_plan_t plan;                   /* the command being planned / flown */
    pk_check_t check;                 /* its predictive check */
    pk_low_cmd_t last_cmd;            /* the last command computed from a plausible reading */
    int bad_ticks;                    /* consecutive implausible readings (PK_SENSOR_HOLD_TICKS) */
    int unchecked;                    /* research knob, 0 after pk_jump_init (the port never sets
                                       * it; the environment's pke_set_check): 1 flies every plan
                                       * that could be made without its predictive refusals - the
                                       * lift-off speed cap and ballistic test of pk_plan_make and
                                       * every refusal of the check's samples (which still run,
                                       * so an accepted plan flies the same either way) */
} pk_jump_t;

void pk_jump_init(pk_jump_t *j, const pk_robot_t *rb, const pk_mlp_t *net);

/* Offer a command at `tick` using the latest state. Returns the result: PK_RESULT_PENDING (the
 * plan's predictive check runs over the next ticks; the outcome arrives in j->status) or
 * PK_RESULT_REJECTED (reason in j->status). */
pk_result_t pk_jump_command(pk_jump_t *j, const pk_jump_cmd_t *cmd, const pk_low_state_t *st);

/* One controller tick: state in, command out.  An implausible reading (pk_sensor_check) does
 * not reach the phase machine: the last command is repeated (for the new tick) for up to
 * PK_SENSOR_HOLD_TICKS consecutive ticks, then the controller damps (PK_REASON_SENSOR). */
void pk_jump_tick(pk_jump_t *j, const pk_low_state_t *st, pk_low_cmd_t *cmd);

/* Force damping (watchdog / operator). */
void pk_jump_damp(pk_jump_t *j, pk_reason_t why);

/* Record that command `id` was refused for `why` without being offered to the controller (the
 * port's queue replaced it: PK_REASON_REPLACED): rejected_id / rejected_reason, `changed`; the
 * running jump's id, result and reason stay. */
void pk_jump_refuse(pk_jump_t *j, int64_t id, pk_reason_t why);

#endif
