/* stand_client - minimal LCM controller for pronk_sim tests: answers every low_state(k) with
 * low_cmd(k) = stand pose q_stand, kp 50, kd 1.5 (optionally a constant calf feed-forward).
 * A repeated tick (host retransmit) is answered with the cached bytes.  Exits after answering
 * --duration seconds of sim time, after --idle-s without a low_state, or on SIGINT/SIGTERM.
 * --drop-every N ignores the first copy of every N-th tick (deterministic drop injection). */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "pks_sim.h"
#include "pronk_lcm.h"
#include "pronk_low_cmd_t.h"
#include "pronk_low_state_t.h"

static volatile sig_atomic_t g_stop = 0;
static void on_signal(int sig) { (void)sig; g_stop = 1; }

typedef struct {
    lcm_t *lcm;
    pronk_low_cmd_t cmd;
    unsigned char buf[1024];
    int len;
    long long last_tick, end_tick, answered, resent, dropped, malformed, drop_every;
    double last_rx;
} client_t;

static void on_state(const lcm_recv_buf_t *rb, const char *ch, void *user) {
    client_t *c = (client_t *)user;
    pronk_low_state_t st;
    (void)ch;
    c->last_rx = pronk_now_s();
    if (pronk_low_state_t_decode(rb->data, 0, (int)rb->data_size, &st) < 0) { c->malformed++; return; }
    if (st.tick == c->last_tick) {  /* retransmit: same answer */
        lcm_publish(c->lcm, PRONK_CH_LOW_CMD, c->buf, (unsigned)c->len);
        c->resent++;
        return;
    }
    if (st.tick < c->last_tick) return;
    c->last_tick = st.tick;
    c->cmd.tick = st.tick;
    c->len = pronk_low_cmd_t_encode(c->buf, 0, (int)sizeof c->buf, &c->cmd);
    if (c->drop_every > 0 && st.tick % c->drop_every == 0) { c->dropped++; return; }
    lcm_publish(c->lcm, PRONK_CH_LOW_CMD, c->buf, (unsigned)c->len);
    c->answered++;
    if (st.tick + 1 >= c->end_tick) g_stop = 1;
}

static void usage(void) {
    printf("usage: stand_client [--robot go1|aliengo] [--lcm-url URL] [--duration SEC] [--idle-s S]\n"
           "                    [--kp KP] [--kd KD] [--calf-ff TAU] [--drop-every N]\n");
}

int main(int argc, char **argv) {
    const char *robot = "go1", *url = NULL;
    double duration = 10.0, idle = 10.0, kp = 50.0, kd = 1.5, calf_ff = 0.0;
    long long drop_every = 0;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--help")) { usage(); return 0; }
        if (!v) { fprintf(stderr, "stand_client: bad or incomplete flag %s\n", a); return 2; }
        if (!strcmp(a, "--robot")) robot = v;
        else if (!strcmp(a, "--lcm-url")) url = v;
        else if (!strcmp(a, "--duration")) duration = atof(v);
        else if (!strcmp(a, "--idle-s")) idle = atof(v);
        else if (!strcmp(a, "--kp")) kp = atof(v);
        else if (!strcmp(a, "--kd")) kd = atof(v);
        else if (!strcmp(a, "--calf-ff")) calf_ff = atof(v);
        else if (!strcmp(a, "--drop-every")) drop_every = atoll(v);
        else { fprintf(stderr, "stand_client: unknown flag %s\n", a); return 2; }
        ++i;
    }
    const pk_robot_t *rb = !strcmp(robot, "aliengo") ? &pk_robot_aliengo : &pk_robot_go1;
    client_t c;
    memset(&c, 0, sizeof c);
    c.last_tick = -1;
    c.end_tick = (long long)(duration * 1000.0 + 0.5);
    c.drop_every = drop_every;
    pk_low_cmd_t pc;
    pks_stand_cmd(rb, (float)kp, (float)kd, &pc);
    for (int j = 0; j < PK_NUM_JOINTS; ++j) {
        c.cmd.q_des[j] = pc.q_des[j];
        c.cmd.kp[j] = pc.kp[j];
        c.cmd.kd[j] = pc.kd[j];
        c.cmd.tau_ff[j] = (j % 3 == 2) ? (float)calf_ff : 0.0f;
    }
    c.lcm = pronk_lcm_create(url);
    if (!c.lcm) { fprintf(stderr, "stand_client: lcm_create failed\n"); return 1; }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    lcm_subscribe(c.lcm, PRONK_CH_LOW_STATE, on_state, &c);
    c.last_rx = pronk_now_s();
    while (!g_stop) {
        if (pronk_lcm_wait(c.lcm, 0.1)) lcm_handle(c.lcm);
        else if (pronk_now_s() - c.last_rx > idle) { fprintf(stderr, "stand_client: idle, exiting\n"); break; }
    }
    printf("stand_client: answered %lld, re-sent %lld, dropped %lld, malformed %lld, last tick %lld\n", c.answered,
           c.resent, c.dropped, c.malformed, c.last_tick);
    lcm_destroy(c.lcm);
    return 0;
}
