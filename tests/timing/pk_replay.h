/* pk_replay.h - the replay file formats (tests/timing/replay_format.md), as C99 byte
 * (de)serialisers with no I/O, shared by the host tools and the target harness.
 * All multi-byte fields are little-endian and packed at the offsets below, so the files do
 * not depend on struct padding, the compiler or the machine. */
#ifndef PK_REPLAY_H
#define PK_REPLAY_H

#include <stdint.h>
#include <string.h>
#include "pronk/pk_jump.h"

#define PKR_MAGIC          "PKRPLAY1"   /* recording: inputs */
#define PKR_OUT_MAGIC      "PKROUT01"   /* replay output: commands + counts */
#define PKR_VERSION        1u
#define PKR_HEADER_SIZE    160u
#define PKR_STATE_SIZE     208u         /* int64 tick + 50 floats */
#define PKR_OUT_HEADER_SIZE 32u
#define PKR_OUT_REC_SIZE   272u         /* see pkr_put_out */
#define PKR_FLAG_SYNTHETIC 1u           /* produced by a model, not by a robot or the HIL sim */
#define PKR_FLAG_HIL       2u

typedef struct {
    uint32_t version, n_ticks, flags;
    int64_t cmd_tick;           /* pk_jump_command is offered after the input of this tick ... */
    pk_jump_cmd_t cmd;          /* ... (and before pk_jump_step of the same tick) */
    char robot[16];             /* "go1" */
    char source[17];            /* free text, 16 chars stored, e.g. "synth-fakeplant1" */
} pkr_header_t;

/* ---- little-endian primitives ---- */
static inline void pkr_put_u32(uint8_t *p, uint32_t v)
{ p[0] = (uint8_t)v; p[1] = (uint8_t)(v >> 8); p[2] = (uint8_t)(v >> 16); p[3] = (uint8_t)(v >> 24); }
static inline uint32_t pkr_get_u32(const uint8_t *p)
{ return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24); }
static inline void pkr_put_i64(uint8_t *p, int64_t v)
{ uint64_t u = (uint64_t)v; pkr_put_u32(p, (uint32_t)u); pkr_put_u32(p + 4, (uint32_t)(u >> 32)); }
static inline int64_t pkr_get_i64(const uint8_t *p)
{ return (int64_t)((uint64_t)pkr_get_u32(p) | ((uint64_t)pkr_get_u32(p + 4) << 32)); }
static inline void pkr_put_f32(uint8_t *p, float f)
{ uint32_t u; memcpy(&u, &f, 4); pkr_put_u32(p, u); }
static inline float pkr_get_f32(const uint8_t *p)
{ uint32_t u = pkr_get_u32(p); float f; memcpy(&f, &u, 4); return f; }
static inline void pkr_put_fv(uint8_t *p, const float *v, int n)
{ int i; for (i = 0; i < n; ++i) pkr_put_f32(p + 4 * i, v[i]); }
static inline void pkr_get_fv(const uint8_t *p, float *v, int n)
{ int i; for (i = 0; i < n; ++i) v[i] = pkr_get_f32(p + 4 * i); }

/* ---- header: 160 bytes ---- */
static inline void pkr_put_header(uint8_t b[PKR_HEADER_SIZE], const pkr_header_t *h)
{
    memset(b, 0, PKR_HEADER_SIZE);
    memcpy(b, PKR_MAGIC, 8);
    pkr_put_u32(b + 8, PKR_VERSION);
    pkr_put_u32(b + 12, PKR_HEADER_SIZE);
    pkr_put_u32(b + 16, PKR_STATE_SIZE);
    pkr_put_u32(b + 20, h->n_ticks);
    pkr_put_u32(b + 24, h->flags);
    pkr_put_f32(b + 28, h->cmd.max_shorten);                  /* was reserved (0 = exact) */
    pkr_put_i64(b + 32, h->cmd_tick);
    pkr_put_i64(b + 40, h->cmd.id);
    pkr_put_f32(b + 48, h->cmd.target.dx);
    pkr_put_f32(b + 52, h->cmd.target.dy);
    pkr_put_f32(b + 56, h->cmd.target.dz);
    pkr_put_f32(b + 60, h->cmd.target.droll);
    pkr_put_f32(b + 64, h->cmd.target.dpitch);
    pkr_put_f32(b + 68, h->cmd.target.dyaw);
    pkr_put_u32(b + 72, (uint32_t)h->cmd.use_action);
    pkr_put_fv(b + 76, h->cmd.action, PK_ACTION_DIM);        /* 76 .. 128 */
    memcpy(b + 128, h->robot, 16);                            /* 128 .. 144, NUL padded */
    memcpy(b + 144, h->source, 16);                           /* first 16 chars of source */
}

/* Returns 0 if the header is valid. */
static inline int pkr_get_header(const uint8_t b[PKR_HEADER_SIZE], pkr_header_t *h)
{
    memset(h, 0, sizeof *h);
    if (memcmp(b, PKR_MAGIC, 8) != 0) return 1;
    if (pkr_get_u32(b + 8) != PKR_VERSION || pkr_get_u32(b + 12) != PKR_HEADER_SIZE
        || pkr_get_u32(b + 16) != PKR_STATE_SIZE) return 2;
    h->version = PKR_VERSION;
    h->n_ticks = pkr_get_u32(b + 20);
    h->flags = pkr_get_u32(b + 24);
    h->cmd.max_shorten = pkr_get_f32(b + 28);
    h->cmd_tick = pkr_get_i64(b + 32);
    h->cmd.id = pkr_get_i64(b + 40);
    h->cmd.target.dx = pkr_get_f32(b + 48);
    h->cmd.target.dy = pkr_get_f32(b + 52);
    h->cmd.target.dz = pkr_get_f32(b + 56);
    h->cmd.target.droll = pkr_get_f32(b + 60);
    h->cmd.target.dpitch = pkr_get_f32(b + 64);
    h->cmd.target.dyaw = pkr_get_f32(b + 68);
    h->cmd.use_action = (int)pkr_get_u32(b + 72);
    pkr_get_fv(b + 76, h->cmd.action, PK_ACTION_DIM);
    memcpy(h->robot, b + 128, 15);
    memcpy(h->source, b + 144, 16);
    return 0;
}

/* ---- one low_state: 208 bytes, pk_low_state_t field order ---- */
static inline void pkr_put_state(uint8_t b[PKR_STATE_SIZE], const pk_low_state_t *s)
{
    pkr_put_i64(b, s->tick);
    pkr_put_fv(b + 8, s->q, 12);
    pkr_put_fv(b + 56, s->dq, 12);
    pkr_put_fv(b + 104, s->tau_est, 12);
    pkr_put_fv(b + 152, s->foot_force, 4);
    pkr_put_fv(b + 168, s->quat, 4);
    pkr_put_fv(b + 184, s->gyro, 3);
    pkr_put_fv(b + 196, s->accel, 3);
}
static inline void pkr_get_state(const uint8_t b[PKR_STATE_SIZE], pk_low_state_t *s)
{
    s->tick = pkr_get_i64(b);
    pkr_get_fv(b + 8, s->q, 12);
    pkr_get_fv(b + 56, s->dq, 12);
    pkr_get_fv(b + 104, s->tau_est, 12);
    pkr_get_fv(b + 152, s->foot_force, 4);
    pkr_get_fv(b + 168, s->quat, 4);
    pkr_get_fv(b + 184, s->gyro, 3);
    pkr_get_fv(b + 196, s->accel, 3);
}

/* ---- replay output: 32-byte header, then one 272-byte record per tick ----
 *   0 int64 tick | 8 int32 phase before step | 12 int32 phase after | 16 int32 result
 *  20 int32 reason | 24 uint32 counts of pk_jump_step | 28 uint32 counts of pk_jump_command
 *  (0 on ticks without a command; counts are SysTick counts on the target, 0 on the host)
 *  32 float q_des[12] dq_des[12] kp[12] kd[12] tau_ff[12] */
static inline void pkr_put_out_header(uint8_t b[PKR_OUT_HEADER_SIZE], uint32_t n_ticks,
                                      uint32_t counts_per_unit)
{
    memset(b, 0, PKR_OUT_HEADER_SIZE);
    memcpy(b, PKR_OUT_MAGIC, 8);
    pkr_put_u32(b + 8, PKR_VERSION);
    pkr_put_u32(b + 12, PKR_OUT_HEADER_SIZE);
    pkr_put_u32(b + 16, PKR_OUT_REC_SIZE);
    pkr_put_u32(b + 20, n_ticks);
    pkr_put_u32(b + 24, counts_per_unit);   /* instructions per count (40 on mps2), 0: none */
}
static inline void pkr_put_out(uint8_t b[PKR_OUT_REC_SIZE], const pk_low_cmd_t *c, int phase_in,
                               int phase_out, int result, int reason, uint32_t n_step,
                               uint32_t n_cmd)
{
    pkr_put_i64(b, c->tick);
    pkr_put_u32(b + 8, (uint32_t)phase_in);
    pkr_put_u32(b + 12, (uint32_t)phase_out);
    pkr_put_u32(b + 16, (uint32_t)result);
    pkr_put_u32(b + 20, (uint32_t)reason);
    pkr_put_u32(b + 24, n_step);
    pkr_put_u32(b + 28, n_cmd);
    pkr_put_fv(b + 32, c->q_des, 12);
    pkr_put_fv(b + 80, c->dq_des, 12);
    pkr_put_fv(b + 128, c->kp, 12);
    pkr_put_fv(b + 176, c->kd, 12);
    pkr_put_fv(b + 224, c->tau_ff, 12);
}

#endif
