/* test_sensor.c - firmware/core/src/pk_sensor.c: plausibility of a low_state reading.
 * A standing reading passes; each kind of fault is found, at its bound (inside passes, just
 * past fails), on both robots. */
#include "fw_test_util.h"
#include "pronk/pk_sensor.h"
#include "pronk_fields.h"

#include <string.h>

#define NEAR 1e-3f /* how far inside / past a bound the probes sit */

static void good_state(const pk_robot_t *rb, pk_low_state_t *st)
{
    int i;
    memset(st, 0, sizeof *st);
    st->tick = 700;
    memcpy(st->q, rb->q_stand, sizeof st->q);
    st->quat[0] = 1.0f;
    for (i = 0; i < PK_NUM_LEGS; ++i) st->foot_force[i] = 30.0f;
    st->accel[2] = PK_G;
}

/* Every float of the reading (each field of msgs/pronk_fields.h's table), in turn NaN and
 * +inf: NOT_FINITE. */
static void poison(const pk_robot_t *rb, const pk_low_state_t *st, float *field, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        const float keep = field[i];
        field[i] = NAN;
        assert_int_equal(pk_sensor_check(rb, st), PK_SENSOR_NOT_FINITE);
        field[i] = INFINITY;
        assert_int_equal(pk_sensor_check(rb, st), PK_SENSOR_NOT_FINITE);
        field[i] = keep;
    }
}

#define POISON_FIELD(a, name, n) poison(rb, &st, st.name, n);

static void test_not_finite(void **state)
{
    pk_low_state_t st;
    int r;
    (void)state;
    for (r = 0; r < 2; ++r) {
        const pk_robot_t *rb = fw_robots[r];
        good_state(rb, &st);
        PRONK_LOW_STATE_ARRAYS(POISON_FIELD, ~)
        assert_int_equal(pk_sensor_check(rb, &st), PK_SENSOR_OK);
    }
}

static void test_quat_norm(void **state)
{
    pk_low_state_t st;
    int r;
    (void)state;
    for (r = 0; r < 2; ++r) {
        good_state(fw_robots[r], &st);
        assert_int_equal(pk_sensor_check(fw_robots[r], &st), PK_SENSOR_OK);
        st.quat[0] = 1.0f + PK_SENSOR_QUAT_TOL - NEAR;
        assert_int_equal(pk_sensor_check(fw_robots[r], &st), PK_SENSOR_OK);
        st.quat[0] = 1.0f + PK_SENSOR_QUAT_TOL + NEAR;
        assert_int_equal(pk_sensor_check(fw_robots[r], &st), PK_SENSOR_QUAT_NORM);
        st.quat[0] = 0.0f;   /* the all-zero quaternion (a dead IMU) */
        assert_int_equal(pk_sensor_check(fw_robots[r], &st), PK_SENSOR_QUAT_NORM);
        st.quat[0] = 0.6f;   /* a rotated unit quaternion passes */
        st.quat[3] = 0.8f;
        assert_int_equal(pk_sensor_check(fw_robots[r], &st), PK_SENSOR_OK);
    }
}

/* Each joint below q_min and above q_max by just inside / past the margin. */
static void test_joint_range(void **state)
{
    pk_low_state_t st;
    int r, i;
    (void)state;
    for (r = 0; r < 2; ++r) {
        const pk_robot_t *rb = fw_robots[r];
        for (i = 0; i < PK_NUM_JOINTS; ++i) {
            good_state(rb, &st);
            st.q[i] = rb->q_min[i % 3] - PK_SENSOR_Q_MARGIN + NEAR;
            assert_int_equal(pk_sensor_check(rb, &st), PK_SENSOR_OK);
            st.q[i] = rb->q_min[i % 3] - PK_SENSOR_Q_MARGIN - NEAR;
            assert_int_equal(pk_sensor_check(rb, &st), PK_SENSOR_JOINT_RANGE);
            st.q[i] = rb->q_max[i % 3] + PK_SENSOR_Q_MARGIN - NEAR;
            assert_int_equal(pk_sensor_check(rb, &st), PK_SENSOR_OK);
            st.q[i] = rb->q_max[i % 3] + PK_SENSOR_Q_MARGIN + NEAR;
            assert_int_equal(pk_sensor_check(rb, &st), PK_SENSOR_JOINT_RANGE);
        }
    }
}

static void test_joint_speed(void **state)
{
    pk_low_state_t st;
    int r, i;
    (void)state;
    for (r = 0; r < 2; ++r) {
        const pk_robot_t *rb = fw_robots[r];
        for (i = 0; i < PK_NUM_JOINTS; ++i) {
            const float lim = PK_SENSOR_DQ_FACTOR * rb->dq_max[i % 3];
            good_state(rb, &st);
            st.dq[i] = -lim * (1.0f - NEAR);
            assert_int_equal(pk_sensor_check(rb, &st), PK_SENSOR_OK);
            st.dq[i] = lim * (1.0f + NEAR);
            assert_int_equal(pk_sensor_check(rb, &st), PK_SENSOR_JOINT_SPEED);
            st.dq[i] = -lim * (1.0f + NEAR);
            assert_int_equal(pk_sensor_check(rb, &st), PK_SENSOR_JOINT_SPEED);
        }
    }
}

static void test_foot_force(void **state)
{
    pk_low_state_t st;
    int i;
    (void)state;
    for (i = 0; i < PK_NUM_LEGS; ++i) {
        good_state((&pk_robot_go1), &st);
        st.foot_force[i] = 0.0f;   /* unloaded: fine */
        assert_int_equal(pk_sensor_check((&pk_robot_go1), &st), PK_SENSOR_OK);
        st.foot_force[i] = -0.01f;
        assert_int_equal(pk_sensor_check((&pk_robot_go1), &st), PK_SENSOR_FOOT_FORCE);
    }
}

/* A foot force, joint torque, gyro or accelerometer axis just inside / past its bound. */
static void test_ranges(void **state)
{
    pk_low_state_t st;
    int r, i;
    (void)state;
    for (r = 0; r < 2; ++r) {
        const pk_robot_t *rb = fw_robots[r];
        const float foot = PK_SENSOR_FOOT_WEIGHTS * rb->mass * PK_G;
        for (i = 0; i < PK_NUM_LEGS; ++i) {
            good_state(rb, &st);
            st.foot_force[i] = foot * (1.0f - NEAR);
            assert_int_equal(pk_sensor_check(rb, &st), PK_SENSOR_OK);
            st.foot_force[i] = foot * (1.0f + NEAR);
            assert_int_equal(pk_sensor_check(rb, &st), PK_SENSOR_FOOT_FORCE);
        }
        for (i = 0; i < PK_NUM_JOINTS; ++i) {
            const float lim = PK_SENSOR_TAU_FACTOR * rb->tau_max[i % 3];
            good_state(rb, &st);
            st.tau_est[i] = -lim * (1.0f - NEAR);
            assert_int_equal(pk_sensor_check(rb, &st), PK_SENSOR_OK);
            st.tau_est[i] = -lim * (1.0f + NEAR);
            assert_int_equal(pk_sensor_check(rb, &st), PK_SENSOR_JOINT_TORQUE);
        }
        for (i = 0; i < 3; ++i) {
            good_state(rb, &st);
            st.gyro[i] = PK_SENSOR_GYRO_MAX * (1.0f - NEAR);
            st.accel[i] = -PK_SENSOR_ACCEL_MAX * (1.0f - NEAR);
            assert_int_equal(pk_sensor_check(rb, &st), PK_SENSOR_OK);
            st.gyro[i] = -PK_SENSOR_GYRO_MAX * (1.0f + NEAR);
            assert_int_equal(pk_sensor_check(rb, &st), PK_SENSOR_IMU_RANGE);
            good_state(rb, &st);
            st.accel[i] = PK_SENSOR_ACCEL_MAX * (1.0f + NEAR);
            assert_int_equal(pk_sensor_check(rb, &st), PK_SENSOR_IMU_RANGE);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_not_finite),  cmocka_unit_test(test_quat_norm),
        cmocka_unit_test(test_joint_range), cmocka_unit_test(test_joint_speed),
        cmocka_unit_test(test_foot_force),  cmocka_unit_test(test_ranges),
    };
    return cmocka_run_group_tests_name("pk_sensor", tests, NULL, NULL);
}
