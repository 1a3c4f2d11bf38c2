/* test_ballistic.c - firmware/core/src/pk_ballistic.c against closed-form projectile values
 * (thesis eq. 2.21): apex, flight time, landing point, and the never-lands case. */
#include "fw_test_util.h"
#include "pronk/pk_ballistic.h"

static void test_same_level(void **st)
{
    const float c[3] = { 0.2f, -0.1f, 0.35f }, v[3] = { 1.0f, 0.5f, 2.0f };
    pk_ballistic_t b;
    (void)st;
    pk_ballistic_predict(c, v, 0.35f, &b);
    assert_int_equal(b.lands, 1);
    ASSERT_NEAR(b.t_apex, 2.0 / 9.81, 1e-6);
    ASSERT_NEAR(b.apex_z, 0.35 + 4.0 / (2.0 * 9.81), 1e-6);
    ASSERT_NEAR(b.t_flight, 4.0 / 9.81, 1e-6);
    ASSERT_NEAR(b.landing[0], 0.2 + 4.0 / 9.81, 1e-6);
    ASSERT_NEAR(b.landing[1], -0.1 + 0.5 * 4.0 / 9.81, 1e-6);
    ASSERT_NEAR(b.landing[2], 0.35f, 0.0);
}

/* landing 0.1 m lower: t = (vz + sqrt(vz^2 + 2 g 0.1)) / g */
static void test_lower_landing(void **st)
{
    const float c[3] = { 0.0f, 0.0f, 0.40f }, v[3] = { 1.5f, 0.0f, 1.2f };
    const double t = (1.2 + sqrt(1.44 + 2.0 * 9.81 * 0.1)) / 9.81;
    pk_ballistic_t b;
    (void)st;
    pk_ballistic_predict(c, v, 0.30f, &b);
    assert_int_equal(b.lands, 1);
    ASSERT_NEAR(b.t_flight, t, 1e-6);
    ASSERT_NEAR(b.landing[0], 1.5 * t, 1e-6);
    /* downward lift-off velocity: no apex after lift-off, still lands */
    {
        const float vd[3] = { 0.5f, 0.0f, -0.5f };
        const double td = (-0.5 + sqrt(0.25 + 2.0 * 9.81 * 0.1)) / 9.81;
        pk_ballistic_predict(c, vd, 0.30f, &b);
        assert_int_equal(b.lands, 1);
        ASSERT_NEAR(b.t_apex, 0.0, 0.0);
        ASSERT_NEAR(b.apex_z, 0.40, 1e-7);
        ASSERT_NEAR(b.t_flight, td, 1e-6);
    }
}

/* Up-jump onto a platform: lands on the way down only if the apex clears z_land. */
static void test_up_jump(void **st)
{
    const float c[3] = { 0.0f, 0.0f, 0.35f }, v[3] = { 0.3f, 0.0f, 2.0f };
    pk_ballistic_t b;
    (void)st;
    /* apex 0.35 + 0.2039 = 0.5539; z_land 0.50 is crossed twice: the descending root */
    pk_ballistic_predict(c, v, 0.50f, &b);
    assert_int_equal(b.lands, 1);
    ASSERT_NEAR(b.t_flight, (2.0 + sqrt(4.0 - 2.0 * 9.81 * 0.15)) / 9.81, 1e-5);
    assert_true(b.t_flight > b.t_apex);
    /* too low: never reaches 0.60 */
    pk_ballistic_predict(c, v, 0.60f, &b);
    assert_int_equal(b.lands, 0);
    ASSERT_NEAR(b.apex_z, 0.35 + 4.0 / (2.0 * 9.81), 1e-6);
    /* starting below z_land and moving down */
    {
        const float vd[3] = { 0.3f, 0.0f, -0.1f };
        pk_ballistic_predict(c, vd, 0.40f, &b);
        assert_int_equal(b.lands, 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_level),
        cmocka_unit_test(test_lower_landing),
        cmocka_unit_test(test_up_jump),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
