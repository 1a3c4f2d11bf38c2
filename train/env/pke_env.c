/* pke_env.c - libpronk_env.so: batched in-process jump episodes.
 * Each episode = the sim core (pks_*) + the firmware core (pk_jump_*), stepped in lockstep
 * exactly as pronk_sim and pronk_fw do over LCM, minus the transport.  Episodes are spread
 * over worker threads; each episode is self-contained, so results do not depend on the
 * thread count. */
#define _POSIX_C_SOURCE 200809L
#include "pke_env.h"
#include "pke_scene.h"
#include "pke_score.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pronk/pk_jump.h"
#include "pronk/pk_kin.h"
#include "pks_sim.h"

#define PK_ROBOT_MAX_COUNT 16 /* longest numeric robot-struct field, in scalars (action_min: 13) */
#include "fw_policies.h"

/* ---------------- summary fields (PKE_SUMMARY_FIELDS, pke_score.h) ---------------- */
static const char *const field_names[] = {
#define X(n) #n,
    PKE_SUMMARY_FIELDS(X)
#undef X
};

int pke_num_fields(void) { return PKE_F_COUNT; }
const char *pke_field_name(int i) { return (i >= 0 && i < PKE_F_COUNT) ? field_names[i] : NULL; }

#define TRAJ_COLS(X) \
    X(tick) \
    X(x) \
    X(y) \
    X(z) \
    X(roll) \
    X(pitch) \
    X(yaw) \
    X(q0) \
    X(q1) \
    X(q2) \
    X(q3) \
    X(q4) \
    X(q5) \
    X(q6) \
    X(q7) \
    X(q8) \
    X(q9) \
    X(q10) \
    X(q11) \
    X(qd0) \
    X(qd1) \
    X(qd2) \
    X(qd3) \
    X(qd4) \
    X(qd5) \
    X(qd6) \
    X(qd7) \
    X(qd8) \
    X(qd9) \
    X(qd10) \
    X(qd11) \
    X(tau0) \
    X(tau1) \
    X(tau2) \
    X(tau3) \
    X(tau4) \
    X(tau5) \
    X(tau6) \
    X(tau7) \
    X(tau8) \
    X(tau9) \
    X(tau10) \
    X(tau11) \
    X(ff0) \
    X(ff1) \
    X(ff2) \
    X(ff3) \
    X(phase) \
    X(dq0) \
    X(dq1) \
    X(dq2) \
    X(dq3) \
    X(dq4) \
    X(dq5) \
    X(dq6) \
    X(dq7) \
    X(dq8) \
    X(dq9) \
    X(dq10) \
    X(dq11)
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
    int check;                     /* 0: pk_jump_t.unchecked for every command (pke_set_check) */
    pks_perturb_t perturb;         /* the sim core's robot that is not the model (pke_set_perturbation) */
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
    if (!p) {
        snprintf(err, (size_t)errlen, "out of memory");
        return NULL;
    }
    snprintf(p->robot, sizeof p->robot, "%s", robot);
    snprintf(p->model_dir, sizeof p->model_dir, "%s", model_dir ? model_dir : "sim_host/models");
    p->n_threads = n_threads < 1 ? 1 : (n_threads > 64 ? 64 : n_threads);
    p->rb_env = *pke_robot(robot);
    p->rb = &p->rb_env;
    p->check = 1;
    pks_perturb_default(&p->perturb);
    pthread_mutex_init(&p->create_lock, NULL);
    /* fail early on a missing model */
    pks_config_default(&cfg);
    cfg.robot = p->robot;
    cfg.model_dir = p->model_dir;
    s = pks_create(&cfg, err, errlen);
    if (!s) {
        pthread_mutex_destroy(&p->create_lock);
        free(p);
        return NULL;
    }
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
typedef struct {
    const float *target, *action;
    int action_mode;
    float raw_clip;
    int max_ticks;
    float *rows;
    int max_rows;
    int rows_written;
} episode_io_t;

#define SETTLE_TICKS PKE_SETTLE_TICKS
#define SOFT_LIMIT   0.9        /* soft joint-limit factor for the position cost (reference) */
#define MU           0.8                /* friction-cone cost coefficient */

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

/* The state of one running episode. */
typedef struct {
    pke_pool_t *p;
    const pk_robot_t *rb;
    episode_io_t *io;
    float *out;                     /* summary row (PKE_F_*) */
    thread_ctx_t *ctx;              /* NULL: fresh settle, no cache */
    pks_sim_t *sim;
    pk_jump_t *j;
    pk_jump_cmd_t jc;
    pks_truth_t gt, gt0;            /* this tick after the step; the command tick before it */
    pk_low_state_t st;
    pk_low_cmd_t cmd;
    pke_start_t s0;                 /* start pose (gt0) */
    pke_limits_t lim;
    double rpy_t[3], R_t[3][3];     /* base attitude of this tick */
    double td_xy[2];                /* base xy at touchdown, world */
    int tick, tick0, cached;
    int commanded, rejected, stand_tick, prev_phase, nonfoot, fall, touchdown;
} episode_t;

static void scene_config(const pke_pool_t *p, const pke_scene_t *sc, pks_config_t *cfg)
{
    pks_config_default(cfg);
    cfg->robot = p->robot;
    cfg->model_dir = p->model_dir;
    cfg->scene = (pks_scene_t)sc->scene;
    cfg->perturb = p->perturb;
    if (sc->scene != PKS_SCENE_FLAT) {
        cfg->platform_h = sc->h;
        cfg->platform_xy[0] = sc->xy[0];
        cfg->platform_xy[1] = sc->xy[1];
        cfg->platform_yaw = sc->yaw;
        cfg->platform_size[0] = sc->size[0];
        cfg->platform_size[1] = sc->size[1];
    }
    cfg->settle_ticks = 0;
}

/* Stand the firmware for SETTLE_TICKS on the flat sim and keep that state for this worker. */
static void settle_flat(episode_t *e)
{
    int tick;
    for (tick = 0; tick < SETTLE_TICKS; ++tick) {
        pks_low_state(e->sim, &e->st);
        pk_jump_tick(e->j, &e->st, &e->cmd);
        pks_step(e->sim, &e->cmd);
        pks_truth(e->sim, &e->gt);
        if (e->gt.nonfoot_contact) e->nonfoot = 1;
    }
    pks_snapshot(e->sim);
    memcpy(&e->ctx->settled, e->j, sizeof *e->j);
    e->ctx->settle_nonfoot = e->nonfoot;
    e->ctx->flat = e->sim;
    e->tick0 = SETTLE_TICKS;
    e->cached = 1;
}

/* The sim and the firmware at the episode's first tick: the worker's settled flat state, or a
 * fresh sim for the scene.  Returns 0, or -1 when the sim cannot be made. */
static int episode_start(episode_t *e, const pke_scene_t *sc)
{
    pks_config_t cfg;
    char err[256];
    scene_config(e->p, sc, &cfg);
    if (e->ctx && sc->scene == PKS_SCENE_FLAT && e->ctx->flat) {
        e->sim = e->ctx->flat;
        pks_reset(e->sim);
        memcpy(e->j, &e->ctx->settled, sizeof *e->j);
        e->tick0 = SETTLE_TICKS;
        e->nonfoot = e->ctx->settle_nonfoot;
        e->cached = 1;
        return 0;
    }
    pthread_mutex_lock(&e->p->create_lock);
    e->sim = pks_create(&cfg, err, (int)sizeof err);
    pthread_mutex_unlock(&e->p->create_lock);
    if (!e->sim) {
        fprintf(stderr, "pke: %s\n", err);
        return -1;
    }
    pk_jump_init(e->j, e->rb, NULL);
    if (e->ctx && sc->scene == PKS_SCENE_FLAT) settle_flat(e);
    return 0;
}

static void make_command(episode_t *e)
{
    const float *tg = e->io->target;
    pk_jump_cmd_t *jc = &e->jc;
    e->j->net = e->io->action_mode == 2 ? fw_policy_default() : NULL;
    e->j->unchecked = !e->p->check;
    memset(jc, 0, sizeof *jc);
    jc->id = 1;
    jc->max_shorten = e->p->max_shorten;
    jc->target.dx = tg[0];
    jc->target.dy = tg[1];
    jc->target.dz = tg[2];
    jc->target.droll = tg[3];
    jc->target.dpitch = tg[4];
    jc->target.dyaw = tg[5];
    if (e->io->action_mode == 0) {
        jc->use_action = 1;
        pk_policy_scale(e->rb, e->io->action, e->io->raw_clip, jc->action);
    } else if (e->io->action_mode == 1) {
        jc->use_action = 1;
        memcpy(jc->action, e->io->action, sizeof jc->action);
    }
}

/* The plan the status reports: ballistic prediction, thrust duration, apex, scale. */
static void book_plan(episode_t *e)
{
    const pk_jump_status_t *s = &e->j->status;
    e->out[PKE_F_pred_x] = s->landing_pos[0];
    e->out[PKE_F_pred_y] = s->landing_pos[1];
    e->out[PKE_F_t_thrust] = s->t_liftoff;
    e->out[PKE_F_apex_z] = s->apex_height;
    e->out[PKE_F_scale] = s->scale;
}

/* At SETTLE_TICKS: the start pose, then the command. */
static void command_tick(episode_t *e)
{
    pks_truth(e->sim, &e->gt0);
    pke_start_pose(&e->s0, e->gt0.base_pos, e->gt0.base_quat, e->gt0.foot_pos);
    e->commanded = 1;
    if (pk_jump_command(e->j, &e->jc, &e->st) == PK_RESULT_REJECTED) e->rejected = 1;
    e->out[PKE_F_reason] = (float)e->j->status.reason;
    e->out[PKE_F_excess] = e->j->status.excess;
    book_plan(e);
}

static void record_row(episode_t *e)
{
    episode_io_t *io = e->io;
    float *r;
    int k;
    if (!io->rows || io->rows_written >= io->max_rows) return;
    r = io->rows + (size_t)io->rows_written * T_COUNT;
    r[T_tick] = (float)e->tick;
    for (k = 0; k < 3; ++k) {
        r[T_x + k] = (float)e->gt.base_pos[k];
        r[T_roll + k] = (float)e->rpy_t[k];
    }
    for (k = 0; k < 12; ++k) {
        r[T_q0 + k] = e->st.q[k];
        r[T_qd0 + k] = e->cmd.q_des[k];
        r[T_dq0 + k] = e->st.dq[k];
        r[T_tau0 + k] = (float)e->gt.tau[k];
    }
    for (k = 0; k < 4; ++k) r[T_ff0 + k] = e->st.foot_force[k];
    r[T_phase] = (float)e->j->phase;
    io->rows_written++;
}

/* Path costs of one thrust tick: soft joint limits, speed limits, torque clipping. */
static void cost_joints(episode_t *e)
{
    const pk_robot_t *rb = e->rb;
    int k;
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        int jt = k % 3;
        double mid = 0.5 * (rb->q_min[jt] + rb->q_max[jt]),
               half = 0.5 * SOFT_LIMIT * (rb->q_max[jt] - rb->q_min[jt]);
        double ex = fabs(e->st.q[k] - mid) - half, ev = fabs(e->st.dq[k]) - rb->dq_max[jt];
        if (ex > 0) e->out[PKE_F_c_qlim] += (float)ex;
        if (ev > 0) e->out[PKE_F_c_dqlim] += (float)(ev > 1.0 ? 1.0 : ev);
        e->out[PKE_F_c_tau] += (float)e->gt.tau_clip[k];
    }
}

/* Friction-cone and unilaterality costs of the contact forces estimated from the applied
 * torque: f_body = -J^-T tau, rotated to the world. */
static void cost_contacts(episode_t *e)
{
    int leg, a;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        float J[3][3], f[3], tau3[3];
        double fw[3], fxy;
        for (a = 0; a < 3; ++a) tau3[a] = (float)e->gt.tau[3 * leg + a];
        pk_kin_jacobian(e->rb, leg, &e->st.q[3 * leg], J);
        if (pke_solve3_transposed(J, tau3, f) != 0) continue;
        for (a = 0; a < 3; ++a) fw[a] = -(e->R_t[a][0] * f[0] + e->R_t[a][1] * f[1] + e->R_t[a][2] * f[2]);
        fxy = sqrt(fw[0] * fw[0] + fw[1] * fw[1]);
        if (fxy - MU * fw[2] > 0) e->out[PKE_F_c_fric] += (float)(fxy - MU * fw[2]);
        if (fw[2] < 0) e->out[PKE_F_c_unil] += (float)(-fw[2]);
    }
}

/* Singularity-box cost: the base outside the thrust workspace (start heading frame). */
static void cost_workspace(episode_t *e)
{
    const pk_robot_t *rb = e->rb;
    double h[2], hz = e->gt.base_pos[2] - (e->s0.foot_z - rb->foot_radius), s = 0.0;
    pke_heading_xy(&e->s0, e->gt.base_pos, h);
    if (fabs(h[0]) > rb->ws_xy_max) s += fabs(h[0]) - rb->ws_xy_max;
    if (fabs(h[1]) > rb->ws_xy_max) s += fabs(h[1]) - rb->ws_xy_max;
    if (hz < rb->ws_z_min) s += rb->ws_z_min - hz;
    if (hz > rb->ws_z_max) s += hz - rb->ws_z_max;
    e->out[PKE_F_c_sing] += (float)s;
}

/* Lift-off tracking errors vs the plan, stance frame (origin below the start CoM). */
static void liftoff_metrics(episode_t *e)
{
    const pks_truth_t *gt = &e->gt, *gt0 = &e->gt0;
    const pk_jump_t *j = e->j;
    double c = cos(-e->s0.rpy[2]), s = sin(-e->s0.rpy[2]), d[3], v[3], rpy[3], e2[3], dp[3];
    double ex = 0, ev = 0, ew = 0;
    int k;
    d[0] = gt->com_pos[0] - gt0->com_pos[0];
    d[1] = gt->com_pos[1] - gt0->com_pos[1];
    d[2] = gt->com_pos[2] - (e->s0.foot_z - e->rb->foot_radius);
    v[0] = c * gt->com_vel[0] - s * gt->com_vel[1];
    v[1] = s * gt->com_vel[0] + c * gt->com_vel[1];
    v[2] = gt->com_vel[2];
    dp[0] = c * d[0] - s * d[1];
    dp[1] = s * d[0] + c * d[1];
    dp[2] = d[2];
    for (k = 0; k < 3; ++k) {
        ex += pow(dp[k] - j->plan.thrust.c_lo[k], 2);
        ev += pow(v[k] - j->plan.thrust.v_lo[k], 2);
    }
    pke_quat_to_rpy(gt->base_quat, rpy);
    rpy[2] = pke_wrap_pi(rpy[2] - e->s0.rpy[2]);
    for (k = 0; k < 3; ++k) e2[k] = j->plan.thrust.phi_lo[k];
    for (k = 0; k < 3; ++k) ew += pow(gt->base_ang_vel[k] - j->plan.thrust.dphi_lo[k], 2);
    e->out[PKE_F_lo_pos_err] = (float)sqrt(ex);
    e->out[PKE_F_lo_vel_err] = (float)sqrt(ev);
    e->out[PKE_F_lo_orient_err] = (float)pke_orient_angle(rpy, e2);
    e->out[PKE_F_lo_angvel_err] = (float)sqrt(ew);
}

/* The first landing tick: base position (start heading frame) and angular speed. */
static void touchdown_metrics(episode_t *e)
{
    const double *w = e->gt.base_ang_vel;
    double h[2];
    pke_heading_xy(&e->s0, e->gt.base_pos, h);
    e->touchdown = 1;
    e->td_xy[0] = e->gt.base_pos[0];
    e->td_xy[1] = e->gt.base_pos[1];
    e->out[PKE_F_touchdown] = 1;
    e->out[PKE_F_td_x] = (float)h[0];
    e->out[PKE_F_td_y] = (float)h[1];
    e->out[PKE_F_td_z] = (float)(e->gt.base_pos[2] - e->gt0.base_pos[2]);
    e->out[PKE_F_td_angvel] = (float)sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
}

/* Bookkeeping of one commanded tick after its step.  Returns 1 when the episode ends. */
static int book_tick(episode_t *e)
{
    int phase = e->j->phase;
    pke_limits_add(&e->lim, e->rb, e->gt.tau, e->st.q, e->st.dq, 1);
    if (phase == PK_PHASE_THRUST) {
        cost_joints(e);
        cost_contacts(e);
        cost_workspace(e);
    }
    if (e->prev_phase == PK_PHASE_THRUST && phase != PK_PHASE_THRUST) liftoff_metrics(e);
    if (!e->touchdown && phase == PK_PHASE_LANDING) touchdown_metrics(e);
    e->prev_phase = phase;
    if (pke_fell(e->rpy_t) || phase == PK_PHASE_DAMPING) e->fall = 1;
    if (e->nonfoot || e->fall) return 1;
    if (e->j->status.result == PK_RESULT_LANDED && e->stand_tick < 0) e->stand_tick = e->tick;
    return e->stand_tick >= 0 && e->tick - e->stand_tick >= PKE_AFTER_STAND_TICKS;
}

/* One tick: sensors, command (at SETTLE_TICKS), firmware, sim, recording, bookkeeping.
 * Returns 1 when the episode ends at this tick. */
static int step_tick(episode_t *e)
{
    pks_low_state(e->sim, &e->st);
    if (e->tick == SETTLE_TICKS) {
        command_tick(e);
        if (e->rejected) return 1;
    }
    pk_jump_tick(e->j, &e->st, &e->cmd);
    if (e->commanded && e->j->status.result == PK_RESULT_REJECTED) {   /* predictive check failed */
        e->rejected = 1;
        e->out[PKE_F_reason] = (float)e->j->status.reason;
        e->out[PKE_F_excess] = e->j->status.excess;
        return 1;
    }
    if (e->commanded && e->j->phase == PK_PHASE_THRUST && e->out[PKE_F_tick_thrust] == 0.0f) {
        e->out[PKE_F_tick_thrust] = (float)(e->tick - SETTLE_TICKS);
        book_plan(e);                                    /* the plan flown (shortened or not) */
    }
    pks_step(e->sim, &e->cmd);
    pks_truth(e->sim, &e->gt);
    pke_quat_to_rpy(e->gt.base_quat, e->rpy_t);          /* base attitude of this tick, once */
    pke_rot_zyx(e->rpy_t[0], e->rpy_t[1], e->rpy_t[2], e->R_t);
    record_row(e);
    if (e->gt.nonfoot_contact) e->nonfoot = 1;
    return e->commanded ? book_tick(e) : 0;
}

/* Final state (start heading frame), limit ratios and the outcome. */
static void finish(episode_t *e)
{
    float *out = e->out;
    double res[PKE_FINAL_COUNT], lim[3], tg[6];
    int k;
    pks_truth(e->sim, &e->gt);
    if (e->commanded && !e->rejected) {
        for (k = 0; k < 6; ++k) tg[k] = e->io->target[k];
        pke_score_final(&e->s0, e->gt.base_pos, e->gt.base_quat, e->gt.foot_pos, tg, 1, res);
        for (k = 0; k < PKE_FINAL_COUNT; ++k) out[PKE_F_ach_x + k] = (float)res[k];
        if (e->touchdown)
            out[PKE_F_bounce] =
                (float)hypot(e->gt.base_pos[0] - e->td_xy[0], e->gt.base_pos[1] - e->td_xy[1]);
    }
    out[PKE_F_nonfoot] = (float)e->nonfoot;
    out[PKE_F_fall] = (float)e->fall;
    out[PKE_F_ticks] = (float)(e->tick - SETTLE_TICKS);
    pke_limits_out(&e->lim, !e->rejected, lim);
    out[PKE_F_max_torque_ratio] = (float)lim[0];
    out[PKE_F_max_speed_ratio] = (float)lim[1];
    out[PKE_F_joint_limit_margin] = (float)lim[2];
    out[PKE_F_bad_states] = (float)e->j->status.bad_states;
    out[PKE_F_stretch] =
        e->j->check.stretch > 1.0f ? e->j->check.stretch : 1.0f;   /* 1: not stretched, or no check */
    out[PKE_F_result] = (float)pke_classify(e->rejected, e->nonfoot || e->fall,
                                            e->touchdown && e->j->status.result == PK_RESULT_LANDED);
}

static void run_episode(pke_pool_t *p, episode_io_t *io, float *out, thread_ctx_t *ctx)
{
    episode_t *e;
    pke_scene_t sc;
    int total;
    memset(out, 0, sizeof(float) * PKE_F_COUNT);
    out[PKE_F_scale] = 1.0f;
    out[PKE_F_stretch] = 1.0f;
    if (!pke_scene_for_target(p->rb, io->target, &sc)) {   /* no static terrain for it: not flown */
        out[PKE_F_result] = (float)PKE_OUTCOME_REJECTED;
        out[PKE_F_reason] = (float)PKE_REASON_NO_SCENE;
        return;
    }
    e = (episode_t *)calloc(1, sizeof *e);
    if (e) e->j = (pk_jump_t *)calloc(1, sizeof *e->j);
    if (!e || !e->j) {
        free(e);
        out[PKE_F_result] = (float)PKE_OUTCOME_FAILED;
        return;
    }
    e->p = p;
    e->rb = p->rb;
    e->io = io;
    e->out = out;
    e->ctx = ctx;
    e->stand_tick = -1;
    e->prev_phase = PK_PHASE_STAND;
    pke_limits_init(&e->lim);
    if (episode_start(e, &sc) == 0) {
        make_command(e);
        total = SETTLE_TICKS + io->max_ticks;
        for (e->tick = e->tick0; e->tick < total; ++e->tick)
            if (step_tick(e)) break;
        finish(e);
        if (!e->cached) {
            pthread_mutex_lock(&p->create_lock);
            pks_destroy(e->sim);
            pthread_mutex_unlock(&p->create_lock);
        }
    } else {
        out[PKE_F_result] = (float)PKE_OUTCOME_FAILED;
    }
    free(e->j);
    free(e);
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
        run_episode(b->p, &io, b->out + (size_t)PKE_F_COUNT * i, &ctx);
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

int pke_set_check(pke_pool_t *p, int on)
{
    if (!p || (on != 0 && on != 1)) return -1;
    p->check = on;
    return 0;
}

int pke_set_land_min_feet(pke_pool_t *p, int n)
{
    if (!p || n < 0 || n == 1 || n > PK_NUM_LEGS) return -1;
    p->rb_env.land_min_feet = n ? n : pke_robot(p->robot)->land_min_feet;
    return 0;
}

int pke_set_robot_value(pke_pool_t *p, const char *name, int k, double value)
{
    double own[PK_ROBOT_MAX_COUNT];
    int i, n;
    if (!p) return -1;
    if (!isnan(value)) return pke_robot_write_f32(&p->rb_env, name, k, value);
    for (i = 0; i < pke_robot_num_fields(); ++i) {
        if (strcmp(pke_robot_field_name(i), name) != 0) continue;
        n = pke_robot_values(p->robot, i, own, PK_ROBOT_MAX_COUNT);
        return (k >= 0 && k < n) ? pke_robot_write_f32(&p->rb_env, name, k, own[k]) : -1;
    }
    return -1;
}

int pke_set_perturbation(pke_pool_t *p, const double *values, int n, char *err, int errlen)
{
    pks_perturb_t q;
    int i;
    if (!p || !values || n != pks_perturb_count()) {
        if (err && errlen > 0)
            snprintf(err, (size_t)errlen, "need %d perturbation values", pks_perturb_count());
        return -1;
    }
    for (i = 0; i < n; ++i) *pks_perturb_field(&q, i) = values[i];
    if (pks_perturb_check(&q, err, errlen) != 0) return -1;
    p->perturb = q;
    return 0;
}

int pke_run(pke_pool_t *p, int n, const float *targets, const float *actions, int action_mode, float raw_clip,
            int max_ticks, float *out)
{
    batch_t b;
    pthread_t th[64];
    int i, nt;
    if (!p || n < 0 || !targets || !out || (action_mode != 2 && !actions) || action_mode < 0
        || action_mode > 2)
        return -1;
    if (action_mode == 2 && !fw_policy_default()) return -2;
    memset(&b, 0, sizeof b);
    b.p = p;
    b.n = n;
    b.targets = targets;
    b.actions = actions;
    b.action_mode = action_mode;
    b.raw_clip = raw_clip;
    b.max_ticks = max_ticks > 0 ? max_ticks : 2000;
    b.out = out;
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
