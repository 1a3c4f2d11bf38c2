/* test_wire.c - msgs/pronk_wire: every per-tick message survives pk_* -> LCM bytes -> pk_*
 * bit for bit, a truncated message is refused and leaves the output untouched, and the jump
 * status / command conversions carry each field to its place. */
#include <stdio.h>
#include <string.h>

#include "pronk_wire.h"

static int n_pass, n_fail;
static void check(int ok, const char *what)
{
    if (ok) n_pass++;
    else { n_fail++; printf("FAIL: %s\n", what); }
}

static void fill(void *p, size_t n, unsigned seed)
{
    unsigned char *b = (unsigned char *)p;
    size_t i;
    for (i = 0; i < n; ++i) b[i] = (unsigned char)(seed + 29u * (unsigned)i);
}

static void test_low_state(void)
{
    pk_low_state_t a, b, c;
    unsigned char buf[1024];
    int n;
    fill(&a, sizeof a, 3u);
    n = pronk_wire_encode_low_state(&a, buf, (int)sizeof buf);
    check(n > 0, "low_state encodes");
    fill(&b, sizeof b, 7u);
    check(pronk_wire_decode_low_state(buf, n, &b) == n, "low_state decodes");
    check(memcmp(&a, &b, sizeof a) == 0, "low_state round trip bit for bit");
    memcpy(&c, &b, sizeof c);
    check(pronk_wire_decode_low_state(buf, n - 1, &b) < 0, "truncated low_state refused");
    check(memcmp(&b, &c, sizeof b) == 0, "refused low_state leaves the output untouched");
}

static void test_low_cmd(void)
{
    pk_low_cmd_t a, b;
    unsigned char buf[1024];
    int n;
    fill(&a, sizeof a, 5u);
    n = pronk_wire_encode_low_cmd(&a, buf, (int)sizeof buf);
    check(n > 0, "low_cmd encodes");
    fill(&b, sizeof b, 11u);
    check(pronk_wire_decode_low_cmd(buf, n, &b) == n, "low_cmd decodes");
    check(memcmp(&a, &b, sizeof a) == 0, "low_cmd round trip bit for bit");
    check(pronk_wire_encode_low_cmd(&a, buf, n - 1) < 0, "low_cmd does not overrun a short buffer");
}

static void test_jump_status(void)
{
    pk_jump_status_t s;
    pronk_jump_status_t m;
    memset(&s, 0, sizeof s);
    s.tick = 1234; s.id = 7; s.phase = PK_PHASE_THRUST; s.result = PK_RESULT_ACCEPTED;
    s.reason = PK_REASON_BALLISTIC; s.excess = 0.5f; s.rejected_id = 6;
    s.rejected_reason = PK_REASON_BUSY; s.action[12] = 0.125f; s.liftoff_pos[2] = 0.3f;
    s.liftoff_vel[0] = 1.5f; s.landing_pos[1] = -0.2f; s.apex_height = 0.4f; s.t_liftoff = 0.25f;
    s.scale = 0.9f; s.tick_liftoff = 1500; s.tick_apex = 1600; s.tick_touchdown = 1700;
    s.tick_stand = 1900;
    s.ready = 1; s.tick_end = 1901; s.bad_states = 3;
    fill(&m, sizeof m, 1u);
    pronk_wire_jump_status_to_msg(&s, &m);
    check(m.tick == 1234 && m.id == 7 && m.phase == PK_PHASE_THRUST && m.result == PK_RESULT_ACCEPTED
          && m.reason == PK_REASON_BALLISTIC && m.excess == 0.5f && m.rejected_id == 6
          && m.rejected_reason == PK_REASON_BUSY, "jump_status codes and ids");
    check(m.action[12] == 0.125f && m.liftoff_pos[2] == 0.3f && m.liftoff_vel[0] == 1.5f
          && m.landing_pos[1] == -0.2f && m.apex_height == 0.4f && m.t_liftoff == 0.25f
          && m.scale == 0.9f, "jump_status plan values");
    check(m.tick_liftoff == 1500 && m.tick_apex == 1600 && m.tick_touchdown == 1700
          && m.tick_stand == 1900, "jump_status event ticks");
    check(m.ready == 1 && m.tick_end == 1901 && m.bad_states == 3 && m.states_refused == 0,
          "jump_status readiness, end of the jump, counters");
    check(m.compute_us_last == 0.0f && m.compute_us_max == 0.0f && m.compute_us_mean == 0.0f
          && m.plan_us == 0.0f, "jump_status timing left 0 for the port");
}

static void test_jump_cmd(void)
{
    pronk_jump_command_t m;
    pk_jump_cmd_t c;
    int i;
    memset(&m, 0, sizeof m);
    m.id = 42; m.at_tick = 600; m.use_action = 3; m.max_shorten = 0.3f;
    for (i = 0; i < 6; ++i) m.target[i] = 0.1 * (i + 1);
    for (i = 0; i < PK_ACTION_DIM; ++i) m.action[i] = -0.5 + 0.1 * i;
    fill(&c, sizeof c, 9u);
    pronk_wire_jump_cmd_from_msg(&m, &c);
    check(c.id == 42 && c.use_action == 1 && c.max_shorten == 0.3f, "jump_command id, flag, max_shorten");
    check(c.target.dx == (float)0.1 && c.target.dy == (float)0.2 && c.target.dz == (float)(0.1 * 3)
          && c.target.droll == (float)0.4 && c.target.dpitch == (float)0.5
          && c.target.dyaw == (float)(0.1 * 6), "jump_command target in order dx..dyaw");
    check(c.action[0] == (float)-0.5 && c.action[12] == (float)(-0.5 + 0.1 * 12), "jump_command action");
}

int main(void)
{
    test_low_state();
    test_low_cmd();
    test_jump_status();
    test_jump_cmd();
    printf("test_wire: %d passed, %d failed\n", n_pass, n_fail);
    return n_fail != 0;
}
