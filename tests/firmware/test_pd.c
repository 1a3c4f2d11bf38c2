/* test_pd.c - firmware/core/src/pk_pd.c: every gain set maps the robot's (kp, kd) of that
 * phase onto all 12 joints (the Go1's reference numbers). */
#include "fw_test_util.h"
#include "pronk/pk_pd.h"

static void test_sets(void **st)
{
    const pk_gain_set_t sets[5] = { PK_GAINS_STAND, PK_GAINS_THRUST, PK_GAINS_FLIGHT,
                                    PK_GAINS_LANDING, PK_GAINS_DAMPING };
    int r, s, i;
    (void)st;
    for (r = 0; r < 2; ++r) {
        const pk_robot_t *rb = fw_robots[r];
        const pk_gain_t g[5] = { rb->gain_stand, rb->gain_thrust, rb->gain_flight,
                                 rb->gain_landing, rb->gain_damping };
        for (s = 0; s < 5; ++s) {
            float kp[PK_NUM_JOINTS], kd[PK_NUM_JOINTS];
            for (i = 0; i < PK_NUM_JOINTS; ++i) kp[i] = kd[i] = -1.0f;
            pk_pd_gains(rb, sets[s], kp, kd);
            for (i = 0; i < PK_NUM_JOINTS; ++i) {
                ASSERT_NEAR(kp[i], g[s].kp, 0.0);
                ASSERT_NEAR(kd[i], g[s].kd, 0.0);
            }
        }
    }
}

static void test_go1_reference(void **st)
{
    float kp[PK_NUM_JOINTS], kd[PK_NUM_JOINTS];
    (void)st;
    pk_pd_gains(&pk_robot_go1, PK_GAINS_THRUST, kp, kd);
    ASSERT_NEAR(kp[7], 50.0f, 0.0); ASSERT_NEAR(kd[7], 0.8f, 0.0);
    pk_pd_gains(&pk_robot_go1, PK_GAINS_FLIGHT, kp, kd);
    ASSERT_NEAR(kp[11], 50.0f / 3.0f, 0.05);           /* Kp / 3 after lift-off */
    pk_pd_gains(&pk_robot_go1, PK_GAINS_DAMPING, kp, kd);
    ASSERT_NEAR(kp[0], 0.0f, 0.0); assert_true(kd[0] > 0.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sets),
        cmocka_unit_test(test_go1_reference),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
