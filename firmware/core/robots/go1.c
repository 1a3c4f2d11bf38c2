/* Unitree Go1 parameters (Unitree's published Go1 description: kinematics, limits).
 * Mass: 13.10 kg = URDF trunk + 4 hip rotors + lumped legs, i.e. the real
 * robot's link total rather than menagerie's 12.74 kg that drops the hip rotors; the MJCF in
 * sim_host/models/go1.xml uses the same lumping (tests/sim_host checks both). */
#include "pronk/pk_robot.h"

#define HX 0.1881f
#define HY 0.04675f

const pk_robot_t pk_robot_go1 = {
    .name = "go1",
    .mass = 13.0994f,
    .com_offset = { -0.0039f, 0.0009f, -0.0179f },           /* CoM in base frame at q_stand (from the MJCF, test_sim_model) */
    .hip_pos = { { HX, -HY, 0.0f }, { HX, HY, 0.0f }, { -HX, -HY, 0.0f }, { -HX, HY, 0.0f } },
    .hip_offset = 0.08f, .thigh_len = 0.213f, .calf_len = 0.213f, .foot_radius = 0.023f,
    .q_min = { -0.863f, -0.686f, -2.818f }, .q_max = { 0.863f, 4.501f, -0.888f },
    .dq_max = { 30.1f, 30.1f, 20.06f },
    .tau_max = { 23.7f, 23.7f, 35.55f },
    /* stand: hip out 0.1, thigh 0.8 front / 1.0 rear, calf -1.5 (reference default pose) */
    .q_stand = { -0.1f, 0.8f, -1.5f,   0.1f, 0.8f, -1.5f,   -0.1f, 1.0f, -1.5f,   0.1f, 1.0f, -1.5f },
    /* retraction in flight (reference q_0_lo, rounded) */
    .q_retract = { -0.23f, 1.38f, -2.46f, 0.23f, 1.38f, -2.46f, -0.23f, 1.69f, -2.32f, 0.23f, 1.69f, -2.32f },
    .stand_height = 0.3211f,            /* base origin over the support at q_stand, feet touching (test_sim_model) */
    .gain_stand = { 50.0f, 1.5f },    /* stand */
    .gain_thrust = { 50.0f, 0.8f },    /* thrust (reference) */
    .gain_flight = { 16.7f, 0.8f },    /* flight: Kp / 3 after lift-off */
    .gain_liftoff = { 16.7f, 2.0f },   /* lift-off: flight Kp, Kd 2 brakes the legs still extending (docs/controller.md) */
    .gain_landing = { 16.7f, 2.0f },    /* landing: Kd 2 halves the slide */
    .gain_damping = { 0.0f, 2.0f },     /* damping */
    .touchdown_force = 10.0f, .touchdown_debounce = 3, .liftoff_force = 5.0f,
    .ws_xy_max = 0.15f, .ws_z_min = 0.15f, .ws_z_max = 0.40f,
    .leg_reach_min = 0.10f, .leg_reach_max = 0.415f,
    /* action min/max: T_th_b r theta r_v theta_v roll pitch yaw droll dpitch dyaw k d */
    .action_min = { 0.4f, 0.20f, 0.785398f, 0.5f, 0.523599f, -0.523599f, -0.523599f, -0.785398f, -1.0f, -1.0f, -4.0f, 1.0f, 0.0f },
    .action_max = { 1.0f, 0.40f, 1.570796f, 5.0f, 1.570796f,  0.523599f,  0.523599f,  0.785398f,  1.0f,  1.0f,  4.0f, 3.0f, 0.3f },
    /* target envelope dx dy dz droll dpitch dyaw */
    .target_min = { -0.6f, -0.6f, -0.4f, -0.2618f, -0.2618f, -1.5708f },
    .target_max = {  1.2f,  0.6f,  0.4f,  0.2618f,  0.2618f,  1.5708f },
    .max_liftoff_speed = 4.0f,
    .touchdown_min_feet = 2, .knee_clearance = 0.035f, .torque_margin = 1.5f,    /* touchdown on 2 loaded feet; knee clearance [m]; torque margin */
    .check_q_margin = { 0.04f, 0.04f, 0.04f },   /* check: joint-limit margins hip, thigh, calf [rad] (docs/check.md) */
    .check_dq_frac = 0.92f,                      /* check: saturated motors reach 0.92 x dq_max (docs/check.md) */
    .plan_dq_frac = 0.82f,                       /* check: a faster plan is flown stretched to 0.82 x dq_max (docs/check.md) */
    .step_margin = 0.05f, .step_clear = 0.02f,       /* down-jump step clearance: platform margin, foot clearance [m] */
    .land_kv = 6.0f, .land_kw = 10.0f,        /* landing balance kv [1/s], kw [N m s/rad] (docs/controller.md) */
    .stop_acc = { 200.0f, 200.0f, 3000.0f },  /* lift-off stopping decelerations [rad/s^2] (docs/check.md) */
    .land_min_feet = 2,                  /* landing balance on >= 2 loaded feet (docs/controller.md, landing balance) */
    .housing_radius = 0.046f,             /* thigh housing radius [m] (go1.xml hip geom) */
    .trunk_half = { 0.1881f, 0.04675f, 0.057f },  /* trunk box half extents [m] (go1.xml trunk geom) */
    .retime_t_min = 0.0f,                       /* no retiming: the shipped policy is not trained for it (docs/check.md) */
};
