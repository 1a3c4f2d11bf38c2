/* test_detect.c - firmware/core/src/pk_detect.c on synthetic tick series: debounced
 * touchdown with a bouncing foot, gated lift-off, apex by prediction or by vz. */
#include "fw_test_util.h"
#include "pronk/pk_detect.h"

static void set4(float f[PK_NUM_LEGS], float a, float b, float c, float d)
{
    f[0] = a; f[1] = b; f[2] = c; f[3] = d;
}

/* Flight (0 N), one bounce of 2 ticks above threshold (debounce 3), drop, real landing at
 * tick 1120: tick_fired must be 1120, reported on tick 1122. */
static void test_touchdown_bounce(void **st)
{
    pk_touchdown_t d;
    int64_t t, fired_on = -1;
    (void)st;
    pk_touchdown_init(&d, 10.0f, 3);
    assert_true(d.tick_fired == -1);
    for (t = 1000; t < 1200; ++t) {
        float f[PK_NUM_LEGS];
        int r;
        if (t >= 1100 && t < 1102) set4(f, 40.0f, 35.0f, 30.0f, 45.0f);        /* bounce */
        else if (t >= 1110 && t < 1115) set4(f, 40.0f, 35.0f, 2.0f, 45.0f);    /* 3 feet only */
        else if (t >= 1120) set4(f, 60.0f + (float)(t % 7), 50.0f, 40.0f, 55.0f);
        else set4(f, 0.0f, 0.0f, 0.0f, 0.0f);
        r = pk_touchdown_update(&d, t, f);
        if (r && fired_on < 0) fired_on = t;
        if (t < 1122) assert_int_equal(r, 0);
    }
    assert_int_equal(d.fired, 1);
    assert_true(fired_on == 1122);
    assert_true(d.tick_fired == 1120);
}

/* Force exactly at the threshold does not count (strictly above). */
static void test_touchdown_threshold(void **st)
{
    pk_touchdown_t d;
    float f[PK_NUM_LEGS];
    int64_t t;
    (void)st;
    pk_touchdown_init(&d, 10.0f, 2);
    set4(f, 10.0f, 10.0f, 10.0f, 10.0f);
    for (t = 0; t < 10; ++t) assert_int_equal(pk_touchdown_update(&d, t, f), 0);
    set4(f, 10.5f, 10.5f, 10.5f, 10.5f);
    assert_int_equal(pk_touchdown_update(&d, 10, f), 0);
    assert_int_equal(pk_touchdown_update(&d, 11, f), 1);
    assert_true(d.tick_fired == 10);
    /* latched */
    set4(f, 0, 0, 0, 0);
    assert_int_equal(pk_touchdown_update(&d, 12, f), 1);
    assert_true(d.tick_fired == 10);
}

/* A fast squat unloads the feet at ticks 50..59 before the gate (tick 500): ignored.
 * Real lift-off at 520: run counted from the gate, fires at 520 + debounce - 1. */
static void test_liftoff_gated(void **st)
{
    pk_liftoff_t d;
    int64_t t, fired_on = -1;
    (void)st;
    pk_liftoff_init(&d, 5.0f, 3, 500);
    for (t = 0; t < 700; ++t) {
        float f[PK_NUM_LEGS];
        int r;
        if (t >= 50 && t < 60) set4(f, 1.0f, 0.5f, 0.0f, 2.0f);
        else if (t >= 505 && t < 507) set4(f, 0.0f, 0.0f, 0.0f, 0.0f);      /* too short */
        else if (t >= 520) set4(f, 0.0f, 1.0f, 0.0f, 4.9f);
        else set4(f, 30.0f, 30.0f, 30.0f, 30.0f);
        r = pk_liftoff_update(&d, t, f);
        if (r && fired_on < 0) fired_on = t;
    }
    assert_true(fired_on == 522);
    assert_true(d.tick_fired == 520);
    /* run already in progress at the gate: counted from the gate tick */
    pk_liftoff_init(&d, 5.0f, 3, 100);
    for (t = 90; t < 110; ++t) {
        const float f0[PK_NUM_LEGS] = { 0, 0, 0, 0 };
        pk_liftoff_update(&d, t, f0);
    }
    assert_true(d.tick_fired == 100);
}

static void test_apex(void **st)
{
    pk_apex_t d;
    int64_t t, fired_on = -1;
    (void)st;
    /* by prediction: vz stays above -margin */
    pk_apex_init(&d, 1300, 0.2f);
    for (t = 1200; t < 1400; ++t) {
        const float vz = 1.0f - 9.81f * (float)(t - 1200) * 0.001f;   /* 1 m/s at 1200, > -0.2 until ~1322 */
        if (pk_apex_update(&d, t, vz) && fired_on < 0) fired_on = t;
    }
    assert_true(fired_on == 1300 && d.tick_fired == 1300);
    /* by velocity, before the (late) prediction: vz < -0.2 first at tick 1200 + 123 */
    pk_apex_init(&d, 2000, 0.2f);
    fired_on = -1;
    for (t = 1200; t < 1400; ++t) {
        const float vz = 1.0f - 9.81f * (float)(t - 1200) * 0.001f;
        if (pk_apex_update(&d, t, vz) && fired_on < 0) fired_on = t;
    }
    assert_true(fired_on == 1323);
    assert_true(d.tick_fired == 1323);
    assert_int_equal(pk_apex_update(&d, 1500, 5.0f), 1);
    assert_true(d.tick_fired == 1323);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_touchdown_bounce),
        cmocka_unit_test(test_touchdown_threshold),
        cmocka_unit_test(test_liftoff_gated),
        cmocka_unit_test(test_apex),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
