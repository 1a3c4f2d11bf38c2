/* pronk_frame.h - the serial link of the processor-in-the-loop runs: byte frames between the
 * Cortex-M image (firmware/image/pil_main.c, over the board's UART) and the host bridge
 * (firmware/image/pil_bridge.c, LCM on the other side).  Written once, compiled for both:
 * C99, no LCM, no I/O, no heap (the bridge and the image link the same object code).
 *
 * Frame:   0xA5 0x5A | type (1) | payload length (2, little endian) | payload | CRC (2, LE)
 * The CRC is CRC-16/CCITT-FALSE (polynomial 0x1021, initial value 0xFFFF, no reflection, no
 * final xor; check value 0x29B1 for "123456789") over type, length and payload.  A frame whose
 * CRC does not match is dropped whole; the receiver then hunts for the next 0xA5 0x5A.
 *
 * Payloads: every number little endian, floats as IEEE-754 binary32 bit patterns.  The per-tick
 * structs go field for field through the tables of msgs/pronk_fields.h (tick, then the arrays
 * in table order), so low_state / low_cmd have the layout of the .pkr / .pko records. */
#ifndef PRONK_FRAME_H
#define PRONK_FRAME_H

#include <stddef.h>
#include <stdint.h>

#include "pronk/pk_jump.h"
#include "pronk/pk_types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PRONK_FRAME_SYNC0       0xA5u
#define PRONK_FRAME_SYNC1       0x5Au
#define PRONK_FRAME_HEADER      5       /* sync0, sync1, type, length (2) */
#define PRONK_FRAME_TRAILER     2       /* CRC */
#define PRONK_FRAME_MAX_PAYLOAD 320
#define PRONK_FRAME_MAX         (PRONK_FRAME_HEADER + PRONK_FRAME_MAX_PAYLOAD + PRONK_FRAME_TRAILER)
#define PRONK_FRAME_VERSION     2u      /* in the HELLO payload; bump on any layout change */

/* Frame types: host -> target below 0x80, target -> host from 0x80. */
typedef enum {
    PRONK_FRAME_STATE = 0x01,       /* pk_low_state_t (pronk_frame_put_state) */
    PRONK_FRAME_JUMP_CMD = 0x02,    /* pronk_frame_jump_cmd_t */
    PRONK_FRAME_CONFIG = 0x03,      /* u32 watchdog [ms of target time] */
    PRONK_FRAME_STOP = 0x04,        /* empty: send STATS, then exit */
    PRONK_FRAME_HELLO = 0x81,       /* u32 version, u32 sizeof(pk_jump_t): the target is ready */
    PRONK_FRAME_CMD_OUT = 0x82,     /* pronk_frame_cmd_out_t: the answer to one STATE */
    PRONK_FRAME_STATUS = 0x83,      /* pk_jump_status_t (when the LCM port would publish it) */
    PRONK_FRAME_STATS = 0x84        /* PRONK_STATS_N x u32, PRONK_STATS_LIST order */
} pronk_frame_type_t;

/* The target's link counters, in STATS order. */
#define PRONK_STATS_LIST(X) \
    X(ticks)       /* ticks computed */ \
    X(retx)        /* repeated ticks answered from the cached frame */ \
    X(gaps)        /* ticks that skipped one or more ticks */ \
    X(crc_errors)  /* frames dropped for a bad CRC */ \
    X(bad_frames)  /* frames of an unknown type or a wrong length */ \
    X(watchdog)    /* watchdog firings (damping) */ \
    X(stack_used)  /* painted-stack high-water mark [bytes] */
#define PRONK_STATS_ENUM_(n) PRONK_STATS_##n,
enum { PRONK_STATS_LIST(PRONK_STATS_ENUM_) PRONK_STATS_N };

/* A jump command as it crosses the link: pk_jump_cmd_t and the port's scheduling tick. */
typedef struct {
    pk_jump_cmd_t cmd;
    int64_t at_tick;                /* apply at the first tick >= at_tick */
} pronk_frame_jump_cmd_t;

/* The target's answer to one state: the command, and what it cost. */
typedef struct {
    pk_low_cmd_t cmd;
    uint32_t insn_command;          /* pk_jump_command on this tick [instructions], 0: none */
    uint32_t insn_tick;             /* pk_jump_tick [instructions] */
    uint8_t phase_in, phase_out;    /* pk_phase_t before and after the tick */
} pronk_frame_cmd_out_t;

/* CRC-16/CCITT-FALSE of n bytes, continuing from crc (start: 0xFFFF). */
uint16_t pronk_crc16(const uint8_t *p, size_t n, uint16_t crc);

/* Frame `payload` (n bytes) as `type` into out (at least n + header + trailer bytes):
 * the frame's length, < 0 when n is too long. */
int pronk_frame_encode(uint8_t type, const uint8_t *payload, int n, uint8_t *out, int maxlen);

/* Receiver: feed bytes one at a time. */
typedef struct {
    int state;                      /* position in the frame (internal) */
    uint8_t type;
    uint16_t len, pos;
    uint8_t crc_lo;
    uint8_t payload[PRONK_FRAME_MAX_PAYLOAD];
    uint32_t crc_errors;            /* frames dropped for a bad CRC */
    uint32_t skipped;               /* bytes skipped while hunting for a frame start */
} pronk_frame_rx_t;

#define PRONK_FRAME_RX_FRAME 1      /* a whole frame with a good CRC: type, len, payload */
#define PRONK_FRAME_RX_BAD   (-1)   /* a frame was dropped (bad CRC or length) */
void pronk_frame_rx_init(pronk_frame_rx_t *rx);
int pronk_frame_rx_byte(pronk_frame_rx_t *rx, uint8_t b);

/* Payloads.  put: the number of bytes written (buffers of PRONK_FRAME_MAX_PAYLOAD suffice);
 * get: 0, or -1 when n is not the payload's length (then the output is untouched). */
#define PRONK_FRAME_STATE_LEN    (8 + 4 * 50)
#define PRONK_FRAME_CMD_LEN      (8 + 4 * 60)
#define PRONK_FRAME_CMD_OUT_LEN  (PRONK_FRAME_CMD_LEN + 4 + 4 + 1 + 1)
#define PRONK_FRAME_JUMP_CMD_LEN (8 + 8 + 4 * 6 + 1 + 4 * PK_ACTION_DIM + 4)
#define PRONK_FRAME_STATUS_LEN   (8 + 8 + 4 + 8 + 4 + 4 * PK_ACTION_DIM + 4 * 9 + 4 * 3 + 8 * 6 + 1 + 1)
int pronk_frame_put_state(const pk_low_state_t *st, uint8_t *p);
int pronk_frame_get_state(const uint8_t *p, int n, pk_low_state_t *st);
int pronk_frame_put_cmd_out(const pronk_frame_cmd_out_t *c, uint8_t *p);
int pronk_frame_get_cmd_out(const uint8_t *p, int n, pronk_frame_cmd_out_t *c);
int pronk_frame_put_jump_cmd(const pronk_frame_jump_cmd_t *c, uint8_t *p);
int pronk_frame_get_jump_cmd(const uint8_t *p, int n, pronk_frame_jump_cmd_t *c);
int pronk_frame_put_status(const pk_jump_status_t *s, uint8_t *p);
int pronk_frame_get_status(const uint8_t *p, int n, pk_jump_status_t *s);
int pronk_frame_put_u32s(const uint32_t *v, int count, uint8_t *p);
int pronk_frame_get_u32s(const uint8_t *p, int n, uint32_t *v, int count);

#ifdef __cplusplus
}
#endif

#endif
