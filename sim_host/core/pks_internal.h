// pks_internal.h - private layout of the sim core (C++ only; not part of the C API).
#ifndef PKS_INTERNAL_H
#define PKS_INTERNAL_H

#include <mujoco/mujoco.h>
#include <string>
#include "pks_sim.h"

namespace pks {

// Geom roles for contact classification.
enum GeomRole { ROLE_WORLD = -2, ROLE_NONFOOT = -1 };  // >= 0: foot of that leg

// Values that come out of the constraint solve of the last step (interval k-1 -> k).
struct StepCache {
    double foot_fn[PK_NUM_LEGS];       // normal force per foot [N]
    double foot_f[PK_NUM_LEGS][3];     // force on the foot, world [N]
    int nonfoot;                       // any non-foot robot geom touching the world
    double accel[3];                   // accelerometer, body (site) frame [m/s^2]
    double tau[PK_NUM_JOINTS];         // applied torque [N m]
    double tau_clip[PK_NUM_JOINTS];    // |requested - applied| [N m]
};

// Model indices resolved once after loading.
struct Index {
    int qadr[PK_NUM_JOINTS];           // qpos address per pronk joint
    int vadr[PK_NUM_JOINTS];           // qvel / qfrc address per pronk joint
    int foot_geom[PK_NUM_LEGS];
    int root_q, root_v;                // free joint addresses
    int trunk_body;
    int acc_adr, com_adr, comvel_adr;  // sensordata addresses
};

// Build the scene MJCF text (robot file + ground + platform) and compile it.
mjModel *load_scene(const pks_config_t &cfg, std::string &err);
bool resolve_index(const mjModel *m, Index &ix, std::string &err);
// Per-geom role table (size m->ngeom).
void geom_roles(const mjModel *m, const Index &ix, int *role);
// Support surface height below the robot's start position [m].
double support_height(const pks_config_t &cfg);

// The perturbation (pks_perturb.cpp): changes the compiled model (returns true when masses or
// the CoM changed: mj_setConst is due), the motor model's robot struct; the ground's frame in
// the world as a quaternion (slope).
bool perturb_model(mjModel *m, const Index &ix, const pks_perturb_t &p);
void perturb_robot(pk_robot_t *rb, const pks_perturb_t &p);
void slope_quat(const pks_perturb_t &p, double q[4]);

// Deterministic noise: standard normal from (seed, tick, channel), no state.
double gauss(uint64_t seed, int64_t tick, int channel);
// The same counter hash as a uniform number in (0, 1).
double uniform(uint64_t seed, int64_t tick, int channel);

}  // namespace pks

struct pks_sim {
    pks_config_t cfg;
    std::string robot_name, model_dir;  // owned copies of the config strings
    const pk_robot_t *rb;               // = &rb_motor
    pk_robot_t rb_motor;                // the robot's struct, torque limits perturbed
    bool sloped;                        // perturb.slope_*: the IMU reads slope_q x the base quat
    double slope_q[4];
    mjModel *m;
    mjData *d;
    mjData *snap;                       // state right after create (+ settle), for reset
    pks::Index ix;
    int *role;                          // per geom
    int64_t tick, snap_tick;
    pks::StepCache c, snap_c;
};

#endif
