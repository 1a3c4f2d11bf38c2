/* replay_main.c - replay harness: feeds a recorded low_state stream (tests/timing/
 * replay_format.md) tick by tick to the firmware core, offers the recorded jump command at
 * its tick, writes every low_cmd, and measures instruction counts per tick and per module.
 *
 * The same file builds for the Cortex-M image (arm-none-eabi, semihosting I/O, SysTick
 * counter) and for the host (gcc, stdio, counts from callgrind), so both run identical code
 * on identical inputs.  All I/O lives here and in the small platform layer below; the core
 * never sees it.
 *
 * Usage:  host:   pk_replay_host IN.pkr OUT.pko [nobench|policyonly]
 *         target: qemu-system-arm ... -kernel pronk_fw_cm7.elf -append "IN.pkr OUT.pko [..]"
 *                 qemu-system-arm ... -kernel pronk_fw_cm7.elf -append pil -serial ...: the
 *                 processor-in-the-loop port instead (pil_main.c, UART0 link)
 *   nobench     the replay only, no per-module benches
 *   policyonly  no replay: only the policy bench on the recorded target (the cost of the
 *               compiled-in network's call; used for the shipped-size network, image.mk)
 *
 * Order within the command tick (as firmware/port and train/env do it): pk_jump_command
 * with that tick's state, then pk_jump_tick of the same tick.
 *
 * Measured regions (each a noinline function, so callgrind can attribute them on the host;
 * on the target a SysTick read brackets the same call):
 *   pkr_command           pk_jump_command (validation + policy unless the command carries
 *                         an action + trajectory set-up + ballistic check; enters CHECK)
 *   pkr_step_cmdtick      pk_jump_tick on the command tick (CHECK entered, no sample yet)
 *   pkr_step_check        pk_jump_tick in the CHECK phase on the ticks after the command:
 *                         stand control + PK_CHECK_PER_TICK samples of the predictive check
 *   pkr_step_<phase>      pk_jump_tick in the other phases, split by the phase it runs in
 *   pkb_*                 per-module benches on every recorded state (after the step):
 *     policy (once)       pk_policy_act on the recorded target
 *     plan_noact (once)   pk_jump_command from the pre-command state with the accepted
 *                         action given explicitly (= planning without the policy call)
 *     thrust_plan (once)  pk_thrust_plan alone (trajectory set-up)
 *     fk4                 4 x pk_kin_fk on the measured joints
 *     ik4                 4 x pk_kin_ik of those feet
 *     jac4                4 x (pk_kin_jacobian + pk_kin_dq_from_v)
 *     wbc                 gravity wrench + 4-contact min-norm force split + tau_ff
 *     detect              lift-off + touchdown + apex detector updates
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "pronk/pk_jump.h"
#include "pronk/pk_kin.h"
#include "pronk/pk_wbc.h"
#include "pronk/pk_traj.h"
#include "pk_replay.h"
#include PK_NET_HEADER            /* -DPK_NET_HEADER='"pk_policy_testnet.h"' -DPK_NET=pk_policy_testnet */

#define NOINLINE __attribute__((noinline))
#define STR2(x)  #x
#define STR(x)   STR2(x)

/* ===================================================================== platform layer */
#if defined(__arm__)
/* ---- Cortex-M under QEMU: semihosting + SysTick ---- */
#include "pil_main.h"
#include "pk_board.h"
static int32_t sh_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return (int32_t)r0;
}
typedef int32_t pkh_file_t;
#define PKH_BAD (-1)
static pkh_file_t pkh_open(const char *path, int write)
{
    uint32_t a[3];
    a[0] = (uint32_t)(uintptr_t)path;
    a[1] = write ? 5u : 1u;              /* "wb" : "rb" */
    a[2] = (uint32_t)strlen(path);
    return sh_call(0x01u, a);            /* SYS_OPEN */
}
static int pkh_read(pkh_file_t f, void *buf, uint32_t n)
{
    uint32_t a[3];
    a[0] = (uint32_t)f;
    a[1] = (uint32_t)(uintptr_t)buf;
    a[2] = n;
    return sh_call(0x06u, a) == 0 ? 0 : -1; /* SYS_READ returns the bytes NOT read */
}
static int pkh_write(pkh_file_t f, const void *buf, uint32_t n)
{
    uint32_t a[3];
    a[0] = (uint32_t)f;
    a[1] = (uint32_t)(uintptr_t)buf;
    a[2] = n;
    return sh_call(0x05u, a) == 0 ? 0 : -1;
}
static void pkh_close(pkh_file_t f)
{
    uint32_t a = (uint32_t)f;
    sh_call(0x02u, &a);
}
static void pkh_puts(const char *s) { sh_call(0x04u, s); }
static int pkh_cmdline(char *buf, uint32_t n)
{
    uint32_t a[2];
    a[0] = (uint32_t)(uintptr_t)buf;
    a[1] = n - 1u;
    if (sh_call(0x15u, a) != 0) return -1; /* SYS_GET_CMDLINE */
    buf[n - 1u] = '\0';
    return 0;
}
/* SysTick on the processor clock, free running, polled (pk_board.h). */
#define PKH_INSN_PER_COUNT PK_INSN_PER_COUNT
static void pkh_counter_init(void) { pk_systick_init(); }
static inline uint32_t pkh_counter(void) { return pk_systick(); }
static inline uint32_t pkh_elapsed(uint32_t t0, uint32_t t1) { return pk_systick_elapsed(t0, t1); }
/* Stack high-water mark: the stack is painted by pk_start_c (startup_cm7.c). */
extern uint32_t __stack_limit[], __stack_top[];
static uint32_t pkh_stack_used(void)
{
    const uint32_t *p = __stack_limit;
    while (p < __stack_top && *p == 0xDEADBEEFu) ++p;
    return (uint32_t)((uintptr_t)__stack_top - (uintptr_t)p);
}
#else
/* ---- host: stdio; instruction counts come from callgrind ---- */
#include <stdio.h>
typedef FILE *pkh_file_t;
#define PKH_BAD            NULL
static pkh_file_t pkh_open(const char *path, int write) { return fopen(path, write ? "wb" : "rb"); }
static int pkh_read(pkh_file_t f, void *buf, uint32_t n) { return fread(buf, 1, n, f) == n ? 0 : -1; }
static int pkh_write(pkh_file_t f, const void *buf, uint32_t n) { return fwrite(buf, 1, n, f) == n ? 0 : -1; }
static void pkh_close(pkh_file_t f) { fclose(f); }
static void pkh_puts(const char *s) { fputs(s, stdout); }
#define PKH_INSN_PER_COUNT 0u
static void pkh_counter_init(void) {}
static inline uint32_t pkh_counter(void) { return 0u; }
static inline uint32_t pkh_elapsed(uint32_t t0, uint32_t t1)
{
    (void)t0;
    (void)t1;
    return 0u;
}
static uint32_t pkh_stack_used(void) { return 0u; }
#endif

/* ===================================================================== tiny text output */
static char *put_u(char *p, uint32_t v)
{
    char t[11];
    int n = 0;
    do {
        t[n++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v);
    while (n) *p++ = t[--n];
    return p;
}
static char *put_s(char *p, const char *s)
{
    while (*s) *p++ = *s++;
    return p;
}

typedef struct {
    const char *name;
    uint32_t n, max;
    uint64_t sum;
} stat_t;
static void stat_add(stat_t *s, uint32_t d)
{
    s->n++;
    s->sum += d;
    if (d > s->max) s->max = d;
}
static void stat_print(const stat_t *s)
{
    char line[128], *p = line;
    uint32_t mean = s->n ? (uint32_t)((s->sum + s->n / 2u) / s->n) : 0u;
    p = put_s(p, "PKT ");
    p = put_s(p, s->name);
    p = put_s(p, " n=");
    p = put_u(p, s->n);
    p = put_s(p, " mean=");
    p = put_u(p, mean * PKH_INSN_PER_COUNT);
    p = put_s(p, " max=");
    p = put_u(p, s->max * PKH_INSN_PER_COUNT);
    p = put_s(p, "\n");
    *p = '\0';
    pkh_puts(line);
}
static void kv_print(const char *k, uint32_t v)
{
    char line[96], *p = line;
    p = put_s(p, "PKT ");
    p = put_s(p, k);
    p = put_s(p, " ");
    p = put_u(p, v);
    p = put_s(p, "\n");
    *p = '\0';
    pkh_puts(line);
}

#define MEASURE(st, call) \
    do { \
        uint32_t t0_ = pkh_counter(); \
        call; \
        stat_add(&(st), pkh_elapsed(t0_, pkh_counter())); \
    } while (0)

/* ===================================================================== measured regions */
static pk_jump_t J, J_pre, J_bench;      /* static: keeps the ~5 KiB controller off the stack */
static volatile float sink_f;
static volatile int sink_i;

NOINLINE static pk_result_t pkr_command(pk_jump_t *j, const pk_jump_cmd_t *c, const pk_low_state_t *s)
{
    return pk_jump_command(j, c, s);
}
NOINLINE static void pkr_step_stand(pk_jump_t *j, const pk_low_state_t *s, pk_low_cmd_t *c)
{
    pk_jump_tick(j, s, c);
}
NOINLINE static void pkr_step_thrust(pk_jump_t *j, const pk_low_state_t *s, pk_low_cmd_t *c)
{
    pk_jump_tick(j, s, c);
}
NOINLINE static void pkr_step_flight(pk_jump_t *j, const pk_low_state_t *s, pk_low_cmd_t *c)
{
    pk_jump_tick(j, s, c);
}
NOINLINE static void pkr_step_landing(pk_jump_t *j, const pk_low_state_t *s, pk_low_cmd_t *c)
{
    pk_jump_tick(j, s, c);
}
NOINLINE static void pkr_step_cmdtick(pk_jump_t *j, const pk_low_state_t *s, pk_low_cmd_t *c)
{
    pk_jump_tick(j, s, c);
}
NOINLINE static void pkr_step_check(pk_jump_t *j, const pk_low_state_t *s, pk_low_cmd_t *c)
{
    pk_jump_tick(j, s, c);
}
NOINLINE static void pkr_step_other(pk_jump_t *j, const pk_low_state_t *s, pk_low_cmd_t *c)
{
    pk_jump_tick(j, s, c);
}

NOINLINE static void pkb_empty(void) { __asm volatile("" ::: "memory"); }
NOINLINE static int pkb_policy(const pk_jump_cmd_t *c, float a[PK_ACTION_DIM], pk_mlp_scratch_t *s)
{
    return pk_policy_act(&PK_NET, &pk_robot_go1, &c->target, a, s);
}
NOINLINE static pk_result_t pkb_plan_noact(pk_jump_t *j, const pk_jump_cmd_t *c, const pk_low_state_t *s)
{
    return pk_jump_command(j, c, s);
}
NOINLINE static int pkb_thrust_plan(pk_thrust_t *tr, const float c0[3], const float phi0[3],
                                    const float a[PK_ACTION_DIM], float az)
{
    static const float zero[3] = { 0.0f, 0.0f, 0.0f };
    return pk_thrust_plan(tr, c0, zero, phi0, zero, a, az);
}
NOINLINE static void pkb_fk4(const float q[PK_NUM_JOINTS], float p[PK_NUM_LEGS][3])
{
    int leg;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) pk_kin_fk(&pk_robot_go1, leg, &q[3 * leg], p[leg]);
}
NOINLINE static int pkb_ik4(float p[PK_NUM_LEGS][3], float q[PK_NUM_JOINTS])
{
    int leg, s = 0;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) s += (int)pk_kin_ik(&pk_robot_go1, leg, p[leg], &q[3 * leg]);
    return s;
}
NOINLINE static void pkb_jac4(const float q[PK_NUM_JOINTS], const float v[3], float dq[PK_NUM_JOINTS])
{
    float Jl[3][3];
    int leg;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        pk_kin_jacobian(&pk_robot_go1, leg, &q[3 * leg], Jl);
        pk_kin_dq_from_v((const float(*)[3])Jl, v, 0.005f, &dq[3 * leg]);
    }
}
NOINLINE static int pkb_wbc(float r[PK_NUM_LEGS][3], const float q[PK_NUM_JOINTS], float R[3][3],
                            float tau[PK_NUM_JOINTS])
{
    static const int contact[PK_NUM_LEGS] = { 1, 1, 1, 1 };
    float w[6], f[PK_NUM_LEGS][3];
    int rc;
    pk_wbc_gravity_wrench(&pk_robot_go1, w);
    rc = pk_wbc_force_split((const float(*)[3])r, contact, w, f);
    pk_wbc_tau_ff(&pk_robot_go1, q, (const float(*)[3])R, (const float(*)[3])f, tau);
    return rc;
}
static pk_liftoff_t b_lo;
static pk_touchdown_t b_td;
static pk_apex_t b_ap;
NOINLINE static int pkb_detect(int64_t tick, const float ff[PK_NUM_LEGS], float vz)
{
    int n = pk_liftoff_update(&b_lo, tick, ff);
    n += pk_touchdown_update(&b_td, tick, ff);
    n += pk_apex_update(&b_ap, tick, vz);
    return n;
}

/* ===================================================================== main */
static uint8_t hbuf[PKR_HEADER_SIZE], sbuf[PKR_STATE_SIZE], obuf[PKR_OUT_REC_SIZE];

enum {
    S_CMD,
    S_STAND,
    S_THRUST,
    S_FLIGHT,
    S_LANDING,
    S_OTHER,
    S_TICK_MAX_NONCMD,
    S_CMDTICK,
    S_CMDSTEP,
    S_CHECK,
    S_POLICY,
    S_PLAN_NOACT,
    S_THRUST_PLAN,
    S_FK4,
    S_IK4,
    S_JAC4,
    S_WBC,
    S_DETECT,
    S_EMPTY,
    S_N
};
static stat_t stats[S_N] = {
    { "command", 0, 0, 0 },     { "step_stand", 0, 0, 0 },   { "step_thrust", 0, 0, 0 },
    { "step_flight", 0, 0, 0 }, { "step_landing", 0, 0, 0 }, { "step_other", 0, 0, 0 },
    { "tick_noncmd", 0, 0, 0 }, { "tick_cmd", 0, 0, 0 },     { "step_cmdtick", 0, 0, 0 },
    { "step_check", 0, 0, 0 },  { "policy", 0, 0, 0 },       { "plan_noact", 0, 0, 0 },
    { "thrust_plan", 0, 0, 0 }, { "fk4", 0, 0, 0 },          { "ik4", 0, 0, 0 },
    { "jac4", 0, 0, 0 },        { "wbc", 0, 0, 0 },          { "detect", 0, 0, 0 },
    { "empty", 0, 0, 0 }
};

static int fail(const char *msg)
{
    pkh_puts("replay: ");
    pkh_puts(msg);
    pkh_puts("\n");
    return 2;
}

static void run_once_benches(const pkr_header_t *h, const pk_low_state_t *st)
{
    float a[PK_ACTION_DIM], rpy[3], phi0[3], az;
    pk_thrust_t tr;
    pk_jump_cmd_t c = h->cmd;
    pk_result_t r;
    int rc;
    static pk_mlp_scratch_t scr;

    (void)pk_policy_act(&PK_NET, &pk_robot_go1, &h->cmd.target, a, &scr); /* untimed: host PLT */
    MEASURE(stats[S_POLICY], rc = pkb_policy(&h->cmd, a, &scr));
    kv_print("policy_rc", (uint32_t)rc);
    /* planning without the policy: the action the recorded run actually flew */
    c.use_action = 1;
    memcpy(c.action, J.status.action, sizeof c.action);
    memcpy(&J_bench, &J_pre, sizeof J_bench);
    MEASURE(stats[S_PLAN_NOACT], r = pkb_plan_noact(&J_bench, &c, st));
    kv_print("plan_noact_result", (uint32_t)r);
    pk_euler_from_quat(st->quat, rpy);
    phi0[0] = rpy[0];
    phi0[1] = rpy[1];
    phi0[2] = 0.0f;
    az = (h->cmd.target.dx * h->cmd.target.dx + h->cmd.target.dy * h->cmd.target.dy) < 1e-10f
        ? 0.0f
        : atan2f(h->cmd.target.dy, h->cmd.target.dx);
    MEASURE(stats[S_THRUST_PLAN], rc = pkb_thrust_plan(&tr, J.plan.com0, phi0, J.status.action, az));
    sink_i = rc;
    kv_print("check_samples", (uint32_t)ceilf((J.plan.thrust.T_b + J.plan.thrust.T_e) / 0.01f) + 1u);
    kv_print("thrust_T_us", (uint32_t)(J.plan.thrust.T * 1e6f));
}

static void run_tick_benches(const pk_low_state_t *st)
{
    float p[PK_NUM_LEGS][3], q[PK_NUM_JOINTS], dq[PK_NUM_JOINTS], R[3][3], tau[PK_NUM_JOINTS];
    static const float v[3] = { 0.1f, 0.0f, -0.4f };
    int leg, k, rc;
    MEASURE(stats[S_FK4], pkb_fk4(st->q, p));
    MEASURE(stats[S_IK4], rc = pkb_ik4(p, q));
    sink_i = rc;
    MEASURE(stats[S_JAC4], pkb_jac4(st->q, v, dq));
    sink_f = q[0] + dq[0];
    pk_rot_from_quat(st->quat, R);
    for (leg = 0; leg < PK_NUM_LEGS; ++leg)
        for (k = 0; k < 3; ++k) p[leg][k] -= pk_robot_go1.com_offset[k];
    MEASURE(stats[S_WBC], rc = pkb_wbc(p, st->q, R, tau));
    sink_f = tau[0] + (float)rc;
    MEASURE(stats[S_DETECT], rc = pkb_detect(st->tick, st->foot_force, st->dq[1]));
    if (b_lo.fired) pk_liftoff_init(&b_lo, pk_robot_go1.liftoff_force, 3, 0);
    if (b_td.fired) pk_touchdown_init(&b_td, pk_robot_go1.touchdown_force, pk_robot_go1.touchdown_debounce);
    if (b_ap.fired) pk_apex_init(&b_ap, st->tick + 1000, 0.2f);
    sink_i = rc;
    MEASURE(stats[S_EMPTY], pkb_empty());
}

#if defined(__arm__)
int main(void)
#else
int main(int argc, char **argv)
#endif
{
    const char *in_path, *out_path;
    int bench = 1, policy_only = 0;
    pkr_header_t h;
    pkh_file_t fin, fout;
    pk_low_state_t st;
    pk_low_cmd_t cmd;
    uint32_t i;
    uint8_t ohdr[PKR_OUT_HEADER_SIZE];
#if defined(__arm__)
    static char cl[256];
    char *argv[4], *p;
    int argc = 0;
    if (pkh_cmdline(cl, sizeof cl) != 0) return fail("no semihosting command line (-append)");
    for (p = cl; *p && argc < 4;) {       /* argv[0] = the kernel name, then -append words */
        while (*p == ' ') *p++ = '\0';
        if (!*p) break;
        argv[argc++] = p;
        while (*p && *p != ' ') ++p;
    }
    if (argc > 1 && strcmp(argv[1], "pil") == 0) return pk_pil_main(&PK_NET); /* processor in the loop */
#endif
    if (argc < 3) return fail("usage: IN.pkr OUT.pko [nobench|policyonly]");
    in_path = argv[1];
    out_path = argv[2];
    if (argc > 3 && strcmp(argv[3], "nobench") == 0) bench = 0;
    if (argc > 3 && strcmp(argv[3], "policyonly") == 0) policy_only = 1;

    fin = pkh_open(in_path, 0);
    if (fin == PKH_BAD) return fail("cannot open the recording");
    if (pkh_read(fin, hbuf, PKR_HEADER_SIZE) != 0 || pkr_get_header(hbuf, &h) != 0)
        return fail("bad recording header");
    if (strcmp(h.robot, "go1") != 0) return fail("recording is not for go1");
    fout = pkh_open(out_path, 1);
    if (fout == PKH_BAD) return fail("cannot open the output");
    if (policy_only) h.n_ticks = 0;       /* no replay: empty output, only the PKT lines */
    pkr_put_out_header(ohdr, h.n_ticks, PKH_INSN_PER_COUNT);
    if (pkh_write(fout, ohdr, sizeof ohdr) != 0) return fail("write failed");

    pkh_counter_init();
    pk_jump_init(&J, &pk_robot_go1, &PK_NET);
    pk_liftoff_init(&b_lo, pk_robot_go1.liftoff_force, 3, 0);
    pk_touchdown_init(&b_td, pk_robot_go1.touchdown_force, pk_robot_go1.touchdown_debounce);
    pk_apex_init(&b_ap, 1000000, 0.2f);

    if (policy_only) {                    /* the network's call alone, on the recorded target */
        float a[PK_ACTION_DIM];
        static pk_mlp_scratch_t scr;
        int rc;
        /* one untimed call first: on the host the first call also resolves libm's PLT entries */
        (void)pk_policy_act(&PK_NET, &pk_robot_go1, &h.cmd.target, a, &scr);
        MEASURE(stats[S_POLICY], rc = pkb_policy(&h.cmd, a, &scr));
        kv_print("policy_rc", (uint32_t)rc);
    }
    for (i = 0; i < h.n_ticks; ++i) {
        uint32_t c_cmd = 0, c_step = 0, t0;
        int ph_in, is_cmd;
        if (pkh_read(fin, sbuf, PKR_STATE_SIZE) != 0) return fail("short recording");
        pkr_get_state(sbuf, &st);
        is_cmd = (st.tick == h.cmd_tick);
        if (is_cmd) {
            pk_result_t r;
            memcpy(&J_pre, &J, sizeof J);
            t0 = pkh_counter();
            r = pkr_command(&J, &h.cmd, &st);
            c_cmd = pkh_elapsed(t0, pkh_counter());
            stat_add(&stats[S_CMD], c_cmd);
            kv_print("command_result", (uint32_t)r);
            kv_print("command_reason", (uint32_t)J.status.reason);
        }
        ph_in = (int)J.phase;
        t0 = pkh_counter();
        if (is_cmd) pkr_step_cmdtick(&J, &st, &cmd);
        else switch (J.phase) {
            case PK_PHASE_STAND:          pkr_step_stand(&J, &st, &cmd); break;
            case PK_PHASE_CHECK:          pkr_step_check(&J, &st, &cmd); break;
            case PK_PHASE_THRUST:         pkr_step_thrust(&J, &st, &cmd); break;
            case PK_PHASE_FLIGHT_RETRACT:
            case PK_PHASE_FLIGHT_EXTEND:  pkr_step_flight(&J, &st, &cmd); break;
            case PK_PHASE_LANDING:        pkr_step_landing(&J, &st, &cmd); break;
            default:                      pkr_step_other(&J, &st, &cmd); break;
            }
        c_step = pkh_elapsed(t0, pkh_counter());
        if (is_cmd) stat_add(&stats[S_CMDSTEP], c_step);
        else switch (ph_in) {
            case PK_PHASE_STAND:          stat_add(&stats[S_STAND], c_step); break;
            case PK_PHASE_THRUST:         stat_add(&stats[S_THRUST], c_step); break;
            case PK_PHASE_FLIGHT_RETRACT:
            case PK_PHASE_FLIGHT_EXTEND:  stat_add(&stats[S_FLIGHT], c_step); break;
            case PK_PHASE_LANDING:        stat_add(&stats[S_LANDING], c_step); break;
            case PK_PHASE_CHECK:          stat_add(&stats[S_CHECK], c_step); break;
            default:                      stat_add(&stats[S_OTHER], c_step); break;
            }
        if (is_cmd) stat_add(&stats[S_CMDTICK], c_cmd + c_step);
        else stat_add(&stats[S_TICK_MAX_NONCMD], c_step);
        pkr_put_out(obuf, &cmd, ph_in, (int)J.phase, (int)J.status.result, (int)J.status.reason, c_step,
                    c_cmd);
        if (pkh_write(fout, obuf, PKR_OUT_REC_SIZE) != 0) return fail("write failed");
        if (bench) {
            if (is_cmd) run_once_benches(&h, &st);
            run_tick_benches(&st);
        }
    }
    pkh_close(fin);
    pkh_close(fout);

    kv_print("ticks", h.n_ticks);
    kv_print("cmd_use_action", (uint32_t)h.cmd.use_action);
    kv_print("insn_per_count", PKH_INSN_PER_COUNT);
    kv_print("final_phase", (uint32_t)J.phase);
    kv_print("final_result", (uint32_t)J.status.result);
    kv_print("final_reason", (uint32_t)J.status.reason);
    kv_print("final_scale_permille", (uint32_t)(J.status.scale * 1000.0f + 0.5f)); /* 1000: as commanded */
    for (i = 0; i < S_N; ++i) stat_print(&stats[i]);
    kv_print("stack_used_bytes", pkh_stack_used());
    kv_print("sizeof_pk_jump_t", (uint32_t)sizeof(pk_jump_t));
    pkh_puts("PKT net " STR(PK_NET) "\n");
    pkh_puts("PKT done\n");
    return 0;
}
