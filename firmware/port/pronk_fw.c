/* pronk_fw - the firmware executable: the firmware core behind a thin LCM port.
 * This file is the only firmware code that includes LCM headers.  All buffers are static;
 * decoding fixed-size LCM types never allocates.
 *
 * Lockstep: the host publishes low_state(k) and waits for low_cmd(k).  We compute a new
 * command only for k = last + 1 (or the first tick we see) and answer a repeated k from the
 * cached bytes, so host retransmits never advance the controller.  The firmware clock is the
 * sim tick.  Watchdog: no low_state for --watchdog-ms of wall time -> damping. */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pronk/pk_jump.h"
#include "pronk_channels.h"
#include "pronk_host_control_t.h"
#include "pronk_lcm.h"
#include "pronk_wire.h"
#include "fw_policies.h"

typedef struct {
    lcm_t *lcm;
    pk_jump_t jump;
    pk_low_state_t st;
    int64_t last_tick;
    uint8_t cmd_buf[1024];
    int cmd_len;
    uint8_t status_buf[1024];
    /* pending jump command (applied at the first tick >= at_tick) */
    int pending;
    int64_t pending_at;
    pk_jump_cmd_t pending_cmd;
    /* statistics */
    double us_last, us_max, us_sum, plan_us;
    int64_t n_ticks, n_retx, n_decode_err, n_gaps;
    double last_rx;             /* monotonic seconds of the last low_state */
    float us_hist[1 << 17];     /* per-tick compute times for the exit percentiles (static) */
    int stop;
    int verbose;
} fw_t;

static volatile sig_atomic_t g_signal_stop = 0;   /* port layer only: signal flag */
static void on_signal(int s)
{
    (void)s;
    g_signal_stop = 1;
}

static void publish_status(fw_t *fw)
{
    pronk_jump_status_t m;
    int n;
    pronk_wire_jump_status_to_msg(&fw->jump.status, &m);
    m.compute_us_last = (float)fw->us_last;
    m.compute_us_max = (float)fw->us_max;
    m.compute_us_mean = (float)(fw->n_ticks ? fw->us_sum / (double)fw->n_ticks : 0.0);
    m.plan_us = (float)fw->plan_us;
    n = pronk_jump_status_t_encode(fw->status_buf, 0, (int)sizeof fw->status_buf, &m);
    if (n > 0) lcm_publish(fw->lcm, PRONK_CH_JUMP_STATUS, fw->status_buf, (unsigned)n);
}

static void on_low_state(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    fw_t *fw = (fw_t *)user;
    pk_low_state_t m;
    pk_low_cmd_t cmd;
    double t0, dt_us;
    int was_changed = 0;
    (void)ch;
    if (pronk_wire_decode_low_state(rb->data, (int)rb->data_size, &m) < 0) {
        fw->n_decode_err++;
        fprintf(stderr, "pronk_fw: malformed low_state (%u bytes) ignored\n", rb->data_size);
        return;
    }
    fw->last_rx = pronk_now_s();
    if (fw->last_tick >= 0 && m.tick == fw->last_tick) {          /* retransmit: cached answer */
        if (fw->cmd_len > 0) lcm_publish(fw->lcm, PRONK_CH_LOW_CMD, fw->cmd_buf, (unsigned)fw->cmd_len);
        fw->n_retx++;
        return;
    }
    if (fw->last_tick >= 0 && m.tick < fw->last_tick) return;      /* stale */
    if (fw->last_tick >= 0 && m.tick > fw->last_tick + 1) fw->n_gaps++;
    fw->st = m;

    t0 = pronk_now_s();
    if (fw->pending && m.tick >= fw->pending_at) {
        double p0 = pronk_now_s();
        pk_result_t r = pk_jump_command(&fw->jump, &fw->pending_cmd, &fw->st);
        fw->plan_us = (pronk_now_s() - p0) * 1e6;
        fw->pending = 0;
        was_changed = 1;
        if (fw->verbose)
            fprintf(stderr, "pronk_fw: tick %lld command %lld %s (%s), plan %.1f us\n", (long long)m.tick,
                    (long long)fw->pending_cmd.id, r == PK_RESULT_PENDING ? "taken, checking" : "rejected",
                    pk_reason_str(fw->jump.status.reason), fw->plan_us);
    }
    pk_jump_tick(&fw->jump, &fw->st, &cmd);
    dt_us = (pronk_now_s() - t0) * 1e6;

    fw->cmd_len = pronk_wire_encode_low_cmd(&cmd, fw->cmd_buf, (int)sizeof fw->cmd_buf);
    if (fw->cmd_len > 0) lcm_publish(fw->lcm, PRONK_CH_LOW_CMD, fw->cmd_buf, (unsigned)fw->cmd_len);
    fw->last_tick = m.tick;

    fw->us_last = dt_us;
    if (fw->n_ticks < (int64_t)(sizeof fw->us_hist / sizeof fw->us_hist[0]))
        fw->us_hist[fw->n_ticks] = (float)dt_us;
    if (dt_us > fw->us_max) fw->us_max = dt_us;
    fw->us_sum += dt_us;
    fw->n_ticks++;
    if (fw->jump.status.changed || was_changed || m.tick % 100 == 0) publish_status(fw);
}

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

/* Percentile p in [0, 1] of the first n recorded tick times (sorts in place). */
static double tick_percentile(fw_t *fw, int64_t n, double p)
{
    if (n <= 0) return 0.0;
    qsort(fw->us_hist, (size_t)n, sizeof fw->us_hist[0], cmp_float);
    return fw->us_hist[(int64_t)(p * (double)(n - 1) + 0.5)];
}

static void on_jump_command(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    fw_t *fw = (fw_t *)user;
    pronk_jump_command_t m;
    (void)ch;
    if (pronk_jump_command_t_decode(rb->data, 0, (int)rb->data_size, &m) < 0) {
        fw->n_decode_err++;
        fprintf(stderr, "pronk_fw: malformed jump_command ignored\n");
        return;
    }
    pronk_wire_jump_cmd_from_msg(&m, &fw->pending_cmd);
    fw->pending_at = m.at_tick;
    fw->pending = 1;
}

static void on_host_control(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    fw_t *fw = (fw_t *)user;
    pronk_host_control_t m;
    (void)ch;
    if (pronk_host_control_t_decode(rb->data, 0, (int)rb->data_size, &m) < 0) return;
    if (m.command == 1) fw->stop = 1;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: pronk_fw [options]\n"
            "  --robot go1|aliengo     robot parameter set (default go1)\n"
            "  --policy NAME           compiled-in policy: %s (default: first)\n"
            "  --lcm-url URL           LCM provider (default: LCM_DEFAULT_URL or udpm ttl=0)\n"
            "  --watchdog-ms N         no low_state for N ms wall time -> damping (default 20;\n"
            "                          use a larger value in lockstep when the host may pause)\n"
            "  --idle-exit-s S         exit when no low_state for S seconds after the first (default 3)\n"
            "  --jump dx,dy,dz,droll,dpitch,dyaw   queue one jump command (id 1)\n"
            "  --action a0,...,a12     fly these 13 physical action values instead of the policy\n"
            "  --at-tick K             apply the queued jump at the first tick >= K (default 600)\n"
            "  --max-shorten F         the queued flat jump may be flown up to F shorter when its\n"
            "                          plan is refused (0..0.75, default 0: as commanded or refuse)\n"
            "  -v, --verbose           log command decisions to stderr\n"
            "  -h, --help              this text\n",
            fw_policy_names());
}

static int parse_floats(const char *s, float *out, int n)
{
    int i;
    char *end;
    for (i = 0; i < n; ++i) {
        out[i] = strtof(s, &end);
        if (end == s) return -1;
        s = end;
        if (i < n - 1) {
            if (*s != ',') return -1;
            ++s;
        }
    }
    return *s == '\0' ? 0 : -1;
}

int main(int argc, char **argv)
{
    static fw_t fw;    /* static: no large stack frame, no heap */
    const pk_robot_t *rb = &pk_robot_go1;
    const pk_mlp_t *net = fw_policy_default();
    const char *url = NULL;
    double watchdog_s = 0.020, idle_exit_s = 3.0, t_start;
    int i, have_jump = 0, have_action = 0;
    float tg[6], act[PK_ACTION_DIM], max_shorten = 0.0f;
    long long at_tick = 600;

    memset(&fw, 0, sizeof fw);
    for (i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(a, "-v") || !strcmp(a, "--verbose")) fw.verbose = 1;
        else if (!v) {
            fprintf(stderr, "pronk_fw: %s needs a value (or is unknown)\n", a);
            usage(stderr);
            return 2;
        } else if (!strcmp(a, "--robot")) {
            if (!strcmp(v, "go1")) rb = &pk_robot_go1;
            else if (!strcmp(v, "aliengo")) rb = &pk_robot_aliengo;
            else {
                fprintf(stderr, "pronk_fw: unknown robot '%s'\n", v);
                return 2;
            }
            ++i;
        } else if (!strcmp(a, "--policy")) {
            net = fw_policy_find(v);
            if (!net) {
                fprintf(stderr, "pronk_fw: unknown policy '%s' (have: %s)\n", v, fw_policy_names());
                return 2;
            }
            ++i;
        } else if (!strcmp(a, "--lcm-url")) {
            url = v;
            ++i;
        } else if (!strcmp(a, "--watchdog-ms")) {
            watchdog_s = atof(v) * 1e-3;
            ++i;
        } else if (!strcmp(a, "--idle-exit-s")) {
            idle_exit_s = atof(v);
            ++i;
        } else if (!strcmp(a, "--at-tick")) {
            at_tick = atoll(v);
            ++i;
        } else if (!strcmp(a, "--max-shorten")) {
            char *end;
            max_shorten = strtof(v, &end);
            if (end == v || *end || !(max_shorten >= 0.0f && max_shorten <= PK_SHORTEN_MAX)) {
                fprintf(stderr, "pronk_fw: --max-shorten needs a number in [0, %.2f]\n",
                        (double)PK_SHORTEN_MAX);
                return 2;
            }
            ++i;
        } else if (!strcmp(a, "--jump")) {
            if (parse_floats(v, tg, 6)) {
                fprintf(stderr, "pronk_fw: --jump needs 6 comma-separated numbers\n");
                return 2;
            }
            have_jump = 1;
            ++i;
        } else if (!strcmp(a, "--action")) {
            if (parse_floats(v, act, PK_ACTION_DIM)) {
                fprintf(stderr, "pronk_fw: --action needs 13 comma-separated numbers\n");
                return 2;
            }
            have_action = 1;
            ++i;
        } else {
            fprintf(stderr, "pronk_fw: unknown option '%s'\n", a);
            usage(stderr);
            return 2;
        }
    }
    if (have_action && !have_jump) {
        fprintf(stderr, "pronk_fw: --action needs --jump (the target)\n");
        return 2;
    }

    pk_jump_init(&fw.jump, rb, net);
    fw.last_tick = -1;
    if (have_jump) {
        fw.pending_cmd.id = 1;
        fw.pending_cmd.target.dx = tg[0];
        fw.pending_cmd.target.dy = tg[1];
        fw.pending_cmd.target.dz = tg[2];
        fw.pending_cmd.target.droll = tg[3];
        fw.pending_cmd.target.dpitch = tg[4];
        fw.pending_cmd.target.dyaw = tg[5];
        fw.pending_cmd.use_action = have_action;
        fw.pending_cmd.max_shorten = max_shorten;
        if (have_action) memcpy(fw.pending_cmd.action, act, sizeof act);
        fw.pending_at = at_tick;
        fw.pending = 1;
    }

    fw.lcm = pronk_lcm_create(url);
    if (!fw.lcm) {
        fprintf(stderr,
                "pronk_fw: lcm_create(%s) failed (udpm needs a multicast route: "
                "ip route add 224.0.0.0/4 dev lo)\n",
                url ? url : "default");
        return 1;
    }
    lcm_subscribe(fw.lcm, PRONK_CH_LOW_STATE, on_low_state, &fw);
    lcm_subscribe(fw.lcm, PRONK_CH_JUMP_COMMAND, on_jump_command, &fw);
    lcm_subscribe(fw.lcm, PRONK_CH_HOST_CONTROL, on_host_control, &fw);
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);

    t_start = pronk_now_s();
    while (!fw.stop && !g_signal_stop) {
        int r = lcm_handle_timeout(fw.lcm, 5);
        double t = pronk_now_s();
        if (r < 0) {
            fprintf(stderr, "pronk_fw: lcm_handle failed\n");
            break;
        }
        if (fw.last_tick >= 0 && t - fw.last_rx > watchdog_s && fw.jump.phase != PK_PHASE_DAMPING) {
            pk_jump_damp(&fw.jump, PK_REASON_WATCHDOG);
            publish_status(&fw);
            if (fw.verbose) fprintf(stderr, "pronk_fw: watchdog -> damping\n");
        }
        if (fw.last_tick >= 0 && t - fw.last_rx > idle_exit_s) break;
        if (fw.last_tick < 0 && t - t_start > 60.0) {
            fprintf(stderr, "pronk_fw: no low_state for 60 s, exiting\n");
            break;
        }
    }
    {
        int64_t nh = fw.n_ticks < (int64_t)(sizeof fw.us_hist / sizeof fw.us_hist[0])
            ? fw.n_ticks
            : (int64_t)(sizeof fw.us_hist / sizeof fw.us_hist[0]);
        double p50 = tick_percentile(&fw, nh, 0.5), p99 = tick_percentile(&fw, nh, 0.99);
        printf("pronk_fw: tick compute us median %.2f p99 %.2f max %.2f over %lld ticks (wall clock, this "
               "host)\n",
               p50, p99, fw.us_max, (long long)nh);
    }
    printf("pronk_fw: ticks %lld, last tick %lld, phase %s, result %d (%s), compute us mean %.2f max %.2f, "
           "plan us %.1f, retransmits answered %lld, gaps %lld, decode errors %lld\n",
           (long long)fw.n_ticks, (long long)fw.last_tick, pk_phase_str(fw.jump.phase),
           (int)fw.jump.status.result, pk_reason_str(fw.jump.status.reason),
           fw.n_ticks ? fw.us_sum / (double)fw.n_ticks : 0.0, fw.us_max, fw.plan_us, (long long)fw.n_retx,
           (long long)fw.n_gaps, (long long)fw.n_decode_err);
    lcm_destroy(fw.lcm);
    return 0;
}
