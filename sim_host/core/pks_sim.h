/* pks_sim.h - the sim core: one MuJoCo 2.2 Go1/Aliengo emulation, stepped at 1 ms by the
 * caller (no threads, no wall clock).  C API so the LCM host (sim_host/host), the in-process
 * training environment (train/env) and tests all share it.  Prefix: pks_. */
#ifndef PKS_SIM_H
#define PKS_SIM_H

#include <stdint.h>
#include "pronk/pk_types.h"
#include "pronk/pk_robot.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { PKS_SCENE_FLAT = 0, PKS_SCENE_START_PLATFORM, PKS_SCENE_LAND_PLATFORM } pks_scene_t;

typedef struct {
    const char *robot;        /* "go1" or "aliengo" */
    const char *model_dir;    /* folder with <robot>.xml (default: sim_host/models) */
    pks_scene_t scene;
    double platform_h;        /* platform height [m] (start or landing platform) */
    double platform_xy[2];    /* landing platform centre, world [m] */
    double platform_yaw;      /* landing platform yaw [rad] */
    double platform_size[2];  /* platform full size x, y [m] */
    double init_xy[2];        /* initial base position xy [m] */
    double init_yaw;          /* initial heading [rad] */
    double friction;          /* foot-ground sliding friction */
    uint64_t seed;            /* sensor-noise seed */
    double imu_noise;         /* 0 = noiseless (gyro std rad/s; accel std = 10x) */
    int settle_ticks;         /* ticks of built-in stand PD run at creation (0: none) */
} pks_config_t;

typedef struct {
    int64_t tick;
    double base_pos[3], base_quat[4], base_lin_vel[3], base_ang_vel[3];
    double com_pos[3], com_vel[3];
    double foot_force[PK_NUM_LEGS][3];   /* world frame [N] */
    double foot_pos[PK_NUM_LEGS][3];     /* foot centres, world [m] */
    int nonfoot_contact;                 /* any non-foot geom in contact this tick */
    double tau[PK_NUM_JOINTS];           /* applied torque after the envelope */
    double tau_clip[PK_NUM_JOINTS];      /* |requested - applied| (envelope clipping) */
} pks_truth_t;

typedef struct pks_sim pks_sim_t;

void pks_config_default(pks_config_t *cfg);
/* NULL on failure; a message is written to err (size errlen).  Installs a MuJoCo warning
 * handler that prints to stderr (the default one writes MUJOCO_LOG.TXT into the cwd). */
pks_sim_t *pks_create(const pks_config_t *cfg, char *err, int errlen);
void pks_destroy(pks_sim_t *s);
void pks_reset(pks_sim_t *s);                       /* back to the configured initial state */
/* Make the current state (and tick) the one pks_reset returns to: lets a caller settle once
 * and replay many episodes from the settled state, bit-identically to running the settle. */
void pks_snapshot(pks_sim_t *s);
const pk_robot_t *pks_robot(const pks_sim_t *s);     /* limits used by the motor model */

/* Sensors of the current tick (float, exactly what goes on the wire).  q, dq, quat, gyro are
 * those of state `tick`; foot_force, accel, tau_est are what acted over the last step
 * (tick-1 -> tick).  Noise depends only on (seed, tick), so repeated calls agree. */
void pks_low_state(pks_sim_t *s, pk_low_state_t *st);
/* Apply cmd through the motor model and advance 1 ms (tick += 1). */
void pks_step(pks_sim_t *s, const pk_low_cmd_t *cmd);
void pks_truth(const pks_sim_t *s, pks_truth_t *gt);

/* Motor model, exposed for tests: tau = kp (q_des - q) + kd (dq_des - dq) + tau_ff clipped
 * to the torque-speed envelope of joint type jt (0 hip, 1 thigh, 2 calf). */
double pks_motor_torque(const pk_robot_t *rb, int jt, double q, double dq, double q_des, double dq_des,
                        double kp, double kd, double tau_ff);
void pks_motor_envelope(const pk_robot_t *rb, int jt, double dq, double *lo, double *hi);

/* --- state, configuration and host helpers --- */
/* Defaults of pks_config_default: go1, sim_host/models (relative to the cwd), flat, platform
 * 1.0 x 1.0 m, friction 0.8, seed 0, no noise, settle_ticks 500.  After create/reset the tick is 0. */
int64_t pks_tick(const pks_sim_t *s);                /* tick of the current state */
double pks_support_height(const pks_sim_t *s);       /* top of the start support, world z [m] */
/* q_stand with the given gains, dq_des = tau_ff = 0 (tick left 0). */
void pks_stand_cmd(const pk_robot_t *rb, float kp, float kd, pk_low_cmd_t *cmd);
/* Damping fallback: kp 0, kd = rb->gain_damping.kd, tau_ff 0. */
void pks_damping_cmd(const pk_robot_t *rb, pk_low_cmd_t *cmd);
/* Escape hatch for tests and viewers: the MuJoCo model/data (cast; include <mujoco/mujoco.h>). */
struct mjModel_;
struct mjData_;
const struct mjModel_ *pks_mj_model(const pks_sim_t *s);
struct mjData_ *pks_mj_data(pks_sim_t *s);

#ifdef __cplusplus
}
#endif
#endif
