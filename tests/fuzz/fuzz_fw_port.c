/* fuzz_fw_port.c - the firmware port's message handlers (firmware/port/fw_port.c) with
 * arbitrary message sequences, in both modes, on a fake clock, from a port just initialised
 * or from one that has stood through the boot blend (ready for commands: snapshots built
 * once).  Input: [mode: bit 0 lockstep, bit 1 booted] then records
 * [op][len][bytes]: op % 8 = 0 raw low_state bytes, 1 low_state fingerprint + raw body,
 * 2 a standing low_state at last tick + (int8) delta perturbed in a few floats, 3 raw
 * jump_command bytes, 4 jump_command fingerprint + raw body, 5 a structured jump_command
 * (id, at_tick, target from bytes), 6 raw host_control bytes, 7 the clock advances and the
 * watchdog polls.  Every low_cmd the port publishes must decode and be finite. */
#include <stddef.h>
#include <stdio.h>

#include "fuzz_util.h"
#include "fw_port.h"
#include "go1/pk_policy_go1.h"
#include "pronk_channels.h"
#include "pronk_wire.h"

#define MAX_RECORDS 2000
#define BOOT_TICKS  600   /* standing states before the booted snapshots [ticks] */

static fw_t fw;
static fw_t snap[4];      /* [mode bits]: realtime / lockstep x fresh / booted */
static double snap_s[4];  /* the fake clock of each snapshot */
static double fake_s;

static double fake_now(void) { return fake_s; }

static void publish(void *ctx, const char *ch, const void *buf, int len)
{
    pk_low_cmd_t c;
    (void)ctx;
    if (len <= 0) abort();
    if (!strcmp(ch, PRONK_CH_LOW_CMD)) {
        if (pronk_wire_decode_low_cmd(buf, len, &c) < 0) abort();
        fz_check_cmd(&c);
    }
}

/* A message of type T: the fingerprint of a valid encoding, then raw bytes. */
static int with_fingerprint(fz_in_t *in, const uint8_t *tmpl, int n, uint8_t *out)
{
    memcpy(out, tmpl, 8);
    fz_bytes(in, out + 8, (size_t)n - 8);
    return n;
}

static void op_state(fz_in_t *in, uint8_t op, uint8_t *buf, int cap)
{
    pk_low_state_t st;
    int n;
    fz_stand_state(&pk_robot_go1, 0, &st);
    n = pronk_wire_encode_low_state(&st, buf, cap);
    if (op == 1) n = with_fingerprint(in, buf, n, buf);
    if (op == 2) {
        st.tick = fw.last_tick + (int8_t)fz_u8(in);
        fz_perturb(in, &st, fz_u8(in) % 4, 0.05f);
        n = pronk_wire_encode_low_state(&st, buf, cap);
        fake_s += FW_TICK_S;
    }
    fw_on_low_state(&fw, buf, n);
}

static void op_command(fz_in_t *in, uint8_t op, uint8_t *buf, int cap)
{
    pronk_jump_command_t m;
    int n, i;
    memset(&m, 0, sizeof m);
    n = pronk_jump_command_t_encode(buf, 0, cap, &m);
    if (op == 4) n = with_fingerprint(in, buf, n, buf);
    if (op == 5) {
        m.id = (int8_t)fz_u8(in);
        m.at_tick = fw.last_tick + (int8_t)fz_u8(in);
        for (i = 0; i < 6; ++i) m.target[i] = (int8_t)fz_u8(in) * 0.01;
        m.use_action = (int8_t)(fz_u8(in) % 3);
        m.max_shorten = fz_range(in, -0.1f, 0.9f);
        n = pronk_jump_command_t_encode(buf, 0, cap, &m);
    }
    fw_on_jump_command(&fw, buf, n);
}

/* Snapshot k: a fresh port in mode k & 1; with k & 2 after BOOT_TICKS standing states. */
static void build_snapshot(int k)
{
    static uint8_t buf[FW_BUF_BYTES];
    pk_low_state_t st;
    int64_t t;
    fw_init(&fw, &pk_robot_go1, &pk_policy_go1, (k & 1) ? FW_MODE_LOCKSTEP : FW_MODE_REALTIME, 0.020);
    fake_s = 0.0;
    fw.now = fake_now;
    fw.publish = publish;
    for (t = 0; (k & 2) && t < BOOT_TICKS; ++t) {
        fz_stand_state(&pk_robot_go1, t, &st);
        fake_s += FW_TICK_S;
        fw_on_low_state(&fw, buf, pronk_wire_encode_low_state(&st, buf, (int)sizeof buf));
    }
    if ((k & 2) && !fw.jump.status.ready) abort();   /* the booted snapshot must take commands */
    snap[k] = fw;
    snap_s[k] = fake_s;
}

/* fw = snap[k] but for the compute-time history (512 kB, read only for the exit percentiles):
 * a whole-struct copy per input would cost more than most inputs' messages. */
static void restore(int k)
{
    const size_t h = offsetof(fw_t, us_hist), e = h + sizeof fw.us_hist;
    memcpy(&fw, &snap[k], h);
    memcpy((char *)&fw + e, (const char *)&snap[k] + e, sizeof fw - e);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    int k;
    (void)argc, (void)argv;
    for (k = 0; k < 4; ++k) build_snapshot(k);
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static uint8_t buf[FW_BUF_BYTES];
    fz_in_t in = { data, size };
    const int k = fz_u8(&in) & 3;
    int r;
    restore(k);
    fake_s = snap_s[k];
    for (r = 0; in.n && r < MAX_RECORDS; ++r) {
        const uint8_t op = fz_u8(&in) % 8;
        int len = fz_u8(&in);
        switch (op) {
        case 0:
        case 6:
            fz_bytes(&in, buf, (size_t)len);
            if (op == 0) fw_on_low_state(&fw, buf, len);
            else fw_on_host_control(&fw, buf, len);
            break;
        case 1:
        case 2: op_state(&in, op, buf, (int)sizeof buf); break;
        case 3:
            fz_bytes(&in, buf, (size_t)len);
            fw_on_jump_command(&fw, buf, len);
            break;
        case 4:
        case 5: op_command(&in, op, buf, (int)sizeof buf); break;
        default:
            fake_s += len * 1e-4;
            (void)fw_poll(&fw);
            if (fw_poll_ms(&fw) < 1) abort();
            break;
        }
    }
    return 0;
}
