/* pronk_frame.c - frames, CRC and payloads of the processor-in-the-loop link (pronk_frame.h). */
#include "pronk_frame.h"

#include <string.h>

#include "pronk_fields.h"

#define PRONK_FRAME_CHECK(name, cond) typedef char pronk_frame_check_##name[(cond) ? 1 : -1]
PRONK_FRAME_CHECK(state_len, PRONK_FRAME_STATE_LEN == 8 + 4 * PRONK_FLOATS(PRONK_LOW_STATE_ARRAYS));
PRONK_FRAME_CHECK(cmd_len, PRONK_FRAME_CMD_LEN == 8 + 4 * PRONK_FLOATS(PRONK_LOW_CMD_ARRAYS));
PRONK_FRAME_CHECK(max_payload,
                  PRONK_FRAME_CMD_OUT_LEN <= PRONK_FRAME_MAX_PAYLOAD
                      && PRONK_FRAME_STATUS_LEN <= PRONK_FRAME_MAX_PAYLOAD
                      && 4 * PRONK_STATS_N <= PRONK_FRAME_MAX_PAYLOAD);

enum { RX_SYNC0, RX_SYNC1, RX_TYPE, RX_LEN0, RX_LEN1, RX_PAYLOAD, RX_CRC0, RX_CRC1 };

uint16_t pronk_crc16(const uint8_t *p, size_t n, uint16_t crc)
{
    size_t i;
    int b;
    for (i = 0; i < n; ++i) {
        crc ^= (uint16_t)((uint16_t)p[i] << 8);
        for (b = 0; b < 8; ++b)
            crc = (uint16_t)((crc & 0x8000u) ? ((unsigned)crc << 1) ^ 0x1021u : (unsigned)crc << 1);
    }
    return crc;
}

int pronk_frame_encode(uint8_t type, const uint8_t *payload, int n, uint8_t *out, int maxlen)
{
    uint16_t crc;
    if (n < 0 || n > PRONK_FRAME_MAX_PAYLOAD || n + PRONK_FRAME_HEADER + PRONK_FRAME_TRAILER > maxlen)
        return -1;
    out[0] = PRONK_FRAME_SYNC0;
    out[1] = PRONK_FRAME_SYNC1;
    out[2] = type;
    out[3] = (uint8_t)(n & 0xFF);
    out[4] = (uint8_t)(n >> 8);
    if (n) memcpy(out + PRONK_FRAME_HEADER, payload, (size_t)n);
    crc = pronk_crc16(out + 2, (size_t)n + 3u, 0xFFFFu);
    out[PRONK_FRAME_HEADER + n] = (uint8_t)(crc & 0xFF);
    out[PRONK_FRAME_HEADER + n + 1] = (uint8_t)(crc >> 8);
    return n + PRONK_FRAME_HEADER + PRONK_FRAME_TRAILER;
}

void pronk_frame_rx_init(pronk_frame_rx_t *rx) { memset(rx, 0, sizeof *rx); }

/* The CRC of the frame held in rx (type, length, payload). */
static uint16_t rx_crc(const pronk_frame_rx_t *rx)
{
    uint8_t h[3];
    h[0] = rx->type;
    h[1] = (uint8_t)(rx->len & 0xFF);
    h[2] = (uint8_t)(rx->len >> 8);
    return pronk_crc16(rx->payload, rx->len, pronk_crc16(h, 3u, 0xFFFFu));
}

int pronk_frame_rx_byte(pronk_frame_rx_t *rx, uint8_t b)
{
    switch (rx->state) {
    case RX_SYNC0:
        if (b == PRONK_FRAME_SYNC0) rx->state = RX_SYNC1;
        else rx->skipped++;
        return 0;
    case RX_SYNC1:
        if (b == PRONK_FRAME_SYNC1) rx->state = RX_TYPE;
        else {
            rx->skipped++;
            rx->state = b == PRONK_FRAME_SYNC0 ? RX_SYNC1 : RX_SYNC0;
        }
        return 0;
    case RX_TYPE:
        rx->type = b;
        rx->state = RX_LEN0;
        return 0;
    case RX_LEN0:
        rx->len = b;
        rx->state = RX_LEN1;
        return 0;
    case RX_LEN1:
        rx->len = (uint16_t)(rx->len | (uint16_t)(b << 8));
        rx->pos = 0;
        if (rx->len > PRONK_FRAME_MAX_PAYLOAD) {
            rx->crc_errors++;
            rx->state = RX_SYNC0;
            return PRONK_FRAME_RX_BAD;
        }
        rx->state = rx->len ? RX_PAYLOAD : RX_CRC0;
        return 0;
    case RX_PAYLOAD:
        rx->payload[rx->pos++] = b;
        if (rx->pos == rx->len) rx->state = RX_CRC0;
        return 0;
    case RX_CRC0:
        rx->crc_lo = b;
        rx->state = RX_CRC1;
        return 0;
    default:
        rx->state = RX_SYNC0;
        if ((uint16_t)(rx->crc_lo | (uint16_t)(b << 8)) == rx_crc(rx)) return PRONK_FRAME_RX_FRAME;
        rx->crc_errors++;
        return PRONK_FRAME_RX_BAD;
    }
}

/* ------------------------------------------------------------------ little-endian fields */
static uint8_t *put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
    return p + 4;
}
static const uint8_t *get_u32(const uint8_t *p, uint32_t *v)
{
    *v = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
    return p + 4;
}
static uint8_t *put_i64(uint8_t *p, int64_t v)
{
    uint64_t u = (uint64_t)v;
    p = put_u32(p, (uint32_t)(u & 0xFFFFFFFFu));
    return put_u32(p, (uint32_t)(u >> 32));
}
static const uint8_t *get_i64(const uint8_t *p, int64_t *v)
{
    uint32_t lo, hi;
    p = get_u32(p, &lo);
    p = get_u32(p, &hi);
    *v = (int64_t)((uint64_t)hi << 32 | (uint64_t)lo);
    return p;
}
static uint8_t *put_f32s(uint8_t *p, const float *v, int n)
{
    int i;
    uint32_t u;
    for (i = 0; i < n; ++i) {
        memcpy(&u, &v[i], 4);
        p = put_u32(p, u);
    }
    return p;
}
static const uint8_t *get_f32s(const uint8_t *p, float *v, int n)
{
    int i;
    uint32_t u;
    for (i = 0; i < n; ++i) {
        p = get_u32(p, &u);
        memcpy(&v[i], &u, 4);
    }
    return p;
}
static uint8_t *put_i64s(uint8_t *p, const int64_t *v, int n)
{
    int i;
    for (i = 0; i < n; ++i) p = put_i64(p, v[i]);
    return p;
}

/* ------------------------------------------------------------------ per-tick structs */
#define PRONK_FRAME_PUT_ARR(a, f, n) p = put_f32s(p, (a)->f, (n));
#define PRONK_FRAME_GET_ARR(a, f, n) q = get_f32s(q, (a)->f, (n));

int pronk_frame_put_state(const pk_low_state_t *st, uint8_t *p)
{
    uint8_t *p0 = p;
    p = put_i64(p, st->tick);
    PRONK_LOW_STATE_ARRAYS(PRONK_FRAME_PUT_ARR, st)
    return (int)(p - p0);
}

int pronk_frame_get_state(const uint8_t *p, int n, pk_low_state_t *st)
{
    const uint8_t *q = p;
    if (n != PRONK_FRAME_STATE_LEN) return -1;
    q = get_i64(q, &st->tick);
    PRONK_LOW_STATE_ARRAYS(PRONK_FRAME_GET_ARR, st)
    return 0;
}

int pronk_frame_put_cmd_out(const pronk_frame_cmd_out_t *c, uint8_t *p)
{
    uint8_t *p0 = p;
    p = put_i64(p, c->cmd.tick);
    PRONK_LOW_CMD_ARRAYS(PRONK_FRAME_PUT_ARR, &c->cmd)
    p = put_u32(p, c->insn_command);
    p = put_u32(p, c->insn_tick);
    *p++ = c->phase_in;
    *p++ = c->phase_out;
    return (int)(p - p0);
}

int pronk_frame_get_cmd_out(const uint8_t *p, int n, pronk_frame_cmd_out_t *c)
{
    const uint8_t *q = p;
    if (n != PRONK_FRAME_CMD_OUT_LEN) return -1;
    q = get_i64(q, &c->cmd.tick);
    PRONK_LOW_CMD_ARRAYS(PRONK_FRAME_GET_ARR, &c->cmd)
    q = get_u32(q, &c->insn_command);
    q = get_u32(q, &c->insn_tick);
    c->phase_in = q[0];
    c->phase_out = q[1];
    return 0;
}

/* ------------------------------------------------------------------ jump command */
int pronk_frame_put_jump_cmd(const pronk_frame_jump_cmd_t *c, uint8_t *p)
{
    uint8_t *p0 = p;
    const pk_target_t *t = &c->cmd.target;
    const float tg[6] = { t->dx, t->dy, t->dz, t->droll, t->dpitch, t->dyaw };
    p = put_i64(p, c->cmd.id);
    p = put_i64(p, c->at_tick);
    p = put_f32s(p, tg, 6);
    *p++ = (uint8_t)(c->cmd.use_action != 0);
    p = put_f32s(p, c->cmd.action, PK_ACTION_DIM);
    p = put_f32s(p, &c->cmd.max_shorten, 1);
    return (int)(p - p0);
}

int pronk_frame_get_jump_cmd(const uint8_t *p, int n, pronk_frame_jump_cmd_t *c)
{
    const uint8_t *q = p;
    float tg[6];
    if (n != PRONK_FRAME_JUMP_CMD_LEN) return -1;
    memset(c, 0, sizeof *c);
    q = get_i64(q, &c->cmd.id);
    q = get_i64(q, &c->at_tick);
    q = get_f32s(q, tg, 6);
    c->cmd.target.dx = tg[0];
    c->cmd.target.dy = tg[1];
    c->cmd.target.dz = tg[2];
    c->cmd.target.droll = tg[3];
    c->cmd.target.dpitch = tg[4];
    c->cmd.target.dyaw = tg[5];
    c->cmd.use_action = *q++ != 0;
    q = get_f32s(q, c->cmd.action, PK_ACTION_DIM);
    (void)get_f32s(q, &c->cmd.max_shorten, 1);
    return 0;
}

/* ------------------------------------------------------------------ status */
int pronk_frame_put_status(const pk_jump_status_t *s, uint8_t *p)
{
    uint8_t *p0 = p;
    const int64_t ticks[6] = { s->tick_liftoff, s->tick_apex, s->tick_touchdown,
                               s->tick_stand,   s->tick_end,  s->bad_states };
    p = put_i64(p, s->tick);
    p = put_i64(p, s->id);
    *p++ = (uint8_t)s->phase;
    *p++ = (uint8_t)s->result;
    *p++ = (uint8_t)s->reason;
    *p++ = (uint8_t)s->rejected_reason;
    p = put_i64(p, s->rejected_id);
    p = put_f32s(p, &s->excess, 1);
    p = put_f32s(p, s->action, PK_ACTION_DIM);
    p = put_f32s(p, s->liftoff_pos, 3);
    p = put_f32s(p, s->liftoff_vel, 3);
    p = put_f32s(p, s->landing_pos, 3);
    p = put_f32s(p, &s->apex_height, 1);
    p = put_f32s(p, &s->t_liftoff, 1);
    p = put_f32s(p, &s->scale, 1);
    p = put_i64s(p, ticks, 6);
    *p++ = (uint8_t)(s->changed != 0);
    *p++ = (uint8_t)(s->ready != 0);
    return (int)(p - p0);
}

int pronk_frame_get_status(const uint8_t *p, int n, pk_jump_status_t *s)
{
    const uint8_t *q = p;
    if (n != PRONK_FRAME_STATUS_LEN) return -1;
    memset(s, 0, sizeof *s);
    q = get_i64(q, &s->tick);
    q = get_i64(q, &s->id);
    s->phase = (pk_phase_t)q[0];
    s->result = (pk_result_t)q[1];
    s->reason = (pk_reason_t)q[2];
    s->rejected_reason = (pk_reason_t)q[3];
    q = get_i64(q + 4, &s->rejected_id);
    q = get_f32s(q, &s->excess, 1);
    q = get_f32s(q, s->action, PK_ACTION_DIM);
    q = get_f32s(q, s->liftoff_pos, 3);
    q = get_f32s(q, s->liftoff_vel, 3);
    q = get_f32s(q, s->landing_pos, 3);
    q = get_f32s(q, &s->apex_height, 1);
    q = get_f32s(q, &s->t_liftoff, 1);
    q = get_f32s(q, &s->scale, 1);
    q = get_i64(q, &s->tick_liftoff);
    q = get_i64(q, &s->tick_apex);
    q = get_i64(q, &s->tick_touchdown);
    q = get_i64(q, &s->tick_stand);
    q = get_i64(q, &s->tick_end);
    q = get_i64(q, &s->bad_states);
    s->changed = q[0] != 0;
    s->ready = q[1] != 0;
    return 0;
}

/* ------------------------------------------------------------------ counters */
int pronk_frame_put_u32s(const uint32_t *v, int count, uint8_t *p)
{
    int i;
    for (i = 0; i < count; ++i) p = put_u32(p, v[i]);
    return 4 * count;
}

int pronk_frame_get_u32s(const uint8_t *p, int n, uint32_t *v, int count)
{
    int i;
    if (n != 4 * count) return -1;
    for (i = 0; i < count; ++i) p = get_u32(p, &v[i]);
    return 0;
}
