/* pke_env.c - libpronk_env.so: batched in-process jump episodes.
 * Each episode = the sim core (pks_*) + the firmware core (pk_jump_*), stepped in lockstep
 * exactly as pronk_sim and pronk_fw do over LCM, minus the transport.  Episodes are spread
 * over worker threads; each episode is self-contained, so results do not depend on the
 * thread count. */
#define _POSIX_C_SOURCE 200809L
#include "pke_env.h"
#include "pke_scene.h"

#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pronk/pk_jump.h"
#include "pronk/pk_kin.h"
#include "pks_sim.h"
#include "fw_policies.h"

/* ---------------- summary fields ---------------- */
#define FIELDS(X) \
    X(result) X(reason) \
    X(ach_x) X(ach_y) X(ach_z) X(ach_roll) X(ach_pitch) X(ach_yaw) \
    X(xy_err) X(pos_err) X(yaw_err) X(orient_err) \
    X(touchdown) X(td_x) X(td_y) X(td_z) X(td_angvel) X(bounce) \
    X(c_qlim) X(c_dqlim) X(c_tau) X(c_fric) X(c_unil) X(c_sing) \
    X(lo_pos_err) X(lo_orient_err) X(lo_vel_err) X(lo_angvel_err) \
    X(nonfoot) X(fall) X(ticks) \
    X(max_torque_ratio) X(max_speed_ratio) X(joint_limit_margin) \
    X(pred_x) X(pred_y) X(t_thrust) X(apex_z) X(excess) X(tick_thrust) X(scale)

enum {
#define X(n) F_##n,
    FIELDS(X)
#undef X
    F_COUNT
};
static const char *const field_names[] = {
#define X(n) #n,
    FIELDS(X)
#undef X
};

int pke_num_fields(void) { return F_COUNT; }
const char *pke_field_name(int i) { return (i >= 0 && i < F_COUNT) ? field_names[i] : NULL; }

#define TRAJ_COLS(X) X(tick) X(x) X(y) X(z) X(roll) X(pitch) X(yaw) \
    X(q0) X(q1) X(q2) X(q3) X(q4) X(q5) X(q6) X(q7) X(q8) X(q9) X(q10) X(q11) \
    X(qd0) X(qd1) X(qd2) X(qd3) X(qd4) X(qd5) X(qd6) X(qd7) X(qd8) X(qd9) X(qd10) X(qd11) \
    X(tau0) X(tau1) X(tau2) X(tau3) X(tau4) X(tau5) X(tau6) X(tau7) X(tau8) X(tau9) X(tau10) X(tau11) \
    X(ff0) X(ff1) X(ff2) X(ff3) X(phase)
enum {
#define X(n) T_##n,
    TRAJ_COLS(X)
#undef X
    T_COUNT
};
static const char *const traj_names[] = {
#define X(n) #n,
    TRAJ_COLS(X)
#undef X
};
int pke_traj_cols(void) { return T_COUNT; }
const char *pke_traj_col_name(int i) { return (i >= 0 && i < T_COUNT) ? traj_names[i] : NULL; }

/* ---------------- pool ---------------- */
struct pke_pool {
    char robot[16];
    char model_dir[512];
    int n_threads;
    float max_shorten;             /* pk_jump_cmd_t.max_shorten of every command (pke_set_max_shorten) */
    pk_robot_t rb_env;             /* the robot's const struct, copied: pke_set_land_min_feet */
    const pk_robot_t *rb;          /* = &rb_env */
    pthread_mutex_t create_lock;   /* MuJoCo's XML compiler is not assumed thread-safe */
};

pke_pool_t *pke_create(const char *robot, const char *model_dir, int n_threads, char *err, int errlen)
{
    pke_pool_t *p;
    pks_config_t cfg;
    pks_sim_t *s;
    if (!robot || (strcmp(robot, "go1") && strcmp(robot, "aliengo"))) {
        snprintf(err, (size_t)errlen, "unknown robot '%s' (go1, aliengo)", robot ? robot : "(null)");
        return NULL;
    }
    p = (pke_pool_t *)calloc(1, sizeof *p);
    if (!p) { snprintf(err, (size_t)errlen, "out of memory"); return NULL; }
    snprintf(p->robot, sizeof p->robot, "%s", robot);
    snprintf(p->model_dir, sizeof p->model_dir, "%s", model_dir ? model_dir : "sim_host/models");
    p->n_threads = n_threads < 1 ? 1 : (n_threads > 64 ? 64 : n_threads);
    p->rb_env = *pke_robot(robot);
    p->rb = &p->rb_env;
    pthread_mutex_init(&p->create_lock, NULL);
    /* fail early on a missing model */
    pks_config_default(&cfg);
    cfg.robot = p->robot;
    cfg.model_dir = p->model_dir;
    s = pks_create(&cfg, err, errlen);
    if (!s) { pthread_mutex_destroy(&p->create_lock); free(p); return NULL; }
    pks_destroy(s);
    return p;
}

void pke_destroy(pke_pool_t *p)
{
    if (!p) return;
    pthread_mutex_destroy(&p->create_lock);
    free(p);
}

/* ---------------- one episode ---------------- */
static double wrap_pi(double a)
{
    while (a > M_PI) a -= 2.0 * M_PI;
    while (a < -M_PI) a += 2.0 * M_PI;
    return a;
}

static void quat_to_rpy(const double q[4], double rpy[3])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    rpy[0] = atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
    {
        double s = 2.0 * (w * y - z * x);
        rpy[1] = s >= 1.0 ? M_PI / 2 : (s <= -1.0 ? -M_PI / 2 : asin(s));
    }
    rpy[2] = atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

static void rot_zyx(double r, double p, double y, double R[3][3])
{
    double cr = cos(r), sr = sin(r), cp = cos(p), sp = sin(p), cy = cos(y), sy = sin(y);
    R[0][0] = cy * cp; R[0][1] = cy * sp * sr - sy * cr; R[0][2] = cy * sp * cr + sy * sr;
    R[1][0] = sy * cp; R[1][1] = sy * sp * sr + cy * cr; R[1][2] = sy * sp * cr - cy * sr;
    R[2][0] = -sp;     R[2][1] = cp * sr;                R[2][2] = cp * cr;
}

/* Rotation angle between two ZYX attitudes. */
static double orient_angle(const double a[3], const double b[3])
{
    double Ra[3][3], Rb[3][3], tr = 0.0, c;
    int i, k;
    rot_zyx(a[0], a[1], a[2], Ra);
    rot_zyx(b[0], b[1], b[2], Rb);
    for (i = 0; i < 3; ++i)
        for (k = 0; k < 3; ++k) tr += Ra[k][i] * Rb[k][i];
    c = 0.5 * (tr - 1.0);
    c = c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c);
    return acos(c);
}

typedef struct {
    const float *target, *action;
    int action_mode;
    float raw_clip;
    int max_ticks;
    float *rows;
    int max_rows;
    int rows_written;
} episode_io_t;

#define SETTLE_TICKS 600      /* firmware stands this long before the command (0.6 s > 0.5 s boot blend) */
#define AFTER_STAND_TICKS 200 /* keep measuring after the firmware reports "standing" */
#define SOFT_LIMIT 0.9        /* soft joint-limit factor for the position cost (reference) */
#define MU 0.8                /* friction-cone cost coefficient */

/* Per-worker cache: a flat-ground sim settled once (firmware standing for SETTLE_TICKS) and
 * the firmware state at that tick; flat episodes restart from it (pks_reset + struct copy),
 * which is bit-identical to settling again (the HIL test compares against a fresh LCM run). */
typedef struct {
    pks_sim_t *flat;
    pk_jump_t settled;
    int settle_nonfoot;
} thread_ctx_t;

static void ctx_free(pke_pool_t *p, thread_ctx_t *c)
{
    if (!c || !c->flat) return;
    pthread_mutex_lock(&p->create_lock);
    pks_destroy(c->flat);
    pthread_mutex_unlock(&p->create_lock);
    c->flat = NULL;
}

static void run_episode(pke_pool_t *p, episode_io_t *io, float *out, thread_ctx_t *ctx)
{
    const pk_robot_t *rb = p->rb;
    pke_scene_t sc;
    pks_config_t cfg;
    pks_sim_t *sim;
    pks_truth_t gt, gt0;
    pk_low_state_t st;
    pk_low_cmd_t cmd;
    pk_jump_t *j;
    pk_jump_cmd_t jc;
    char err[256];
    double start_rpy[3], start_foot_z = 0.0, c_yaw, s_yaw;
    double td_xy[2] = { 0, 0 };
    int k, leg, commanded = 0, stand_tick = -1, total, tick, prev_phase = PK_PHASE_STAND;
    int nonfoot = 0, fall = 0, touchdown = 0, rejected = 0, tick0 = 0, cached = 0;
    double max_tau = 0.0, max_dq = 0.0, min_margin = 1e9, rpy_t[3], R_t[3][3];
    const float *tg = io->target;

    memset(out, 0, sizeof(float) * F_COUNT);
    out[F_joint_limit_margin] = 0.0f;
    out[F_scale] = 1.0f;
    if (!pke_scene_for_target(rb, tg, &sc)) {   /* no static terrain for it: not flown */
        out[F_result] = 1;
        out[F_reason] = (float)PKE_REASON_NO_SCENE;
        return;
    }
    j = (pk_jump_t *)calloc(1, sizeof *j);
    if (!j) { out[F_result] = 2; return; }

    pks_config_default(&cfg);
    cfg.robot = p->robot;
    cfg.model_dir = p->model_dir;
    cfg.scene = (pks_scene_t)sc.scene;
    if (sc.scene != PKS_SCENE_FLAT) {
        cfg.platform_h = sc.h;
        cfg.platform_xy[0] = sc.xy[0];
        cfg.platform_xy[1] = sc.xy[1];
        cfg.platform_yaw = sc.yaw;
        cfg.platform_size[0] = sc.size[0];
        cfg.platform_size[1] = sc.size[1];
    }
    cfg.settle_ticks = 0;
    if (ctx && sc.scene == PKS_SCENE_FLAT && ctx->flat) {
        sim = ctx->flat;
        pks_reset(sim);
        memcpy(j, &ctx->settled, sizeof *j);
        tick0 = SETTLE_TICKS;
        nonfoot = ctx->settle_nonfoot;
        cached = 1;
    } else {
        pthread_mutex_lock(&p->create_lock);
        sim = pks_create(&cfg, err, (int)sizeof err);
        pthread_mutex_unlock(&p->create_lock);
        if (!sim) { fprintf(stderr, "pke: %s\n", err); out[F_result] = 2; free(j); return; }
        pk_jump_init(j, rb, NULL);
        if (ctx && sc.scene == PKS_SCENE_FLAT) {   /* settle once, keep it for this worker */
            for (tick = 0; tick < SETTLE_TICKS; ++tick) {
                pks_low_state(sim, &st);
                pk_jump_step(j, &st, &cmd);
                pks_step(sim, &cmd);
                pks_truth(sim, &gt);
                if (gt.nonfoot_contact) nonfoot = 1;
            }
            pks_snapshot(sim);
            memcpy(&ctx->settled, j, sizeof *j);
            ctx->settle_nonfoot = nonfoot;
            ctx->flat = sim;
            tick0 = SETTLE_TICKS;
            cached = 1;
        }
    }
    j->net = io->action_mode == 2 ? fw_policy_default() : NULL;
    memset(&jc, 0, sizeof jc);
    jc.id = 1;
    jc.max_shorten = p->max_shorten;
    jc.target.dx = tg[0]; jc.target.dy = tg[1]; jc.target.dz = tg[2];
    jc.target.droll = tg[3]; jc.target.dpitch = tg[4]; jc.target.dyaw = tg[5];
    if (io->action_mode == 0) {
        jc.use_action = 1;
        pk_policy_scale(rb, io->action, io->raw_clip, jc.action);
    } else if (io->action_mode == 1) {
        jc.use_action = 1;
        memcpy(jc.action, io->action, sizeof jc.action);
    }

    total = SETTLE_TICKS + io->max_ticks;
    for (tick = tick0; tick < total; ++tick) {
        pks_low_state(sim, &st);
        if (tick == SETTLE_TICKS) {
            pks_truth(sim, &gt0);
            quat_to_rpy(gt0.base_quat, start_rpy);
            for (leg = 0; leg < PK_NUM_LEGS; ++leg) start_foot_z += gt0.foot_pos[leg][2] / PK_NUM_LEGS;
            commanded = 1;
            if (pk_jump_command(j, &jc, &st) == PK_RESULT_REJECTED) { rejected = 1; }
            out[F_reason] = (float)j->status.reason;
            out[F_excess] = j->status.excess;
            out[F_pred_x] = j->status.landing_pos[0];
            out[F_pred_y] = j->status.landing_pos[1];
            out[F_t_thrust] = j->status.t_liftoff;
            out[F_apex_z] = j->status.apex_height;
            out[F_scale] = j->status.scale;
            if (rejected) break;
        }
        pk_jump_step(j, &st, &cmd);
        if (commanded && j->status.result == PK_RESULT_REJECTED) {   /* predictive check failed */
            rejected = 1;
            out[F_reason] = (float)j->status.reason;
            out[F_excess] = j->status.excess;
            break;
        }
        if (commanded && j->phase == PK_PHASE_THRUST && out[F_tick_thrust] == 0.0f) {
            out[F_tick_thrust] = (float)(tick - SETTLE_TICKS);
            out[F_pred_x] = j->status.landing_pos[0];    /* the plan flown (shortened or not) */
            out[F_pred_y] = j->status.landing_pos[1];
            out[F_t_thrust] = j->status.t_liftoff;
            out[F_apex_z] = j->status.apex_height;
            out[F_scale] = j->status.scale;
        }
        pks_step(sim, &cmd);
        pks_truth(sim, &gt);
        quat_to_rpy(gt.base_quat, rpy_t);              /* base attitude of this tick, once */
        rot_zyx(rpy_t[0], rpy_t[1], rpy_t[2], R_t);

        if (io->rows && io->rows_written < io->max_rows) {
            float *r = io->rows + (size_t)io->rows_written * T_COUNT;
            const double *rpy = rpy_t;
            r[T_tick] = (float)tick;
            for (k = 0; k < 3; ++k) { r[T_x + k] = (float)gt.base_pos[k]; r[T_roll + k] = (float)rpy[k]; }
            for (k = 0; k < 12; ++k) {
                r[T_q0 + k] = st.q[k];
                r[T_qd0 + k] = cmd.q_des[k];
                r[T_tau0 + k] = (float)gt.tau[k];
            }
            for (k = 0; k < 4; ++k) r[T_ff0 + k] = st.foot_force[k];
            r[T_phase] = (float)j->phase;
            io->rows_written++;
        }
        if (gt.nonfoot_contact) nonfoot = 1;
        if (!commanded) continue;

        /* ---- constraint bookkeeping ---- */
        for (k = 0; k < PK_NUM_JOINTS; ++k) {
            int jt = k % 3;
            double tr = fabs(gt.tau[k]) / rb->tau_max[jt], sr = fabs(st.dq[k]) / rb->dq_max[jt];
            double m = fmin(st.q[k] - rb->q_min[jt], rb->q_max[jt] - st.q[k]);
            if (tr > max_tau) max_tau = tr;
            if (sr > max_dq) max_dq = sr;
            if (m < min_margin) min_margin = m;
        }
        if (j->phase == PK_PHASE_THRUST) {
            double cy = cos(-start_rpy[2]), sy = sin(-start_rpy[2]);
            double bx = gt.base_pos[0] - gt0.base_pos[0], by = gt.base_pos[1] - gt0.base_pos[1];
            double hx = cy * bx - sy * by, hy = sy * bx + cy * by;
            double hz = gt.base_pos[2] - (start_foot_z - rb->foot_radius);
            for (k = 0; k < PK_NUM_JOINTS; ++k) {
                int jt = k % 3;
                double mid = 0.5 * (rb->q_min[jt] + rb->q_max[jt]), half = 0.5 * SOFT_LIMIT * (rb->q_max[jt] - rb->q_min[jt]);
                double ex = fabs(st.q[k] - mid) - half, ev = fabs(st.dq[k]) - rb->dq_max[jt];
                if (ex > 0) out[F_c_qlim] += (float)ex;
                if (ev > 0) out[F_c_dqlim] += (float)(ev > 1.0 ? 1.0 : ev);
                out[F_c_tau] += (float)gt.tau_clip[k];
            }
            for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
                /* contact force estimated from the applied torque: f_body = -J^-T tau */
                float J[3][3], f[3], tau3[3];
                double fw[3], fxy;
                int a;
                for (a = 0; a < 3; ++a) tau3[a] = (float)gt.tau[3 * leg + a];
                pk_kin_jacobian(rb, leg, &st.q[3 * leg], J);
                if (pke_solve3_transposed(J, tau3, f) == 0) {
                    for (a = 0; a < 3; ++a) fw[a] = -(R_t[a][0] * f[0] + R_t[a][1] * f[1] + R_t[a][2] * f[2]);
                    fxy = sqrt(fw[0] * fw[0] + fw[1] * fw[1]);
                    if (fxy - MU * fw[2] > 0) out[F_c_fric] += (float)(fxy - MU * fw[2]);
                    if (fw[2] < 0) out[F_c_unil] += (float)(-fw[2]);
                }
            }
            {
                double s = 0.0;
                if (fabs(hx) > rb->ws_xy_max) s += fabs(hx) - rb->ws_xy_max;
                if (fabs(hy) > rb->ws_xy_max) s += fabs(hy) - rb->ws_xy_max;
                if (hz < rb->ws_z_min) s += rb->ws_z_min - hz;
                if (hz > rb->ws_z_max) s += hz - rb->ws_z_max;
                out[F_c_sing] += (float)s;
            }
        }
        if (prev_phase == PK_PHASE_THRUST && j->phase != PK_PHASE_THRUST) {
            /* lift-off tracking errors vs the plan, stance frame (origin below the start CoM) */
            double c = cos(-start_rpy[2]), s = sin(-start_rpy[2]), d[3], v[3], rpy[3], e2[3], dp[3];
            double ex = 0, ev = 0, ew = 0;
            d[0] = gt.com_pos[0] - gt0.com_pos[0]; d[1] = gt.com_pos[1] - gt0.com_pos[1];
            d[2] = gt.com_pos[2] - (start_foot_z - rb->foot_radius);
            v[0] = c * gt.com_vel[0] - s * gt.com_vel[1]; v[1] = s * gt.com_vel[0] + c * gt.com_vel[1]; v[2] = gt.com_vel[2];
            dp[0] = c * d[0] - s * d[1]; dp[1] = s * d[0] + c * d[1]; dp[2] = d[2];
            for (k = 0; k < 3; ++k) {
                ex += pow(dp[k] - j->plan.thrust.c_lo[k], 2);
                ev += pow(v[k] - j->plan.thrust.v_lo[k], 2);
            }
            quat_to_rpy(gt.base_quat, rpy);
            rpy[2] = wrap_pi(rpy[2] - start_rpy[2]);
            for (k = 0; k < 3; ++k) e2[k] = j->plan.thrust.phi_lo[k];
            for (k = 0; k < 3; ++k) ew += pow(gt.base_ang_vel[k] - j->plan.thrust.dphi_lo[k], 2);
            out[F_lo_pos_err] = (float)sqrt(ex);
            out[F_lo_vel_err] = (float)sqrt(ev);
            out[F_lo_orient_err] = (float)orient_angle(rpy, e2);
            out[F_lo_angvel_err] = (float)sqrt(ew);
        }
        if (!touchdown && j->phase == PK_PHASE_LANDING) {
            double c = cos(-start_rpy[2]), s = sin(-start_rpy[2]);
            double bx = gt.base_pos[0] - gt0.base_pos[0], by = gt.base_pos[1] - gt0.base_pos[1];
            touchdown = 1;
            td_xy[0] = gt.base_pos[0]; td_xy[1] = gt.base_pos[1];
            out[F_touchdown] = 1;
            out[F_td_x] = (float)(c * bx - s * by);
            out[F_td_y] = (float)(s * bx + c * by);
            out[F_td_z] = (float)(gt.base_pos[2] - gt0.base_pos[2]);
            out[F_td_angvel] = (float)sqrt(gt.base_ang_vel[0] * gt.base_ang_vel[0] + gt.base_ang_vel[1] * gt.base_ang_vel[1]
                                           + gt.base_ang_vel[2] * gt.base_ang_vel[2]);
        }
        prev_phase = j->phase;
        if (fabs(rpy_t[0]) > 1.0 || fabs(rpy_t[1]) > 1.0 || j->phase == PK_PHASE_DAMPING) fall = 1;
        if (nonfoot || fall) break;
        if (j->status.result == PK_RESULT_LANDED && stand_tick < 0) stand_tick = tick;
        if (stand_tick >= 0 && tick - stand_tick >= AFTER_STAND_TICKS) break;
    }

    /* ---- final state, start heading frame ---- */
    pks_truth(sim, &gt);
    c_yaw = cos(-start_rpy[2]);
    s_yaw = sin(-start_rpy[2]);
    if (commanded && !rejected) {
        double bx = gt.base_pos[0] - gt0.base_pos[0], by = gt.base_pos[1] - gt0.base_pos[1];
        double rpy[3], foot_z = 0.0, ach[3], tgo[3], ex, ey, ez;
        quat_to_rpy(gt.base_quat, rpy);
        for (leg = 0; leg < PK_NUM_LEGS; ++leg) foot_z += gt.foot_pos[leg][2] / PK_NUM_LEGS;
        out[F_ach_x] = (float)(c_yaw * bx - s_yaw * by);
        out[F_ach_y] = (float)(s_yaw * bx + c_yaw * by);
        out[F_ach_z] = (float)(foot_z - start_foot_z);
        out[F_ach_roll] = (float)rpy[0];
        out[F_ach_pitch] = (float)rpy[1];
        out[F_ach_yaw] = (float)wrap_pi(rpy[2] - start_rpy[2]);
        ex = out[F_ach_x] - tg[0]; ey = out[F_ach_y] - tg[1]; ez = out[F_ach_z] - tg[2];
        out[F_xy_err] = (float)sqrt(ex * ex + ey * ey);
        out[F_pos_err] = (float)sqrt(ex * ex + ey * ey + ez * ez);
        out[F_yaw_err] = (float)fabs(wrap_pi(out[F_ach_yaw] - tg[5]));
        ach[0] = out[F_ach_roll]; ach[1] = out[F_ach_pitch]; ach[2] = out[F_ach_yaw];
        tgo[0] = tg[3]; tgo[1] = tg[4]; tgo[2] = tg[5];
        out[F_orient_err] = (float)orient_angle(ach, tgo);
        if (touchdown) out[F_bounce] = (float)hypot(gt.base_pos[0] - td_xy[0], gt.base_pos[1] - td_xy[1]);
    }
    out[F_nonfoot] = (float)nonfoot;
    out[F_fall] = (float)fall;
    out[F_ticks] = (float)(tick - SETTLE_TICKS);
    out[F_max_torque_ratio] = (float)max_tau;
    out[F_max_speed_ratio] = (float)max_dq;
    out[F_joint_limit_margin] = (float)(min_margin > 1e8 ? 0.0 : min_margin);
    if (rejected)     /* nothing flown (the standing ticks of a check that refused do not count) */
        out[F_max_torque_ratio] = out[F_max_speed_ratio] = out[F_joint_limit_margin] = 0.0f;
    if (rejected) out[F_result] = 1;
    else if (nonfoot || fall) out[F_result] = 2;
    else if (!touchdown || j->status.result != PK_RESULT_LANDED) out[F_result] = 3;
    else out[F_result] = 0;

    if (!cached) {
        pthread_mutex_lock(&p->create_lock);
        pks_destroy(sim);
        pthread_mutex_unlock(&p->create_lock);
    }
    free(j);
}

/* ---------------- batch ---------------- */
typedef struct {
    pke_pool_t *p;
    int n;
    const float *targets, *actions;
    int action_mode;
    float raw_clip;
    int max_ticks;
    float *out;
    int next;
    pthread_mutex_t lock;
} batch_t;

static void *worker(void *arg)
{
    batch_t *b = (batch_t *)arg;
    thread_ctx_t ctx;
    memset(&ctx, 0, sizeof ctx);
    for (;;) {
        int i;
        episode_io_t io;
        pthread_mutex_lock(&b->lock);
        i = b->next++;
        pthread_mutex_unlock(&b->lock);
        if (i >= b->n) break;
        memset(&io, 0, sizeof io);
        io.target = b->targets + 6 * i;
        io.action = b->actions ? b->actions + PK_ACTION_DIM * i : NULL;
        io.action_mode = b->action_mode;
        io.raw_clip = b->raw_clip;
        io.max_ticks = b->max_ticks;
        run_episode(b->p, &io, b->out + (size_t)F_COUNT * i, &ctx);
    }
    ctx_free(b->p, &ctx);
    return NULL;
}

int pke_set_max_shorten(pke_pool_t *p, float max_shorten)
{
    if (!p || !(max_shorten >= 0.0f && max_shorten <= PK_SHORTEN_MAX)) return -1;
    p->max_shorten = max_shorten;
    return 0;
}

int pke_set_land_min_feet(pke_pool_t *p, int n)
{
    if (!p || n < 0 || n == 1 || n > PK_NUM_LEGS) return -1;
    p->rb_env.land_min_feet = n ? n : pke_robot(p->robot)->land_min_feet;
    return 0;
}

int pke_run(pke_pool_t *p, int n, const float *targets, const float *actions, int action_mode,
            float raw_clip, int max_ticks, float *out)
{
    batch_t b;
    pthread_t th[64];
    int i, nt;
    if (!p || n < 0 || !targets || !out || (action_mode != 2 && !actions) || action_mode < 0 || action_mode > 2)
        return -1;
    if (action_mode == 2 && !fw_policy_default()) return -2;
    memset(&b, 0, sizeof b);
    b.p = p; b.n = n; b.targets = targets; b.actions = actions; b.action_mode = action_mode;
    b.raw_clip = raw_clip; b.max_ticks = max_ticks > 0 ? max_ticks : 2000; b.out = out;
    pthread_mutex_init(&b.lock, NULL);
    nt = p->n_threads < n ? p->n_threads : n;
    if (nt <= 1) worker(&b);
    else {
        for (i = 0; i < nt; ++i) pthread_create(&th[i], NULL, worker, &b);
        for (i = 0; i < nt; ++i) pthread_join(th[i], NULL);
    }
    pthread_mutex_destroy(&b.lock);
    return 0;
}

int pke_run_traj(pke_pool_t *p, const float target[6], const float action[13], int action_mode,
                 float raw_clip, int max_ticks, float *rows, int max_rows, float *summary)
{
    episode_io_t io;
    if (!p || !target || !summary || (action_mode != 2 && !action)) return -1;
    memset(&io, 0, sizeof io);
    io.target = target;
    io.action = action;
    io.action_mode = action_mode;
    io.raw_clip = raw_clip;
    io.max_ticks = max_ticks > 0 ? max_ticks : 2000;
    io.rows = rows;
    io.max_rows = max_rows;
    run_episode(p, &io, summary, NULL);   /* fresh settle: rows include the standing phase */
    return io.rows_written;
}
