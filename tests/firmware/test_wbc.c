/* test_wbc.c - firmware/core/src/pk_wbc.c: the force split renders the gravity wrench
 * (sum f = m g up, zero moment about the CoM) with 4 and with 3 contacts (eq. 2.10-2.13),
 * symmetric-stance closed form, rank-deficient contact sets rejected, the two-foot
 * least-squares split (pk_wbc_force_split_ls), tau_ff = -J^T R^T f (eq. 2.14) sign and
 * frame checks. */
#include <string.h>
#include "fw_test_util.h"
#include "pronk/pk_wbc.h"
#include "pronk/pk_kin.h"

/* foot positions relative to the CoM for the stand pose (level base, base-frame = world) */
static void stand_feet(const pk_robot_t *rb, float r[PK_NUM_LEGS][3])
{
    int leg, i;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        pk_kin_fk(rb, leg, &rb->q_stand[3 * leg], r[leg]);
        for (i = 0; i < 3; ++i) r[leg][i] -= rb->com_offset[i];
    }
}

/* resultant force and moment about the CoM, accumulated in double */
static void resultant(const float r[PK_NUM_LEGS][3], const float f[PK_NUM_LEGS][3], double w[6])
{
    int leg, i;
    for (i = 0; i < 6; ++i) w[i] = 0.0;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        for (i = 0; i < 3; ++i) w[i] += f[leg][i];
        w[3] += (double)r[leg][1] * f[leg][2] - (double)r[leg][2] * f[leg][1];
        w[4] += (double)r[leg][2] * f[leg][0] - (double)r[leg][0] * f[leg][2];
        w[5] += (double)r[leg][0] * f[leg][1] - (double)r[leg][1] * f[leg][0];
    }
}

static void check_gravity_split(const pk_robot_t *rb, const float r[PK_NUM_LEGS][3],
                                const int contact[PK_NUM_LEGS])
{
    float w[6], f[PK_NUM_LEGS][3];
    double res[6];
    int leg, i;
    pk_wbc_gravity_wrench(rb, w);
    ASSERT_NEAR(w[2], rb->mass * 9.81f, 1e-4);
    assert_int_equal(pk_wbc_force_split(r, contact, w, f), 0);
    resultant(r, f, res);
    ASSERT_NEAR(res[0], 0.0, 1e-4); ASSERT_NEAR(res[1], 0.0, 1e-4);
    ASSERT_NEAR(res[2], rb->mass * 9.81, 1e-4 * rb->mass * 9.81);
    for (i = 3; i < 6; ++i) ASSERT_NEAR(res[i], 0.0, 1e-4);
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        if (!contact[leg])
            for (i = 0; i < 3; ++i) ASSERT_NEAR(f[leg][i], 0.0, 0.0);
        else
            assert_true(f[leg][2] > 0.0f);       /* every stance foot pushes up */
    }
}

static void test_split_4_and_3(void **st)
{
    int r, off;
    (void)st;
    for (r = 0; r < 2; ++r) {
        const pk_robot_t *rb = fw_robots[r];
        float feet[PK_NUM_LEGS][3];
        const int all[PK_NUM_LEGS] = { 1, 1, 1, 1 };
        stand_feet(rb, feet);
        check_gravity_split(rb, feet, all);
        for (off = 0; off < PK_NUM_LEGS; ++off) {
            int c[PK_NUM_LEGS] = { 1, 1, 1, 1 };
            float f3[PK_NUM_LEGS][3], w[6];
            c[off] = 0;
            pk_wbc_gravity_wrench(rb, w);
            assert_int_equal(pk_wbc_force_split((const float (*)[3])feet, c, w, f3), 0);
            {
                double res[6];
                int i;
                resultant((const float (*)[3])feet, (const float (*)[3])f3, res);
                ASSERT_NEAR(res[2], rb->mass * 9.81, 1e-4 * rb->mass * 9.81);
                for (i = 3; i < 6; ++i) ASSERT_NEAR(res[i], 0.0, 1e-4);
                for (i = 0; i < 3; ++i) ASSERT_NEAR(f3[off][i], 0.0, 0.0);
            }
        }
    }
}

/* CoM at the centre of a symmetric rectangle: minimum norm = m g / 4 straight up per foot. */
static void test_split_symmetric(void **st)
{
    const float feet[PK_NUM_LEGS][3] = {
        { 0.19f, -0.13f, -0.3f }, { 0.19f, 0.13f, -0.3f }, { -0.19f, -0.13f, -0.3f }, { -0.19f, 0.13f, -0.3f } };
    const int all[PK_NUM_LEGS] = { 1, 1, 1, 1 };
    float w[6] = { 0, 0, 100.0f, 0, 0, 0 }, f[PK_NUM_LEGS][3];
    int leg;
    (void)st;
    assert_int_equal(pk_wbc_force_split(feet, all, w, f), 0);
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        ASSERT_NEAR(f[leg][0], 0.0f, 1e-4);
        ASSERT_NEAR(f[leg][1], 0.0f, 1e-4);
        ASSERT_NEAR(f[leg][2], 25.0f, 1e-4);
    }
    /* a pure yaw moment: tangential forces, no vertical component */
    w[2] = 0.0f; w[5] = 2.0f;
    assert_int_equal(pk_wbc_force_split(feet, all, w, f), 0);
    {
        double res[6];
        resultant(feet, (const float (*)[3])f, res);
        ASSERT_NEAR(res[5], 2.0, 1e-5);
        ASSERT_NEAR(res[2], 0.0, 1e-5);
        for (leg = 0; leg < PK_NUM_LEGS; ++leg) ASSERT_NEAR(f[leg][2], 0.0f, 1e-5);
    }
}

static void test_split_rank_deficient(void **st)
{
    const float feet[PK_NUM_LEGS][3] = {
        { 0.19f, -0.13f, -0.3f }, { 0.19f, 0.13f, -0.3f }, { -0.19f, -0.13f, -0.3f }, { -0.19f, 0.13f, -0.3f } };
    const float line[PK_NUM_LEGS][3] = {
        { 0.2f, 0.0f, -0.3f }, { 0.1f, 0.0f, -0.3f }, { -0.1f, 0.0f, -0.3f }, { -0.2f, 0.0f, -0.3f } };
    const int two[PK_NUM_LEGS] = { 1, 0, 0, 1 }, all[PK_NUM_LEGS] = { 1, 1, 1, 1 };
    const int none[PK_NUM_LEGS] = { 0, 0, 0, 0 };
    const float w[6] = { 0, 0, 100.0f, 0, 0, 0 };
    float f[PK_NUM_LEGS][3];
    (void)st;
    assert_int_not_equal(pk_wbc_force_split(feet, two, w, f), 0);
    assert_int_not_equal(pk_wbc_force_split(feet, none, w, f), 0);
    assert_int_not_equal(pk_wbc_force_split(line, all, w, f), 0);   /* collinear feet */
    ASSERT_NEAR(f[0][2], 0.0f, 0.0);
}

/* Two feet (landing): the force is rendered exactly, so is the moment normal to the line
 * through the feet; the residual moment lies along that line; no other split with the same
 * force and moment-normal part has a smaller norm (g -> g + e along d raises |f|).  Three or
 * more feet: the same as pk_wbc_force_split; fewer than two: refused. */
static void test_split_ls_two_feet(void **st)
{
    const pk_robot_t *rb = &pk_robot_go1;
    static const int pairs[6][2] = { { 0, 1 }, { 0, 2 }, { 0, 3 }, { 1, 2 }, { 1, 3 }, { 2, 3 } };
    const float w[6] = { 12.0f, -7.0f, 130.0f, 3.0f, -4.0f, 2.5f };
    float feet[PK_NUM_LEGS][3], f[PK_NUM_LEGS][3], f3[PK_NUM_LEGS][3];
    int p, i, leg;
    (void)st;
    stand_feet(rb, feet);
    feet[1][2] += 0.04f;                                  /* uneven: not a planar special case */
    for (p = 0; p < 6; ++p) {
        int c[PK_NUM_LEGS] = { 0, 0, 0, 0 }, a = pairs[p][0], b = pairs[p][1];
        double res[6], d[3], dn, along = 0.0, nf = 0.0, nf2 = 0.0;
        c[a] = c[b] = 1;
        assert_int_equal(pk_wbc_force_split_ls((const float (*)[3])feet, c, w, f), 0);
        resultant((const float (*)[3])feet, (const float (*)[3])f, res);
        for (i = 0; i < 3; ++i) ASSERT_NEAR(res[i], w[i], 1e-3);
        for (i = 0; i < 3; ++i) d[i] = (double)feet[a][i] - feet[b][i];
        dn = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (i = 0; i < 3; ++i) along += (res[3 + i] - w[3 + i]) * d[i] / dn;
        for (i = 0; i < 3; ++i)                            /* residual moment = along * d / |d| */
            ASSERT_NEAR(res[3 + i] - w[3 + i], along * d[i] / dn, 1e-3);
        for (leg = 0; leg < PK_NUM_LEGS; ++leg)
            for (i = 0; i < 3; ++i) {
                double e = (leg == a ? 0.01 : (leg == b ? -0.01 : 0.0)) * d[i] / dn;
                if (!c[leg]) ASSERT_NEAR(f[leg][i], 0.0f, 0.0);
                nf += (double)f[leg][i] * f[leg][i];
                nf2 += (f[leg][i] + e) * (f[leg][i] + e);
            }
        assert_true(nf < nf2);
    }
    {
        const int all[PK_NUM_LEGS] = { 1, 1, 1, 1 }, three[PK_NUM_LEGS] = { 1, 1, 0, 1 };
        const int one[PK_NUM_LEGS] = { 0, 0, 1, 0 }, two[PK_NUM_LEGS] = { 1, 1, 0, 0 };
        float same[PK_NUM_LEGS][3];
        assert_int_equal(pk_wbc_force_split_ls((const float (*)[3])feet, all, w, f), 0);
        assert_int_equal(pk_wbc_force_split((const float (*)[3])feet, all, w, f3), 0);
        for (leg = 0; leg < PK_NUM_LEGS; ++leg)
            for (i = 0; i < 3; ++i) ASSERT_NEAR(f[leg][i], f3[leg][i], 0.0);
        assert_int_equal(pk_wbc_force_split_ls((const float (*)[3])feet, three, w, f), 0);
        assert_int_equal(pk_wbc_force_split((const float (*)[3])feet, three, w, f3), 0);
        for (leg = 0; leg < PK_NUM_LEGS; ++leg)
            for (i = 0; i < 3; ++i) ASSERT_NEAR(f[leg][i], f3[leg][i], 0.0);
        assert_int_not_equal(pk_wbc_force_split_ls((const float (*)[3])feet, one, w, f), 0);
        memcpy(same, feet, sizeof same);
        for (i = 0; i < 3; ++i) same[1][i] = same[0][i];   /* coincident feet */
        assert_int_not_equal(pk_wbc_force_split_ls((const float (*)[3])same, two, w, f), 0);
    }
}

/* Standing: the feed-forward torques make each leg push its foot down with ~ its share of
 * m g (F_leg = J^-T tau has F_z < 0), i.e. the knee torque extends the knee (calf > 0). */
static void test_tau_ff_stand(void **st)
{
    int r;
    (void)st;
    for (r = 0; r < 2; ++r) {
        const pk_robot_t *rb = fw_robots[r];
        const float I[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
        const int all[PK_NUM_LEGS] = { 1, 1, 1, 1 };
        float feet[PK_NUM_LEGS][3], w[6], f[PK_NUM_LEGS][3], tau[PK_NUM_JOINTS];
        double fz_sum = 0.0;
        int leg;
        stand_feet(rb, feet);
        pk_wbc_gravity_wrench(rb, w);
        assert_int_equal(pk_wbc_force_split((const float (*)[3])feet, all, w, f), 0);
        pk_wbc_tau_ff(rb, rb->q_stand, I, (const float (*)[3])f, tau);
        for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
            float J[3][3];
            double JT[3][3], F[3], det;
            int i, j;
            pk_kin_jacobian(rb, leg, &rb->q_stand[3 * leg], J);
            /* solve J^T F = tau (Cramer's rule, double) */
            for (i = 0; i < 3; ++i)
                for (j = 0; j < 3; ++j) JT[i][j] = J[j][i];
            det = JT[0][0] * (JT[1][1] * JT[2][2] - JT[1][2] * JT[2][1])
                - JT[0][1] * (JT[1][0] * JT[2][2] - JT[1][2] * JT[2][0])
                + JT[0][2] * (JT[1][0] * JT[2][1] - JT[1][1] * JT[2][0]);
            for (i = 0; i < 3; ++i) {
                double M[3][3];
                int a, b;
                for (a = 0; a < 3; ++a)
                    for (b = 0; b < 3; ++b) M[a][b] = (b == i) ? tau[3 * leg + a] : JT[a][b];
                F[i] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1])
                      - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
                      + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) / det;
            }
            assert_true(F[2] < -0.15 * rb->mass * 9.81);      /* pushes down */
            for (i = 0; i < 3; ++i) ASSERT_NEAR(F[i], -f[leg][i], 1e-3);
            assert_true(tau[3 * leg + 2] > 0.5f);             /* knee extends */
            fz_sum += -F[2];
        }
        ASSERT_NEAR(fz_sum, rb->mass * 9.81, 1e-3 * rb->mass * 9.81);
    }
}

/* The world-frame forces are rotated into the base frame: tau(R, R f_b) == tau(I, f_b). */
static void test_tau_ff_frame(void **st)
{
    const pk_robot_t *rb = &pk_robot_go1;
    const float I[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
    float R[3][3], fb[PK_NUM_LEGS][3], fw[PK_NUM_LEGS][3], t1[PK_NUM_JOINTS], t2[PK_NUM_JOINTS];
    int leg, i;
    (void)st;
    pk_rot_from_euler(0.1f, -0.2f, 0.7f, R);
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        fb[leg][0] = 3.0f * (float)leg - 4.0f; fb[leg][1] = 1.5f; fb[leg][2] = 30.0f + (float)leg;
        for (i = 0; i < 3; ++i) fw[leg][i] = R[i][0] * fb[leg][0] + R[i][1] * fb[leg][1] + R[i][2] * fb[leg][2];
    }
    pk_wbc_tau_ff(rb, rb->q_stand, I, (const float (*)[3])fb, t1);
    pk_wbc_tau_ff(rb, rb->q_stand, R, (const float (*)[3])fw, t2);
    for (i = 0; i < PK_NUM_JOINTS; ++i) ASSERT_NEAR(t2[i], t1[i], 1e-4);
    /* and it is not the identity mapping */
    pk_wbc_tau_ff(rb, rb->q_stand, I, (const float (*)[3])fw, t2);
    assert_true(fabs(t2[0] - t1[0]) + fabs(t2[1] - t1[1]) + fabs(t2[2] - t1[2]) > 0.1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_split_4_and_3),
        cmocka_unit_test(test_split_symmetric),
        cmocka_unit_test(test_split_rank_deficient),
        cmocka_unit_test(test_split_ls_two_feet),
        cmocka_unit_test(test_tau_ff_stand),
        cmocka_unit_test(test_tau_ff_frame),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
