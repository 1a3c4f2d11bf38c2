/* fw_port.h - the firmware port's message handling, without a socket: the bodies of pronk_fw's
 * LCM handlers (low_state, jump_command, host_control) and its watchdog, on byte buffers.
 * pronk_fw.c wires them to LCM; the fuzz targets (tests/fuzz) call them directly.  Output
 * goes through fw_t.publish; the clock is fw_t.now (wall seconds), so a caller can drive both.
 * The rules (docs/protocol.md, "Firmware port"):
 *   low_state  tick == last + 1 .. last + 1 + watchdog ticks: new (a gap is counted; a gap longer
 *              than the watchdog damps first); tick == last: a retransmit, answered from the
 *              cache; tick < last: stale; beyond the window: out of sequence.  Stale and out of
 *              sequence states are refused (counted in jump_status.states_refused) and never
 *              refresh the watchdog; FW_RESYNC_STATES consecutive out-of-sequence states with
 *              consecutive ticks re-synchronise the link on the new sequence (damping first:
 *              the old stream stopped for longer than the watchdog).
 *   watchdog   real time: no new state for watchdog_s of wall time -> damping; the port then
 *              publishes a damping low_cmd every poll for the tick it expects the host at.
 *              Lockstep: the host's pause cannot move the simulation, so wall time is not
 *              watched; a tick gap longer than the watchdog (sim time) damps.
 *   commands   one pending slot: a new command replaces a pending one (the replaced id gets
 *              rejected_reason REPLACED); a resend with the pending id only updates it; a
 *              resend with the id of the last applied command is ignored.  Refused as
 *              malformed (not a command, no status): id < 0, use_action not 0/1, at_tick < 0 or
 *              more than FW_AT_TICK_HORIZON ahead. */
#ifndef FW_PORT_H
#define FW_PORT_H

#include <stdint.h>

#include "pronk/pk_jump.h"

#define FW_BUF_BYTES       1024           /* encode buffers of low_cmd / jump_status [bytes] */
#define FW_HIST_TICKS      (1 << 17)      /* per-tick compute times kept for the exit percentiles */
#define FW_RESYNC_STATES   5              /* consecutive out-of-sequence states that re-synchronise */
#define FW_AT_TICK_HORIZON 3600000LL /* at_tick at most this far ahead of the last tick [ticks] = 1 h */
#define FW_STATUS_EVERY    100 /* jump_status at least every this many ticks [ticks] */
#define FW_TICK_S          0.001 /* one tick [s] */

typedef enum { FW_MODE_REALTIME = 0, FW_MODE_LOCKSTEP = 1 } fw_mode_t;

typedef void (*fw_publish_fn)(void *ctx, const char *channel, const void *buf, int len);
typedef double (*fw_clock_fn)(void);

typedef struct {
    /* set by fw_init; publish / now may be replaced by the caller */
    fw_publish_fn publish;
    void *publish_ctx;
    fw_clock_fn now;
    fw_mode_t mode;
    double watchdog_s; /* real time: wall seconds; lockstep: sim seconds of gap */
    int64_t watchdog_ticks; /* watchdog_s in ticks (the sequence window) */
    int verbose;
    /* controller */
    pk_jump_t jump;
    pk_low_state_t st;
    int64_t last_tick; /* last accepted tick, -1 before the first */
    double last_rx; /* wall seconds of the last accepted new state */
    uint8_t cmd_buf[FW_BUF_BYTES];
    int cmd_len;
    uint8_t status_buf[FW_BUF_BYTES];
    int ready_sent; /* jump_status.ready last published (a change publishes) */
    /* the pending command (applied at the first tick >= pending_at) */
    int pending;
    int64_t pending_at;
    pk_jump_cmd_t pending_cmd;
    int64_t last_applied_id; /* -1 before the first */
    /* out-of-sequence run (re-synchronisation) */
    int64_t oos_tick;
    int oos_run;
    /* statistics */
    double us_last, us_max, us_sum, plan_us;
    int64_t n_ticks, n_retx, n_decode_err, n_gaps, n_stale, n_out_of_seq, n_resync;
    int64_t n_cmd_malformed, n_cmd_replaced, n_cmd_dup, n_watchdog_cmds;
    float us_hist[FW_HIST_TICKS]; /* per-tick compute times (static storage: fw_t is static) */
    int stop; /* host_control stop received */
} fw_t;

/* Zero fw, then the controller for robot rb / network net (NULL: use_action only).  publish
 * must be set by the caller before the first message; now defaults to pronk_now_s. */
void fw_init(fw_t *fw, const pk_robot_t *rb, const pk_mlp_t *net, fw_mode_t mode, double watchdog_s);

/* Queue a command as if it had arrived (the --jump flag); same rules as fw_on_jump_command. */
void fw_queue_command(fw_t *fw, const pk_jump_cmd_t *cmd, int64_t at_tick);

/* Message bodies (LCM encoded, `len` bytes).  Never read past len; malformed input is
 * counted and ignored. */
void fw_on_low_state(fw_t *fw, const void *data, int len);
void fw_on_jump_command(fw_t *fw, const void *data, int len);
void fw_on_host_control(fw_t *fw, const void *data, int len);

/* The watchdog (call at least every fw_poll_ms); returns 1 when it damped on this call. */
int fw_poll(fw_t *fw);
/* How long the caller may wait for the next message [ms, >= 1]. */
int fw_poll_ms(const fw_t *fw);

void fw_publish_status(fw_t *fw);

#endif
