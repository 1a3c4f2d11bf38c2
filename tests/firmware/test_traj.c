/* test_traj.c - firmware/core/src/pk_traj.c: Bezier (table 3.3/3.2) and UARM (eq. 3.11-3.19)
 * boundary conditions, velocity = d/dt position, Bezier -> UARM continuity, thrust plan
 * from an action (spherical lift-off state), the d = 0 degenerate case, k = 1 constant speed, blend,
 * the crouch's lowest point and its retiming above a floor, the time stretch. */
#include "fw_test_util.h"
#include "pronk/pk_traj.h"

static void vec_near(const float a[3], const float b[3], double tol)
{
    int i;
    for (i = 0; i < 3; ++i) ASSERT_NEAR(a[i], b[i], tol);
}

static void test_bezier_ends(void **st)
{
    const float p0[3] = { 0.01f, -0.02f, 0.30f }, v0[3] = { 0.1f, 0.0f, -0.2f };
    const float p1[3] = { 0.15f, 0.05f, 0.36f }, v1[3] = { 1.2f, 0.3f, 1.9f };
    const float T = 0.7f;
    pk_bezier_t b;
    float p[3], v[3];
    (void)st;
    pk_bezier_init(&b, p0, v0, p1, v1, T);
    /* control points of table 3.3 */
    ASSERT_NEAR(b.P[1][2], 0.30f + 0.7f / 3.0f * -0.2f, 1e-7);
    ASSERT_NEAR(b.P[2][0], 0.15f - 0.7f / 3.0f * 1.2f, 1e-7);
    pk_bezier_eval(&b, 0.0f, p, v);
    vec_near(p, p0, 1e-7); vec_near(v, v0, 1e-6);
    pk_bezier_eval(&b, T, p, v);
    vec_near(p, p1, 1e-6); vec_near(v, v1, 1e-5);
    /* clamped outside [0, T] */
    pk_bezier_eval(&b, 5.0f, p, v);
    vec_near(p, p1, 1e-6); vec_near(v, v1, 1e-5);
    pk_bezier_eval(&b, -1.0f, p, v);
    vec_near(p, p0, 1e-7);
}

/* The velocity output is the time derivative of the position output (central differences). */
static void test_bezier_derivative(void **st)
{
    const float p0[3] = { 0.0f, 0.0f, 0.3f }, v0[3] = { 0.0f, 0.0f, 0.0f };
    const float p1[3] = { 0.1f, 0.1f, 0.35f }, v1[3] = { 1.0f, 1.0f, 2.0f };
    const float T = 0.5f, h = 1e-3f;
    pk_bezier_t b;
    int k, i;
    (void)st;
    pk_bezier_init(&b, p0, v0, p1, v1, T);
    for (k = 1; k < 10; ++k) {
        const float t = T * (float)k / 10.0f;
        float pp[3], pm[3], p[3], v[3], dum[3];
        pk_bezier_eval(&b, t + h, pp, dum);
        pk_bezier_eval(&b, t - h, pm, dum);
        pk_bezier_eval(&b, t, p, v);
        for (i = 0; i < 3; ++i) ASSERT_NEAR(((double)pp[i] - pm[i]) / (2.0 * h), v[i], 2e-3);
    }
}

static void test_uarm(void **st)
{
    const float c0[3] = { 0.1f, 0.05f, 0.33f }, v0[3] = { 0.6f, 0.0f, 0.8f };   /* |v0| = 1 */
    const float k = 2.0f, d = 0.2f;
    pk_uarm_t s;
    float p[3], v[3];
    int i, n;
    (void)st;
    pk_uarm_init(&s, c0, v0, k, d);
    /* eq. 3.15 on the segment: a = (4 - 1) / 0.4 = 7.5, T = 0.4 / 3 */
    ASSERT_NEAR(s.a, 7.5f, 1e-5);
    ASSERT_NEAR(s.T, 0.4f / 3.0f, 1e-7);
    pk_uarm_eval(&s, 0.0f, p, v);
    vec_near(p, c0, 1e-7); vec_near(v, v0, 1e-6);
    pk_uarm_eval(&s, s.T, p, v);
    for (i = 0; i < 3; ++i) {
        ASSERT_NEAR(p[i], c0[i] + d * v0[i], 1e-6);
        ASSERT_NEAR(v[i], k * v0[i], 1e-5);
    }
    /* true UARM: velocity is the derivative of position (the thesis lerp would fail this) */
    for (n = 1; n < 8; ++n) {
        const float t = s.T * (float)n / 8.0f, h = 1e-3f;
        float pp[3], pm[3], dum[3];
        pk_uarm_eval(&s, t + h, pp, dum);
        pk_uarm_eval(&s, t - h, pm, dum);
        pk_uarm_eval(&s, t, p, v);
        for (i = 0; i < 3; ++i) ASSERT_NEAR(((double)pp[i] - pm[i]) / (2.0 * h), v[i], 1e-3);
    }
    /* degenerate: d == 0 */
    pk_uarm_init(&s, c0, v0, k, 0.0f);
    assert_true(s.T == 0.0f);
    pk_uarm_eval(&s, 0.1f, p, v);
    vec_near(p, c0, 0.0); vec_near(v, v0, 1e-7);
    /* k == 1, d > 0: constant velocity over d / |v0| (continuous with k -> 1+) */
    pk_uarm_init(&s, c0, v0, 1.0f, d);
    ASSERT_NEAR(s.T, d / sqrtf(v0[0] * v0[0] + v0[1] * v0[1] + v0[2] * v0[2]), 1e-6);
    assert_true(s.a == 0.0f);
    pk_uarm_eval(&s, s.T, p, v);
    for (i = 0; i < 3; ++i) ASSERT_NEAR(p[i], c0[i] + d * s.u[i], 1e-6);
    vec_near(v, v0, 1e-6);
}

/* Go1 example action (within the Go1's action ranges): forward jump with some twist. */
static void example_action(float a[PK_ACTION_DIM])
{
    a[PK_A_T_TH] = 0.6f;  a[PK_A_R] = 0.32f; a[PK_A_THETA] = 1.2f;
    a[PK_A_RV] = 1.8f;    a[PK_A_THETA_V] = 0.9f;
    a[PK_A_ROLL] = 0.05f; a[PK_A_PITCH] = -0.1f; a[PK_A_YAW] = 0.3f;
    a[PK_A_DROLL] = 0.2f; a[PK_A_DPITCH] = -0.3f; a[PK_A_DYAW] = 2.0f;
    a[PK_A_K] = 1.5f;     a[PK_A_D] = 0.1f;
}

/* pk_thrust_stretch: the same path at stretch x the time, velocities and the lift-off rates
 * over the stretch, the duration stretch x T; stretch <= 1 or non-finite changes nothing. */
static void test_thrust_stretch(void **st)
{
    const float c0[3] = { 0.01f, 0.002f, 0.30f }, zero[3] = { 0, 0, 0 };
    float a[PK_ACTION_DIM], c[3], dc[3], phi[3], dphi[3], cs[3], dcs[3], phis[3], dphis[3];
    const float lam = 1.7f;
    pk_thrust_t tr, ts;
    int i, k;
    (void)st;
    example_action(a);
    assert_int_equal(pk_thrust_plan(&tr, c0, zero, zero, zero, a, 0.3f), 0);
    ts = tr;
    pk_thrust_stretch(&ts, 0.5f);
    pk_thrust_stretch(&ts, NAN);
    assert_memory_equal(&ts, &tr, sizeof ts);
    pk_thrust_stretch(&ts, lam);
    pk_thrust_stretch(&ts, lam);                          /* twice: the same plan */
    ASSERT_NEAR(ts.T, lam * tr.T, 1e-6);
    for (k = 0; k < 3; ++k) {
        ASSERT_NEAR(ts.v_lo[k], tr.v_lo[k] / lam, 1e-6);
        ASSERT_NEAR(ts.dphi_lo[k], tr.dphi_lo[k] / lam, 1e-6);
        ASSERT_NEAR(ts.c_lo[k], tr.c_lo[k], 0.0);
    }
    for (i = 0; i <= 20; ++i) {
        float t = tr.T * (float)i / 20.0f;
        pk_thrust_eval(&tr, t, c, dc, phi, dphi);
        pk_thrust_eval(&ts, lam * t, cs, dcs, phis, dphis);
        vec_near(cs, c, 1e-6);
        vec_near(phis, phi, 1e-6);
        for (k = 0; k < 3; ++k) {
            ASSERT_NEAR(dcs[k], dc[k] / lam, 1e-5);
            ASSERT_NEAR(dphis[k], dphi[k] / lam, 1e-5);
        }
    }
    pk_thrust_eval(&ts, ts.T, cs, dcs, phis, dphis);     /* its end is the stretched lift-off */
    vec_near(cs, ts.c_lo, 1e-5);
    vec_near(dcs, ts.v_lo, 1e-5);
}

/* Lowest CoM height of a thrust plan's Bezier, by dense sampling of pk_bezier_eval. */
static float sampled_min_z(const float c0[3], const float a[PK_ACTION_DIM])
{
    const float zero[3] = { 0, 0, 0 };
    pk_thrust_t tr;
    float lo = 1e9f, p[3], v[3];
    int i;
    assert_int_equal(pk_thrust_plan(&tr, c0, zero, zero, zero, a, 0.3f), 0);
    for (i = 0; i <= 4000; ++i) {
        pk_bezier_eval(&tr.pos, tr.T_b * (float)i / 4000.0f, p, v);
        if (p[2] < lo) lo = p[2];
    }
    return lo;
}

/* pk_bezier_min_height against sampling; pk_thrust_retime: above the floor after, the longest
 * such duration (1 % longer dips below), unchanged when already above or when it cannot help. */
static void test_thrust_retime(void **st)
{
    const float c0[3] = { 0.0f, 0.0f, 0.30f };
    float a[PK_ACTION_DIM], Tn, floor_z = 0.20f;
    int k;
    (void)st;
    example_action(a);
    for (k = 0; k < 12; ++k) {
        a[PK_A_T_TH] = 0.2f + 0.1f * (float)k;
        a[PK_A_THETA_V] = 0.5f + 0.08f * (float)k;
        ASSERT_NEAR(pk_bezier_min_height(c0[2], a[PK_A_R] * sinf(a[PK_A_THETA]) - c0[2],
                                         a[PK_A_RV] * sinf(a[PK_A_THETA_V]), a[PK_A_T_TH]),
                    sampled_min_z(c0, a), 1e-5);
    }
    a[PK_A_T_TH] = 1.2f;   /* dips to ~0.05 m */
    assert_true(sampled_min_z(c0, a) < floor_z - 0.02f);
    Tn = pk_thrust_retime(c0, a, floor_z, 0.1f);
    assert_true(Tn < 1.2f && Tn > 0.1f);
    a[PK_A_T_TH] = Tn;
    ASSERT_NEAR(sampled_min_z(c0, a), floor_z, 1e-4);
    assert_true(sampled_min_z(c0, a) >= floor_z - 1e-5f);
    a[PK_A_T_TH] = 1.01f * Tn;
    assert_true(sampled_min_z(c0, a) < floor_z);
    a[PK_A_T_TH] = 0.9f * Tn;   /* already above: unchanged */
    ASSERT_NEAR(pk_thrust_retime(c0, a, floor_z, 0.1f), 0.9f * Tn, 0.0);
    a[PK_A_T_TH] = 1.2f;        /* never below t_min */
    ASSERT_NEAR(pk_thrust_retime(c0, a, floor_z, 0.9f), 0.9f, 0.0);
    ASSERT_NEAR(pk_thrust_retime(c0, a, floor_z, 1.5f), 1.2f, 0.0);   /* nor above T */
    a[PK_A_THETA_V] = -0.2f;    /* not rising at lift-off: left to the ballistic test */
    ASSERT_NEAR(pk_thrust_retime(c0, a, floor_z, 0.1f), 1.2f, 0.0);
    a[PK_A_THETA_V] = 0.9f;
    ASSERT_NEAR(pk_thrust_retime(c0, a, 0.35f, 0.1f), 1.2f, 0.0);   /* floor above the start */
    a[PK_A_THETA] = 0.3f;       /* lift-off itself below the floor: cannot help */
    ASSERT_NEAR(pk_thrust_retime(c0, a, floor_z, 0.1f), 1.2f, 0.0);
}

static void test_thrust_plan(void **st)
{
    const float c0[3] = { 0.01f, 0.002f, 0.30f }, v0[3] = { 0, 0, 0 };
    const float phi0[3] = { 0.01f, -0.02f, 0.0f }, dphi0[3] = { 0, 0, 0 };
    const float az = 0.4f;
    float a[PK_ACTION_DIM], c[3], dc[3], phi[3], dphi[3], clob[3], vlob[3];
    pk_thrust_t tr;
    int i;
    (void)st;
    example_action(a);
    assert_int_equal(pk_thrust_plan(&tr, c0, v0, phi0, dphi0, a, az), 0);
    /* spherical lift-off state about the support point below the start CoM */
    clob[0] = c0[0] + 0.32f * cosf(1.2f) * cosf(az);
    clob[1] = c0[1] + 0.32f * cosf(1.2f) * sinf(az);
    clob[2] = 0.32f * sinf(1.2f);
    vlob[0] = 1.8f * cosf(0.9f) * cosf(az);
    vlob[1] = 1.8f * cosf(0.9f) * sinf(az);
    vlob[2] = 1.8f * sinf(0.9f);
    ASSERT_NEAR(tr.T_b, 0.6f, 0.0);
    /* T_e = 2 d / (v0 + k v0) = 0.2 / (2.5 * 1.8) */
    ASSERT_NEAR(tr.T_e, 0.2f / (2.5f * 1.8f), 1e-6);
    ASSERT_NEAR(tr.T, tr.T_b + tr.T_e, 1e-7);
    for (i = 0; i < 3; ++i) {
        ASSERT_NEAR(tr.c_lo[i], clob[i] + 0.1f * vlob[i] / 1.8f, 1e-6);
        ASSERT_NEAR(tr.v_lo[i], 1.5f * vlob[i], 1e-5);
    }
    /* start */
    pk_thrust_eval(&tr, 0.0f, c, dc, phi, dphi);
    vec_near(c, c0, 1e-7); vec_near(dc, v0, 1e-6);
    vec_near(phi, phi0, 1e-7); vec_near(dphi, dphi0, 1e-6);
    /* switch Bezier -> UARM: both sides meet the Bezier lift-off state */
    pk_thrust_eval(&tr, tr.T_b, c, dc, phi, dphi);
    vec_near(c, clob, 1e-6); vec_near(dc, vlob, 1e-5);
    {
        const float h = 1e-4f;
        float cm[3], dcm[3], cp[3], dcp[3];
        pk_thrust_eval(&tr, tr.T_b - h, cm, dcm, phi, dphi);
        pk_thrust_eval(&tr, tr.T_b + h, cp, dcp, phi, dphi);
        for (i = 0; i < 3; ++i) {
            /* position continuous and differentiable: secant slope = velocity */
            ASSERT_NEAR(((double)cp[i] - cm[i]) / (2.0 * h), vlob[i], 5e-3);
            /* velocity continuous: jump bounded by 2 h * (max acceleration ~ 50 m/s^2) */
            ASSERT_NEAR(dcp[i], dcm[i], 1e-2);
        }
    }
    /* end: planned lift-off state, orientation reaches the action values at T = T_b + T_e */
    pk_thrust_eval(&tr, tr.T, c, dc, phi, dphi);
    vec_near(c, tr.c_lo, 1e-6); vec_near(dc, tr.v_lo, 1e-5);
    ASSERT_NEAR(phi[0], 0.05f, 1e-6); ASSERT_NEAR(phi[1], -0.1f, 1e-6); ASSERT_NEAR(phi[2], 0.3f, 1e-6);
    ASSERT_NEAR(dphi[0], 0.2f, 1e-4); ASSERT_NEAR(dphi[1], -0.3f, 1e-4); ASSERT_NEAR(dphi[2], 2.0f, 1e-4);
    vec_near(tr.phi_lo, phi, 1e-7);
    /* during UARM the speed grows monotonically along the lift-off direction */
    {
        float c1[3], d1[3], c2[3], d2[3];
        pk_thrust_eval(&tr, tr.T_b + 0.3f * tr.T_e, c1, d1, phi, dphi);
        pk_thrust_eval(&tr, tr.T_b + 0.7f * tr.T_e, c2, d2, phi, dphi);
        assert_true(fw_norm3(d2) > fw_norm3(d1) + 0.1);
    }
}

static void test_thrust_degenerate(void **st)
{
    const float c0[3] = { 0.0f, 0.0f, 0.30f }, z3[3] = { 0, 0, 0 };
    float a[PK_ACTION_DIM], c[3], dc[3], phi[3], dphi[3];
    pk_thrust_t tr;
    int pass;
    (void)st;
    for (pass = 0; pass < 2; ++pass) {
        example_action(a);
        a[PK_A_D] = 0.0f;                       /* d = 0: no explosive segment, any k */
        if (pass == 1) a[PK_A_K] = 1.0f;
        assert_int_equal(pk_thrust_plan(&tr, c0, z3, z3, z3, a, 0.0f), 0);
        assert_true(tr.T_e == 0.0f);
        ASSERT_NEAR(tr.T, a[PK_A_T_TH], 0.0);
        /* lift-off = Bezier lift-off state (in-plane az = 0) */
        ASSERT_NEAR(tr.c_lo[0], 0.32f * cosf(1.2f), 1e-6);
        ASSERT_NEAR(tr.c_lo[1], 0.0f, 1e-7);
        ASSERT_NEAR(tr.c_lo[2], 0.32f * sinf(1.2f), 1e-6);
        ASSERT_NEAR(tr.v_lo[2], 1.8f * sinf(0.9f), 1e-6);
        pk_thrust_eval(&tr, 10.0f, c, dc, phi, dphi);
        vec_near(c, tr.c_lo, 1e-6);
        vec_near(dc, tr.v_lo, 1e-5);
        ASSERT_NEAR(phi[2], 0.3f, 1e-6);
    }
    /* invalid actions */
    example_action(a);
    a[PK_A_T_TH] = 0.0f;
    assert_int_not_equal(pk_thrust_plan(&tr, c0, z3, z3, z3, a, 0.0f), 0);
    a[PK_A_T_TH] = -0.1f;
    assert_int_not_equal(pk_thrust_plan(&tr, c0, z3, z3, z3, a, 0.0f), 0);
    example_action(a);
    a[PK_A_RV] = NAN;
    assert_int_not_equal(pk_thrust_plan(&tr, c0, z3, z3, z3, a, 0.0f), 0);
    example_action(a);
    a[PK_A_D] = INFINITY;
    assert_int_not_equal(pk_thrust_plan(&tr, c0, z3, z3, z3, a, 0.0f), 0);
    example_action(a);
    assert_int_not_equal(pk_thrust_plan(&tr, c0, z3, z3, z3, a, NAN), 0);
}

static void test_hermite(void **st)
{
    (void)st;
    ASSERT_NEAR(pk_hermite_blend(0.0f, 0.1f), 0.0f, 0.0);
    ASSERT_NEAR(pk_hermite_blend(0.05f, 0.1f), 0.5f, 1e-6);
    ASSERT_NEAR(pk_hermite_blend(0.025f, 0.1f), 3 * 0.0625f - 2 * 0.015625f, 1e-6);
    ASSERT_NEAR(pk_hermite_blend(0.1f, 0.1f), 1.0f, 1e-6);
    ASSERT_NEAR(pk_hermite_blend(0.3f, 0.1f), 1.0f, 0.0);
    ASSERT_NEAR(pk_hermite_blend(-0.3f, 0.1f), 0.0f, 0.0);
    ASSERT_NEAR(pk_hermite_blend(0.0f, 0.0f), 1.0f, 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bezier_ends),
        cmocka_unit_test(test_bezier_derivative),
        cmocka_unit_test(test_uarm),
        cmocka_unit_test(test_thrust_plan),
        cmocka_unit_test(test_thrust_degenerate),
        cmocka_unit_test(test_thrust_retime),
        cmocka_unit_test(test_thrust_stretch),
        cmocka_unit_test(test_hermite),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
