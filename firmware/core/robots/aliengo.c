/* Unitree Aliengo parameters (Unitree's published Aliengo description).
 * Mass 24.94 kg: URDF trunk + 4 hip rotors + lumped legs. Thigh range from
 * const.xacro (the URDF leaves it continuous).  Used for zero-shot transfer (thesis 4.1.6). */
#include "pronk/pk_robot.h"

#define HX 0.2407f
#define HY 0.051f

const pk_robot_t pk_robot_aliengo = {
    .name = "aliengo",
    .mass = 24.936f,
    .com_offset = { -0.0044f, 0.0018f, -0.0131f },           /* CoM in base frame at q_stand (from the MJCF, test_sim_model) */
    .hip_pos = { { HX, -HY, 0.0f }, { HX, HY, 0.0f }, { -HX, -HY, 0.0f }, { -HX, HY, 0.0f } },
    .hip_offset = 0.0868f, .thigh_len = 0.25f, .calf_len = 0.25f, .foot_radius = 0.0265f,
    .q_min = { -1.2217f, -2.0944f, -2.7751f }, .q_max = { 1.2217f, 4.1888f, -0.6458f },
    .dq_max = { 20.0f, 20.0f, 15.89f },
    .tau_max = { 35.278f, 35.278f, 44.4f },
    .q_stand = { -0.1f, 0.8f, -1.5f,   0.1f, 0.8f, -1.5f,   -0.1f, 1.0f, -1.5f,   0.1f, 1.0f, -1.5f },
    .q_retract = { -0.29f, 1.48f, -2.61f, 0.29f, 1.48f, -2.61f, -0.25f, 1.81f, -2.48f, 0.25f, 1.81f, -2.48f },
    .stand_height = 0.3770f,            /* base origin over the support at q_stand, feet touching (test_sim_model) */
    .gain_stand = { 80.0f, 4.5f },
    .gain_thrust = { 60.0f, 4.5f },    /* reference Aliengo thrust gains */
    .gain_flight = { 40.0f, 4.5f },    /* Kp / 1.5 after lift-off */
    .gain_liftoff = { 40.0f, 4.5f },   /* lift-off: as the flight (its Kd already brakes) */
    .gain_landing = { 40.0f, 4.5f },
    .gain_damping = { 0.0f, 4.5f },
    .touchdown_force = 10.0f, .touchdown_debounce = 3, .liftoff_force = 8.0f,
    .ws_xy_max = 0.15f, .ws_z_min = 0.20f, .ws_z_max = 0.60f,
    .leg_reach_min = 0.12f, .leg_reach_max = 0.49f,
    .action_min = { 0.4f, 0.20f, 0.785398f, 0.5f, 0.523599f, -0.523599f, -0.523599f, -0.785398f, -1.0f, -1.0f, -4.0f, 1.0f, 0.0f },
    .action_max = { 1.0f, 0.60f, 1.570796f, 5.0f, 1.570796f,  0.523599f,  0.523599f,  0.785398f,  1.0f,  1.0f,  4.0f, 3.0f, 0.3f },
    .target_min = { -0.6f, -0.6f, -0.4f, -0.2618f, -0.2618f, -1.5708f },
    .target_max = {  1.2f,  0.6f,  0.4f,  0.2618f,  0.2618f,  1.5708f },
    .max_liftoff_speed = 4.0f,
    .touchdown_min_feet = 2, .knee_clearance = 0.04f, .torque_margin = 1.5f,    /* touchdown on 2 loaded feet; knee clearance [m]; torque margin */
    .check_q_margin = { 0.04f, 0.04f, 0.04f }, .check_dq_frac = 0.92f, .plan_dq_frac = 0.85f,      /* check: joint-limit margin [rad]; motors reach 0.92 x dq_max (as the Go1, not measured) */
    .step_margin = 0.05f, .step_clear = 0.02f,      /* down-jump step clearance (as the Go1) */
    .land_kv = 6.0f, .land_kw = 20.0f,        /* landing balance kv [1/s], kw [N m s/rad] (docs/controller.md) */
    .stop_acc = { 200.0f, 200.0f, 3000.0f },  /* lift-off stopping decelerations (as the Go1, not measured) */
    .land_min_feet = 2,                  /* landing balance on >= 2 loaded feet (as the Go1) */
    .housing_radius = 0.05f,             /* thigh housing radius [m] (aliengo.xml hip geom) */
    .trunk_half = { 0.3235f, 0.075f, 0.056f },  /* trunk box half extents [m] (aliengo.xml trunk geom) */
    .retime_t_min = 0.0f,                       /* no retiming: the shipped policy is not trained for it (docs/check.md) */
};
