/* pronk_fw - the firmware executable: the firmware core behind a thin LCM port.
 * This file and fw_port.c are the only firmware code that includes LCM headers.  All buffers
 * are static; decoding fixed-size LCM types never allocates.
 *
 * The message handling (tick sequence, cached answers to retransmits, the command queue, the
 * watchdog) lives in fw_port.c on byte buffers; here: flags, LCM wiring, the main loop and the
 * exit summary.  Lockstep: the firmware clock is the sim tick and a paused host cannot move
 * the simulation, so only sim-time gaps are watched; real time: no new low_state for
 * --watchdog-ms of wall time -> damping (docs/protocol.md, "Firmware port"). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pronk/pk_jump.h"
#include "pronk_channels.h"
#include "pronk_lcm.h"
#include "fw_policies.h"
#include "fw_port.h"

#define FW_NO_STATE_EXIT_S 60.0     /* exit when no low_state came this long after start [s] */
#define FW_WATCHDOG_MS_MIN 1.0      /* --watchdog-ms range [ms] */
#define FW_WATCHDOG_MS_MAX 60000.0
#define FW_IDLE_EXIT_S_MIN 0.01     /* --idle-exit-s range [s] */
#define FW_IDLE_EXIT_S_MAX 86400.0

static volatile sig_atomic_t g_signal_stop = 0;   /* port layer only: signal flag */
static void on_signal(int s)
{
    (void)s;
    g_signal_stop = 1;
}

static void lcm_publish_cb(void *ctx, const char *channel, const void *buf, int len)
{
    lcm_publish((lcm_t *)ctx, channel, buf, (unsigned)len);
}

static void on_low_state(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    (void)ch;
    fw_on_low_state((fw_t *)user, rb->data, (int)rb->data_size);
}

static void on_jump_command(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    (void)ch;
    fw_on_jump_command((fw_t *)user, rb->data, (int)rb->data_size);
}

static void on_host_control(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    (void)ch;
    fw_on_host_control((fw_t *)user, rb->data, (int)rb->data_size);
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

/* A whole-string decimal number in [lo, hi]; else a message naming the flag, and -1. */
static int parse_double(const char *flag, const char *s, double lo, double hi, double *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v) || v < lo || v > hi) {
        fprintf(stderr, "pronk_fw: %s needs a number in [%g, %g], got '%s'\n", flag, lo, hi, s);
        return -1;
    }
    *out = v;
    return 0;
}

/* A whole-string decimal integer in [lo, hi]; else a message naming the flag, and -1. */
static int parse_ll(const char *flag, const char *s, long long lo, long long hi, long long *out)
{
    char *end;
    long long v;
    errno = 0;
    v = strtoll(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE || v < lo || v > hi) {
        fprintf(stderr, "pronk_fw: %s needs an integer in [%lld, %lld], got '%s'\n", flag, lo, hi, s);
        return -1;
    }
    *out = v;
    return 0;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: pronk_fw [options]\n"
            "  --robot go1|aliengo     robot parameter set (default go1)\n"
            "  --policy NAME           compiled-in policy: %s (default: first)\n"
            "  --lcm-url URL           LCM provider (default: LCM_DEFAULT_URL or udpm ttl=0)\n"
            "  --mode realtime|lockstep  the host's clock (default realtime).  realtime: no new\n"
            "                          low_state for --watchdog-ms of wall time -> damping;\n"
            "                          lockstep: wall time is not watched (a paused host cannot\n"
            "                          move the simulation), a tick gap > --watchdog-ms damps\n"
            "  --watchdog-ms N         watchdog [1, 60000] ms (default 20); also the largest tick\n"
            "                          gap accepted as the next state\n"
            "  --idle-exit-s S         exit when no new low_state for S seconds after the first\n"
            "                          (default 3)\n"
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
        errno = 0;
        out[i] = strtof(s, &end);
        if (end == s || errno == ERANGE) return -1;
        s = end;
        if (i < n - 1) {
            if (*s != ',') return -1;
            ++s;
        }
    }
    return *s == '\0' ? 0 : -1;
}

typedef struct {
    const pk_robot_t *rb;
    const pk_mlp_t *net;
    const char *url;
    fw_mode_t mode;
    double watchdog_ms, idle_exit_s, max_shorten;
    long long at_tick;
    int have_jump, have_action, verbose;
    float tg[6], act[PK_ACTION_DIM];
} opts_t;

/* One option with its value v (i: index of the option; returns the index of the last
 * argument consumed, -1 on error, -2 for --help). */
static int parse_opt(opts_t *o, int argc, char **argv, int i)
{
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) return -2;
    if (!strcmp(a, "-v") || !strcmp(a, "--verbose")) return o->verbose = 1, i;
    if (!v) return fprintf(stderr, "pronk_fw: %s needs a value (or is unknown)\n", a), -1;
    if (!strcmp(a, "--robot")) {
        o->rb = !strcmp(v, "go1") ? &pk_robot_go1 : !strcmp(v, "aliengo") ? &pk_robot_aliengo : NULL;
        if (!o->rb) return fprintf(stderr, "pronk_fw: unknown robot '%s'\n", v), -1;
    } else if (!strcmp(a, "--policy")) {
        o->net = fw_policy_find(v);
        if (!o->net)
            return fprintf(stderr, "pronk_fw: unknown policy '%s' (have: %s)\n", v, fw_policy_names()), -1;
    } else if (!strcmp(a, "--lcm-url")) {
        o->url = v;
    } else if (!strcmp(a, "--mode")) {
        if (!strcmp(v, "realtime")) o->mode = FW_MODE_REALTIME;
        else if (!strcmp(v, "lockstep")) o->mode = FW_MODE_LOCKSTEP;
        else return fprintf(stderr, "pronk_fw: --mode needs realtime or lockstep, got '%s'\n", v), -1;
    } else if (!strcmp(a, "--watchdog-ms")) {
        if (parse_double(a, v, FW_WATCHDOG_MS_MIN, FW_WATCHDOG_MS_MAX, &o->watchdog_ms)) return -1;
    } else if (!strcmp(a, "--idle-exit-s")) {
        if (parse_double(a, v, FW_IDLE_EXIT_S_MIN, FW_IDLE_EXIT_S_MAX, &o->idle_exit_s)) return -1;
    } else if (!strcmp(a, "--at-tick")) {
        if (parse_ll(a, v, 0, FW_AT_TICK_HORIZON, &o->at_tick)) return -1;
    } else if (!strcmp(a, "--max-shorten")) {
        if (parse_double(a, v, 0.0, (double)PK_SHORTEN_MAX, &o->max_shorten)) return -1;
    } else if (!strcmp(a, "--jump")) {
        if (parse_floats(v, o->tg, 6))
            return fprintf(stderr, "pronk_fw: --jump needs 6 comma-separated numbers\n"), -1;
        o->have_jump = 1;
    } else if (!strcmp(a, "--action")) {
        if (parse_floats(v, o->act, PK_ACTION_DIM))
            return fprintf(stderr, "pronk_fw: --action needs 13 comma-separated numbers\n"), -1;
        o->have_action = 1;
    } else {
        return fprintf(stderr, "pronk_fw: unknown option '%s'\n", a), -1;
    }
    return i + 1;
}

/* 0: run; 1: --help printed; 2: usage error (message printed). */
static int parse_args(opts_t *o, int argc, char **argv)
{
    int i;
    memset(o, 0, sizeof *o);
    o->rb = &pk_robot_go1;
    o->net = fw_policy_default();
    o->mode = FW_MODE_REALTIME;
    o->watchdog_ms = 20.0;
    o->idle_exit_s = 3.0;
    o->at_tick = 600;
    for (i = 1; i < argc; ++i) {
        i = parse_opt(o, argc, argv, i);
        if (i == -2) return usage(stdout), 1;
        if (i < 0) return usage(stderr), 2;
    }
    if (o->have_action && !o->have_jump)
        return fprintf(stderr, "pronk_fw: --action needs --jump (the target)\n"), 2;
    return 0;
}

static void queue_cli_jump(fw_t *fw, const opts_t *o)
{
    pk_jump_cmd_t c;
    memset(&c, 0, sizeof c);
    c.id = 1;
    c.target.dx = o->tg[0];
    c.target.dy = o->tg[1];
    c.target.dz = o->tg[2];
    c.target.droll = o->tg[3];
    c.target.dpitch = o->tg[4];
    c.target.dyaw = o->tg[5];
    c.use_action = o->have_action;
    c.max_shorten = (float)o->max_shorten;
    if (o->have_action) memcpy(c.action, o->act, sizeof c.action);
    fw_queue_command(fw, &c, o->at_tick);
}

static void print_summary(fw_t *fw)
{
    int64_t nh = fw->n_ticks < FW_HIST_TICKS ? fw->n_ticks : FW_HIST_TICKS;
    double p50 = tick_percentile(fw, nh, 0.5), p99 = tick_percentile(fw, nh, 0.99);
    printf(
        "pronk_fw: tick compute us median %.2f p99 %.2f max %.2f over %lld ticks (wall clock, this host)\n",
        p50, p99, fw->us_max, (long long)nh);
    printf("pronk_fw: ticks %lld, last tick %lld, phase %s, result %d (%s), compute us mean %.2f max %.2f, "
           "plan us %.1f, retransmits answered %lld, gaps %lld, decode errors %lld, stale %lld, "
           "out of sequence %lld, resyncs %lld, commands malformed %lld, replaced %lld, resent %lld, "
           "watchdog commands %lld\n",
           (long long)fw->n_ticks, (long long)fw->last_tick, pk_phase_str(fw->jump.phase),
           (int)fw->jump.status.result, pk_reason_str(fw->jump.status.reason),
           fw->n_ticks ? fw->us_sum / (double)fw->n_ticks : 0.0, fw->us_max, fw->plan_us,
           (long long)fw->n_retx, (long long)fw->n_gaps, (long long)fw->n_decode_err, (long long)fw->n_stale,
           (long long)fw->n_out_of_seq, (long long)fw->n_resync, (long long)fw->n_cmd_malformed,
           (long long)fw->n_cmd_replaced, (long long)fw->n_cmd_dup, (long long)fw->n_watchdog_cmds);
}

int main(int argc, char **argv)
{
    static fw_t fw;    /* static: no large stack frame, no heap */
    opts_t o;
    lcm_t *lcm;
    double t_start;
    int rc = parse_args(&o, argc, argv);
    if (rc) return rc == 1 ? 0 : rc;

    fw_init(&fw, o.rb, o.net, o.mode, o.watchdog_ms * 1e-3);
    fw.verbose = o.verbose;
    if (o.have_jump) queue_cli_jump(&fw, &o);
    lcm = pronk_lcm_create(o.url);
    if (!lcm) {
        fprintf(stderr,
                "pronk_fw: lcm_create(%s) failed (udpm needs a multicast route: "
                "ip route add 224.0.0.0/4 dev lo)\n",
                o.url ? o.url : "default");
        return 1;
    }
    fw.publish = lcm_publish_cb;
    fw.publish_ctx = lcm;
    lcm_subscribe(lcm, PRONK_CH_LOW_STATE, on_low_state, &fw);
    lcm_subscribe(lcm, PRONK_CH_JUMP_COMMAND, on_jump_command, &fw);
    lcm_subscribe(lcm, PRONK_CH_HOST_CONTROL, on_host_control, &fw);
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);

    t_start = pronk_now_s();
    while (!fw.stop && !g_signal_stop) {
        double t;
        if (lcm_handle_timeout(lcm, fw_poll_ms(&fw)) < 0) {
            fprintf(stderr, "pronk_fw: lcm_handle failed\n");
            break;
        }
        (void)fw_poll(&fw);
        t = pronk_now_s();
        if (fw.last_tick >= 0 && t - fw.last_rx > o.idle_exit_s) break;
        if (fw.last_tick < 0 && t - t_start > FW_NO_STATE_EXIT_S) {
            fprintf(stderr, "pronk_fw: no low_state for %.0f s, exiting\n", FW_NO_STATE_EXIT_S);
            break;
        }
    }
    print_summary(&fw);
    lcm_destroy(lcm);
    return 0;
}
