/* fw_test_util.h - shared helpers of the firmware unit tests (cmocka). */
#ifndef FW_TEST_UTIL_H
#define FW_TEST_UTIL_H

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "pronk/pk_robot.h"

/* The standing robot of the synthetic tests: stand pose, level trunk at rest (specific force
 * +g), each foot carrying about a quarter of the weight. */
#define FW_STAND_FOOT_N 32.1f /* ~ m g / 4 of a Go1 [N] */
static inline void fw_stand_state(const pk_robot_t *rb, int64_t tick, pk_low_state_t *st)
{
    int i;
    memset(st, 0, sizeof *st);
    st->tick = tick;
    memcpy(st->q, rb->q_stand, sizeof st->q);
    st->quat[0] = 1.0f;
    for (i = 0; i < PK_NUM_LEGS; ++i) st->foot_force[i] = FW_STAND_FOOT_N;
    st->accel[2] = PK_G;
}

/* Known-good hand-set plan for the Go1's 0.3 m forward jump: T = 0.7 s (k = 1, d = 0: no UARM);
 * r 0.35 (r 0.36 plans the calves to within 0.02 rad of their limit, inside the check's 0.04
 * margin).  The same jump as train/robots.py HANDSET. */
static const float FW_A_GOOD[PK_ACTION_DIM] __attribute__((unused)) = {
    0.7f, 0.35f, 1.35f, 1.45f, 1.0f, 0, 0, 0, 0, 0, 0, 1.0f, 0.0f
};

static const pk_robot_t *const fw_robots[2] __attribute__((unused)) = { &pk_robot_go1, &pk_robot_aliengo };

/* Fail with a message when |a - b| > tol. */
#define ASSERT_NEAR(a, b, tol) do {                                                    \
        double a_ = (double)(a), b_ = (double)(b), t_ = (double)(tol);                 \
        if (!(fabs(a_ - b_) <= t_)) fail_msg("%s = %.9g, %s = %.9g, |diff| %.3g > %.3g", \
                                             #a, a_, #b, b_, fabs(a_ - b_), t_);        \
    } while (0)

/* Deterministic uniform numbers in [lo, hi) (xorshift32). */
static uint32_t fw_rng_state = 2463534242u;
static inline float fw_uniform(float lo, float hi)
{
    uint32_t x = fw_rng_state;
    x ^= x << 13; x ^= x >> 17; x ^= x << 5;
    fw_rng_state = x;
    return lo + (hi - lo) * (float)((double)(x >> 8) / 16777216.0);
}

static inline double fw_norm3(const float a[3])
{
    return sqrt((double)a[0] * a[0] + (double)a[1] * a[1] + (double)a[2] * a[2]);
}

#endif
