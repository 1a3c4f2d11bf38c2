/* pk_sensor.c - plausibility of a low_state reading (pk_sensor.h). */
#include "pronk/pk_sensor.h"

#include <math.h>

#define JOINTS_PER_LEG 3

static int all_finite(const float *v, int n)
{
    int i;
    for (i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static int state_finite(const pk_low_state_t *st)
{
    return all_finite(st->q, PK_NUM_JOINTS) && all_finite(st->dq, PK_NUM_JOINTS)
        && all_finite(st->tau_est, PK_NUM_JOINTS) && all_finite(st->foot_force, PK_NUM_LEGS)
        && all_finite(st->quat, 4) && all_finite(st->gyro, 3) && all_finite(st->accel, 3);
}

static int quat_unit(const float q[4])
{
    const float n = sqrtf(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    return fabsf(n - 1.0f) <= PK_SENSOR_QUAT_TOL;
}

static float foot_max(const pk_robot_t *rb) { return PK_SENSOR_FOOT_WEIGHTS * rb->mass * PK_G; }

/* Every check at once, one pass (the per-tick path): comparisons written so that NaN fails
 * them; 1 when the reading is plausible.  pk_sensor_check classifies a failure. */
static int plausible(const pk_robot_t *rb, const pk_low_state_t *st)
{
    int leg, k, ok = 1;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        for (k = 0; k < JOINTS_PER_LEG; ++k) {
            const int i = leg * JOINTS_PER_LEG + k;
            ok &= st->q[i] >= rb->q_min[k] - PK_SENSOR_Q_MARGIN
                && st->q[i] <= rb->q_max[k] + PK_SENSOR_Q_MARGIN;
            ok &= fabsf(st->dq[i]) <= PK_SENSOR_DQ_FACTOR * rb->dq_max[k];
            ok &= fabsf(st->tau_est[i]) <= PK_SENSOR_TAU_FACTOR * rb->tau_max[k];
        }
        ok &= st->foot_force[leg] >= 0.0f && st->foot_force[leg] <= foot_max(rb);
    }
    for (k = 0; k < 3; ++k)
        ok &= fabsf(st->gyro[k]) <= PK_SENSOR_GYRO_MAX && fabsf(st->accel[k]) <= PK_SENSOR_ACCEL_MAX;
    return ok && quat_unit(st->quat);
}

pk_sensor_fault_t pk_sensor_check(const pk_robot_t *rb, const pk_low_state_t *st)
{
    int i;
    if (plausible(rb, st)) return PK_SENSOR_OK;
    if (!state_finite(st)) return PK_SENSOR_NOT_FINITE;
    if (!quat_unit(st->quat)) return PK_SENSOR_QUAT_NORM;
    for (i = 0; i < PK_NUM_JOINTS; ++i) {
        const int k = i % JOINTS_PER_LEG;
        if (st->q[i] < rb->q_min[k] - PK_SENSOR_Q_MARGIN || st->q[i] > rb->q_max[k] + PK_SENSOR_Q_MARGIN)
            return PK_SENSOR_JOINT_RANGE;
    }
    for (i = 0; i < PK_NUM_JOINTS; ++i)
        if (fabsf(st->dq[i]) > PK_SENSOR_DQ_FACTOR * rb->dq_max[i % JOINTS_PER_LEG])
            return PK_SENSOR_JOINT_SPEED;
    for (i = 0; i < PK_NUM_JOINTS; ++i)
        if (fabsf(st->tau_est[i]) > PK_SENSOR_TAU_FACTOR * rb->tau_max[i % JOINTS_PER_LEG])
            return PK_SENSOR_JOINT_TORQUE;
    for (i = 0; i < PK_NUM_LEGS; ++i)
        if (st->foot_force[i] < 0.0f || st->foot_force[i] > foot_max(rb)) return PK_SENSOR_FOOT_FORCE;
    for (i = 0; i < 3; ++i)
        if (fabsf(st->gyro[i]) > PK_SENSOR_GYRO_MAX || fabsf(st->accel[i]) > PK_SENSOR_ACCEL_MAX)
            return PK_SENSOR_IMU_RANGE;
    return PK_SENSOR_OK;
}
