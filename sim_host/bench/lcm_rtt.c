/* lcm_rtt - LCM round trip of one lockstep exchange: the parent publishes an encoded
 * low_state on PKS_RTT_PING, a forked child decodes it and answers an encoded low_cmd on
 * PKS_RTT_PONG.  Prints median / p90 / p99 / max in microseconds.
 * usage: lcm_rtt [URL] [iterations]   (udpm needs a multicast route; see docs/performance.md) */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include "pronk_lcm.h"
#include "pronk_low_cmd_t.h"
#include "pronk_low_state_t.h"

static double now_us(void) { return 1e6 * pronk_now_s(); }

static unsigned char g_out[1024];

static void on_ping(const lcm_recv_buf_t *rb, const char *ch, void *u) {
    pronk_low_state_t st;
    pronk_low_cmd_t cmd;
    (void)ch;
    if (pronk_low_state_t_decode(rb->data, 0, (int)rb->data_size, &st) < 0) return;
    memset(&cmd, 0, sizeof cmd);
    cmd.tick = st.tick;
    int n = pronk_low_cmd_t_encode(g_out, 0, (int)sizeof g_out, &cmd);
    lcm_publish((lcm_t *)u, "PKS_RTT_PONG", g_out, (unsigned)n);
}

static volatile int g_got;
static long long g_want;
static void on_pong(const lcm_recv_buf_t *rb, const char *ch, void *u) {
    pronk_low_cmd_t cmd;
    (void)ch;
    (void)u;
    if (pronk_low_cmd_t_decode(rb->data, 0, (int)rb->data_size, &cmd) >= 0 && cmd.tick == g_want) g_got = 1;
}

static int cmp_d(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv) {
    const char *url = argc > 1 ? argv[1] : NULL;
    int n = argc > 2 ? atoi(argv[2]) : 5000, warm = 200;
    pid_t child = fork();
    if (child == 0) {  /* echo side */
        lcm_t *l = pronk_lcm_create(url);
        if (!l) return 1;
        lcm_subscribe(l, "PKS_RTT_PING", on_ping, l);
        for (;;)
            if (pronk_lcm_wait(l, 5.0)) lcm_handle(l);
            else break;
        lcm_destroy(l);
        return 0;
    }
    lcm_t *l = pronk_lcm_create(url);
    if (!l) {
        fprintf(stderr, "lcm_rtt: lcm_create failed\n");
        kill(child, SIGTERM);
        return 1;
    }
    lcm_subscribe(l, "PKS_RTT_PONG", on_pong, NULL);
    struct timespec pause = {0, 200000000L};
    nanosleep(&pause, NULL);  /* let the child subscribe */
    double *rtt = malloc(sizeof(double) * (size_t)n);
    unsigned char buf[1024];
    pronk_low_state_t st;
    memset(&st, 0, sizeof st);
    int len = pronk_low_state_t_encode(buf, 0, (int)sizeof buf, &st), lost = 0;
    for (int i = -warm; i < n; ++i) {
        st.tick = i + warm;
        pronk_low_state_t_encode(buf, 0, (int)sizeof buf, &st);
        g_want = st.tick;
        g_got = 0;
        double t0 = now_us();
        lcm_publish(l, "PKS_RTT_PING", buf, (unsigned)len);
        while (!g_got && now_us() - t0 < 100000.0)
            if (pronk_lcm_wait(l, 0.1)) lcm_handle(l);
        if (!g_got) {
            ++lost;
            --i;
            continue;
        }
        if (i >= 0) rtt[i] = now_us() - t0;
    }
    kill(child, SIGTERM);
    waitpid(child, NULL, 0);
    qsort(rtt, (size_t)n, sizeof(double), cmp_d);
    printf(
        "lcm_rtt: %s, %d round trips (state %d B, cmd %d B): median %.1f us, p90 %.1f, p99 %.1f, max %.1f, "
        "lost %d\n",
        url ? url : "(default url)", n, len, pronk_low_cmd_t_encoded_size(&(pronk_low_cmd_t){0}), rtt[n / 2],
        rtt[(int)(0.9 * n)], rtt[(int)(0.99 * n)], rtt[n - 1], lost);
    free(rtt);
    lcm_destroy(l);
    return 0;
}
