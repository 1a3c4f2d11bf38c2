/* pronk_wire.c - pk_* <-> pronk_* conversions (msgs/pronk_wire.h).  The per-tick messages
 * are copied through the field tables of msgs/pronk_fields.h; the compile-time checks below
 * fail when a struct and its table (or its LCM type) stop matching. */
#include "pronk_wire.h"

#include <string.h>

#include "pronk_fields.h"

/* C99 compile-time check: a negative array size when cond is false. */
#define PRONK_WIRE_CHECK(name, cond) typedef char pronk_wire_check_##name[(cond) ? 1 : -1]

#define PRONK_WIRE_SAME_FIELD(pk, msg, f, n) \
    (sizeof(((const pk *)0)->f) == (n) * sizeof(float) && sizeof(((const msg *)0)->f) == (n) * sizeof(float))

#define PRONK_WIRE_STATE_FIELD(a, f, n) \
    PRONK_WIRE_CHECK(state_##f, PRONK_WIRE_SAME_FIELD(pk_low_state_t, pronk_low_state_t, f, n));
PRONK_LOW_STATE_ARRAYS(PRONK_WIRE_STATE_FIELD, ~)
#define PRONK_WIRE_CMD_FIELD(a, f, n) \
    PRONK_WIRE_CHECK(cmd_##f, PRONK_WIRE_SAME_FIELD(pk_low_cmd_t, pronk_low_cmd_t, f, n));
PRONK_LOW_CMD_ARRAYS(PRONK_WIRE_CMD_FIELD, ~)
/* The tables cover the structs whole (tick + the arrays, no field left out). */
PRONK_WIRE_CHECK(state_whole,
                 sizeof(pk_low_state_t)
                         == sizeof(int64_t) + sizeof(float) * PRONK_FLOATS(PRONK_LOW_STATE_ARRAYS)
                     && sizeof(pronk_low_state_t) == sizeof(pk_low_state_t));
PRONK_WIRE_CHECK(cmd_whole,
                 sizeof(pk_low_cmd_t) == sizeof(int64_t) + sizeof(float) * PRONK_FLOATS(PRONK_LOW_CMD_ARRAYS)
                     && sizeof(pronk_low_cmd_t) == sizeof(pk_low_cmd_t));
PRONK_WIRE_CHECK(action_dim,
                 sizeof(((const pronk_jump_status_t *)0)->action) == PK_ACTION_DIM * sizeof(float)
                     && sizeof(((const pronk_jump_command_t *)0)->action) == PK_ACTION_DIM * sizeof(double));

#define PRONK_WIRE_COPY(a, f, n) memcpy(dst->f, src->f, sizeof dst->f);

void pronk_wire_low_state_to_msg(const pk_low_state_t *src, pronk_low_state_t *dst)
{
    memset(dst, 0, sizeof *dst);
    dst->tick = src->tick;
    PRONK_LOW_STATE_ARRAYS(PRONK_WIRE_COPY, ~)
}

void pronk_wire_low_state_from_msg(const pronk_low_state_t *src, pk_low_state_t *dst)
{
    dst->tick = src->tick;
    PRONK_LOW_STATE_ARRAYS(PRONK_WIRE_COPY, ~)
}

void pronk_wire_low_cmd_to_msg(const pk_low_cmd_t *src, pronk_low_cmd_t *dst)
{
    memset(dst, 0, sizeof *dst);
    dst->tick = src->tick;
    PRONK_LOW_CMD_ARRAYS(PRONK_WIRE_COPY, ~)
}

void pronk_wire_low_cmd_from_msg(const pronk_low_cmd_t *src, pk_low_cmd_t *dst)
{
    dst->tick = src->tick;
    PRONK_LOW_CMD_ARRAYS(PRONK_WIRE_COPY, ~)
}

void pronk_wire_jump_status_to_msg(const pk_jump_status_t *s, pronk_jump_status_t *m)
{
    int i;
    memset(m, 0, sizeof *m);
    m->tick = s->tick;
    m->id = s->id;
    m->phase = (int8_t)s->phase;
    m->result = (int8_t)s->result;
    m->reason = (int8_t)s->reason;
    m->excess = s->excess;
    m->rejected_id = s->rejected_id;
    m->rejected_reason = (int8_t)s->rejected_reason;
    for (i = 0; i < PK_ACTION_DIM; ++i) m->action[i] = s->action[i];
    for (i = 0; i < 3; ++i) {
        m->liftoff_pos[i] = s->liftoff_pos[i];
        m->liftoff_vel[i] = s->liftoff_vel[i];
        m->landing_pos[i] = s->landing_pos[i];
    }
    m->apex_height = s->apex_height;
    m->t_liftoff = s->t_liftoff;
    m->scale = s->scale;
    m->tick_liftoff = s->tick_liftoff;
    m->tick_apex = s->tick_apex;
    m->tick_touchdown = s->tick_touchdown;
    m->tick_stand = s->tick_stand;
    m->ready = (int8_t)(s->ready != 0);
    m->tick_end = s->tick_end;
    m->bad_states = s->bad_states;
}

void pronk_wire_jump_cmd_from_msg(const pronk_jump_command_t *m, pk_jump_cmd_t *c)
{
    int i;
    memset(c, 0, sizeof *c);
    c->id = m->id;
    c->target.dx = (float)m->target[0];
    c->target.dy = (float)m->target[1];
    c->target.dz = (float)m->target[2];
    c->target.droll = (float)m->target[3];
    c->target.dpitch = (float)m->target[4];
    c->target.dyaw = (float)m->target[5];
    c->use_action = m->use_action != 0;
    for (i = 0; i < PK_ACTION_DIM; ++i) c->action[i] = (float)m->action[i];
    c->max_shorten = m->max_shorten;   /* range-checked by pk_jump_command */
}

int pronk_wire_encode_low_state(const pk_low_state_t *st, void *buf, int maxlen)
{
    pronk_low_state_t m;
    pronk_wire_low_state_to_msg(st, &m);
    return pronk_low_state_t_encode(buf, 0, maxlen, &m);
}

int pronk_wire_decode_low_state(const void *buf, int len, pk_low_state_t *st)
{
    pronk_low_state_t m;
    int n = pronk_low_state_t_decode(buf, 0, len, &m);
    if (n >= 0) pronk_wire_low_state_from_msg(&m, st);
    return n;
}

int pronk_wire_encode_low_cmd(const pk_low_cmd_t *c, void *buf, int maxlen)
{
    pronk_low_cmd_t m;
    pronk_wire_low_cmd_to_msg(c, &m);
    return pronk_low_cmd_t_encode(buf, 0, maxlen, &m);
}

int pronk_wire_decode_low_cmd(const void *buf, int len, pk_low_cmd_t *c)
{
    pronk_low_cmd_t m;
    int n = pronk_low_cmd_t_decode(buf, 0, len, &m);
    if (n >= 0) pronk_wire_low_cmd_from_msg(&m, c);
    return n;
}
