/* pil_bridge - processor in the loop: joins the Cortex-M image in QEMU (its UART0 on a unix
 * socket: -chardev socket,path=...,server=on -serial chardev:...) to LCM, so that to pronk_sim
 * and to the operator it looks like pronk_fw (firmware/port/pronk_fw.c): low_state in,
 * low_cmd out (lockstep: the target answers a repeated tick from its cache), jump_command
 * in (with at_tick), jump_status out.  The frames are those of msgs/pronk_frame.h; the image's
 * side is firmware/image/pil_main.c.
 *
 * jump_status compute fields: the target's instruction counts (QEMU -icount shift=0, SysTick)
 * at PIL_MHZ instructions per microsecond - a 480 MHz Cortex-M7 at one instruction per cycle.
 *
 * Fault injection (tests): --corrupt-state K,...  flips one payload byte of the state frame of
 * tick K (first send only: the target drops it on its CRC, pronk_sim's retransmit recovers);
 * --corrupt-reply K,...  flips one byte of the target's answer to tick K (the bridge drops
 * it); --blackout K  stops forwarding states at tick K until the target's watchdog damps.
 *
 * Jump list (--jump-list FILE, benchmarks: many jumps in one session): one jump a line,
 * "id dx dy dz droll dpitch dyaw max_shorten" (ids >= 1, increasing; '#' starts a comment).
 * The first jump is applied at max(--at-tick, a ready status's tick + PIL_LIST_LEAD), each next
 * one --list-gap ticks after the status that reports the previous command's final result
 * (tick_end >= 0, or refused) together with ready == 1.  The decision depends on the target's
 * frames only, so a lockstep session is deterministic.  --list-margin ticks after the last one
 * the bridge publishes host_control stop (pronk_sim writes its log and exits; the bridge exits
 * on the idle timeout).  A jump without a final result within --jump-timeout ticks ends the list.
 * --ticks-out streams one record per tick with the id of the jump whose command came last. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include "pronk/pk_jump.h"
#include "pronk_channels.h"
#include "pronk_frame.h"
#include "pronk_host_control_t.h"
#include "pronk_lcm.h"
#include "pronk_wire.h"

#define PIL_MHZ       480.0     /* instructions per us for the compute_us fields */
#define PIL_MAX_TICKS (1 << 19) /* per-tick records kept for the summary (~9 min of sim) */
#define PIL_MAX_JUMPS 4096      /* entries of a --jump-list */
/* A list command is applied >= this many ticks after the status it answers, so that its frame
 * reaches the target before that tick's state does. */
#define PIL_LIST_LEAD      5
#define PIL_LINE_MAX       512       /* longest --jump-list line */
#define PIL_MAX_FAULTS     16
#define PIL_CONNECT_S      20.0      /* wait this long for QEMU's socket */
#define PIL_STOP_WAIT_S    3.0       /* wait this long for the target's STATS after STOP */
#define PIL_BLACKOUT_MAX_S 30.0      /* a blackout ends after this much wall time regardless */
#define PIL_CORRUPT_AT     10        /* byte of a frame that fault injection flips */

typedef struct {
    int64_t tick;
    uint32_t insn_command, insn_tick;
    uint8_t phase_in;
} tick_rec_t;

typedef struct {
    int64_t v[PIL_MAX_FAULTS];
    int n;
} tick_set_t;

typedef struct {
    int64_t id;
    float target[6], max_shorten;
} list_jump_t;

typedef struct {
    list_jump_t *j;
    int n, next;                    /* entries; index of the next one to send */
    int64_t gap, margin, timeout;   /* [ticks] */
    int cur_done;                   /* the last sent command has its final result */
    int64_t end_tick;               /* tick the list finished (-1: not yet) */
    int stop_sent;
    double t0;                      /* wall time of the first command */
} jump_list_t;

typedef struct {
    lcm_t *lcm;
    int fd;
    pronk_frame_rx_t rx;
    uint8_t frame[PRONK_FRAME_MAX], payload[PRONK_FRAME_MAX_PAYLOAD];
    int have_jump, hello, stats_in, stop;
    pronk_frame_jump_cmd_t jump;
    uint32_t watchdog_ms;
    uint32_t tstats[PRONK_STATS_N];
    /* fault injection */
    tick_set_t corrupt_state, corrupt_reply;
    int64_t blackout_tick;
    int blackout;                   /* 1 while states are held back */
    double blackout_t0;
    int64_t reply_wait_tick;        /* corrupt the answer to this tick (-1: none) */
    long reply_bytes;               /* bytes received since that state went out */
    /* statistics */
    tick_rec_t *rec;
    int64_t n_rec, n_states, n_held, n_cmds, n_status, n_bad_cmd, last_answered;
    double t_first, t_last, last_rx;
    double insn_sum, insn_max;
    uint32_t insn_plan;             /* pk_jump_command of the last command tick */
    const char *ticks_out;
    FILE *ticks_f;
    /* the jump each tick belongs to: the last command sent (cur) and the one before (prev) */
    int64_t cur_id, cur_at, prev_id;
    jump_list_t list;
} br_t;

static volatile sig_atomic_t g_stop = 0;
static void on_signal(int s)
{
    (void)s;
    g_stop = 1;
}

static int in_set(tick_set_t *s, int64_t k, int take)
{
    int i;
    for (i = 0; i < s->n; ++i)
        if (s->v[i] == k) {
            if (take) s->v[i] = s->v[--s->n];
            return 1;
        }
    return 0;
}

static int write_all(int fd, const uint8_t *p, int n)
{
    while (n > 0) {
        ssize_t w = write(fd, p, (size_t)n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) return -1;
        p += w;
        n -= (int)w;
    }
    return 0;
}

static int send_frame(br_t *b, uint8_t type, int n)
{
    int len = pronk_frame_encode(type, b->payload, n, b->frame, (int)sizeof b->frame);
    return len > 0 ? write_all(b->fd, b->frame, len) : -1;
}

/* Queue a jump in the target; its ticks from at_tick on belong to its id. */
static void send_jump(br_t *b, const pronk_frame_jump_cmd_t *c)
{
    b->prev_id = b->cur_id;
    b->cur_id = c->cmd.id;
    b->cur_at = c->at_tick;
    send_frame(b, PRONK_FRAME_JUMP_CMD, pronk_frame_put_jump_cmd(c, b->payload));
}

static void send_setup(br_t *b)
{
    send_frame(b, PRONK_FRAME_CONFIG, pronk_frame_put_u32s(&b->watchdog_ms, 1, b->payload));
    if (b->have_jump) send_jump(b, &b->jump);
}

/* ------------------------------------------------------------------ jump list */
static void list_send_next(br_t *b, int64_t at)
{
    jump_list_t *l = &b->list;
    const list_jump_t *e = &l->j[l->next++];
    pronk_frame_jump_cmd_t c;
    memset(&c, 0, sizeof c);
    c.cmd.id = e->id;
    c.cmd.target.dx = e->target[0];
    c.cmd.target.dy = e->target[1];
    c.cmd.target.dz = e->target[2];
    c.cmd.target.droll = e->target[3];
    c.cmd.target.dpitch = e->target[4];
    c.cmd.target.dyaw = e->target[5];
    c.cmd.max_shorten = e->max_shorten;
    c.at_tick = at;
    l->cur_done = 0;
    if (l->next == 1) l->t0 = pronk_now_s();
    send_jump(b, &c);
}

static void list_end(br_t *b, int64_t tick, const char *why)
{
    b->list.end_tick = tick;
    fprintf(stderr, "pil_bridge: jump list %s at tick %lld (%d of %d jumps sent)\n", why, (long long)tick,
            b->list.next, b->list.n);
}

/* A status from the target: the running list command's final result, then the next command
 * once the robot is ready again. */
static void list_on_status(br_t *b, const pk_jump_status_t *s)
{
    jump_list_t *l = &b->list;
    if (!l->n || l->end_tick >= 0) return;
    if (l->next > 0 && !l->cur_done && s->tick >= b->cur_at
        && ((s->id == b->cur_id && s->tick_end >= 0) || s->rejected_id == b->cur_id)) {
        l->cur_done = 1;
        fprintf(stderr, "pil_bridge: jump %lld (%d/%d) %s at tick %lld, %.0f s elapsed\n",
                (long long)b->cur_id, l->next, l->n,
                s->id == b->cur_id ? pk_result_str(s->result) : "refused (not ready)", (long long)s->tick,
                pronk_now_s() - l->t0);
    }
    if ((l->next > 0 && !l->cur_done) || !s->ready) return;
    if (l->next == l->n) list_end(b, s->tick, "done");
    else if (l->next == 0)
        list_send_next(b,
                       s->tick + PIL_LIST_LEAD > b->jump.at_tick ? s->tick + PIL_LIST_LEAD : b->jump.at_tick);
    else list_send_next(b, s->tick + l->gap);
}

/* Every new tick: the list's timeout and, a margin after its end, the session's stop. */
static void list_on_tick(br_t *b, int64_t tick)
{
    jump_list_t *l = &b->list;
    if (!l->n) return;
    if (l->end_tick < 0 && l->next > 0 && !l->cur_done && tick > b->cur_at + l->timeout)
        list_end(b, tick, "stopped: no final result within --jump-timeout");
    if (l->end_tick >= 0 && !l->stop_sent && tick >= l->end_tick + l->margin) {
        pronk_host_control_t m;
        uint8_t buf[64];
        int len;
        m.seq = 1;
        m.command = 1; /* stop the session */
        len = pronk_host_control_t_encode(buf, 0, (int)sizeof buf, &m);
        if (len > 0) lcm_publish(b->lcm, PRONK_CH_HOST_CONTROL, buf, (unsigned)len);
        l->stop_sent = 1;
    }
}

/* ------------------------------------------------------------------ LCM -> target */
static void on_low_state(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    br_t *b = (br_t *)user;
    pk_low_state_t st;
    int len;
    (void)ch;
    if (pronk_wire_decode_low_state(rb->data, (int)rb->data_size, &st) < 0 || !b->hello) return;
    b->last_rx = pronk_now_s();
    if (b->n_states == 0) b->t_first = b->last_rx;
    b->n_states++;
    if (!b->blackout && st.tick == b->blackout_tick) {
        b->blackout = 1;
        b->blackout_t0 = b->last_rx;
        b->blackout_tick = -1;
        fprintf(stderr, "pil_bridge: tick %lld: holding states back until the watchdog damps\n",
                (long long)st.tick);
    }
    if (b->blackout) {
        b->n_held++;
        if (b->last_rx - b->blackout_t0 < PIL_BLACKOUT_MAX_S) return;
        b->blackout = 0;
    }
    len = pronk_frame_encode(PRONK_FRAME_STATE, b->payload, pronk_frame_put_state(&st, b->payload), b->frame,
                             (int)sizeof b->frame);
    if (in_set(&b->corrupt_state, st.tick, 1)) b->frame[PIL_CORRUPT_AT] ^= 0xFFu;
    if (in_set(&b->corrupt_reply, st.tick, 1)) {
        b->reply_wait_tick = st.tick;
        b->reply_bytes = 0;
    }
    if (write_all(b->fd, b->frame, len) != 0) b->stop = 1;
}

static void on_jump_command(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    br_t *b = (br_t *)user;
    pronk_jump_command_t m;
    pronk_frame_jump_cmd_t c;
    (void)ch;
    if (pronk_jump_command_t_decode(rb->data, 0, (int)rb->data_size, &m) < 0) {
        b->n_bad_cmd++;
        return;
    }
    pronk_wire_jump_cmd_from_msg(&m, &c.cmd);
    c.at_tick = m.at_tick;
    send_jump(b, &c);
}

static void on_host_control(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    br_t *b = (br_t *)user;
    pronk_host_control_t m;
    (void)ch;
    if (pronk_host_control_t_decode(rb->data, 0, (int)rb->data_size, &m) >= 0 && m.command == 1) b->stop = 1;
}

/* ------------------------------------------------------------------ target -> LCM */
static void on_cmd_out(br_t *b, const uint8_t *p, int n)
{
    pronk_frame_cmd_out_t c;
    uint8_t buf[1024];
    int len;
    if (pronk_frame_get_cmd_out(p, n, &c) != 0) return;
    len = pronk_wire_encode_low_cmd(&c.cmd, buf, (int)sizeof buf);
    if (len > 0) lcm_publish(b->lcm, PRONK_CH_LOW_CMD, buf, (unsigned)len);
    b->n_cmds++;
    b->t_last = pronk_now_s();
    if (c.cmd.tick <= b->last_answered) return;   /* an answer from the target's cache */
    b->last_answered = c.cmd.tick;
    if (b->ticks_f)
        fprintf(b->ticks_f, "%lld,%s,%u,%u,%lld\n", (long long)c.cmd.tick,
                pk_phase_str((pk_phase_t)c.phase_in), c.insn_command, c.insn_tick,
                (long long)(c.cmd.tick >= b->cur_at ? b->cur_id : b->prev_id));
    list_on_tick(b, c.cmd.tick);
    if (b->n_rec < PIL_MAX_TICKS) {
        tick_rec_t *r = &b->rec[b->n_rec++];
        r->tick = c.cmd.tick;
        r->insn_command = c.insn_command;
        r->insn_tick = c.insn_tick;
        r->phase_in = c.phase_in;
    }
    if (c.insn_command) b->insn_plan = c.insn_command;
    b->insn_sum += (double)c.insn_command + (double)c.insn_tick;
    if ((double)c.insn_command + (double)c.insn_tick > b->insn_max)
        b->insn_max = (double)c.insn_command + (double)c.insn_tick;
}

static void on_status(br_t *b, const uint8_t *p, int n)
{
    pk_jump_status_t s;
    pronk_jump_status_t m;
    uint8_t buf[1024];
    int len;
    if (pronk_frame_get_status(p, n, &s) != 0) return;
    pronk_wire_jump_status_to_msg(&s, &m);
    if (b->n_rec > 0) {
        const tick_rec_t *r = &b->rec[b->n_rec - 1];
        m.compute_us_last = (float)(((double)r->insn_command + (double)r->insn_tick) / PIL_MHZ);
        m.compute_us_max = (float)(b->insn_max / PIL_MHZ);
        m.compute_us_mean = (float)(b->insn_sum / (double)b->n_rec / PIL_MHZ);
        m.plan_us = (float)(b->insn_plan / PIL_MHZ);
    }
    len = pronk_jump_status_t_encode(buf, 0, (int)sizeof buf, &m);
    if (len > 0) lcm_publish(b->lcm, PRONK_CH_JUMP_STATUS, buf, (unsigned)len);
    b->n_status++;
    list_on_status(b, &s);
    if (b->blackout && s.phase == PK_PHASE_DAMPING && s.reason == PK_REASON_WATCHDOG) {
        b->blackout = 0;
        fprintf(stderr, "pil_bridge: target watchdog damped at tick %lld; forwarding states again\n",
                (long long)s.tick);
    }
}

static void on_frame(br_t *b)
{
    switch (b->rx.type) {
    case PRONK_FRAME_HELLO: {
        uint32_t h[2];
        if (pronk_frame_get_u32s(b->rx.payload, b->rx.len, h, 2) != 0 || h[0] != PRONK_FRAME_VERSION) {
            fprintf(stderr, "pil_bridge: target speaks another frame version\n");
            b->stop = 1;
            return;
        }
        b->hello = 1;
        send_setup(b);
        return;
    }
    case PRONK_FRAME_CMD_OUT: on_cmd_out(b, b->rx.payload, b->rx.len); return;
    case PRONK_FRAME_STATUS:  on_status(b, b->rx.payload, b->rx.len); return;
    case PRONK_FRAME_STATS:
        if (pronk_frame_get_u32s(b->rx.payload, b->rx.len, b->tstats, PRONK_STATS_N) == 0) b->stats_in = 1;
        return;
    default: return;
    }
}

/* Read what the socket has; 0, or -1 when QEMU closed it. */
static int read_target(br_t *b)
{
    uint8_t buf[4096];
    ssize_t n = read(b->fd, buf, sizeof buf), i;
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) return 0;
    if (n <= 0) return -1;
    for (i = 0; i < n; ++i) {
        if (b->reply_wait_tick >= 0 && b->reply_bytes++ == PIL_CORRUPT_AT) {
            buf[i] ^= 0xFFu;
            b->reply_wait_tick = -1;
        }
        if (pronk_frame_rx_byte(&b->rx, buf[i]) == PRONK_FRAME_RX_FRAME) on_frame(b);
    }
    return 0;
}

/* ------------------------------------------------------------------ summary */
static int cmp_u32(const void *x, const void *y)
{
    uint32_t a = *(const uint32_t *)x, c = *(const uint32_t *)y;
    return (a > c) - (a < c);
}

static void print_summary(const br_t *b)
{
    static uint32_t tot[PIL_MAX_TICKS];
    uint32_t ph_max[PK_PHASE_COUNT + 1];
    int64_t i, worst_i = 0;
    memset(ph_max, 0, sizeof ph_max);
    for (i = 0; i < b->n_rec; ++i) {
        const tick_rec_t *r = &b->rec[i];
        int ph = r->phase_in < PK_PHASE_COUNT ? r->phase_in : PK_PHASE_COUNT;
        tot[i] = r->insn_command + r->insn_tick;
        if (tot[i] > tot[worst_i]) worst_i = i;
        if (tot[i] > ph_max[ph]) ph_max[ph] = tot[i];
    }
    if (b->n_rec > 0) {
        const tick_rec_t *w = &b->rec[worst_i];
        uint32_t worst = tot[worst_i];
        qsort(tot, (size_t)b->n_rec, sizeof tot[0], cmp_u32);
        printf(
            "pil_bridge: instructions per tick median %u p99 %u worst %u (tick %lld, %s%s) over %lld ticks\n",
            tot[b->n_rec / 2], tot[(int64_t)(0.99 * (double)(b->n_rec - 1) + 0.5)], worst, (long long)w->tick,
            pk_phase_str((pk_phase_t)w->phase_in), w->insn_command ? ", command tick" : "",
            (long long)b->n_rec);
        if (b->n_rec == PIL_MAX_TICKS)
            printf("pil_bridge: (the summary keeps the first %d ticks)\n", PIL_MAX_TICKS);
        printf("pil_bridge: worst tick per phase:");
        for (i = 0; i < PK_PHASE_COUNT; ++i)
            if (ph_max[i]) printf(" %s %u", pk_phase_str((pk_phase_t)i), ph_max[i]);
        printf("\n");
    }
    printf("pil_bridge: real-time factor %.3f (%lld sim ticks in %.2f s wall)\n",
           b->t_last > b->t_first ? (double)b->n_rec * 1e-3 / (b->t_last - b->t_first) : 0.0,
           (long long)b->n_rec, b->t_last - b->t_first);
    printf(
        "pil_bridge: link: states %lld (held back %lld), commands %lld, statuses %lld, bridge CRC drops %u; "
        "target: ticks %u, cached answers %u, gaps %u, CRC drops %u, bad frames %u, watchdog %u, stack %u "
        "B%s\n",
        (long long)b->n_states, (long long)b->n_held, (long long)b->n_cmds, (long long)b->n_status,
        b->rx.crc_errors, b->tstats[PRONK_STATS_ticks], b->tstats[PRONK_STATS_retx],
        b->tstats[PRONK_STATS_gaps], b->tstats[PRONK_STATS_crc_errors], b->tstats[PRONK_STATS_bad_frames],
        b->tstats[PRONK_STATS_watchdog], b->tstats[PRONK_STATS_stack_used],
        b->stats_in ? "" : " (no STATS from the target)");
}

/* ------------------------------------------------------------------ setup */
static int connect_qemu(const char *path)
{
    struct sockaddr_un a;
    double t0 = pronk_now_s();
    struct timespec pause = { 0, 50000000L };
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    if (strlen(path) >= sizeof a.sun_path) return -1;
    strcpy(a.sun_path, path);
    while (pronk_now_s() - t0 < PIL_CONNECT_S && !g_stop) {
        int fd = socket(AF_UNIX, SOCK_STREAM, 0);
        if (fd < 0) return -1;
        if (connect(fd, (const struct sockaddr *)&a, sizeof a) == 0) return fd;
        close(fd);
        nanosleep(&pause, NULL);
    }
    return -1;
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

static int parse_ticks(const char *s, tick_set_t *t)
{
    char *end;
    while (*s && t->n < PIL_MAX_FAULTS) {
        t->v[t->n++] = strtoll(s, &end, 10);
        if (end == s) return -1;
        s = *end == ',' ? end + 1 : end;
    }
    return *s ? -1 : 0;
}

/* One --jump-list line into l (blank and comment lines: nothing); 0, or -1 (reported). */
static int parse_list_line(char *line, const char *path, int ln, jump_list_t *l)
{
    list_jump_t e;
    long long id;
    int used = 0, k, n;
    char *hash = strchr(line, '#');
    const char *why = NULL;
    if (hash) *hash = '\0';
    if (strspn(line, " \t\r\n") == strlen(line)) return 0;
    n = sscanf(line, "%lld %f %f %f %f %f %f %f %n", &id, &e.target[0], &e.target[1], &e.target[2],
               &e.target[3], &e.target[4], &e.target[5], &e.max_shorten, &used);
    e.id = id;
    if (n != 8 || line[used] != '\0') why = "want 8 numbers: id dx dy dz droll dpitch dyaw max_shorten";
    for (k = 0; !why && k < 7; ++k)
        if (!isfinite(k < 6 ? e.target[k] : e.max_shorten)) why = "a value is not finite";
    if (!why && (e.max_shorten < 0.0f || e.max_shorten > PK_SHORTEN_MAX))
        why = "max_shorten outside [0, 0.75]";
    if (!why && (e.id < 1 || (l->n > 0 && e.id <= l->j[l->n - 1].id)))
        why = "ids must be >= 1 and increasing";
    if (!why && l->n >= PIL_MAX_JUMPS) why = "too many jumps";
    if (why) {
        fprintf(stderr, "pil_bridge: %s:%d: %s\n", path, ln, why);
        return -1;
    }
    l->j[l->n++] = e;
    return 0;
}

/* Read a --jump-list file into l; 0, or -1 (reported). */
static int parse_list(const char *path, jump_list_t *l)
{
    char line[PIL_LINE_MAX];
    int ln = 0, bad = 0;
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "pil_bridge: cannot open the jump list %s: %s\n", path, strerror(errno));
        return -1;
    }
    l->j = (list_jump_t *)calloc(PIL_MAX_JUMPS, sizeof *l->j);
    while (l->j && !bad && fgets(line, sizeof line, f)) {
        ++ln;
        if (!strchr(line, '\n') && !feof(f)) {
            fprintf(stderr, "pil_bridge: %s:%d: line longer than %d characters\n", path, ln,
                    PIL_LINE_MAX - 2);
            bad = 1;
        } else bad = parse_list_line(line, path, ln, l) != 0;
    }
    fclose(f);
    if (!bad && l->n == 0) fprintf(stderr, "pil_bridge: %s: no jumps\n", path);
    return !l->j || bad || l->n == 0 ? -1 : 0;
}

static int parse_count(const char *s, int64_t lo, int64_t *out)
{
    char *end;
    long long v = strtoll(s, &end, 10);
    if (end == s || *end || v < lo) return -1;
    *out = v;
    return 0;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: pil_bridge --socket PATH [options]   (QEMU: -chardev socket,id=c,path=PATH,server=on "
            "-serial chardev:c -append pil)\n"
            "  --lcm-url URL              LCM provider (default: LCM_DEFAULT_URL or udpm ttl=0)\n"
            "  --watchdog-ms N            target watchdog, ms of target time (default 20)\n"
            "  --idle-exit-s S            stop when no low_state for S seconds after the first (default 3)\n"
            "  --jump dx,dy,dz,droll,dpitch,dyaw  queue one jump command (id 1)\n"
            "  --action a0,...,a12        fly these 13 physical action values\n"
            "  --at-tick K                apply the queued jump at the first tick >= K (default 600)\n"
            "  --max-shorten F            see pronk_fw --max-shorten\n"
            "  --ticks-out FILE           per-tick instruction counts and jump id (csv, written as it runs)\n"
            "  --jump-list FILE           fly these jumps in sequence (lines: id dx dy dz droll dpitch dyaw\n"
            "                             max_shorten); the first at --at-tick, then stop the session\n"
            "  --list-gap N               ticks between a jump's end (standing, ready) and the next (default "
            "100)\n"
            "  --list-margin N            ticks after the last jump's end before the stop (default 200)\n"
            "  --jump-timeout N           end the list when a jump has no result N ticks after its command\n"
            "                             (default 5000)\n"
            "  --check-list               read and check the --jump-list, print its size, exit\n"
            "  --corrupt-state K,..  --corrupt-reply K,..  --blackout K   fault injection\n");
}

/* The --jump-list options (0: not one of them; 1: taken; -1: bad value). */
static int parse_list_arg(br_t *b, const char *a, const char *v, const char **list_path)
{
    jump_list_t *l = &b->list;
    if (!strcmp(a, "--jump-list")) *list_path = v;
    else if (!strcmp(a, "--list-gap")) return parse_count(v, PIL_LIST_LEAD, &l->gap) ? -1 : 1;
    else if (!strcmp(a, "--list-margin")) return parse_count(v, 0, &l->margin) ? -1 : 1;
    else if (!strcmp(a, "--jump-timeout")) return parse_count(v, 1, &l->timeout) ? -1 : 1;
    else return 0;
    return 1;
}

/* Options into b; 0, 1 for --help or a done --check-list, -1 on an error (reported). */
static int parse_args(br_t *b, int argc, char **argv, const char **sock, const char **url, double *idle_s)
{
    int i, have_action = 0, check_list = 0;
    const char *list_path = NULL;
    float tg[6] = { 0 };
    for (i = 1; i < argc; ++i) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int bad = 0, r;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return 1;
        }
        if (!strcmp(a, "--check-list")) {
            check_list = 1;
            continue;
        }
        if (!v) {
            fprintf(stderr, "pil_bridge: %s needs a value (or is unknown)\n", a);
            return -1;
        }
        ++i;
        if ((r = parse_list_arg(b, a, v, &list_path)) != 0) bad = r < 0;
        else if (!strcmp(a, "--socket")) *sock = v;
        else if (!strcmp(a, "--lcm-url")) *url = v;
        else if (!strcmp(a, "--watchdog-ms")) b->watchdog_ms = (uint32_t)atol(v);
        else if (!strcmp(a, "--idle-exit-s")) *idle_s = atof(v);
        else if (!strcmp(a, "--at-tick")) b->jump.at_tick = atoll(v);
        else if (!strcmp(a, "--max-shorten")) b->jump.cmd.max_shorten = strtof(v, NULL);
        else if (!strcmp(a, "--ticks-out")) b->ticks_out = v;
        else if (!strcmp(a, "--corrupt-state")) bad = parse_ticks(v, &b->corrupt_state);
        else if (!strcmp(a, "--corrupt-reply")) bad = parse_ticks(v, &b->corrupt_reply);
        else if (!strcmp(a, "--blackout")) b->blackout_tick = atoll(v);
        else if (!strcmp(a, "--jump")) {
            bad = parse_floats(v, tg, 6);
            b->have_jump = 1;
        } else if (!strcmp(a, "--action")) {
            bad = parse_floats(v, b->jump.cmd.action, PK_ACTION_DIM);
            have_action = 1;
        } else bad = 1;
        if (bad) {
            fprintf(stderr, "pil_bridge: bad option %s %s\n", a, v);
            return -1;
        }
    }
    if (list_path && (b->have_jump || parse_list(list_path, &b->list) != 0)) {
        if (b->have_jump) fprintf(stderr, "pil_bridge: --jump-list and --jump exclude each other\n");
        return -1;
    }
    if (check_list) {
        if (!list_path) fprintf(stderr, "pil_bridge: --check-list needs --jump-list\n");
        else
            printf("pil_bridge: %s: %d jumps, ids %lld..%lld\n", list_path, b->list.n,
                   (long long)b->list.j[0].id, (long long)b->list.j[b->list.n - 1].id);
        return list_path ? 1 : -1;
    }
    if (!*sock || (have_action && !b->have_jump)) {
        usage(stderr);
        return -1;
    }
    b->jump.cmd.id = 1;
    b->jump.cmd.use_action = have_action;
    b->jump.cmd.target.dx = tg[0];
    b->jump.cmd.target.dy = tg[1];
    b->jump.cmd.target.dz = tg[2];
    b->jump.cmd.target.droll = tg[3];
    b->jump.cmd.target.dpitch = tg[4];
    b->jump.cmd.target.dyaw = tg[5];
    return 0;
}

/* Poll QEMU and LCM until stopped. */
static void run(br_t *b, double idle_s)
{
    struct pollfd pf[2];
    pf[0].fd = b->fd;
    pf[0].events = POLLIN;
    pf[1].fd = lcm_get_fileno(b->lcm);
    pf[1].events = POLLIN;
    while (!b->stop && !g_stop) {
        int r = poll(pf, 2, 5);
        if (r < 0 && errno != EINTR) break;
        if (r > 0 && (pf[0].revents & (POLLIN | POLLHUP | POLLERR)) && read_target(b) != 0) {
            fprintf(stderr, "pil_bridge: QEMU closed the link\n");
            return;
        }
        if (r > 0 && (pf[1].revents & POLLIN)) lcm_handle(b->lcm);
        if (b->n_states > 0 && pronk_now_s() - b->last_rx > idle_s) break;
    }
    /* stop the target and collect its counters */
    if (send_frame(b, PRONK_FRAME_STOP, 0) == 0) {
        double t0 = pronk_now_s();
        while (!b->stats_in && pronk_now_s() - t0 < PIL_STOP_WAIT_S) {
            pf[0].revents = 0;
            if (poll(pf, 1, 50) > 0 && read_target(b) != 0) break;
        }
    }
}

int main(int argc, char **argv)
{
    static br_t b;
    const char *sock = NULL, *url = NULL;
    double idle_s = 3.0;
    int rc;
    memset(&b, 0, sizeof b);
    b.watchdog_ms = 20;
    b.jump.at_tick = 600;
    b.blackout_tick = -1;
    b.reply_wait_tick = -1;
    b.last_answered = -1;
    b.list.gap = 100;
    b.list.margin = 200;
    b.list.timeout = 5000;
    b.list.end_tick = -1;
    rc = parse_args(&b, argc, argv, &sock, &url, &idle_s);
    if (rc) return rc > 0 ? 0 : 2;
    if (b.ticks_out && !(b.ticks_f = fopen(b.ticks_out, "w"))) {
        fprintf(stderr, "pil_bridge: cannot write %s: %s\n", b.ticks_out, strerror(errno));
        return 2;
    }
    if (b.ticks_f) fprintf(b.ticks_f, "tick,phase_in,insn_command,insn_tick,jump\n");
    b.rec = (tick_rec_t *)calloc(PIL_MAX_TICKS, sizeof *b.rec);
    pronk_frame_rx_init(&b.rx);
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    signal(SIGPIPE, SIG_IGN);
    b.fd = connect_qemu(sock);
    if (b.fd < 0) {
        fprintf(stderr, "pil_bridge: cannot connect to QEMU's serial socket %s\n", sock);
        return 1;
    }
    b.lcm = pronk_lcm_create(url);
    if (!b.lcm || !b.rec) {
        fprintf(stderr, "pil_bridge: lcm_create(%s) failed\n", url ? url : "default");
        return 1;
    }
    lcm_subscribe(b.lcm, PRONK_CH_LOW_STATE, on_low_state, &b);
    lcm_subscribe(b.lcm, PRONK_CH_JUMP_COMMAND, on_jump_command, &b);
    lcm_subscribe(b.lcm, PRONK_CH_HOST_CONTROL, on_host_control, &b);
    run(&b, idle_s);
    print_summary(&b);
    if (b.ticks_f) fclose(b.ticks_f);
    lcm_destroy(b.lcm);
    close(b.fd);
    free(b.rec);
    free(b.list.j);
    return 0;
}
