/* fw_port.c - the firmware port's message handling on byte buffers (fw_port.h). */
#define _POSIX_C_SOURCE 200809L
#include "fw_port.h"

#include <stdio.h>
#include <string.h>

#include "pronk/pk_pd.h"
#include "pronk_channels.h"
#include "pronk_clock.h"
#include "pronk_host_control_t.h"
#include "pronk_wire.h"

#define FW_POLL_MAX_MS    5    /* longest wait for a message [ms] */
#define FW_WARN_MAX       10   /* malformed-message warnings printed at most [-] */
#define HOST_CONTROL_STOP 1    /* host_control_t.command: stop the session */

typedef enum { SEQ_NEW, SEQ_RETRANSMIT, SEQ_STALE, SEQ_OUT_OF_SEQUENCE } seq_t;

static void warn(fw_t *fw, int64_t count, const char *what, int len)
{
    (void)fw;
    if (count <= FW_WARN_MAX) fprintf(stderr, "pronk_fw: %s (%d bytes) ignored\n", what, len);
}

void fw_init(fw_t *fw, const pk_robot_t *rb, const pk_mlp_t *net, fw_mode_t mode, double watchdog_s)
{
    memset(fw, 0, sizeof *fw);
    fw->now = pronk_now_s;
    fw->mode = mode;
    fw->watchdog_s = watchdog_s;
    fw->watchdog_ticks = (int64_t)(watchdog_s / FW_TICK_S + 0.5);
    if (fw->watchdog_ticks < 1) fw->watchdog_ticks = 1;
    fw->last_tick = -1;
    fw->last_applied_id = -1;
    pk_jump_init(&fw->jump, rb, net);
}

void fw_publish_status(fw_t *fw)
{
    pronk_jump_status_t m;
    int n;
    pronk_wire_jump_status_to_msg(&fw->jump.status, &m);
    m.compute_us_last = (float)fw->us_last;
    m.compute_us_max = (float)fw->us_max;
    m.compute_us_mean = (float)(fw->n_ticks ? fw->us_sum / (double)fw->n_ticks : 0.0);
    m.plan_us = (float)fw->plan_us;
    m.states_refused = fw->n_decode_err + fw->n_stale + fw->n_out_of_seq;
    fw->ready_sent = fw->jump.status.ready;
    n = pronk_jump_status_t_encode(fw->status_buf, 0, (int)sizeof fw->status_buf, &m);
    if (n > 0) fw->publish(fw->publish_ctx, PRONK_CH_JUMP_STATUS, fw->status_buf, n);
}

/* ---------- low_state ---------- */

static seq_t classify(const fw_t *fw, int64_t tick)
{
    if (tick < 0) return SEQ_OUT_OF_SEQUENCE;
    if (fw->last_tick < 0) return SEQ_NEW;
    if (tick == fw->last_tick) return SEQ_RETRANSMIT;
    if (tick < fw->last_tick) return SEQ_STALE;
    if (tick - fw->last_tick > fw->watchdog_ticks + 1) return SEQ_OUT_OF_SEQUENCE;
    return SEQ_NEW;
}

/* A refused state continues a run of consecutive ticks?  1 when the run is long enough to
 * re-synchronise on it. */
static int resync_run(fw_t *fw, int64_t tick)
{
    if (tick < 0) return 0;
    if (fw->oos_run > 0 && fw->oos_tick < INT64_MAX && tick == fw->oos_tick + 1) fw->oos_run++;
    else fw->oos_run = 1;
    fw->oos_tick = tick;
    return fw->oos_run >= FW_RESYNC_STATES;
}

/* Apply the pending command when its tick has come (before the tick it is applied on). */
static int apply_pending(fw_t *fw)
{
    double p0;
    pk_result_t r;
    if (!fw->pending || fw->st.tick < fw->pending_at) return 0;
    p0 = fw->now();
    r = pk_jump_command(&fw->jump, &fw->pending_cmd, &fw->st);
    fw->plan_us = (fw->now() - p0) * 1e6;
    fw->pending = 0;
    fw->last_applied_id = fw->pending_cmd.id;
    if (fw->verbose)
        fprintf(stderr, "pronk_fw: tick %lld command %lld %s (%s), plan %.1f us\n", (long long)fw->st.tick,
                (long long)fw->pending_cmd.id, r == PK_RESULT_PENDING ? "taken, checking" : "rejected",
                pk_reason_str(r == PK_RESULT_PENDING ? PK_REASON_NONE : fw->jump.status.rejected_reason),
                fw->plan_us);
    return 1;
}

static void record_time(fw_t *fw, double dt_us)
{
    fw->us_last = dt_us;
    if (fw->n_ticks < FW_HIST_TICKS) fw->us_hist[fw->n_ticks] = (float)dt_us;
    if (dt_us > fw->us_max) fw->us_max = dt_us;
    fw->us_sum += dt_us;
    fw->n_ticks++;
}

/* A new state (fw->st): the controller's tick, the answer, the status. */
static void process_state(fw_t *fw)
{
    pk_low_cmd_t cmd;
    const double t0 = fw->now();
    int applied = apply_pending(fw);
    pk_jump_tick(&fw->jump, &fw->st, &cmd);
    record_time(fw, (fw->now() - t0) * 1e6);
    fw->cmd_len = pronk_wire_encode_low_cmd(&cmd, fw->cmd_buf, (int)sizeof fw->cmd_buf);
    if (fw->cmd_len > 0) fw->publish(fw->publish_ctx, PRONK_CH_LOW_CMD, fw->cmd_buf, fw->cmd_len);
    if (fw->jump.status.changed || applied || fw->jump.status.ready != fw->ready_sent
        || fw->st.tick % FW_STATUS_EVERY == 0)
        fw_publish_status(fw);
}

/* The state m is taken as the next one (a gap of at most watchdog_ticks: classify). */
static void accept_state(fw_t *fw, const pk_low_state_t *m)
{
    if (fw->last_tick >= 0 && m->tick > fw->last_tick + 1) fw->n_gaps++;
    fw->oos_run = 0;
    fw->last_rx = fw->now();
    fw->last_tick = m->tick;
    fw->st = *m;
    process_state(fw);
}

void fw_on_low_state(fw_t *fw, const void *data, int len)
{
    pk_low_state_t m;
    seq_t s;
    if (len < 0 || pronk_wire_decode_low_state(data, len, &m) < 0) {
        warn(fw, ++fw->n_decode_err, "malformed low_state", len);
        return;
    }
    s = classify(fw, m.tick);
    if (s == SEQ_RETRANSMIT) {   /* lockstep retransmit: the cached answer, the controller does not run */
        if (fw->cmd_len > 0) fw->publish(fw->publish_ctx, PRONK_CH_LOW_CMD, fw->cmd_buf, fw->cmd_len);
        fw->n_retx++;
        return;
    }
    if (s != SEQ_NEW) {
        if (!resync_run(fw, m.tick)) {   /* refused */
            if (s == SEQ_STALE) fw->n_stale++;
            else fw->n_out_of_seq++;
            return;
        }
        fw->n_resync++;
        fprintf(stderr, "pronk_fw: link re-synchronised at tick %lld (last %lld): damping\n",
                (long long)m.tick, (long long)fw->last_tick);
        pk_jump_damp(&fw->jump, PK_REASON_WATCHDOG);
        fw_publish_status(fw);
        fw->last_tick = -1;      /* the new sequence starts here */
    }
    accept_state(fw, &m);
}

/* ---------- jump_command ---------- */

/* Structurally a command (not random bytes with the right fingerprint)? */
static int command_wellformed(const fw_t *fw, const pronk_jump_command_t *m)
{
    const int64_t base = fw->last_tick > 0 ? fw->last_tick : 0;
    if (m->id < 0) return 0;
    if (m->use_action != 0 && m->use_action != 1) return 0;
    if (m->at_tick < 0 || m->at_tick - base > FW_AT_TICK_HORIZON) return 0;
    return 1;
}

void fw_queue_command(fw_t *fw, const pk_jump_cmd_t *cmd, int64_t at_tick)
{
    int replaced = 0;
    if (cmd->id == fw->last_applied_id) {   /* a resend of a command already applied */
        fw->n_cmd_dup++;
        return;
    }
    if (fw->pending && fw->pending_cmd.id != cmd->id) {
        pk_jump_refuse(&fw->jump, fw->pending_cmd.id, PK_REASON_REPLACED);
        fw->n_cmd_replaced++;
        replaced = 1;
    }
    fw->pending_cmd = *cmd;
    fw->pending_at = at_tick;
    fw->pending = 1;
    if (replaced && fw->publish) fw_publish_status(fw);
}

void fw_on_jump_command(fw_t *fw, const void *data, int len)
{
    pronk_jump_command_t m;
    pk_jump_cmd_t c;
    if (len < 0 || pronk_jump_command_t_decode(data, 0, len, &m) < 0) {
        warn(fw, ++fw->n_decode_err, "malformed jump_command", len);
        return;
    }
    if (!command_wellformed(fw, &m)) {
        warn(fw, ++fw->n_cmd_malformed,
             "jump_command with id < 0, use_action not 0/1 or at_tick out of range", len);
        return;
    }
    pronk_wire_jump_cmd_from_msg(&m, &c);
    fw_queue_command(fw, &c, m.at_tick);
}

/* ---------- host_control ---------- */

void fw_on_host_control(fw_t *fw, const void *data, int len)
{
    pronk_host_control_t m;
    if (len < 0 || pronk_host_control_t_decode(data, 0, len, &m) < 0) {
        warn(fw, ++fw->n_decode_err, "malformed host_control", len);
        return;
    }
    if (m.command == HOST_CONTROL_STOP) fw->stop = 1;
}

/* ---------- watchdog ---------- */

/* Real time, no state: damping for the tick the host should be at now (kp 0, kd damping, the
 * last q_des, no feed-forward). */
static void publish_damping(fw_t *fw, double silent_s)
{
    pk_low_cmd_t cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.tick = fw->last_tick + (int64_t)(silent_s / FW_TICK_S);
    memcpy(cmd.q_des, fw->jump.q_des, sizeof cmd.q_des);
    pk_pd_gains(fw->jump.rb, PK_GAINS_DAMPING, cmd.kp, cmd.kd);
    fw->cmd_len = pronk_wire_encode_low_cmd(&cmd, fw->cmd_buf, (int)sizeof fw->cmd_buf);
    if (fw->cmd_len > 0) fw->publish(fw->publish_ctx, PRONK_CH_LOW_CMD, fw->cmd_buf, fw->cmd_len);
    fw->n_watchdog_cmds++;
}

int fw_poll(fw_t *fw)
{
    double silent;
    int fired;
    if (fw->mode != FW_MODE_REALTIME || fw->last_tick < 0) return 0;
    silent = fw->now() - fw->last_rx;
    if (silent <= fw->watchdog_s) return 0;
    fired = fw->jump.phase != PK_PHASE_DAMPING;
    if (fired) {
        const pk_phase_t was = fw->jump.phase;
        pk_jump_damp(&fw->jump, PK_REASON_WATCHDOG);
        fw_publish_status(fw);
        fprintf(stderr, "pronk_fw: watchdog: no new low_state for %.2f ms after tick %lld in %s -> damping\n",
                silent * 1e3, (long long)fw->last_tick, pk_phase_str(was));
    }
    publish_damping(fw, silent);
    return fired;
}

int fw_poll_ms(const fw_t *fw)
{
    double left_ms;
    if (fw->mode != FW_MODE_REALTIME || fw->last_tick < 0) return FW_POLL_MAX_MS;
    left_ms = (fw->watchdog_s - (fw->now() - fw->last_rx)) * 1e3;
    if (left_ms < 1.0) return 1;
    if (left_ms > FW_POLL_MAX_MS) return FW_POLL_MAX_MS;
    return (int)left_ms + 1;
}
