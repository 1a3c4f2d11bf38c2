/* test_policy.c - cmocka unit tests of firmware/core/src/pk_policy.c:
 * action scaling endpoints and clipping, the ZYX target quaternion, a hand-computable forward
 * pass, the rounding order (bias added last, as ONNX Runtime), structural rejection (ABI, sizes,
 * std), and the full plan call. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "pronk/pk_policy.h"

#define EPS 1e-6f

static void assert_near(float got, float want, float tol)
{
    if (!(fabsf(got - want) <= tol)) {
        print_error("got %.9g want %.9g (tol %.3g)\n", (double)got, (double)want, (double)tol);
        fail();
    }
}

/* ---------------------------------------------------------------- tiny hand-computable net
 * obs [10] -> 2 (ELU) -> 13 (linear).  obs_mean[0] = 1, obs_std[0] = 2, others 0 / 1.
 *   h0 = ELU(+x0n), h1 = ELU(-x1n), out[j] = j * h0 + 1 * h1 + 0.5 */
static const float k_W0[2 * PK_OBS_DIM] = {
    1, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    0, -1, 0, 0, 0, 0, 0, 0, 0, 0,
};
static const float k_b0[2] = { 0.0f, 0.0f };
static const float k_W1[PK_ACTION_DIM * 2] = {
    0, 1,  1, 1,  2, 1,  3, 1,  4, 1,  5, 1,  6, 1,  7, 1,  8, 1,  9, 1,  10, 1,  11, 1,  12, 1,
};
static const float k_b1[PK_ACTION_DIM] = {
    0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f,
};

static pk_mlp_t tiny_net(void)
{
    pk_mlp_t n;
    int i;
    memset(&n, 0, sizeof n);
    n.abi_version = PK_POLICY_ABI;
    n.n_layers = 2;
    n.sizes[0] = PK_OBS_DIM; n.sizes[1] = 2; n.sizes[2] = PK_ACTION_DIM;
    n.W[0] = k_W0; n.b[0] = k_b0; n.W[1] = k_W1; n.b[1] = k_b1;
    for (i = 0; i < PK_OBS_DIM; ++i) { n.obs_mean[i] = 0.0f; n.obs_std[i] = 1.0f; }
    n.obs_mean[0] = 1.0f; n.obs_std[0] = 2.0f;
    n.raw_clip = 1.0f;
    n.weights_hash = "tiny";
    return n;
}

static void test_forward_tiny(void **state)
{
    pk_mlp_t net = tiny_net();
    pk_mlp_scratch_t s;
    float obs[PK_OBS_DIM] = { 3.0f, 1.0f, 0, 0, 0, 0, 0, 0, 0, 0 };
    float out[PK_ACTION_DIM];
    const float h0 = 1.0f;                     /* ELU((3 - 1) / 2) = 1 */
    const float h1 = (float)(exp(-1.0) - 1.0); /* ELU(-1) = e^-1 - 1 */
    int j;
    (void)state;
    assert_int_equal(pk_mlp_forward(&net, obs, out, &s), 0);
    for (j = 0; j < PK_ACTION_DIM; ++j) assert_near(out[j], (float)j * h0 + h1 + 0.5f, EPS);

    /* negative side of the first unit and positive side of the second: x0n = -2, x1n = -0.5 */
    obs[0] = -3.0f; obs[1] = -0.5f;
    assert_int_equal(pk_mlp_forward(&net, obs, out, &s), 0);
    for (j = 0; j < PK_ACTION_DIM; ++j)
        assert_near(out[j], (float)j * (float)(exp(-2.0) - 1.0) + 0.5f + 0.5f, EPS);
}

static void test_forward_single_linear_layer(void **state)
{
    /* n_layers = 1: no activation at all, out = W (obs - mean) / std + b */
    static float W[PK_ACTION_DIM * PK_OBS_DIM], b[PK_ACTION_DIM];
    pk_mlp_t net = tiny_net();
    pk_mlp_scratch_t s;
    float obs[PK_OBS_DIM], out[PK_ACTION_DIM];
    int i, j;
    (void)state;
    for (j = 0; j < PK_ACTION_DIM; ++j) {
        b[j] = -0.25f * (float)j;
        for (i = 0; i < PK_OBS_DIM; ++i) W[j * PK_OBS_DIM + i] = (i == j % PK_OBS_DIM) ? -2.0f : 0.0f;
    }
    for (i = 0; i < PK_OBS_DIM; ++i) obs[i] = 0.5f * (float)i - 1.0f;
    net.n_layers = 1;
    net.sizes[1] = PK_ACTION_DIM; net.sizes[2] = 0;
    net.W[0] = W; net.b[0] = b; net.W[1] = 0; net.b[1] = 0;
    assert_int_equal(pk_mlp_forward(&net, obs, out, &s), 0);
    for (j = 0; j < PK_ACTION_DIM; ++j) {
        int i0 = j % PK_OBS_DIM;
        float xn = (obs[i0] - net.obs_mean[i0]) / net.obs_std[i0];
        assert_near(out[j], -2.0f * xn + b[j], EPS);   /* negative values pass unchanged */
    }
}

/* The rounding order is a contract (policy/ort_check): each dot product accumulates from zero
 * in input order and the bias is added last, as ONNX Runtime's Gemm does.  Inputs chosen so
 * that the orders give different float32 results: w = (1, 1), x = (1, -1), b = 2^-30.
 *   bias last:  ((0 + 1) - 1) + 2^-30 = 2^-30  (exact)
 *   bias first: ((2^-30 + 1) - 1) = 0          (2^-30 is lost against 1) */
static void test_forward_bias_added_last(void **state)
{
    static float W[PK_ACTION_DIM * PK_OBS_DIM], b[PK_ACTION_DIM];
    pk_mlp_t net = tiny_net();
    pk_mlp_scratch_t s;
    float obs[PK_OBS_DIM] = { 0 }, out[PK_ACTION_DIM];
    const float tiny = 9.31322575e-10f;   /* 2^-30 */
    int i, j;
    (void)state;
    for (j = 0; j < PK_ACTION_DIM; ++j) {
        b[j] = tiny;
        for (i = 0; i < PK_OBS_DIM; ++i) W[j * PK_OBS_DIM + i] = (i < 2) ? 1.0f : 0.0f;
    }
    for (i = 0; i < PK_OBS_DIM; ++i) { net.obs_mean[i] = 0.0f; net.obs_std[i] = 1.0f; }
    obs[0] = 1.0f; obs[1] = -1.0f;
    net.n_layers = 1;
    net.sizes[1] = PK_ACTION_DIM; net.sizes[2] = 0;
    net.W[0] = W; net.b[0] = b; net.W[1] = 0; net.b[1] = 0;
    assert_int_equal(pk_mlp_forward(&net, obs, out, &s), 0);
    for (j = 0; j < PK_ACTION_DIM; ++j) {
        if (out[j] != tiny) {
            print_error("out[%d] = %.9g, want exactly 2^-30 (bias added last)\n", j, (double)out[j]);
            fail();
        }
    }
}

static void test_reject_malformed(void **state)
{
    pk_mlp_t net;
    pk_mlp_scratch_t s;
    float obs[PK_OBS_DIM] = { 0 }, out[PK_ACTION_DIM];
    (void)state;

    net = tiny_net(); net.abi_version = PK_POLICY_ABI + 1;
    assert_int_not_equal(pk_mlp_forward(&net, obs, out, &s), 0);
    net = tiny_net(); net.abi_version = 0;
    assert_int_not_equal(pk_mlp_forward(&net, obs, out, &s), 0);
    net = tiny_net(); net.n_layers = 0;
    assert_int_not_equal(pk_mlp_forward(&net, obs, out, &s), 0);
    net = tiny_net(); net.n_layers = PK_MLP_MAX_LAYERS + 1;
    assert_int_not_equal(pk_mlp_forward(&net, obs, out, &s), 0);
    net = tiny_net(); net.sizes[0] = PK_OBS_DIM - 1;
    assert_int_not_equal(pk_mlp_forward(&net, obs, out, &s), 0);
    net = tiny_net(); net.sizes[2] = PK_ACTION_DIM + 1;
    assert_int_not_equal(pk_mlp_forward(&net, obs, out, &s), 0);
    net = tiny_net(); net.sizes[1] = PK_MLP_MAX_WIDTH + 1;
    assert_int_not_equal(pk_mlp_forward(&net, obs, out, &s), 0);
    net = tiny_net(); net.sizes[1] = 0;
    assert_int_not_equal(pk_mlp_forward(&net, obs, out, &s), 0);
    net = tiny_net(); net.W[1] = 0;
    assert_int_not_equal(pk_mlp_forward(&net, obs, out, &s), 0);
    net = tiny_net(); net.obs_std[3] = 0.0f;
    assert_int_not_equal(pk_mlp_forward(&net, obs, out, &s), 0);
    net = tiny_net(); net.obs_std[3] = (float)NAN;
    assert_int_not_equal(pk_mlp_forward(&net, obs, out, &s), 0);
    net = tiny_net(); net.obs_std[3] = (float)INFINITY;
    assert_int_not_equal(pk_mlp_forward(&net, obs, out, &s), 0);
    net = tiny_net(); net.raw_clip = 0.0f;
    assert_int_not_equal(pk_mlp_forward(&net, obs, out, &s), 0);
    assert_int_not_equal(pk_mlp_forward(NULL, obs, out, &s), 0);
    net = tiny_net();
    assert_int_not_equal(pk_mlp_forward(&net, obs, out, NULL), 0);
    assert_int_equal(pk_mlp_forward(&net, obs, out, &s), 0);
}

/* ---------------------------------------------------------------- action scaling */
static void check_all(const float *got, const float *want)
{
    int i;
    for (i = 0; i < PK_ACTION_DIM; ++i) {
        if (got[i] != want[i]) {
            print_error("action %d: %.9g != %.9g\n", i, (double)got[i], (double)want[i]);
            fail();
        }
    }
}

static void test_scale_endpoints(void **state)
{
    const pk_robot_t *rb = &pk_robot_go1;
    const float clips[3] = { 1.0f, 5.0f, 0.3f };
    float raw[PK_ACTION_DIM], act[PK_ACTION_DIM];
    int c, i;
    (void)state;
    for (c = 0; c < 3; ++c) {
        float cl = clips[c];
        for (i = 0; i < PK_ACTION_DIM; ++i) raw[i] = -cl;
        pk_policy_scale(rb, raw, cl, act); check_all(act, rb->action_min);   /* exact */
        for (i = 0; i < PK_ACTION_DIM; ++i) raw[i] = cl;
        pk_policy_scale(rb, raw, cl, act); check_all(act, rb->action_max);
        for (i = 0; i < PK_ACTION_DIM; ++i) raw[i] = -10.0f * cl - 3.0f;    /* clipped */
        pk_policy_scale(rb, raw, cl, act); check_all(act, rb->action_min);
        for (i = 0; i < PK_ACTION_DIM; ++i) raw[i] = 1e30f;
        pk_policy_scale(rb, raw, cl, act); check_all(act, rb->action_max);
        for (i = 0; i < PK_ACTION_DIM; ++i) raw[i] = 0.0f;                   /* mid-range */
        pk_policy_scale(rb, raw, cl, act);
        for (i = 0; i < PK_ACTION_DIM; ++i)
            assert_near(act[i], 0.5f * (rb->action_min[i] + rb->action_max[i]), 1e-6f);
        for (i = 0; i < PK_ACTION_DIM; ++i) raw[i] = 0.5f * cl;              /* 3/4 of the range */
        pk_policy_scale(rb, raw, cl, act);
        for (i = 0; i < PK_ACTION_DIM; ++i)
            assert_near(act[i], rb->action_min[i] + 0.75f * (rb->action_max[i] - rb->action_min[i]), 1e-6f);
    }
    /* spot values on Go1: T_th_b [0.4, 1.0] s, r_v [0.5, 5] m/s */
    for (i = 0; i < PK_ACTION_DIM; ++i) raw[i] = -1.0f;
    raw[PK_A_T_TH] = 1.0f; raw[PK_A_RV] = 0.0f;
    pk_policy_scale(rb, raw, 1.0f, act);
    assert_true(act[PK_A_T_TH] == 1.0f);
    assert_near(act[PK_A_RV], 2.75f, 1e-6f);
    assert_true(act[PK_A_D] == 0.0f);
    /* NaN raw value goes to mid-range instead of propagating */
    raw[PK_A_K] = (float)NAN;
    pk_policy_scale(rb, raw, 1.0f, act);
    assert_near(act[PK_A_K], 2.0f, 1e-6f);
}

/* ---------------------------------------------------------------- observation */
/* 3x3 rotation of the unit quaternion (w x y z). */
static void quat_to_R(const float *q, float R[3][3])
{
    float w = q[0], x = q[1], y = q[2], z = q[3];
    R[0][0] = 1 - 2 * (y * y + z * z); R[0][1] = 2 * (x * y - w * z);     R[0][2] = 2 * (x * z + w * y);
    R[1][0] = 2 * (x * y + w * z);     R[1][1] = 1 - 2 * (x * x + z * z); R[1][2] = 2 * (y * z - w * x);
    R[2][0] = 2 * (x * z - w * y);     R[2][1] = 2 * (y * z + w * x);     R[2][2] = 1 - 2 * (x * x + y * y);
}

/* Rz(yaw) Ry(pitch) Rx(roll) by explicit matrix products. */
static void zyx_R(float r, float p, float y, float R[3][3])
{
    float Rx[3][3] = { { 1, 0, 0 }, { 0, cosf(r), -sinf(r) }, { 0, sinf(r), cosf(r) } };
    float Ry[3][3] = { { cosf(p), 0, sinf(p) }, { 0, 1, 0 }, { -sinf(p), 0, cosf(p) } };
    float Rz[3][3] = { { cosf(y), -sinf(y), 0 }, { sinf(y), cosf(y), 0 }, { 0, 0, 1 } };
    float T[3][3];
    int i, j, k;
    for (i = 0; i < 3; ++i) for (j = 0; j < 3; ++j) {
        T[i][j] = 0; for (k = 0; k < 3; ++k) T[i][j] += Ry[i][k] * Rx[k][j];
    }
    for (i = 0; i < 3; ++i) for (j = 0; j < 3; ++j) {
        R[i][j] = 0; for (k = 0; k < 3; ++k) R[i][j] += Rz[i][k] * T[k][j];
    }
}

static void test_obs_quaternion(void **state)
{
    const float h = 0.70710678f;   /* cos(pi/4) = sin(pi/4) */
    pk_target_t tg = { 0.5f, -0.25f, 0.125f, 0.0f, 0.0f, 0.0f };
    float o[PK_OBS_DIM];
    int a, i, j;
    (void)state;

    pk_policy_obs(&tg, o);
    assert_near(o[0], 0.5f, 0); assert_near(o[1], -0.25f, 0); assert_near(o[2], 0.125f, 0);
    assert_near(o[6], 1.0f, EPS); assert_near(o[7], 0.0f, EPS);
    assert_near(o[8], 0.0f, EPS); assert_near(o[9], 0.0f, EPS);

    tg.dyaw = PK_PI / 2;            /* pure yaw 90 deg: (cos 45, 0, 0, sin 45) */
    pk_policy_obs(&tg, o);
    assert_near(o[5], PK_PI / 2, 0);
    assert_near(o[6], h, EPS); assert_near(o[7], 0, EPS); assert_near(o[8], 0, EPS); assert_near(o[9], h, EPS);
    tg.dyaw = -PK_PI / 2;
    pk_policy_obs(&tg, o);
    assert_near(o[6], h, EPS); assert_near(o[9], -h, EPS);

    tg.dyaw = 0; tg.droll = PK_PI / 2;   /* pure roll */
    pk_policy_obs(&tg, o);
    assert_near(o[6], h, EPS); assert_near(o[7], h, EPS); assert_near(o[8], 0, EPS); assert_near(o[9], 0, EPS);
    tg.droll = 0; tg.dpitch = PK_PI / 2; /* pure pitch */
    pk_policy_obs(&tg, o);
    assert_near(o[6], h, EPS); assert_near(o[7], 0, EPS); assert_near(o[8], h, EPS); assert_near(o[9], 0, EPS);

    /* mixed angles: rotation of the quaternion == Rz(yaw) Ry(pitch) Rx(roll), unit norm */
    for (a = 0; a < 4; ++a) {
        const float ang[4][3] = { { 0.26f, -0.2f, 1.3f }, { -0.26f, 0.26f, -1.5707963f },
                                  { 0.1f, 0.05f, 0.7f }, { 0.7f, -0.9f, 2.5f } };
        float Rq[3][3], Re[3][3], n2;
        tg.droll = ang[a][0]; tg.dpitch = ang[a][1]; tg.dyaw = ang[a][2];
        pk_policy_obs(&tg, o);
        assert_near(o[3], ang[a][0], 0); assert_near(o[4], ang[a][1], 0); assert_near(o[5], ang[a][2], 0);
        n2 = o[6] * o[6] + o[7] * o[7] + o[8] * o[8] + o[9] * o[9];
        assert_near(n2, 1.0f, 1e-6f);
        quat_to_R(o + 6, Rq);
        zyx_R(ang[a][0], ang[a][1], ang[a][2], Re);
        for (i = 0; i < 3; ++i) for (j = 0; j < 3; ++j) assert_near(Rq[i][j], Re[i][j], 2e-6f);
    }
    /* one exact value: roll 0.1, pitch 0.2, yaw 0.3 (computed in double by hand formula) */
    tg.droll = 0.1f; tg.dpitch = 0.2f; tg.dyaw = 0.3f;
    pk_policy_obs(&tg, o);
    assert_near(o[6], 0.983347f, 2e-6f); assert_near(o[7], 0.034271f, 2e-6f);
    assert_near(o[8], 0.106021f, 2e-6f); assert_near(o[9], 0.143572f, 2e-6f);
}

/* ---------------------------------------------------------------- full plan call */
static void test_act(void **state)
{
    static float W0nan[2 * PK_OBS_DIM];
    pk_mlp_t net = tiny_net();
    pk_mlp_scratch_t s;
    pk_target_t tg = { 0.3f, 0.1f, 0.0f, 0.0f, 0.0f, 0.4f };
    float obs[PK_OBS_DIM], raw[PK_ACTION_DIM], want[PK_ACTION_DIM], act[PK_ACTION_DIM];
    int i;
    (void)state;
    net.raw_clip = 2.0f;
    pk_policy_obs(&tg, obs);
    assert_int_equal(pk_mlp_forward(&net, obs, raw, &s), 0);
    pk_policy_scale(&pk_robot_go1, raw, 2.0f, want);
    assert_int_equal(pk_policy_act(&net, &pk_robot_go1, &tg, act, &s), 0);
    check_all(act, want);
    for (i = 0; i < PK_ACTION_DIM; ++i) {
        assert_true(act[i] >= pk_robot_go1.action_min[i]);
        assert_true(act[i] <= pk_robot_go1.action_max[i]);
    }

    net.abi_version = 99;
    assert_int_not_equal(pk_policy_act(&net, &pk_robot_go1, &tg, act, &s), 0);

    /* a NaN weight must not turn into a plan */
    net = tiny_net();
    memcpy(W0nan, k_W0, sizeof W0nan);
    W0nan[0] = (float)NAN;
    net.W[0] = W0nan;
    assert_int_not_equal(pk_policy_act(&net, &pk_robot_go1, &tg, act, &s), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_forward_tiny),
        cmocka_unit_test(test_forward_single_linear_layer),
        cmocka_unit_test(test_forward_bias_added_last),
        cmocka_unit_test(test_reject_malformed),
        cmocka_unit_test(test_scale_endpoints),
        cmocka_unit_test(test_obs_quaternion),
        cmocka_unit_test(test_act),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
