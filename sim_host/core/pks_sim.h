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

/* A robot that is not the model (the robustness study, train/analysis/robustness.py): the sim
 * core's physics changed, the firmware not told.  X(name, nominal, lo, hi, unit, meaning); a
 * field at its nominal value leaves the compiled model untouched (bit-identical runs), any
 * other value must lie in [lo, hi] (pks_perturb_check).  The ground slope tilts gravity in the
 * ground's frame, which for a robot that touches only the ground (and static platforms) is a
 * tilted world: ground truth stays in the ground's frame (x, y along the ground), the IMU
 * (low_state quat, accel) reads the tilt against true gravity. */
#define PKS_SLOPE_MAX_RAD 0.0872664626 /* 5 deg */
#define PKS_PERTURB_FIELDS(X) \
    X(mass_scale, 1.0, 0.8, 1.2, "-", "every robot body's mass and inertia x this") \
    X(com_x, 0.0, -0.02, 0.02, "m", \
      "whole-robot CoM shift, trunk x (the trunk's CoM moves by M / m_trunk x this)") \
    X(com_y, 0.0, -0.02, 0.02, "m", "whole-robot CoM shift, trunk y") \
    X(friction, 0.8, 0.4, 1.0, "-", "sliding friction of the feet, the ground and the platforms") \
    X(motor_scale, 1.0, 0.9, 1.1, "-", "torque limits of the motor model x this") \
    X(contact_tc, 0.01, 0.005, 0.02, "s", "contact time constant (solref[0]) of every geom (stiffness)") \
    X(slope_x, 0.0, -PKS_SLOPE_MAX_RAD, PKS_SLOPE_MAX_RAD, "rad", \
      "ground slope about world x (+: the +y side up)") \
    X(slope_y, 0.0, -PKS_SLOPE_MAX_RAD, PKS_SLOPE_MAX_RAD, "rad", \
      "ground slope about world y (+: the -x side up)")

typedef struct {
#define PKS_PERTURB_MEMBER_(n, nom, lo, hi, unit, what) double n;
    PKS_PERTURB_FIELDS(PKS_PERTURB_MEMBER_)
#undef PKS_PERTURB_MEMBER_
} pks_perturb_t;

/* Every field at its nominal value. */
void pks_perturb_default(pks_perturb_t *p);
/* 0 when every field is nominal or inside its range; else -1 and a message naming the field,
 * its value and its range in err (size errlen). */
int pks_perturb_check(const pks_perturb_t *p, char *err, int errlen);
/* The table, for the exports (train/env) and the flags (pronk_sim): the number of fields; the
 * name, unit and meaning of field i (NULL outside); its nominal, lo, hi (out[3]; -1 outside). */
int pks_perturb_count(void);
const char *pks_perturb_name(int i);
const char *pks_perturb_unit(int i);
const char *pks_perturb_what(int i);
int pks_perturb_range(int i, double out[3]);
double *pks_perturb_field(pks_perturb_t *p, int i); /* &field i (NULL outside) */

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
    pks_perturb_t perturb;    /* the robot that is not the model (nominal: the model as compiled) */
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
/* NULL on failure (also a perturbation out of range); a message is written to err (size errlen).  Installs a MuJoCo warning
 * handler that prints to stderr (the default one writes MUJOCO_LOG.TXT into the cwd). */
pks_sim_t *pks_create(const pks_config_t *cfg, char *err, int errlen);
void pks_destroy(pks_sim_t *s);
void pks_reset(pks_sim_t *s); /* back to the configured initial state */
/* Make the current state (and tick) the one pks_reset returns to: lets a caller settle once
 * and replay many episodes from the settled state, bit-identically to running the settle. */
void pks_snapshot(pks_sim_t *s);
/* The robot struct of the motor model: the robot's, torque limits x perturb.motor_scale. */
const pk_robot_t *pks_robot(const pks_sim_t *s);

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
 * 1.0 x 1.0 m, no perturbation (friction 0.8), seed 0, no noise, settle_ticks 500.  After create/reset the tick is 0. */
int64_t pks_tick(const pks_sim_t *s); /* tick of the current state */
double pks_support_height(const pks_sim_t *s); /* top of the start support, world z [m] */
/* q_stand with the given gains, dq_des = tau_ff = 0 (tick left 0). */
void pks_stand_cmd(const pk_robot_t *rb, float kp, float kd, pk_low_cmd_t *cmd);
/* Damping fallback: kp 0, kd = rb->gain_damping.kd, tau_ff 0. */
void pks_damping_cmd(const pk_robot_t *rb, pk_low_cmd_t *cmd);

/* Counter-based uniform number in (0, 1) from (seed, tick, channel), no state: the hash of the
 * sensor noise (channels 0..5 are the IMU's; 0 <= channel < 64). */
double pks_uniform(unsigned long long seed, int64_t tick, int channel);
/* Escape hatch for tests and viewers: the MuJoCo model/data (cast; include <mujoco/mujoco.h>). */
struct mjModel_;
struct mjData_;
const struct mjModel_ *pks_mj_model(const pks_sim_t *s);
struct mjData_ *pks_mj_data(pks_sim_t *s);

#ifdef __cplusplus
}
#endif
#endif
