/* fuzz_util.h - shared by the libFuzzer targets (tests/fuzz/fuzz.mk): a byte reader over the
 * fuzzer's input, a plausible standing reading, and the output property every target checks
 * (a low_cmd is finite: an actuator never gets NaN / inf). */
#ifndef FUZZ_UTIL_H
#define FUZZ_UTIL_H

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "pronk/pk_jump.h"

typedef struct {
    const uint8_t *p;
    size_t n;
} fz_in_t;

static inline uint8_t fz_u8(fz_in_t *in)
{
    uint8_t v = 0;
    if (in->n) {
        v = in->p[0];
        in->p++;
        in->n--;
    }
    return v;
}

/* Copy up to n bytes (zero-filled when the input runs out). */
static inline void fz_bytes(fz_in_t *in, void *dst, size_t n)
{
    size_t k = n < in->n ? n : in->n;
    memset(dst, 0, n);
    memcpy(dst, in->p, k);
    in->p += k;
    in->n -= k;
}

/* A value in [lo, hi] from one byte. */
static inline float fz_range(fz_in_t *in, float lo, float hi)
{
    return lo + (hi - lo) * (float)fz_u8(in) / 255.0f;
}

#define FZ_STAND_FOOT_N 32.0f   /* ~ m g / 4 of a Go1 [N] */

static inline void fz_stand_state(const pk_robot_t *rb, int64_t tick, pk_low_state_t *st)
{
    int i;
    memset(st, 0, sizeof *st);
    st->tick = tick;
    memcpy(st->q, rb->q_stand, sizeof st->q);
    st->quat[0] = 1.0f;
    for (i = 0; i < PK_NUM_LEGS; ++i) st->foot_force[i] = FZ_STAND_FOOT_N;
    st->accel[2] = PK_G;
}

#define FZ_STATE_FLOATS (3 * PK_NUM_JOINTS + PK_NUM_LEGS + 10)   /* floats after the tick */

/* The k-th float of a reading (k mod FZ_STATE_FLOATS), in message order. */
static inline float *fz_field(pk_low_state_t *st, int k)
{
    k %= FZ_STATE_FLOATS;
    if (k < PK_NUM_JOINTS) return &st->q[k];
    if ((k -= PK_NUM_JOINTS) < PK_NUM_JOINTS) return &st->dq[k];
    if ((k -= PK_NUM_JOINTS) < PK_NUM_JOINTS) return &st->tau_est[k];
    if ((k -= PK_NUM_JOINTS) < PK_NUM_LEGS) return &st->foot_force[k];
    if ((k -= PK_NUM_LEGS) < 4) return &st->quat[k];
    if ((k -= 4) < 3) return &st->gyro[k];
    return &st->accel[k - 3];
}

/* Perturb a reading: pairs (float index, signed byte) add byte x step to that float. */
static inline void fz_perturb(fz_in_t *in, pk_low_state_t *st, int pairs, float step)
{
    int i;
    for (i = 0; i < pairs && in->n >= 2; ++i) {
        float *f = fz_field(st, fz_u8(in));
        *f += (float)(int8_t)fz_u8(in) * step;
    }
}

/* The property: every value of a command is finite (abort: the fuzzer reports the input). */
static inline void fz_check_cmd(const pk_low_cmd_t *c)
{
    const float *v = c->q_des;
    int i;
    for (i = 0; i < 5 * PK_NUM_JOINTS; ++i)
        if (!isfinite(v[i])) abort();
}

#endif
