/* pk_check.h - the predictive check of a plan (pk_plan.h), run over the ticks after the
 * command while the robot keeps standing.  It judges the jump that will be flown, not the
 * nominal plan: a plan faster than the motors is flown slower, which is not unsafe in itself.
 *
 * Thrust samples: every PK_CHECK_DT of the thrust, t = 0 .. T (the last one at T), each
 * checked for workspace (IK reach, base height, knee clearance), joint limits (at the lift-off
 * sample also each joint's stopping point at the speed a motor reaches), and the torques the
 * plan's forces need against what the motors produce (pk_check_thrust_sample); each sample
 * also books the plan's joint-speed ratio to what the saturated motors reach
 * (rb->check_dq_frac x dq_max).  PK_CHECK_PER_TICK per tick, so every tick, the command tick
 * included, stays inside the timing budget (docs/timing.md).
 *
 * Flown lift-off, after the last thrust sample: a plan whose joint speeds pass
 * rb->plan_dq_frac x dq_max somewhere is flown slower along the same path (c->stretch, applied
 * by pk_jump.c with pk_thrust_stretch when the thrust starts), so that its fastest joint
 * stays at that fraction (at most PK_STRETCH_MAX); the flown lift-off velocity is the planned one over the stretch
 * (and over the remaining speed ratio, when plan_dq_frac lets the motors saturate: the legs
 * then follow the path no faster than they reach).  Refused when that speed exceeds
 * rb->max_liftoff_speed (PK_REASON_VELOCITY_LIMIT) or its flight does not come down at the
 * landing height (PK_REASON_BALLISTIC).
 *
 * Platform clearance of a down jump (dz < -PK_FLAT_DZ), after that: the flown flight is
 * replayed every PK_CHECK_DT from lift-off to its predicted touchdown - CoM parabola, attitude
 * at lift-off with its yaw rate, and the flight's own leg references (retract until the
 * predicted apex, then extend, Hermite blends as flown) - and the plan is refused
 * (PK_REASON_STEP_CLEARANCE) if a foot sphere comes within rb->step_clear of the start support
 * while over the start platform, taken as the start feet's hull grown by rb->step_margin.
 * PK_PLATFORM_PER_TICK samples per tick, on ticks without thrust samples.  A step up (dz >
 * PK_FLAT_DZ) is refused for the same reason during its thrust samples if a thigh housing
 * (rb->housing_radius) reaches over the possible platform (beyond that grown hull) less than
 * rb->step_clear above the platform top (the target's dz). */
#ifndef PK_CHECK_H
#define PK_CHECK_H

#include "pk_plan.h"

#define PK_CHECK_PER_TICK    2      /* thrust samples per tick */
#define PK_CHECK_DT          0.01f  /* sampling of the thrust and of the flight replay [s] */
#define PK_PLATFORM_PER_TICK 4      /* platform-clearance samples per tick */
#define PK_STRETCH_MAX \
    2.0f   /* longest time stretch of a thrust; a plan needing more is
                                     * refused (velocity_limit, excess stretch / max - 1) [-] */

typedef struct {
    int thrust_i, thrust_n;           /* next thrust sample, last one (t = T) */
    int platform_i, platform_n;       /* next / last platform-clearance sample (-1: none) */
    float q_lo[PK_NUM_JOINTS];        /* platform replay: thrust reference at the planned lift-off, */
    float att_lo[3], dyaw_lo;         /* the attitude there (ZYX) and its yaw rate [rad, rad/s] */
    float blend_lo;                   /* the retract blend's duration from q_lo [s] */
    float hull_e[PK_NUM_LEGS][3];     /* step jumps: start-foot hull edges FR->FL->RL->RR (ex, ey,
                                       * length), set on the first thrust samples */
    float speed_ratio;                /* largest planned |dq| / (check_dq_frac dq_max) so far */
    int fixed_timing;                 /* 1: never stretch (the research knob flies the action as
                                       * given); pk_check_begin sets 0 */
    float stretch;                    /* after the thrust samples: the plan's time stretch >= 1 */
    float v_fly[3];                   /* after the thrust samples: the flown lift-off velocity */
    pk_ballistic_t ball_fly;          /* ... and its flight to the landing height */
    pk_reason_t reason;               /* PK_REASON_NONE, or why the plan was refused */
    float excess;                     /* refused: how far past its limit (pk_jump_status_t) */
} pk_check_t;

/* Start the check of plan p (made for p->cmd). */
void pk_check_begin(pk_check_t *c, const pk_plan_t *p);

/* One tick of the check: up to thrust_budget thrust samples while any are left, else up to
 * platform_budget platform-clearance samples.  Returns PK_REASON_NONE while the plan passes,
 * else the refusal (also in c->reason, c->excess). */
pk_reason_t pk_check_run(pk_check_t *c, const pk_plan_t *p, const pk_robot_t *rb, int thrust_budget,
                         int platform_budget);

/* The flown lift-off of plan p once every thrust sample booked its speed ratio (pk_check_run
 * calls it after the last): sets v_fly, ball_fly and the platform samples; returns the refusal
 * (speed, ballistic) or PK_REASON_NONE and sets *excess. */
pk_reason_t pk_check_flown_liftoff(pk_check_t *c, const pk_plan_t *p, const pk_robot_t *rb, float *excess);

/* 1 when the plan, stretched, still asks more joint speed than the motors reach (speed_ratio >
 * stretch, known once the thrust samples ran; only when rb->plan_dq_frac > check_dq_frac or
 * fixed_timing): the flight then adapts to legs that lag the plan (pk_jump.c: early
 * unloaded legs held, lift-off braking, blends from the measured legs over pk_flight_blend_t);
 * otherwise it flies as planned. */
int pk_check_saturated(const pk_check_t *c);

/* 1 when every sample ran and passed (0 after a refusal, which stops the check). */
int pk_check_done(const pk_check_t *c);

/* Forget the refusal just found: the next pk_check_run goes on with the next sample (only for
 * pk_jump_t.unchecked, the environment's research knob; the flight firmware never calls it). */
void pk_check_waive(pk_check_t *c);

/* The single samples (pk_check_run calls them in order): thrust time t [s] (*ratio, may
 * be NULL: the plan's largest joint-speed ratio there, whatever the verdict); flight replay
 * sample i (tau = i x PK_CHECK_DT after lift-off; needs q_lo / att_lo / dyaw_lo, hull_e and the
 * flown lift-off, set by pk_check_run).  Return the reason and set *excess on a refusal. */
pk_reason_t pk_check_thrust_sample(const pk_check_t *c, const pk_plan_t *p, const pk_robot_t *rb, float t,
                                   float *excess, float *ratio);
pk_reason_t pk_check_platform_sample(const pk_check_t *c, const pk_plan_t *p, const pk_robot_t *rb, int i,
                                     float *excess);

#endif
