// pks_sim.cpp - the sim core: create / reset / step / sensors / ground truth.
//
// Tick cycle (1 tick = 1 ms = one mj_step split in two):
//   state k (mj_step1 done: kinematics, contacts, CoM, velocity terms are those of state k)
//   pks_step(cmd_k): torques from state k -> qfrc_applied; mj_step2 (solve + Euler integrate);
//                    capture contact forces / accelerometer of that solve; mj_step1 -> state k+1.
// So in low_state(k) and truth(k), q, dq, pose, twist, CoM and foot positions are exactly state k,
// while foot forces, the accelerometer and tau_est are those that acted over the last step
// (k-1 -> k), as a real sensor that integrates over its sample period would report.
#include <cmath>
#include <cstdio>
#include <cstring>
#include "pks_internal.h"

using pks::StepCache;

static void warn_stderr(const char *msg) { std::fprintf(stderr, "mujoco warning: %s\n", msg); }

extern "C" void pks_config_default(pks_config_t *cfg) {
    std::memset(cfg, 0, sizeof *cfg);
    cfg->robot = "go1";
    cfg->model_dir = "sim_host/models";
    cfg->scene = PKS_SCENE_FLAT;
    cfg->platform_size[0] = cfg->platform_size[1] = 1.0;
    pks_perturb_default(&cfg->perturb);
    cfg->settle_ticks = 500;
}

static const pk_robot_t *robot_by_name(const char *name) {
    if (std::strcmp(name, "go1") == 0) return &pk_robot_go1;
    if (std::strcmp(name, "aliengo") == 0) return &pk_robot_aliengo;
    return nullptr;
}

// Contact forces of the solve just done (d->contact and efc_force are consistent here).
static void capture(pks_sim *s) {
    const mjModel *m = s->m;
    const mjData *d = s->d;
    StepCache &c = s->c;
    std::memset(c.foot_fn, 0, sizeof c.foot_fn);
    std::memset(c.foot_f, 0, sizeof c.foot_f);
    c.nonfoot = 0;
    for (int i = 0; i < d->ncon; ++i) {
        const mjContact &con = d->contact[i];
        if (con.exclude != 0) continue;
        int r1 = s->role[con.geom1], r2 = s->role[con.geom2];
        if (r1 == pks::ROLE_NONFOOT || r2 == pks::ROLE_NONFOOT) c.nonfoot = 1;
        int leg = r1 >= 0 ? r1 : r2;
        if (leg < 0 || con.efc_address < 0) continue;
        mjtNum f[6];
        mj_contactForce(m, d, i, f);  // contact frame; the force geom1 exerts on geom2
        double sign = (r2 == leg) ? 1.0 : -1.0;
        c.foot_fn[leg] += f[0];
        for (int a = 0; a < 3; ++a)
            c.foot_f[leg][a] +=
                sign * (f[0] * con.frame[a] + f[1] * con.frame[3 + a] + f[2] * con.frame[6 + a]);
    }
    for (int a = 0; a < 3; ++a) c.accel[a] = d->sensordata[s->ix.acc_adr + a];
}

// Stand pose with all four feet on the support: level the foot plane by pitch/roll, then lift.
static void place_robot(pks_sim *s) {
    mjModel *m = s->m;
    mjData *d = s->d;
    const pks::Index &ix = s->ix;
    mj_resetData(m, d);
    double *root = d->qpos + ix.root_q;
    root[0] = root[1] = root[2] = 0.0;
    root[3] = 1.0;
    root[4] = root[5] = root[6] = 0.0;
    for (int i = 0; i < PK_NUM_JOINTS; ++i) d->qpos[ix.qadr[i]] = s->rb->q_stand[i];
    mj_kinematics(m, d);
    double p[PK_NUM_LEGS][3];
    for (int l = 0; l < PK_NUM_LEGS; ++l) std::memcpy(p[l], d->geom_xpos + 3 * ix.foot_geom[l], sizeof p[l]);
    auto avg = [&](int a, int b, int k) { return 0.5 * (p[a][k] + p[b][k]); };
    // base frame: front FR FL (0,1), rear RR RL (2,3), right FR RR (0,2), left FL RL (1,3)
    double pitch = std::atan((avg(0, 1, 2) - avg(2, 3, 2)) / (avg(0, 1, 0) - avg(2, 3, 0)));
    double roll = std::atan(-(avg(1, 3, 2) - avg(0, 2, 2)) / (avg(1, 3, 1) - avg(0, 2, 1)));
    const double yaw = s->cfg.init_yaw;
    mjtNum qz[4] = {std::cos(0.5 * yaw), 0, 0, std::sin(0.5 * yaw)};
    mjtNum qy[4] = {std::cos(0.5 * pitch), 0, std::sin(0.5 * pitch), 0};
    mjtNum qx[4] = {std::cos(0.5 * roll), std::sin(0.5 * roll), 0, 0};
    mjtNum t[4];
    mju_mulQuat(t, qz, qy);
    mju_mulQuat(root + 3, t, qx);
    root[0] = s->cfg.init_xy[0];
    root[1] = s->cfg.init_xy[1];
    mj_kinematics(m, d);
    double zmin = 1e9;
    for (int l = 0; l < PK_NUM_LEGS; ++l) zmin = std::fmin(zmin, d->geom_xpos[3 * ix.foot_geom[l] + 2]);
    root[2] = pks::support_height(s->cfg) + s->rb->foot_radius - zmin;  // feet just touch
    mj_forward(m, d);
    std::memset(&s->c, 0, sizeof s->c);
    capture(s);
    s->tick = 0;
}

extern "C" pks_sim_t *pks_create(const pks_config_t *cfg, char *err, int errlen) {
    auto fail = [&](const std::string &msg) {
        if (err && errlen > 0) std::snprintf(err, (size_t)errlen, "%s", msg.c_str());
        return (pks_sim_t *)nullptr;
    };
    mju_user_warning = warn_stderr;  // default handler writes MUJOCO_LOG.TXT into the cwd
    pks_config_t c = *cfg;
    if (!c.robot) c.robot = "go1";
    if (!c.model_dir) c.model_dir = "sim_host/models";
    const pk_robot_t *rb = robot_by_name(c.robot);
    if (!rb) return fail(std::string("unknown robot '") + c.robot + "' (go1 | aliengo)");
    if (c.platform_size[0] <= 0 || c.platform_size[1] <= 0) return fail("platform size must be > 0");
    if (c.settle_ticks < 0) return fail("settle_ticks must be >= 0");
    char perr[256];
    if (pks_perturb_check(&c.perturb, perr, (int)sizeof perr) != 0) return fail(perr);

    pks_sim *s = new pks_sim();
    s->robot_name = c.robot;
    s->model_dir = c.model_dir;
    c.robot = s->robot_name.c_str();
    c.model_dir = s->model_dir.c_str();
    s->cfg = c;
    s->rb_motor = *rb;
    pks::perturb_robot(&s->rb_motor, c.perturb);
    s->rb = &s->rb_motor;
    pks::slope_quat(c.perturb, s->slope_q);
    s->sloped = c.perturb.slope_x != 0.0 || c.perturb.slope_y != 0.0;
    std::string e;
    s->m = pks::load_scene(s->cfg, e);
    if (!s->m) {
        delete s;
        return fail(e);
    }
    if (!pks::resolve_index(s->m, s->ix, e)) {
        mj_deleteModel(s->m);
        delete s;
        return fail(e);
    }
    if (std::fabs(s->m->opt.timestep - 0.001) > 1e-12) {
        mj_deleteModel(s->m);
        delete s;
        return fail("model timestep must be 0.001 s (1 tick)");
    }
    const bool mass_changed = pks::perturb_model(s->m, s->ix, c.perturb);
    s->role = new int[s->m->ngeom];
    pks::geom_roles(s->m, s->ix, s->role);
    s->d = mj_makeData(s->m);
    s->snap = mj_makeData(s->m);
    if (mass_changed) mj_setConst(s->m, s->d);  // derived inertia terms of the new masses

    place_robot(s);
    pk_low_cmd_t cmd;
    pks_stand_cmd(rb, 50.0f, 1.5f, &cmd);  // built-in settle PD: kp 50, kd 1.5, no feed-forward
    for (int k = 0; k < c.settle_ticks; ++k) {
        cmd.tick = k;
        pks_step(s, &cmd);
    }
    s->tick = 0;
    pks_snapshot(s);
    return s;
}

extern "C" void pks_destroy(pks_sim_t *s) {
    if (!s) return;
    mj_deleteData(s->d);
    mj_deleteData(s->snap);
    mj_deleteModel(s->m);
    delete[] s->role;
    delete s;
}

extern "C" void pks_reset(pks_sim_t *s) {
    mj_copyData(s->d, s->m, s->snap);
    s->c = s->snap_c;
    s->tick = s->snap_tick;
}

extern "C" void pks_snapshot(pks_sim_t *s) {
    mj_copyData(s->snap, s->m, s->d);
    s->snap_c = s->c;
    s->snap_tick = s->tick;
}

extern "C" const pk_robot_t *pks_robot(const pks_sim_t *s) { return s->rb; }
extern "C" int64_t pks_tick(const pks_sim_t *s) { return s->tick; }
extern "C" double pks_support_height(const pks_sim_t *s) { return pks::support_height(s->cfg); }
extern "C" const struct mjModel_ *pks_mj_model(const pks_sim_t *s) { return s->m; }
extern "C" struct mjData_ *pks_mj_data(pks_sim_t *s) { return s->d; }

extern "C" void pks_stand_cmd(const pk_robot_t *rb, float kp, float kd, pk_low_cmd_t *cmd) {
    std::memset(cmd, 0, sizeof *cmd);
    for (int i = 0; i < PK_NUM_JOINTS; ++i) {
        cmd->q_des[i] = rb->q_stand[i];
        cmd->kp[i] = kp;
        cmd->kd[i] = kd;
    }
}

extern "C" void pks_damping_cmd(const pk_robot_t *rb, pk_low_cmd_t *cmd) {
    std::memset(cmd, 0, sizeof *cmd);
    for (int i = 0; i < PK_NUM_JOINTS; ++i) cmd->kd[i] = rb->gain_damping.kd;
}

extern "C" void pks_low_state(pks_sim_t *s, pk_low_state_t *st) {
    const mjData *d = s->d;
    const pks::Index &ix = s->ix;
    std::memset(st, 0, sizeof *st);
    st->tick = s->tick;
    for (int i = 0; i < PK_NUM_JOINTS; ++i) {
        st->q[i] = (float)d->qpos[ix.qadr[i]];
        st->dq[i] = (float)d->qvel[ix.vadr[i]];
        st->tau_est[i] = (float)s->c.tau[i];
    }
    for (int l = 0; l < PK_NUM_LEGS; ++l) st->foot_force[l] = (float)s->c.foot_fn[l];
    double q[4];
    mju_copy4(q, d->qpos + ix.root_q + 3);
    if (s->sloped) mju_mulQuat(q, s->slope_q, d->qpos + ix.root_q + 3);  // against true gravity
    for (int a = 0; a < 4; ++a) st->quat[a] = (float)q[a];
    const double sg = s->cfg.imu_noise, sa = 10.0 * s->cfg.imu_noise;
    for (int a = 0; a < 3; ++a) {
        double g = d->qvel[ix.root_v + 3 + a];  // free-joint angular velocity is in the body frame
        double acc = s->c.accel[a];
        if (sg > 0) {
            g += sg * pks::gauss(s->cfg.seed, s->tick, a);
            acc += sa * pks::gauss(s->cfg.seed, s->tick, 3 + a);
        }
        st->gyro[a] = (float)g;
        st->accel[a] = (float)acc;
    }
}

extern "C" void pks_step(pks_sim_t *s, const pk_low_cmd_t *cmd) {
    mjData *d = s->d;
    const pks::Index &ix = s->ix;
    for (int i = 0; i < PK_NUM_JOINTS; ++i) {
        const double q = d->qpos[ix.qadr[i]], dq = d->qvel[ix.vadr[i]];
        double req = cmd->kp[i] * ((double)cmd->q_des[i] - q) + cmd->kd[i] * ((double)cmd->dq_des[i] - dq) +
            cmd->tau_ff[i];
        double tau = pks_motor_torque(s->rb, i % 3, q, dq, cmd->q_des[i], cmd->dq_des[i], cmd->kp[i],
                                      cmd->kd[i], cmd->tau_ff[i]);
        d->qfrc_applied[ix.vadr[i]] = tau;
        s->c.tau[i] = tau;
        s->c.tau_clip[i] = std::isfinite(req) ? std::fabs(req - tau) : 0.0;
    }
    mj_step2(s->m, d);
    capture(s);
    mj_step1(s->m, d);
    s->tick += 1;
}

extern "C" void pks_truth(const pks_sim_t *s, pks_truth_t *gt) {
    const mjData *d = s->d;
    const pks::Index &ix = s->ix;
    std::memset(gt, 0, sizeof *gt);  // padding too: truth structs compare bit-exactly
    gt->tick = s->tick;
    for (int a = 0; a < 3; ++a) {
        gt->base_pos[a] = d->qpos[ix.root_q + a];
        gt->base_lin_vel[a] = d->qvel[ix.root_v + a];      // world frame
        gt->base_ang_vel[a] = d->qvel[ix.root_v + 3 + a];  // body frame
        gt->com_pos[a] = d->sensordata[ix.com_adr + a];
        gt->com_vel[a] = d->sensordata[ix.comvel_adr + a];
    }
    for (int a = 0; a < 4; ++a) gt->base_quat[a] = d->qpos[ix.root_q + 3 + a];
    for (int l = 0; l < PK_NUM_LEGS; ++l)
        for (int a = 0; a < 3; ++a) {
            gt->foot_force[l][a] = s->c.foot_f[l][a];
            gt->foot_pos[l][a] = d->geom_xpos[3 * ix.foot_geom[l] + a];
        }
    gt->nonfoot_contact = s->c.nonfoot;
    for (int i = 0; i < PK_NUM_JOINTS; ++i) {
        gt->tau[i] = s->c.tau[i];
        gt->tau_clip[i] = s->c.tau_clip[i];
    }
}
