/* pk_codes.h - the firmware's enumerations, each defined once as an X-macro list.
 *
 * Every other view is generated from these lists: the C enums below, the name strings
 * (pk_phase_str, pk_result_str, pk_reason_str in pk_codes.c), the names the environment
 * library exports to Python (pke_enum_name) and the test that compares them with the LCM
 * messages' documentation.  Append new values at the end: the numbers are on the wire
 * (jump_status_t.phase / result / reason, int8). */
#ifndef PK_CODES_H
#define PK_CODES_H

/* X(ENUM_SUFFIX, name): phase of the jump phase machine (pk_jump.h). */
#define PK_PHASE_LIST(X) \
    X(STAND, stand)                 /* standing, ready for a command */ \
    X(THRUST, thrust)               /* feet on the ground, tracking the thrust trajectory */ \
    X(FLIGHT_RETRACT, flight_retract) /* in the air, legs to the retract pose until apex */ \
    X(FLIGHT_EXTEND, flight_extend) /* after apex, legs to the stand pose until touchdown */ \
    X(LANDING, landing)             /* touchdown until settled */ \
    X(DAMPING, damping)             /* watchdog / fall / operator: terminal until re-init */ \
    X(CHECK, check)                 /* standing while the predictive plan check runs */

/* X(ENUM_SUFFIX, name): what became of the command a status is about. */
#define PK_RESULT_LIST(X) \
    X(NONE, none)                   /* no command yet */ \
    X(ACCEPTED, accepted)           /* the plan passed the check, the jump is flying */ \
    X(REJECTED, rejected)           /* refused; the robot keeps standing */ \
    X(ABORTED, aborted)             /* a running jump was cut off (damping) */ \
    X(LANDED, landed)               /* the jump landed and the robot stands again */ \
    X(PENDING, pending)             /* command taken, predictive check running */

/* X(ENUM_SUFFIX, name): why a command was refused or a jump aborted. */
#define PK_REASON_LIST(X) \
    X(NONE, none) \
    X(NOT_FINITE, not_finite)       /* NaN / inf in the command */ \
    X(OUT_OF_ENVELOPE, out_of_envelope) /* target or option outside the robot's envelope */ \
    X(BUSY, busy)                   /* a jump is in progress */ \
    X(NOT_READY, not_ready)         /* not standing (damping, booting, blending to stand) */ \
    X(POLICY, policy)               /* the policy call failed */ \
    X(BALLISTIC, ballistic)         /* the plan does not come down / misses the target */ \
    X(WORKSPACE, workspace)         /* the plan leaves the workspace (reach, base height) */ \
    X(JOINT_LIMIT, joint_limit)     /* the plan passes a joint position limit */ \
    X(VELOCITY_LIMIT, velocity_limit) /* the flown lift-off is faster than max_liftoff_speed */ \
    X(TORQUE_LIMIT, torque_limit)   /* the plan passes the torque-speed envelope */ \
    X(WATCHDOG, watchdog)           /* abort: the input stream stopped */ \
    X(FALL, fall)                   /* abort: trunk attitude beyond the fall angle */ \
    X(STEP_CLEARANCE, step_clearance) /* a foot / thigh housing would hit a platform */ \
    X(SENSOR, sensor)               /* implausible low_state (pk_sensor.h): refused / held, then damped */ \
    X(REPLACED, replaced)           /* a newer command replaced this one before it was applied */

#define PK_CODES_ENUM_(prefix, suffix, name) prefix##suffix,
#define PK_PHASE_ENUM_(s, n)                 PK_CODES_ENUM_(PK_PHASE_, s, n)
#define PK_RESULT_ENUM_(s, n)                PK_CODES_ENUM_(PK_RESULT_, s, n)
#define PK_REASON_ENUM_(s, n)                PK_CODES_ENUM_(PK_REASON_, s, n)

typedef enum { PK_PHASE_LIST(PK_PHASE_ENUM_) PK_PHASE_COUNT } pk_phase_t;
typedef enum { PK_RESULT_LIST(PK_RESULT_ENUM_) PK_RESULT_COUNT } pk_result_t;
typedef enum { PK_REASON_LIST(PK_REASON_ENUM_) PK_REASON_COUNT } pk_reason_t;

/* Lower-case names ("stand", "rejected", "joint_limit"); "unknown" outside the list. */
const char *pk_phase_str(pk_phase_t p);
const char *pk_result_str(pk_result_t r);
const char *pk_reason_str(pk_reason_t r);

#endif
