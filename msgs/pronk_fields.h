/* pronk_fields.h - the array fields of the per-tick messages, in message order, as X-macro
 * tables.  Each message opens with `int64 tick`; every field after it is a float array, with
 * the same name in the firmware structs (pk_low_state_t, pk_low_cmd_t:
 * firmware/core/include/pronk/pk_types.h), in the LCM types (msgs/low_state_t.lcm,
 * msgs/low_cmd_t.lcm) and in the replay files (tests/timing/replay_format.md).
 *
 * Entries are X(a, name, element count); `a` is passed through from the caller
 * (PRONK_LOW_STATE_ARRAYS(X, a)), so one table can feed another X-macro.
 * Read by msgs/pronk_wire.c (LCM <-> firmware structs) and tests/timing/pk_replay.h (the byte
 * layout of .pkr state records and .pko output records).  Plain macros, no LCM dependency:
 * the Cortex-M image includes it. */
#ifndef PRONK_FIELDS_H
#define PRONK_FIELDS_H

#include "pronk_channels.h"

/* low_state_t / pk_low_state_t after `int64 tick` */
#define PRONK_LOW_STATE_ARRAYS(X, a) \
    X(a, q, PRONK_NUM_JOINTS) \
    X(a, dq, PRONK_NUM_JOINTS) \
    X(a, tau_est, PRONK_NUM_JOINTS) \
    X(a, foot_force, PRONK_NUM_LEGS) \
    X(a, quat, 4) \
    X(a, gyro, 3) \
    X(a, accel, 3)

/* low_cmd_t / pk_low_cmd_t after `int64 tick` */
#define PRONK_LOW_CMD_ARRAYS(X, a) \
    X(a, q_des, PRONK_NUM_JOINTS) \
    X(a, dq_des, PRONK_NUM_JOINTS) \
    X(a, kp, PRONK_NUM_JOINTS) \
    X(a, kd, PRONK_NUM_JOINTS) \
    X(a, tau_ff, PRONK_NUM_JOINTS)

/* Number of floats in a table: PRONK_FLOATS(PRONK_LOW_STATE_ARRAYS) == 50. */
#define PRONK_FIELD_COUNT_(a, name, n) +(n)
#define PRONK_FLOATS(table)            (0 table(PRONK_FIELD_COUNT_, ~))

#endif
