/* pil_main.c - the firmware core behind a target-side port: processor in the loop.
 *
 * The Cortex-M image (qemu-system-arm ... -append pil, replay_main.c dispatches here) talks
 * to the host bridge (firmware/image/pil_bridge.c) over UART0 in the frames of
 * msgs/pronk_frame.h: STATE in, CMD_OUT (low_cmd + the tick's instruction counts) and
 * STATUS out, JUMP_CMD / CONFIG / STOP in.  The port does what the LCM port does
 * (firmware/port/pronk_fw.c):
 *   lockstep  a command is computed only for tick > the last one; a repeated tick is answered
 *             with the cached CMD_OUT frame (the host's retransmit never advances the core);
 *             an older tick is ignored
 *   at_tick   a JUMP_CMD is applied at the first state with tick >= at_tick, before that
 *             tick's pk_jump_tick
 *   status    sent on a phase / result change, on the command tick and every 100th tick
 *   watchdog  no good STATE for `watchdog` ms of target time (SysTick) -> pk_jump_damp
 *             (reason WATCHDOG); until then the last command stays the actuators' command
 * A frame with a bad CRC is dropped whole (counted); the host's retransmit recovers it.
 *
 * PK_PIL_EXTRA_WORK=N (demonstration build only, image.mk pil-budget-fail-demo): N extra
 * loop iterations in every tick, inside the measured region, to show the budget gate fail. */
#include <stdint.h>
#include <string.h>

#include "pil_main.h"
#include "pk_board.h"
#include "pronk/pk_jump.h"
#include "pronk_frame.h"

#define PIL_WATCHDOG_MS_DEFAULT 20u     /* as pronk_fw --watchdog-ms */
#define PIL_STATUS_EVERY_TICKS  100     /* as pronk_fw: status at least every 100 ticks */
#define PIL_COUNTS_PER_MS       (PK_SYSCLK_HZ / 1000u)
/* Idle iterations between two polls of an empty UART.  Each poll is an MMIO access, which in
 * QEMU takes the emulator's global lock; polling back to back starves QEMU's I/O thread, which
 * delivers the received bytes one at a time (measured: ~50 ms per tick without the pause). */
#define PIL_POLL_PAUSE_ITERS 2000u
#ifndef PK_PIL_EXTRA_WORK
#define PK_PIL_EXTRA_WORK 0
#endif

typedef struct {
    pk_jump_t jump;
    pk_low_state_t st;
    int64_t last_tick;              /* -1: no state yet */
    uint8_t reply[PRONK_FRAME_MAX]; /* the last CMD_OUT frame (answer to a repeated tick) */
    int reply_len;
    int pending;
    pronk_frame_jump_cmd_t pend;
    uint32_t stats[PRONK_STATS_N];
    uint64_t now;                   /* target time [SysTick counts] */
    uint32_t systick_last;
    uint64_t last_rx;               /* target time of the last good STATE */
    uint64_t watchdog;              /* [counts] */
    pronk_frame_rx_t rx;
} pil_t;

static pil_t P;                     /* static: the ~5 KiB controller stays off the stack */
static uint8_t tx_payload[PRONK_FRAME_MAX_PAYLOAD], tx_frame[PRONK_FRAME_MAX];
extern uint32_t __stack_limit[], __stack_top[];

static void clock_update(pil_t *p)
{
    uint32_t t = pk_systick();
    p->now += pk_systick_elapsed(p->systick_last, t);
    p->systick_last = t;
}

/* Frame n payload bytes of tx_payload as `type` and send them; the frame's length. */
static int send_frame(uint8_t type, int n)
{
    int len = pronk_frame_encode(type, tx_payload, n, tx_frame, (int)sizeof tx_frame);
    if (len > 0) pk_uart_write(tx_frame, len);
    return len;
}

static void send_status(const pil_t *p)
{
    send_frame(PRONK_FRAME_STATUS, pronk_frame_put_status(&p->jump.status, tx_payload));
}

static uint32_t stack_used(void)
{
    const uint32_t *q = __stack_limit;
    while (q < __stack_top && *q == 0xDEADBEEFu) ++q;
    return (uint32_t)((uintptr_t)__stack_top - (uintptr_t)q);
}

#if PK_PIL_EXTRA_WORK
static void extra_work(void)
{
    volatile uint32_t i;
    for (i = 0; i < (uint32_t)PK_PIL_EXTRA_WORK; ++i) {}
}
#endif

/* One new tick: the pending command when due, pk_jump_tick, the answer, the status. */
static void compute_tick(pil_t *p)
{
    pronk_frame_cmd_out_t out;
    uint32_t t0, t1, t2;
    int was_changed = 0;
    memset(&out, 0, sizeof out);
    out.phase_in = (uint8_t)p->jump.phase;
    t0 = pk_systick();
    if (p->pending && p->st.tick >= p->pend.at_tick) {
        (void)pk_jump_command(&p->jump, &p->pend.cmd, &p->st);
        p->pending = 0;
        was_changed = 1;
    }
    t1 = pk_systick();
    pk_jump_tick(&p->jump, &p->st, &out.cmd);
#if PK_PIL_EXTRA_WORK
    extra_work();
#endif
    t2 = pk_systick();
    out.insn_command = was_changed ? pk_systick_elapsed(t0, t1) * PK_INSN_PER_COUNT : 0u;
    out.insn_tick = pk_systick_elapsed(t1, t2) * PK_INSN_PER_COUNT;
    out.phase_out = (uint8_t)p->jump.phase;
    p->reply_len =
        pronk_frame_encode(PRONK_FRAME_CMD_OUT, tx_payload, pronk_frame_put_cmd_out(&out, tx_payload),
                           p->reply, (int)sizeof p->reply);
    pk_uart_write(p->reply, p->reply_len);
    p->last_tick = p->st.tick;
    p->stats[PRONK_STATS_ticks]++;
    if (p->jump.status.changed || was_changed || p->st.tick % PIL_STATUS_EVERY_TICKS == 0) send_status(p);
}

static void on_state(pil_t *p, const uint8_t *payload, int n)
{
    pk_low_state_t m;
    if (pronk_frame_get_state(payload, n, &m) != 0) {
        p->stats[PRONK_STATS_bad_frames]++;
        return;
    }
    p->last_rx = p->now;
    if (p->last_tick >= 0 && m.tick == p->last_tick) {           /* retransmit: cached answer */
        if (p->reply_len > 0) pk_uart_write(p->reply, p->reply_len);
        p->stats[PRONK_STATS_retx]++;
        return;
    }
    if (p->last_tick >= 0 && m.tick < p->last_tick) return;       /* stale */
    if (p->last_tick >= 0 && m.tick > p->last_tick + 1) p->stats[PRONK_STATS_gaps]++;
    p->st = m;
    compute_tick(p);
}

/* One good frame; 1 when the host asked to stop. */
static int on_frame(pil_t *p, uint8_t type, const uint8_t *payload, int n)
{
    uint32_t v;
    switch (type) {
    case PRONK_FRAME_STATE: on_state(p, payload, n); return 0;
    case PRONK_FRAME_JUMP_CMD:
        if (pronk_frame_get_jump_cmd(payload, n, &p->pend) == 0) p->pending = 1;
        else p->stats[PRONK_STATS_bad_frames]++;
        return 0;
    case PRONK_FRAME_CONFIG:
        if (pronk_frame_get_u32s(payload, n, &v, 1) == 0) p->watchdog = (uint64_t)v * PIL_COUNTS_PER_MS;
        else p->stats[PRONK_STATS_bad_frames]++;
        return 0;
    case PRONK_FRAME_STOP: return 1;
    default:               p->stats[PRONK_STATS_bad_frames]++; return 0;
    }
}

static void poll_pause(void)
{
    volatile uint32_t i;
    for (i = 0; i < PIL_POLL_PAUSE_ITERS; ++i) {}
}

static void watchdog_check(pil_t *p)
{
    if (p->last_tick < 0 || p->jump.phase == PK_PHASE_DAMPING || p->now - p->last_rx <= p->watchdog) return;
    pk_jump_damp(&p->jump, PK_REASON_WATCHDOG);
    p->stats[PRONK_STATS_watchdog]++;
    send_status(p);
}

int pk_pil_main(const pk_mlp_t *net)
{
    uint32_t hello[2];
    pil_t *p = &P;
    pk_systick_init();
    pk_uart_init();
    pk_jump_init(&p->jump, &pk_robot_go1, net);
    pronk_frame_rx_init(&p->rx);
    p->last_tick = -1;
    p->watchdog = (uint64_t)PIL_WATCHDOG_MS_DEFAULT * PIL_COUNTS_PER_MS;
    p->systick_last = pk_systick();
    hello[0] = PRONK_FRAME_VERSION;
    hello[1] = (uint32_t)sizeof(pk_jump_t);
    send_frame(PRONK_FRAME_HELLO, pronk_frame_put_u32s(hello, 2, tx_payload));
    for (;;) {
        int b = pk_uart_getc(), r;
        clock_update(p);
        if (b < 0) {
            watchdog_check(p);
            poll_pause();
            continue;
        }
        r = pronk_frame_rx_byte(&p->rx, (uint8_t)b);
        if (r == PRONK_FRAME_RX_FRAME && on_frame(p, p->rx.type, p->rx.payload, p->rx.len)) break;
    }
    p->stats[PRONK_STATS_crc_errors] = p->rx.crc_errors;
    p->stats[PRONK_STATS_stack_used] = stack_used();
    send_frame(PRONK_FRAME_STATS, pronk_frame_put_u32s(p->stats, PRONK_STATS_N, tx_payload));
    return 0;
}
