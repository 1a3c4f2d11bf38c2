/* pk_replay.h - the replay file formats (tests/timing/replay_format.md), as C99 byte
 * (de)serialisers with no I/O, shared by the host tools and the target harness.
 * All multi-byte fields are little-endian and packed in the order of the field tables below,
 * so the files do not depend on struct padding, the compiler or the machine. */
#ifndef PK_REPLAY_H
#define PK_REPLAY_H

#include <stdint.h>
#include <string.h>
#include "pronk/pk_jump.h"
#include "pronk_fields.h"

#define PKR_MAGIC          "PKRPLAY1"   /* recording: inputs */
#define PKR_OUT_MAGIC      "PKROUT01"   /* replay output: commands + counts */
#define PKR_VERSION        1u
#define PKR_HEADER_SIZE    160u
#define PKR_STATE_SIZE     208u         /* int64 tick + 50 floats (PKR_STATE_FIELDS) */
#define PKR_OUT_HEADER_SIZE 32u
#define PKR_OUT_REC_SIZE   272u         /* see PKR_OUT_FIELDS */
#define PKR_FLAG_SYNTHETIC 1u           /* produced by a model, not by a robot or the HIL sim */
#define PKR_FLAG_HIL       2u

typedef struct {
    uint32_t version, n_ticks, flags;
    int64_t cmd_tick;           /* pk_jump_command is offered after the input of this tick ... */
    pk_jump_cmd_t cmd;          /* ... (and before pk_jump_tick of the same tick) */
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

/* ---- field tables ----
 * Every record is laid out by one table, read by its encoder, its decoder and
 * tests/timing/test_replay_format.c (which checks replay_format.md against it).
 * Entries: X(kind, count, field, name).  Kinds and their bytes:
 *   MAGIC  char[count]  the constant string `field`     CONST  uint32  the constant `field`
 *   U32    uint32       I32  int32 (stored as uint32)    I64    int64
 *   F32    float        F32V float[count]                CHARS  char[count], NUL padded
 *   TARGET float[6]     pk_target_t dx dy dz droll dpitch dyaw
 * `field` is an expression in the scope of the encoder / decoder (h->field for the header).
 * `name` is the start of the field's row in replay_format.md. */
#define PKR_BYTES_MAGIC(n)  ((uint32_t)(n))
#define PKR_BYTES_CONST(n)  4u
#define PKR_BYTES_U32(n)    4u
#define PKR_BYTES_I32(n)    4u
#define PKR_BYTES_I64(n)    8u
#define PKR_BYTES_F32(n)    4u
#define PKR_BYTES_F32V(n)   (4u * (uint32_t)(n))
#define PKR_BYTES_CHARS(n)  ((uint32_t)(n))
#define PKR_BYTES_TARGET(n) 24u
#define PKR_FIELD_BYTES_(kind, n, f, name) + PKR_BYTES_##kind(n)
#define PKR_RECORD_BYTES(table) (0u table(PKR_FIELD_BYTES_))

/* .pkr header, 160 bytes: the identification, then the fields of pkr_header_t */
#define PKR_HEADER_FIELDS(X) PKR_HEADER_ID_FIELDS(X) PKR_HEADER_DATA_FIELDS(X)
#define PKR_HEADER_ID_FIELDS(X)                              \
    X(MAGIC,  8,  PKR_MAGIC,        "magic")                 \
    X(CONST,  1,  PKR_VERSION,      "version")               \
    X(CONST,  1,  PKR_HEADER_SIZE,  "header size")           \
    X(CONST,  1,  PKR_STATE_SIZE,   "state record size")
#define PKR_HEADER_DATA_FIELDS(X)                            \
    X(U32,    1,  h->n_ticks,       "n_ticks")               \
    X(U32,    1,  h->flags,         "flags")                 \
    X(F32,    1,  h->cmd.max_shorten, "cmd.max_shorten")     \
    X(I64,    1,  h->cmd_tick,      "cmd_tick")              \
    X(I64,    1,  h->cmd.id,        "cmd.id")                \
    X(TARGET, 6,  h->cmd.target,    "cmd.target")            \
    X(U32,    1,  h->cmd.use_action, "cmd.use_action")       \
    X(F32V,   PK_ACTION_DIM, h->cmd.action, "cmd.action")    \
    X(CHARS,  16, h->robot,         "robot")                 \
    X(CHARS,  16, h->source,        "source")

/* .pkr state record, 208 bytes: pk_low_state_t (tick, then the arrays of msgs/pronk_fields.h) */
#define PKR_STATE_ARRAY_(X, f, n) X(F32V, n, s->f, #f)
#define PKR_STATE_FIELDS(X)                                  \
    X(I64, 1, s->tick, "tick")                               \
    PRONK_LOW_STATE_ARRAYS(PKR_STATE_ARRAY_, X)

/* .pko header, 32 bytes (the last 4 reserved, 0) */
#define PKR_OUT_HEADER_FIELDS(X)                             \
    X(MAGIC,  8,  PKR_OUT_MAGIC,       "magic")              \
    X(CONST,  1,  PKR_VERSION,         "version")            \
    X(CONST,  1,  PKR_OUT_HEADER_SIZE, "header size")        \
    X(CONST,  1,  PKR_OUT_REC_SIZE,    "record size")        \
    X(U32,    1,  n_ticks,             "n_ticks")            \
    X(U32,    1,  counts_per_unit,     "instructions per count")
#define PKR_OUT_HEADER_RESERVED 4u

/* .pko record, 272 bytes: one per tick (pkr_put_out's arguments, then pk_low_cmd_t) */
#define PKR_OUT_CMD_ARRAY_(X, f, n) X(F32V, n, c->f, #f)
#define PKR_OUT_FIELDS(X)                                    \
    X(I64, 1, c->tick,     "tick")                           \
    X(I32, 1, phase_in,    "phase before the step")          \
    X(I32, 1, phase_out,   "phase after the step")           \
    X(I32, 1, result,      "result")                         \
    X(I32, 1, reason,      "reason")                         \
    X(U32, 1, n_step,      "counts of pk_jump_tick")         \
    X(U32, 1, n_cmd,       "counts of pk_jump_command")      \
    PRONK_LOW_CMD_ARRAYS(PKR_OUT_CMD_ARRAY_, X)

/* ---- encoders / decoders of one entry (p: the entry's first byte) ---- */
#define PKR_PUT_MAGIC(p, n, v)  memcpy(p, v, n)
#define PKR_PUT_CONST(p, n, v)  pkr_put_u32(p, v)
#define PKR_PUT_U32(p, n, v)    pkr_put_u32(p, (uint32_t)(v))
#define PKR_PUT_I32(p, n, v)    pkr_put_u32(p, (uint32_t)(v))
#define PKR_PUT_I64(p, n, v)    pkr_put_i64(p, v)
#define PKR_PUT_F32(p, n, v)    pkr_put_f32(p, v)
#define PKR_PUT_F32V(p, n, v)   pkr_put_fv(p, v, n)
#define PKR_PUT_CHARS(p, n, v)  memcpy(p, v, n)
#define PKR_PUT_TARGET(p, n, v) pkr_put_target(p, &(v))
#define PKR_PUT_(kind, n, v, name) PKR_PUT_##kind(p, n, v); p += PKR_BYTES_##kind(n);

/* Decoders return from the enclosing function: 1 on a wrong magic, 2 on a wrong constant. */
#define PKR_GET_MAGIC(p, n, v)  if (memcmp(p, v, n) != 0) return 1
#define PKR_GET_CONST(p, n, v)  if (pkr_get_u32(p) != (v)) return 2
#define PKR_GET_U32(p, n, v)    (v) = pkr_get_u32(p)
#define PKR_GET_I32(p, n, v)    (v) = (int32_t)pkr_get_u32(p)
#define PKR_GET_I64(p, n, v)    (v) = pkr_get_i64(p)
#define PKR_GET_F32(p, n, v)    (v) = pkr_get_f32(p)
#define PKR_GET_F32V(p, n, v)   pkr_get_fv(p, v, n)
#define PKR_GET_CHARS(p, n, v)  memcpy(v, p, (size_t)(n) < sizeof(v) ? (size_t)(n) : sizeof(v) - 1u) /* keeps a NUL */
#define PKR_GET_TARGET(p, n, v) pkr_get_target(p, &(v))
#define PKR_GET_(kind, n, v, name) PKR_GET_##kind(p, n, v); p += PKR_BYTES_##kind(n);

static inline void pkr_put_target(uint8_t *p, const pk_target_t *t)
{
    pkr_put_f32(p, t->dx); pkr_put_f32(p + 4, t->dy); pkr_put_f32(p + 8, t->dz);
    pkr_put_f32(p + 12, t->droll); pkr_put_f32(p + 16, t->dpitch); pkr_put_f32(p + 20, t->dyaw);
}
static inline void pkr_get_target(const uint8_t *p, pk_target_t *t)
{
    t->dx = pkr_get_f32(p); t->dy = pkr_get_f32(p + 4); t->dz = pkr_get_f32(p + 8);
    t->droll = pkr_get_f32(p + 12); t->dpitch = pkr_get_f32(p + 16); t->dyaw = pkr_get_f32(p + 20);
}

/* The sizes on disk are the tables' (checked at compile time: C99 negative array size). */
typedef char pkr_check_header_size[PKR_RECORD_BYTES(PKR_HEADER_FIELDS) == PKR_HEADER_SIZE ? 1 : -1];
typedef char pkr_check_state_size[PKR_RECORD_BYTES(PKR_STATE_FIELDS) == PKR_STATE_SIZE ? 1 : -1];
typedef char pkr_check_out_header_size[PKR_RECORD_BYTES(PKR_OUT_HEADER_FIELDS) + PKR_OUT_HEADER_RESERVED
                                       == PKR_OUT_HEADER_SIZE ? 1 : -1];
typedef char pkr_check_out_rec_size[PKR_RECORD_BYTES(PKR_OUT_FIELDS) == PKR_OUT_REC_SIZE ? 1 : -1];

/* ---- header: 160 bytes ---- */
static inline void pkr_put_header(uint8_t b[PKR_HEADER_SIZE], const pkr_header_t *h)
{
    uint8_t *p = b;
    memset(b, 0, PKR_HEADER_SIZE);
    PKR_HEADER_FIELDS(PKR_PUT_)
}

/* Returns 0 if the header is valid (1: not a recording, 2: another version or layout). */
static inline int pkr_get_header(const uint8_t b[PKR_HEADER_SIZE], pkr_header_t *h)
{
    const uint8_t *p = b;
    memset(h, 0, sizeof *h);
    PKR_HEADER_ID_FIELDS(PKR_GET_)
    h->version = PKR_VERSION;
    PKR_HEADER_DATA_FIELDS(PKR_GET_)
    return 0;
}

/* ---- one low_state: 208 bytes, pk_low_state_t field order ---- */
static inline void pkr_put_state(uint8_t b[PKR_STATE_SIZE], const pk_low_state_t *s)
{
    uint8_t *p = b;
    PKR_STATE_FIELDS(PKR_PUT_)
}
static inline void pkr_get_state(const uint8_t b[PKR_STATE_SIZE], pk_low_state_t *s)
{
    const uint8_t *p = b;
    PKR_STATE_FIELDS(PKR_GET_)
}

/* ---- replay output: 32-byte header, then one 272-byte record per tick ----
 * counts are SysTick counts on the target (0 on the host); n_cmd is 0 on ticks without a
 * command; counts_per_unit: instructions per count (40 on mps2), 0: none. */
static inline void pkr_put_out_header(uint8_t b[PKR_OUT_HEADER_SIZE], uint32_t n_ticks,
                                      uint32_t counts_per_unit)
{
    uint8_t *p = b;
    memset(b, 0, PKR_OUT_HEADER_SIZE);
    PKR_OUT_HEADER_FIELDS(PKR_PUT_)
}
static inline void pkr_put_out(uint8_t b[PKR_OUT_REC_SIZE], const pk_low_cmd_t *c, int phase_in,
                               int phase_out, int result, int reason, uint32_t n_step,
                               uint32_t n_cmd)
{
    uint8_t *p = b;
    PKR_OUT_FIELDS(PKR_PUT_)
}

#endif
