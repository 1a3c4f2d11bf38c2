/* pronk_wire.h - the firmware structs (pk_*: firmware/core/include/pronk) <-> the generated LCM
 * types (pronk_*: the .lcm files in msgs/), for every message that crosses between the firmware port
 * (firmware/port/pronk_fw.c) and the sim host (sim_host/host).  Written once, in C99, called
 * from C and C++.  Fixed-size types only: nothing here allocates.  Host side only: the Cortex-M
 * image does not link LCM (it reads the same fields through msgs/pronk_fields.h). */
#ifndef PRONK_WIRE_H
#define PRONK_WIRE_H

#include "pronk/pk_jump.h"
#include "pronk/pk_types.h"
#include "pronk_jump_command_t.h"
#include "pronk_jump_status_t.h"
#include "pronk_low_cmd_t.h"
#include "pronk_low_state_t.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Field for field; the message's other fields (none for low_state / low_cmd) are zeroed. */
void pronk_wire_low_state_to_msg(const pk_low_state_t *st, pronk_low_state_t *m);
void pronk_wire_low_state_from_msg(const pronk_low_state_t *m, pk_low_state_t *st);
void pronk_wire_low_cmd_to_msg(const pk_low_cmd_t *c, pronk_low_cmd_t *m);
void pronk_wire_low_cmd_from_msg(const pronk_low_cmd_t *m, pk_low_cmd_t *c);

/* The controller's status; the compute-time fields (compute_us_*, plan_us) and states_refused
 * are left 0 for the port to fill: the core does not measure time or see the link. */
void pronk_wire_jump_status_to_msg(const pk_jump_status_t *s, pronk_jump_status_t *m);
/* An operator's command (at_tick is the port's scheduling, not part of pk_jump_cmd_t). */
void pronk_wire_jump_cmd_from_msg(const pronk_jump_command_t *m, pk_jump_cmd_t *c);

/* Encode into buf (at most maxlen bytes): the encoded length, < 0 on failure.
 * Decode: the consumed length, < 0 if malformed (then the output is untouched). */
int pronk_wire_encode_low_state(const pk_low_state_t *st, void *buf, int maxlen);
int pronk_wire_decode_low_state(const void *buf, int len, pk_low_state_t *st);
int pronk_wire_encode_low_cmd(const pk_low_cmd_t *c, void *buf, int maxlen);
int pronk_wire_decode_low_cmd(const void *buf, int len, pk_low_cmd_t *c);

#ifdef __cplusplus
}
#endif

#endif
