/* test_frame - msgs/pronk_frame: the CRC's check value, frames and payloads round trip, a
 * corrupted byte anywhere in a frame drops it (and only it), the receiver re-synchronises. */
#include <stdio.h>
#include <string.h>

#include "pronk_frame.h"

static int fails = 0;
#define CHECK(c) \
    do { \
        if (!(c)) { \
            printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #c); \
            fails++; \
        } \
    } while (0)

/* Feed n bytes; the number of good frames, the last one's payload in rx. */
static int feed(pronk_frame_rx_t *rx, const uint8_t *p, int n)
{
    int i, good = 0;
    for (i = 0; i < n; ++i) good += pronk_frame_rx_byte(rx, p[i]) == PRONK_FRAME_RX_FRAME;
    return good;
}

static void test_state_roundtrip(void)
{
    pk_low_state_t st, back;
    uint8_t pay[PRONK_FRAME_MAX_PAYLOAD], fr[PRONK_FRAME_MAX];
    pronk_frame_rx_t rx;
    int i, n, len, pos;
    memset(&st, 0, sizeof st);
    st.tick = 0x123456789LL;
    for (i = 0; i < 12; ++i) st.q[i] = 0.1f * (float)i - 0.3f;
    st.quat[0] = 1.0f;
    st.accel[2] = 9.81f;
    n = pronk_frame_put_state(&st, pay);
    CHECK(n == PRONK_FRAME_STATE_LEN);
    len = pronk_frame_encode(PRONK_FRAME_STATE, pay, n, fr, (int)sizeof fr);
    pronk_frame_rx_init(&rx);
    CHECK(feed(&rx, fr, len) == 1 && rx.type == PRONK_FRAME_STATE);
    CHECK(pronk_frame_get_state(rx.payload, rx.len, &back) == 0 && memcmp(&st, &back, sizeof st) == 0);
    /* every single corrupted byte: that frame is lost, the next good one is received */
    for (pos = 0; pos < len; ++pos) {
        uint8_t two[2 * PRONK_FRAME_MAX];
        memcpy(two, fr, (size_t)len);
        memcpy(two + len, fr, (size_t)len);
        two[pos] ^= 0x5Au;
        pronk_frame_rx_init(&rx);
        CHECK(feed(&rx, two, 2 * len) == 1);
    }
}

static void test_status_and_cmd(void)
{
    pk_jump_status_t s, sb;
    pronk_frame_jump_cmd_t c, cb;
    pronk_frame_cmd_out_t o, ob;
    uint8_t pay[PRONK_FRAME_MAX_PAYLOAD];
    memset(&s, 0, sizeof s);
    s.tick = 1234;
    s.id = 7;
    s.phase = PK_PHASE_THRUST;
    s.result = PK_RESULT_ACCEPTED;
    s.scale = 0.9f;
    s.tick_touchdown = -1;
    s.tick_end = 1500;
    s.bad_states = 3;
    s.ready = 1;
    s.changed = 1;
    CHECK(pronk_frame_put_status(&s, pay) == PRONK_FRAME_STATUS_LEN);
    CHECK(pronk_frame_get_status(pay, PRONK_FRAME_STATUS_LEN, &sb) == 0 && memcmp(&s, &sb, sizeof s) == 0);
    memset(&c, 0, sizeof c);
    c.cmd.id = 3;
    c.at_tick = 600;
    c.cmd.target.dyaw = 1.0f;
    c.cmd.use_action = 1;
    c.cmd.action[12] = 0.05f;
    c.cmd.max_shorten = 0.3f;
    CHECK(pronk_frame_put_jump_cmd(&c, pay) == PRONK_FRAME_JUMP_CMD_LEN);
    CHECK(pronk_frame_get_jump_cmd(pay, PRONK_FRAME_JUMP_CMD_LEN, &cb) == 0
          && memcmp(&c, &cb, sizeof c) == 0);
    memset(&o, 0, sizeof o);
    memset(&ob, 0, sizeof ob);
    o.cmd.tick = 99;
    o.cmd.tau_ff[11] = -3.5f;
    o.insn_tick = 43080;
    o.phase_in = PK_PHASE_CHECK;
    CHECK(pronk_frame_put_cmd_out(&o, pay) == PRONK_FRAME_CMD_OUT_LEN);
    CHECK(pronk_frame_get_cmd_out(pay, PRONK_FRAME_CMD_OUT_LEN, &ob) == 0 && memcmp(&o, &ob, sizeof o) == 0);
    CHECK(pronk_frame_get_cmd_out(pay, PRONK_FRAME_CMD_OUT_LEN - 1, &ob) == -1);
}

int main(void)
{
    static const uint8_t check[] = "123456789";
    CHECK(pronk_crc16(check, 9, 0xFFFFu) == 0x29B1u); /* CRC-16/CCITT-FALSE check value */
    test_state_roundtrip();
    test_status_and_cmd();
    printf("test_frame: %s\n", fails ? "FAILED" : "PASSED");
    return fails ? 1 : 0;
}
