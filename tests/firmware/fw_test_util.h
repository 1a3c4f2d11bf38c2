/* fw_test_util.h - shared helpers of the firmware unit tests (cmocka). */
#ifndef FW_TEST_UTIL_H
#define FW_TEST_UTIL_H

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <math.h>
#include <cmocka.h>

#include "pronk/pk_robot.h"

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
