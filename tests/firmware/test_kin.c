/* test_kin.c - firmware/core/src/pk_kin.c: FK against the facts tables, IK(FK(q)) round trip
 * over the reachable workspace (both robots, all legs), analytic Jacobian against central
 * differences, damped least squares, workspace/limit checks, rotation helpers. */
#include "fw_test_util.h"
#include "pronk/pk_kin.h"

/* Go1 at (0, 0.9, -1.8) has the foot straight below the thigh axis at
 * y = +-0.12675 and depth l1 cos 0.9 + l2 cos 0.9 = 0.26481 (0.28781 - foot radius 0.023). */
static void test_fk_facts(void **st)
{
    const float q[3] = { 0.0f, 0.9f, -1.8f };
    float p[3];
    int leg;
    (void)st;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        const float side = (leg == PRONK_LEG_FL || leg == PRONK_LEG_RL) ? 1.0f : -1.0f;
        const float xs = (leg == PRONK_LEG_FR || leg == PRONK_LEG_FL) ? 1.0f : -1.0f;
        pk_kin_fk(&pk_robot_go1, leg, q, p);
        ASSERT_NEAR(p[0], xs * 0.1881f, 1e-6);
        ASSERT_NEAR(p[1], side * 0.12675f, 1e-6);
        ASSERT_NEAR(p[2], -(0.28781f - 0.023f), 1e-5);
    }
    /* Aliengo: y = +-0.1378 at zero abduction */
    pk_kin_fk(&pk_robot_aliengo, PRONK_LEG_RL, q, p);
    ASSERT_NEAR(p[1], 0.1378f, 1e-6);
    ASSERT_NEAR(p[0], -0.2407f, 1e-6);
}

/* Positive abduction moves the foot towards +y (all legs, no flips); positive
 * thigh rotation about +y swings the foot backwards (-x) from a downward leg. */
static void test_fk_signs(void **st)
{
    int leg;
    (void)st;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        const float q0[3] = { 0.0f, 0.8f, -1.5f }, qa[3] = { 0.2f, 0.8f, -1.5f };
        const float qt[3] = { 0.0f, 0.9f, -1.5f };
        float p0[3], pa[3], pt[3];
        pk_kin_fk(&pk_robot_go1, leg, q0, p0);
        pk_kin_fk(&pk_robot_go1, leg, qa, pa);
        pk_kin_fk(&pk_robot_go1, leg, qt, pt);
        assert_true(pa[1] > p0[1] + 0.02f);
        assert_true(pt[0] < p0[0] - 0.01f);
    }
}

static void test_ik_roundtrip_grid(void **st)
{
    double max_p = 0.0, max_q = 0.0;
    long n = 0;
    int r, leg, i0, i1, i2;
    (void)st;
    for (r = 0; r < 2; ++r) {
        const pk_robot_t *rb = fw_robots[r];
        for (leg = 0; leg < PK_NUM_LEGS; ++leg)
            for (i0 = 0; i0 <= 8; ++i0)
                for (i1 = 0; i1 <= 40; ++i1)
                    for (i2 = 0; i2 <= 20; ++i2) {
                        float q[3], p[3], qi[3], pi[3], zl, reach;
                        double ep, eq;
                        int j;
                        pk_kin_status_t s;
                        q[0] = rb->q_min[0] + (rb->q_max[0] - rb->q_min[0]) * (float)i0 / 8.0f;
                        q[1] = rb->q_min[1] + (rb->q_max[1] - rb->q_min[1]) * (float)i1 / 40.0f;
                        q[2] = rb->q_min[2] + (rb->q_max[2] - rb->q_min[2]) * (float)i2 / 20.0f;
                        /* reachable workspace of the knee-backward, foot-below-hip branch */
                        zl = -rb->thigh_len * cosf(q[1]) - rb->calf_len * cosf(q[1] + q[2]);
                        if (zl > -0.02f) continue;
                        pk_kin_fk(rb, leg, q, p);
                        reach = pk_kin_leg_reach(rb, leg, p);
                        if (reach < rb->leg_reach_min + 1e-4f || reach > rb->leg_reach_max - 1e-4f)
                            continue;
                        s = pk_kin_ik(rb, leg, p, qi);
                        if (s != PK_KIN_OK)
                            fail_msg("%s leg %d q (%g %g %g): status %d", rb->name, leg,
                                     q[0], q[1], q[2], (int)s);
                        pk_kin_fk(rb, leg, qi, pi);
                        ep = 0.0; eq = 0.0;
                        for (j = 0; j < 3; ++j) {
                            ep += ((double)pi[j] - p[j]) * ((double)pi[j] - p[j]);
                            if (fabs((double)qi[j] - q[j]) > eq) eq = fabs((double)qi[j] - q[j]);
                        }
                        ep = sqrt(ep);
                        if (ep > max_p) max_p = ep;
                        if (eq > max_q) max_q = eq;
                        ++n;
                    }
    }
    print_message("IK round trip: %ld configurations, max |FK(IK(p)) - p| = %.3g m, max |dq| = %.3g rad\n",
                  n, max_p, max_q);
    assert_true(n > 5000);
    assert_true(max_p < 1e-5);
    assert_true(max_q < 1e-3);
}

static void test_ik_status(void **st)
{
    const pk_robot_t *rb = &pk_robot_go1;
    float q[3], p[3];
    (void)st;
    /* far away */
    p[0] = 0.1881f; p[1] = -0.12675f; p[2] = -0.6f;
    assert_int_equal(pk_kin_ik(rb, PRONK_LEG_FR, p, q), PK_KIN_UNREACHABLE);
    /* inside the abduction-offset cylinder (closer than hip_offset to the hip axis) */
    p[0] = 0.1881f; p[1] = -0.04675f; p[2] = -0.03f;
    assert_int_equal(pk_kin_ik(rb, PRONK_LEG_FR, p, q), PK_KIN_UNREACHABLE);
    /* too close (folded beyond leg_reach_min) */
    p[0] = 0.1881f; p[1] = -0.12675f; p[2] = -0.05f;
    assert_int_equal(pk_kin_ik(rb, PRONK_LEG_FR, p, q), PK_KIN_UNREACHABLE);
    /* reachable but needs hip abduction 1.2 rad > q_max 0.863: clamped to the limit */
    {
        const float qq[3] = { 1.2f, 0.8f, -1.5f };
        pk_kin_fk(rb, PRONK_LEG_FL, qq, p);
        assert_int_equal(pk_kin_ik(rb, PRONK_LEG_FL, p, q), PK_KIN_JOINT_LIMIT);
        ASSERT_NEAR(q[0], rb->q_max[0], 1e-6);
    }
    /* the stand pose itself is fine */
    pk_kin_fk(rb, PRONK_LEG_RL, &rb->q_stand[9], p);
    assert_int_equal(pk_kin_ik(rb, PRONK_LEG_RL, p, q), PK_KIN_OK);
    ASSERT_NEAR(q[1], rb->q_stand[10], 1e-5);
}

static void test_jacobian_fd(void **st)
{
    const float h = 5e-3f;  /* float FK: roundoff ~ ulp(0.5)/h ~ 1e-5, truncation h^2/6 |p'''| ~ 2e-6 */
    double max_e = 0.0;
    int r, leg, k, c, i;
    (void)st;
    for (r = 0; r < 2; ++r)
        for (leg = 0; leg < PK_NUM_LEGS; ++leg)
            for (k = 0; k < 200; ++k) {
                const pk_robot_t *rb = fw_robots[r];
                float q[3], J[3][3];
                for (i = 0; i < 3; ++i) q[i] = fw_uniform(rb->q_min[i], rb->q_max[i]);
                pk_kin_jacobian(rb, leg, q, J);
                for (c = 0; c < 3; ++c) {
                    float qp[3] = { q[0], q[1], q[2] }, qm[3] = { q[0], q[1], q[2] };
                    float pp[3], pm[3];
                    qp[c] += h; qm[c] -= h;
                    pk_kin_fk(rb, leg, qp, pp);
                    pk_kin_fk(rb, leg, qm, pm);
                    for (i = 0; i < 3; ++i) {
                        const double fd = ((double)pp[i] - pm[i]) / (2.0 * h);
                        const double e = fabs(fd - J[i][c]);
                        if (e > max_e) max_e = e;
                    }
                }
            }
    print_message("Jacobian vs central differences (h = 5e-3): max error %.3g m/rad\n", max_e);
    assert_true(max_e < 1e-4);
}

static void matvec(const float J[3][3], const float x[3], float y[3])
{
    int i;
    for (i = 0; i < 3; ++i) y[i] = J[i][0] * x[0] + J[i][1] * x[1] + J[i][2] * x[2];
}

static void test_dls(void **st)
{
    const pk_robot_t *rb = &pk_robot_go1;
    float J[3][3], dq[3], v[3], Jdq[3];
    int k, i;
    (void)st;
    pk_kin_jacobian(rb, PRONK_LEG_FL, &rb->q_stand[3], J);
    for (k = 0; k < 50; ++k) {
        for (i = 0; i < 3; ++i) v[i] = fw_uniform(-1.0f, 1.0f);
        /* lambda = 0: exact inverse; lambda = 1e-3: residual ~ lambda^2 / sigma_min^2 */
        pk_kin_dq_from_v(J, v, 0.0f, dq);
        matvec(J, dq, Jdq);
        for (i = 0; i < 3; ++i) ASSERT_NEAR(Jdq[i], v[i], 1e-5);
        pk_kin_dq_from_v(J, v, 1e-3f, dq);
        matvec(J, dq, Jdq);
        for (i = 0; i < 3; ++i) ASSERT_NEAR(Jdq[i], v[i], 2e-4);
    }
    /* at full knee extension J is singular: DLS (lambda 0.01) stays bounded */
    {
        const float qs[3] = { 0.0f, 0.0f, 0.0f };
        const float vz[3] = { 0.0f, 0.0f, -1.0f };
        pk_kin_jacobian(rb, PRONK_LEG_FL, qs, J);
        pk_kin_dq_from_v(J, vz, 0.01f, dq);
        assert_true(fw_norm3(dq) < 100.0);
        for (i = 0; i < 3; ++i) assert_true(isfinite(dq[i]));
    }
}

static void test_limits_workspace(void **st)
{
    const pk_robot_t *rb = &pk_robot_go1;
    float q[PK_NUM_JOINTS], p[3];
    int i;
    (void)st;
    for (i = 0; i < PK_NUM_JOINTS; ++i) q[i] = rb->q_stand[i];
    assert_int_equal(pk_kin_joints_ok(rb, q, 0.0f), 1);
    assert_int_equal(pk_kin_joints_ok(rb, q, 0.05f), 1);
    q[5] = rb->q_max[2] - 0.01f;                    /* FL calf near its upper limit */
    assert_int_equal(pk_kin_joints_ok(rb, q, 0.0f), 1);
    assert_int_equal(pk_kin_joints_ok(rb, q, 0.05f), 0);
    q[5] = rb->q_max[2] + 0.01f;
    assert_int_equal(pk_kin_joints_ok(rb, q, 0.0f), 0);
    q[5] = NAN;
    assert_int_equal(pk_kin_joints_ok(rb, q, 0.0f), 0);

    /* reach of the stand pose = |(x, zl)| of the sagittal chain */
    pk_kin_fk(rb, PRONK_LEG_RR, &rb->q_stand[6], p);
    {
        const float x = -0.213f * sinf(1.0f) - 0.213f * sinf(-0.5f);
        const float z = -0.213f * cosf(1.0f) - 0.213f * cosf(-0.5f);
        ASSERT_NEAR(pk_kin_leg_reach(rb, PRONK_LEG_RR, p), sqrtf(x * x + z * z), 1e-6);
    }
    assert_int_equal(pk_kin_in_workspace(rb, PRONK_LEG_RR, p), 1);
    p[2] -= 0.2f;
    assert_int_equal(pk_kin_in_workspace(rb, PRONK_LEG_RR, p), 0);
}

static void matmul(const float A[3][3], const float B[3][3], float C[3][3])
{
    int i, j;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            C[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
}

static void test_rotations(void **st)
{
    int k, i, j;
    (void)st;
    for (k = 0; k < 100; ++k) {
        const float r = fw_uniform(-1.5f, 1.5f), p = fw_uniform(-1.5f, 1.5f), y = fw_uniform(-3.1f, 3.1f);
        float Rx[3][3] = { { 1, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } };
        float Ry[3][3] = { { 0, 0, 0 }, { 0, 1, 0 }, { 0, 0, 0 } };
        float Rz[3][3] = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 1 } };
        float T[3][3], Rref[3][3], R[3][3], Rq[3][3], quat[4], rpy[3];
        Rx[1][1] = cosf(r); Rx[1][2] = -sinf(r); Rx[2][1] = sinf(r); Rx[2][2] = cosf(r);
        Ry[0][0] = cosf(p); Ry[0][2] = sinf(p);  Ry[2][0] = -sinf(p); Ry[2][2] = cosf(p);
        Rz[0][0] = cosf(y); Rz[0][1] = -sinf(y); Rz[1][0] = sinf(y); Rz[1][1] = cosf(y);
        matmul(Ry, Rx, T);
        matmul(Rz, T, Rref);
        pk_rot_from_euler(r, p, y, R);
        for (i = 0; i < 3; ++i)
            for (j = 0; j < 3; ++j) ASSERT_NEAR(R[i][j], Rref[i][j], 1e-6);
        /* quaternion of the same rotation: q = qz * qy * qx, scaled by 2 (normalised inside) */
        {
            const float cr = cosf(r / 2), sr = sinf(r / 2), cp = cosf(p / 2), sp = sinf(p / 2);
            const float cy = cosf(y / 2), sy = sinf(y / 2);
            quat[0] = 2.0f * (cy * cp * cr + sy * sp * sr);
            quat[1] = 2.0f * (cy * cp * sr - sy * sp * cr);
            quat[2] = 2.0f * (cy * sp * cr + sy * cp * sr);
            quat[3] = 2.0f * (sy * cp * cr - cy * sp * sr);
        }
        pk_rot_from_quat(quat, Rq);
        for (i = 0; i < 3; ++i)
            for (j = 0; j < 3; ++j) ASSERT_NEAR(Rq[i][j], Rref[i][j], 2e-6);
        pk_euler_from_quat(quat, rpy);
        ASSERT_NEAR(rpy[0], r, 1e-4);
        ASSERT_NEAR(rpy[1], p, 1e-4);
        ASSERT_NEAR(rpy[2], y, 1e-4);
    }
}

/* The thigh joint centre is the knee of a zero-length thigh, on either side. */
static void test_thigh_joint(void **st)
{
    pk_robot_t rb = pk_robot_go1;
    int leg, i;
    (void)st;
    rb.thigh_len = 0.0f;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        const float q[3] = { 0.3f - 0.2f * (float)leg, 0.9f, -1.6f };
        float a[3], b[3];
        pk_kin_thigh_joint(&pk_robot_go1, leg, q[0], a);
        pk_kin_knee(&rb, leg, q, b);
        for (i = 0; i < 3; ++i) ASSERT_NEAR(a[i], b[i], 1e-6);
        assert_true(fabsf(a[1] - pk_robot_go1.hip_pos[leg][1]) > 0.5f * pk_robot_go1.hip_offset);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_thigh_joint),
        cmocka_unit_test(test_fk_facts),
        cmocka_unit_test(test_fk_signs),
        cmocka_unit_test(test_ik_roundtrip_grid),
        cmocka_unit_test(test_ik_status),
        cmocka_unit_test(test_jacobian_fd),
        cmocka_unit_test(test_dls),
        cmocka_unit_test(test_limits_workspace),
        cmocka_unit_test(test_rotations),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
