/* test_pil_list - pil_bridge --jump-list without QEMU or a sim: a scripted fake target on the
 * bridge's unix socket (the frames of msgs/pronk_frame, the object both real sides link).
 *  1. bad list files are refused (exit 2, a message naming the line); a good one is counted
 *  2. sequencing: the first jump goes out for --at-tick once a status says ready; the next one
 *     --list-gap ticks after the status that reports the previous command's final result AND
 *     ready (a result without ready does not count); a refusal is a final result; --list-margin
 *     ticks after the last one the bridge stops the session (host_control on LCM memq://, its
 *     own subscription: the STOP frame); --ticks-out carries the jump id of every tick
 *  3. a jump without a result: the list ends --jump-timeout ticks after its command
 * Run: build/bin/test_pil_list build/bin/pil_bridge */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include "pronk_frame.h"

#define AT_TICK    600  /* --at-tick */
#define GAP        50   /* --list-gap */
#define MARGIN     30   /* --list-margin */
#define TIMEOUT    400  /* --jump-timeout of part 3 */
#define BOOT_READY 500  /* the fake is ready from this tick (as the boot blend) */
#define FLY_TICKS  300  /* a landed fake jump: final result this long after its command */
#define READY_LAG  20   /* ... and ready again this much later */
#define REFUSE_T   3    /* a refused one: result this long after its command, ready at once */
#define MAX_TICKS  8000 /* the fake gives up here (the bridge's stop must come before) */
#define WAIT_MS    5000 /* longest wait for a frame the bridge must send */
#define N_LIST     3

static int fails = 0;
#define CHECK(c) \
    do { \
        if (!(c)) { \
            printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #c); \
            fails++; \
        } \
    } while (0)

static char dir[64];
static const char *bridge;

static void write_file(const char *name, const char *text)
{
    char p[128];
    FILE *f;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    f = fopen(p, "w");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

/* pil_bridge --jump-list NAME --check-list: its exit status; stderr+stdout contain `want`. */
static int check_list(const char *name, const char *want)
{
    char cmd[512], out[1024] = "";
    FILE *p;
    int rc;
    size_t n;
    snprintf(cmd, sizeof cmd, "'%s' --jump-list '%s/%s' --check-list 2>&1", bridge, dir, name);
    p = popen(cmd, "r");
    if (!p) return -1;
    n = fread(out, 1, sizeof out - 1, p);
    out[n] = '\0';
    rc = pclose(p);
    if (!strstr(out, want)) printf("FAIL %s: output '%s' lacks '%s'\n", name, out, want), fails++;
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static void test_parser(void)
{
    write_file("good",
               "# comment\n1 0.3 0 0 0 0 0 0\n\n2 0.5 0.2 0 0 0 0 0.3  # shortened\n7 0 0 0 0 0 1 0\n");
    write_file("few", "1 0.3 0 0 0 0 0\n");
    write_file("more", "1 0.3 0 0 0 0 0 0 9\n");
    write_file("order", "2 0.3 0 0 0 0 0 0\n2 0 0 0 0 0 0 0\n");
    write_file("zero", "0 0.3 0 0 0 0 0 0\n");
    write_file("nan", "1 nan 0 0 0 0 0 0\n");
    write_file("shorten", "1 0.3 0 0 0 0 0 0.8\n");
    write_file("word", "1 0.3x 0 0 0 0 0 0\n");
    write_file("empty", "# nothing\n\n");
    CHECK(check_list("good", "3 jumps, ids 1..7") == 0);
    CHECK(check_list("few", "few:1: want 8 numbers") == 2);
    CHECK(check_list("more", "more:1: want 8 numbers") == 2);
    CHECK(check_list("order", "order:2: ids must be >= 1 and increasing") == 2);
    CHECK(check_list("zero", "zero:1: ids must be") == 2);
    CHECK(check_list("nan", "nan:1: a value is not finite") == 2);
    CHECK(check_list("shorten", "shorten:1: max_shorten outside") == 2);
    CHECK(check_list("word", "word:1: want 8 numbers") == 2);
    CHECK(check_list("empty", "no jumps") == 2);
    CHECK(check_list("missing", "cannot open the jump list") == 2);
}

/* ------------------------------------------------------------------ the fake target */
typedef struct {
    int fd;
    pronk_frame_rx_t rx;
    pk_jump_status_t s;
    int pending, n_cmds, stopped;
    pronk_frame_jump_cmd_t pend, got[N_LIST + 1];
    int64_t end_at, ready_at, stop_tick; /* ticks the running fake jump ends / is ready */
    int never_ends;                      /* part 3: the fake jump never gets a result */
} fake_t;

static void send_frame(fake_t *f, uint8_t type, const uint8_t *pay, int n)
{
    uint8_t fr[PRONK_FRAME_MAX];
    int len = pronk_frame_encode(type, pay, n, fr, (int)sizeof fr);
    if (len > 0 && write(f->fd, fr, (size_t)len) != len) fails++;
}

/* Read what the bridge sent (wait up to ms); frames into f. */
static void read_bridge(fake_t *f, int ms)
{
    struct pollfd pf = { f->fd, POLLIN, 0 };
    uint8_t buf[1024];
    ssize_t n, i;
    if (poll(&pf, 1, ms) <= 0) return;
    n = read(f->fd, buf, sizeof buf);
    for (i = 0; i < n; ++i) {
        if (pronk_frame_rx_byte(&f->rx, buf[i]) != PRONK_FRAME_RX_FRAME) continue;
        if (f->rx.type == PRONK_FRAME_STOP) f->stopped = 1;
        if (f->rx.type == PRONK_FRAME_JUMP_CMD && f->n_cmds <= N_LIST
            && pronk_frame_get_jump_cmd(f->rx.payload, f->rx.len, &f->got[f->n_cmds]) == 0) {
            f->pend = f->got[f->n_cmds++];
            f->pending = 1;
        }
    }
}

/* Wait for the next command from the bridge (up to WAIT_MS). */
static void wait_cmd(fake_t *f)
{
    int ms;
    for (ms = 0; ms < WAIT_MS && !f->pending; ms += 10) read_bridge(f, 10);
}

/* The fake jump machine at tick k; 1 when the status changed. */
static int fake_step(fake_t *f, int64_t k)
{
    pk_jump_status_t *s = &f->s;
    int ch = 0;
    if (f->pending && k >= f->pend.at_tick) {
        f->pending = 0;
        s->id = f->pend.cmd.id;
        s->tick_end = -1;
        s->ready = 0;
        s->result = PK_RESULT_ACCEPTED;
        f->end_at = f->never_ends ? -1 : k + (s->id == 2 ? REFUSE_T : FLY_TICKS);
        f->ready_at = f->end_at + (s->id == 2 ? 0 : READY_LAG);
        ch = 1;
    }
    if (k == f->end_at) {
        s->tick_end = k;
        s->result = s->id == 2 ? PK_RESULT_REJECTED : PK_RESULT_LANDED;
        ch = 1;
    }
    if ((k == f->ready_at) || (s->id < 0 && k == BOOT_READY)) {
        s->ready = 1;
        ch = 1;
    }
    s->tick = k;
    return ch;
}

static void send_tick(fake_t *f, int64_t k, int status)
{
    pronk_frame_cmd_out_t o;
    uint8_t pay[PRONK_FRAME_MAX_PAYLOAD];
    memset(&o, 0, sizeof o);
    o.cmd.tick = k;
    o.insn_tick = 8000;
    send_frame(f, PRONK_FRAME_CMD_OUT, pay, pronk_frame_put_cmd_out(&o, pay));
    if (status || k % 100 == 0) send_frame(f, PRONK_FRAME_STATUS, pay, pronk_frame_put_status(&f->s, pay));
}

/* Tick the fake until the bridge stops it.  After a status that lets the bridge send the
 * next command, wait for that command (the real target does not wait: in lockstep the bridge
 * is in the tick path; here the fake stands in for both). */
static void fake_run(fake_t *f, int n_list)
{
    uint8_t pay[PRONK_FRAME_MAX_PAYLOAD];
    uint32_t stats[PRONK_STATS_N];
    int64_t k;
    for (k = 0; k < MAX_TICKS && !f->stopped; ++k) {
        int ch = fake_step(f, k);
        int done = f->s.id < 0 || f->s.tick_end >= 0;
        send_tick(f, k, ch);
        if ((ch || k % 100 == 0) && f->s.ready && done && !f->pending && f->n_cmds < n_list) wait_cmd(f);
        /* the list is out: a tick per ms, so that the bridge keeps up and its stop arrives */
        read_bridge(f, f->n_cmds == n_list && !f->pending ? 1 : 0);
    }
    f->stop_tick = k;
    memset(stats, 0, sizeof stats);
    send_frame(f, PRONK_FRAME_STATS, pay, pronk_frame_put_u32s(stats, PRONK_STATS_N, pay));
}

#define STR_(x) #x
#define STR(x)  STR_(x)
static pid_t spawn_bridge(const char *sock, const char *list, const char *ticks, const char *timeout)
{
    pid_t pid = fork();
    if (pid == 0) {
        execl(bridge, bridge, "--socket", sock, "--lcm-url", "memq://", "--jump-list", list, "--at-tick",
              STR(AT_TICK), "--list-gap", STR(GAP), "--list-margin", STR(MARGIN), "--jump-timeout", timeout,
              "--ticks-out", ticks, (char *)NULL);
        _exit(127);
    }
    return pid;
}

/* One session against the fake; the bridge's exit status. */
static int session(fake_t *f, const char *timeout, int n_list)
{
    struct sockaddr_un a;
    char list[128], ticks[128];
    uint8_t pay[16];
    uint32_t hello[2] = { PRONK_FRAME_VERSION, 0 };
    int srv = socket(AF_UNIX, SOCK_STREAM, 0), st = -1;
    pid_t pid;
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    snprintf(a.sun_path, sizeof a.sun_path, "%s/uart0.sock", dir);
    unlink(a.sun_path);
    if (srv < 0 || bind(srv, (struct sockaddr *)&a, sizeof a) || listen(srv, 1)) return -1;
    snprintf(list, sizeof list, "%s/good", dir);
    snprintf(ticks, sizeof ticks, "%s/ticks.csv", dir);
    pid = spawn_bridge(a.sun_path, list, ticks, timeout);
    f->fd = accept(srv, NULL, NULL);
    close(srv);
    pronk_frame_rx_init(&f->rx);
    send_frame(f, PRONK_FRAME_HELLO, pay, pronk_frame_put_u32s(hello, 2, pay));
    fake_run(f, n_list);
    waitpid(pid, &st, 0);
    close(f->fd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void fake_init(fake_t *f, int never_ends)
{
    memset(f, 0, sizeof *f);
    f->s.id = -1;
    f->s.tick_end = -1;
    f->end_at = f->ready_at = -1;
    f->never_ends = never_ends;
}

/* Every tick's jump id in the ticks file against the commands' at_ticks. */
static void check_ticks_file(const fake_t *f)
{
    char p[128], line[128];
    long long tick, id;
    int bad = 0, n = 0, j;
    FILE *t;
    snprintf(p, sizeof p, "%s/ticks.csv", dir);
    t = fopen(p, "r");
    CHECK(t && fgets(line, sizeof line, t) && !strcmp(line, "tick,phase_in,insn_command,insn_tick,jump\n"));
    while (t && fgets(line, sizeof line, t)) {
        const char *c = strrchr(line, ',');
        long long want = 0;
        tick = atoll(line);
        id = c ? atoll(c + 1) : -1;
        for (j = 0; j < f->n_cmds; ++j)
            if (tick >= f->got[j].at_tick) want = f->got[j].cmd.id;
        bad += id != want;
        ++n;
    }
    if (t) fclose(t);
    CHECK(n > 0 && bad == 0);
}

static void test_sequence(void)
{
    static fake_t f;
    int64_t end1 = AT_TICK + FLY_TICKS, at2 = end1 + READY_LAG + GAP, at3 = at2 + REFUSE_T + GAP;
    fake_init(&f, 0);
    CHECK(session(&f, "5000", N_LIST) == 0);
    CHECK(f.n_cmds == N_LIST);
    CHECK(f.got[0].cmd.id == 1 && f.got[0].at_tick == AT_TICK);
    CHECK(f.got[0].cmd.target.dx == 0.3f && f.got[0].cmd.max_shorten == 0.0f);
    CHECK(f.got[1].cmd.id == 2 && f.got[1].at_tick == at2);
    CHECK(f.got[1].cmd.target.dy == 0.2f && f.got[1].cmd.max_shorten == 0.3f);
    CHECK(f.got[2].cmd.id == 7 && f.got[2].at_tick == at3 && f.got[2].cmd.target.dyaw == 1.0f);
    CHECK(f.stopped && f.stop_tick >= at3 + FLY_TICKS + READY_LAG + MARGIN);
    printf("sequence: commands at %lld %lld %lld, stopped at tick %lld\n", (long long)f.got[0].at_tick,
           (long long)f.got[1].at_tick, (long long)f.got[2].at_tick, (long long)f.stop_tick);
    check_ticks_file(&f);
}

static void test_timeout(void)
{
    static fake_t f;
    fake_init(&f, 1);
    CHECK(session(&f, STR(TIMEOUT), 1) == 0);
    CHECK(f.n_cmds == 1 && f.stopped);
    CHECK(f.stop_tick >= AT_TICK + TIMEOUT + MARGIN);
    printf("timeout: stopped at tick %lld\n", (long long)f.stop_tick);
}

int main(int argc, char **argv)
{
    char cmd[128];
    if (argc != 2) {
        fprintf(stderr, "usage: test_pil_list PIL_BRIDGE\n");
        return 2;
    }
    bridge = argv[1];
    signal(SIGPIPE, SIG_IGN);
    snprintf(dir, sizeof dir, "/tmp/pronk_pil_list.XXXXXX");
    if (!mkdtemp(dir)) return 2;
    test_parser();
    test_sequence();
    test_timeout();
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) fails++;
    printf("test_pil_list: %s\n", fails ? "FAILED" : "PASSED");
    return fails ? 1 : 0;
}
