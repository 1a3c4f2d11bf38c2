/* synth_replay.c - SYNTHETIC replay recording: closes the loop between the firmware core and
 * a deliberately trivial rigid "fake plant", and records the low_state inputs tick by tick
 * (format: tests/timing/replay_format.md, flag PKR_FLAG_SYNTHETIC).
 *
 * THIS IS NOT A ROBOT MODEL.  It exists so that the replay/timing tests have a plausible
 * input sequence that drives the phase machine through stand -> thrust -> flight -> landing
 * -> stand until a recording from the HIL simulator (sim_host) or train/env replaces it.
 * Model:
 *   joints   first order: dq = dq_des + (q_des - q) / TAU_J, |dq| <= dq_max; q += dq dt;
 *            tau_est = clip(kp (q_des - q) + kd (dq_des - dq) + tau_ff, +-tau_max)
 *   stance   base height from the legs (mean foot height in the body frame + foot radius),
 *            vertical velocity/acceleration by finite differences; each foot carries
 *            m (g + a_z) / 4 (>= 0); IMU specific force (0, 0, g + a_z)
 *   lift-off when the controller leaves THRUST: ballistic with the PLANNED lift-off vertical
 *            velocity (the controller's own plan, j.plan.thrust.v_lo - a shortcut, not physics);
 *            feet unloaded, specific force 0
 *   touchdown when the falling base reaches the height the current leg pose gives; feet
 *            loaded with an impact transient m g / 4 (1 + 2 exp(-t / 30 ms)), and the joints
 *            get a deterministic velocity kick
 *   attitude small deterministic roll/pitch wobble and a constant 0.2 rad heading, so the
 *            frame rotations are exercised
 *
 * Command: target (dx, dy, dz) from the command line (default 0.3 0 0).  Mode "auto": offer
 * the compiled-in policy; if the controller rejects its plan (e.g. the random testnet),
 * record the analytic prior action instead (use_action = 1, the train/learn/prior.py formula).
 *
 * Usage: synth_replay OUT.pkr [dx dy dz [policy|action|auto]] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pronk/pk_jump.h"
#include "pronk/pk_kin.h"
#include "pk_replay.h"
#include PK_NET_HEADER

#define TAU_J      0.015f   /* joint tracking time constant [s] */
#define CMD_TICK   200      /* command after 0.2 s of standing */
#define TAIL_TICKS 200      /* keep recording this long after the robot stands again */
#define MAX_TICKS  4000

static const pk_robot_t *rb = &pk_robot_go1;

/* train/learn/prior.py ballistic_prior, DEFAULT_PRIOR, for one target (float). */
static void prior_action(const float tg[6], float a[PK_ACTION_DIM])
{
    const float T_th = 0.6f, r = 0.34f, th = 1.35f, apex_margin = 0.06f, apex_per_m = 0.06f;
    const float yaw_lo_frac = 0.5f, speed_margin = 0.98f;
    float com_h = rb->stand_height + rb->com_offset[2];
    float D_tot = sqrtf(tg[0] * tg[0] + tg[1] * tg[1]);
    float x_lo = r * cosf(th), z_lo = r * sinf(th), z_land = com_h + tg[2];
    float D = D_tot - x_lo > 0.0f ? D_tot - x_lo : 0.0f;
    float h_apex = (z_land > z_lo ? z_land : z_lo) + apex_margin + apex_per_m * D_tot;
    float vz = sqrtf(2.0f * PK_G * (h_apex - z_lo));
    float hd = h_apex - z_land > 1e-6f ? h_apex - z_land : 1e-6f;
    float tf = vz / PK_G + sqrtf(2.0f * hd / PK_G);
    float vh = D / tf, speed = sqrtf(vh * vh + vz * vz), vmax = speed_margin * rb->max_liftoff_speed;
    float yaw_lo = yaw_lo_frac * tg[5];
    int i;
    if (speed > vmax) speed = vmax;
    if (yaw_lo < rb->action_min[7]) yaw_lo = rb->action_min[7];
    if (yaw_lo > rb->action_max[7]) yaw_lo = rb->action_max[7];
    memset(a, 0, sizeof(float) * PK_ACTION_DIM);
    a[PK_A_T_TH] = T_th; a[PK_A_R] = r; a[PK_A_THETA] = th; a[PK_A_RV] = speed;
    a[PK_A_THETA_V] = atan2f(vz, vh); a[PK_A_ROLL] = 0.5f * tg[3]; a[PK_A_PITCH] = 0.5f * tg[4];
    a[PK_A_YAW] = yaw_lo; a[PK_A_DYAW] = (tg[5] - yaw_lo) / tf; a[PK_A_K] = 1.0f; a[PK_A_D] = 0.0f;
    for (i = 0; i < PK_ACTION_DIM; ++i) {
        if (a[i] < rb->action_min[i]) a[i] = rb->action_min[i];
        if (a[i] > rb->action_max[i]) a[i] = rb->action_max[i];
    }
}

typedef struct {
    float q[12], dq[12], tau[12];
    float z, vz, az, z_prev, vz_prev;
    int airborne, landed;
    int64_t tick_td;
} plant_t;

static float legs_height(const float q[12])
{
    float p[3], h = 0.0f;
    int leg;
    for (leg = 0; leg < 4; ++leg) {
        pk_kin_fk(rb, leg, &q[3 * leg], p);
        h += p[2];
    }
    return -h / 4.0f + rb->foot_radius;
}

static void euler_quat(float r, float p, float y, float q[4])
{
    float cr = cosf(0.5f * r), sr = sinf(0.5f * r), cp = cosf(0.5f * p), sp = sinf(0.5f * p);
    float cy = cosf(0.5f * y), sy = sinf(0.5f * y);
    q[0] = cr * cp * cy + sr * sp * sy;
    q[1] = sr * cp * cy - cr * sp * sy;
    q[2] = cr * sp * cy + sr * cp * sy;
    q[3] = cr * cp * sy - sr * sp * cy;
}

static void sense(const plant_t *P, int64_t tick, pk_low_state_t *st)
{
    float t = (float)tick * PK_DT, w1 = 2.0f * PK_PI * 1.3f, w2 = 2.0f * PK_PI * 0.7f;
    float roll = 0.01f * sinf(w1 * t), pitch = 0.015f * sinf(w2 * t), f;
    int leg;
    memset(st, 0, sizeof *st);
    st->tick = tick;
    memcpy(st->q, P->q, sizeof st->q);
    memcpy(st->dq, P->dq, sizeof st->dq);
    memcpy(st->tau_est, P->tau, sizeof st->tau_est);
    euler_quat(roll, pitch, 0.2f, st->quat);
    st->gyro[0] = 0.01f * w1 * cosf(w1 * t);
    st->gyro[1] = 0.015f * w2 * cosf(w2 * t);
    if (P->airborne) {
        f = 0.0f;                                   /* free fall: no specific force */
    } else if (P->landed) {
        float s = (float)(tick - P->tick_td) * PK_DT;
        f = rb->mass * PK_G / 4.0f * (1.0f + 2.0f * expf(-s / 0.03f));
        st->accel[2] = 4.0f * f / rb->mass;
    } else {
        f = rb->mass * (PK_G + P->az) / 4.0f;
        if (f < 0.0f) f = 0.0f;
        st->accel[2] = PK_G + P->az;
    }
    for (leg = 0; leg < 4; ++leg)
        st->foot_force[leg] = f > 0.0f ? f * (1.0f + 0.02f * (float)(leg - 1.5f)) : 0.0f;
}

static void advance(plant_t *P, const pk_low_cmd_t *c, const pk_jump_t *j, int64_t tick)
{
    int k;
    for (k = 0; k < 12; ++k) {
        float dqm = rb->dq_max[k % 3], tm = rb->tau_max[k % 3];
        float dq = c->dq_des[k] + (c->q_des[k] - P->q[k]) / TAU_J, tau;
        if (dq > dqm) dq = dqm;
        if (dq < -dqm) dq = -dqm;
        tau = c->kp[k] * (c->q_des[k] - P->q[k]) + c->kd[k] * (c->dq_des[k] - dq) + c->tau_ff[k];
        P->tau[k] = tau > tm ? tm : (tau < -tm ? -tm : tau);
        P->dq[k] = dq;
        P->q[k] += dq * PK_DT;
    }
    if (!P->airborne && !P->landed && j->phase == PK_PHASE_FLIGHT_RETRACT) {
        P->airborne = 1;
        P->vz = j->plan.thrust.v_lo[2];
    }
    if (P->airborne) {
        P->z += P->vz * PK_DT;
        P->vz -= PK_G * PK_DT;
        if (P->vz < 0.0f && P->z <= legs_height(P->q)) {
            P->airborne = 0;
            P->landed = 1;
            P->tick_td = tick + 1;
            for (k = 0; k < 12; ++k) P->dq[k] += (k % 3 == 2 ? -1.5f : 0.8f);  /* impact kick */
            P->z = legs_height(P->q);
            P->vz = 0.0f;
        }
    } else {
        float z = legs_height(P->q);
        float vz = (z - P->z_prev) / PK_DT;
        P->az = 0.7f * P->az + 0.3f * (vz - P->vz_prev) / PK_DT;   /* smoothed finite difference */
        P->z = z;
        P->z_prev = z;
        P->vz_prev = vz;
        P->vz = vz;
    }
}

static pk_jump_t J, Jtry;
static uint8_t hb[PKR_HEADER_SIZE], sb[PKR_STATE_SIZE];

int main(int argc, char **argv)
{
    pkr_header_t h;
    plant_t P;
    pk_low_state_t st;
    pk_low_cmd_t cmd;
    float tg[6] = { 0.3f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f };
    const char *mode = "auto";
    int64_t tick, stand_tick = -1;
    long pos_hdr;
    FILE *f;
    int k, phases_seen = 0;

    if (argc < 2) { fprintf(stderr, "usage: %s OUT.pkr [dx dy dz [policy|action|auto]]\n", argv[0]); return 2; }
    if (argc >= 5) { tg[0] = strtof(argv[2], 0); tg[1] = strtof(argv[3], 0); tg[2] = strtof(argv[4], 0); }
    if (argc >= 6) mode = argv[5];
    f = fopen(argv[1], "wb");
    if (!f) { perror(argv[1]); return 2; }

    memset(&h, 0, sizeof h);
    h.cmd_tick = CMD_TICK;
    h.flags = PKR_FLAG_SYNTHETIC;
    h.cmd.id = 1;
    h.cmd.target.dx = tg[0]; h.cmd.target.dy = tg[1]; h.cmd.target.dz = tg[2];
    strcpy(h.robot, "go1");
    strcpy(h.source, "synth-fakeplant1");
    pos_hdr = ftell(f);
    fwrite(hb, 1, PKR_HEADER_SIZE, f);                 /* placeholder, rewritten at the end */

    memset(&P, 0, sizeof P);
    memcpy(P.q, rb->q_stand, sizeof P.q);
    P.z = P.z_prev = legs_height(P.q);
    pk_jump_init(&J, rb, &PK_NET);

    for (tick = 0; tick < MAX_TICKS; ++tick) {
        sense(&P, tick, &st);
        pkr_put_state(sb, &st);
        fwrite(sb, 1, PKR_STATE_SIZE, f);
        if (tick == CMD_TICK) {
            pk_result_t r = PK_RESULT_REJECTED;
            if (strcmp(mode, "action") != 0) {
                memcpy(&Jtry, &J, sizeof J);
                h.cmd.use_action = 0;
                r = pk_jump_command(&Jtry, &h.cmd, &st);
                fprintf(stderr, "synth_replay: policy plan %s (%s)\n",
                        r == PK_RESULT_ACCEPTED ? "accepted" : "rejected", pk_reason_str(Jtry.status.reason));
                if (r != PK_RESULT_ACCEPTED && strcmp(mode, "policy") == 0) return 1;
            }
            if (r != PK_RESULT_ACCEPTED) {
                h.cmd.use_action = 1;
                prior_action(tg, h.cmd.action);
            }
            r = pk_jump_command(&J, &h.cmd, &st);
            fprintf(stderr, "synth_replay: command (%s) %s (%s), T = %.3f s\n",
                    h.cmd.use_action ? "prior action" : "policy",
                    r == PK_RESULT_ACCEPTED ? "accepted" : "rejected", pk_reason_str(J.status.reason),
                    (double)J.plan.thrust.T);
            if (r != PK_RESULT_ACCEPTED) return 1;
        }
        pk_jump_tick(&J, &st, &cmd);
        phases_seen |= 1 << (int)J.phase;
        if (tick > CMD_TICK && J.phase == PK_PHASE_STAND && stand_tick < 0) stand_tick = tick;
        if (J.phase == PK_PHASE_DAMPING) { fprintf(stderr, "synth_replay: controller went to damping\n"); return 1; }
        advance(&P, &cmd, &J, tick);
        if (stand_tick >= 0 && tick >= stand_tick + TAIL_TICKS) { ++tick; break; }
    }
    h.n_ticks = (uint32_t)tick;
    pkr_put_header(hb, &h);
    fseek(f, pos_hdr, SEEK_SET);
    fwrite(hb, 1, PKR_HEADER_SIZE, f);
    fclose(f);
    fprintf(stderr, "synth_replay: %u ticks, lift-off tick %lld, apex %lld, touchdown %lld, stand %lld, result %d\n",
            h.n_ticks, (long long)J.status.tick_liftoff, (long long)J.status.tick_apex,
            (long long)J.status.tick_touchdown, (long long)J.status.tick_stand, (int)J.status.result);
    for (k = 0; k <= PK_PHASE_LANDING; ++k)
        if (!(phases_seen & (1 << k))) { fprintf(stderr, "synth_replay: phase %s never reached\n", pk_phase_str((pk_phase_t)k)); return 1; }
    return J.status.result == PK_RESULT_LANDED ? 0 : 1;
}
