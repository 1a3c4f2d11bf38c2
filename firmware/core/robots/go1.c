/* Unitree Go1 parameters (../shared/facts/go1_aliengo_facts.md, UR HEAD kinematics/limits).
 * Mass: 13.10 kg = URDF trunk + 4 hip rotors + lumped legs (facts 2.3, 2.7), i.e. the real
 * robot's link total rather than menagerie's 12.74 kg that drops the hip rotors; the MJCF in
 * sim_host/models/go1.xml uses the same lumping (tests/sim_host checks both). */
#include "pronk/pk_robot.h"

#define HX 0.1881f
#define HY 0.04675f

const pk_robot_t pk_robot_go1 = {
    "go1",
    13.0994f,
    { -0.0039f, 0.0009f, -0.0179f },           /* CoM in base frame at q_stand (from the MJCF, test_sim_model) */
    { { HX, -HY, 0.0f }, { HX, HY, 0.0f }, { -HX, -HY, 0.0f }, { -HX, HY, 0.0f } },
    0.08f, 0.213f, 0.213f, 0.023f,
    { -0.863f, -0.686f, -2.818f }, { 0.863f, 4.501f, -0.888f },
    { 30.1f, 30.1f, 20.06f },
    { 23.7f, 23.7f, 35.55f },
    /* stand: hip out 0.1, thigh 0.8 front / 1.0 rear, calf -1.5 (reference default pose) */
    { -0.1f, 0.8f, -1.5f,   0.1f, 0.8f, -1.5f,   -0.1f, 1.0f, -1.5f,   0.1f, 1.0f, -1.5f },
    /* retraction in flight (reference q_0_lo, rounded) */
    { -0.23f, 1.38f, -2.46f, 0.23f, 1.38f, -2.46f, -0.23f, 1.69f, -2.32f, 0.23f, 1.69f, -2.32f },
    0.3211f,            /* base origin over the support at q_stand, feet touching (test_sim_model) */
    { 50.0f, 1.5f },    /* stand */
    { 50.0f, 0.8f },    /* thrust (reference) */
    { 16.7f, 0.8f },    /* flight: Kp / 3 after lift-off */
    { 16.7f, 2.0f },    /* landing: Kd 2 halves the slide (SPEC 10) */
    { 0.0f, 2.0f },     /* damping */
    10.0f, 3, 5.0f,
    0.15f, 0.15f, 0.40f,
    0.10f, 0.415f,
    /* action min/max: T_th_b r theta r_v theta_v roll pitch yaw droll dpitch dyaw k d */
    { 0.4f, 0.20f, 0.785398f, 0.5f, 0.523599f, -0.523599f, -0.523599f, -0.785398f, -1.0f, -1.0f, -4.0f, 1.0f, 0.0f },
    { 1.0f, 0.40f, 1.570796f, 5.0f, 1.570796f,  0.523599f,  0.523599f,  0.785398f,  1.0f,  1.0f,  4.0f, 3.0f, 0.3f },
    /* target envelope dx dy dz droll dpitch dyaw */
    { -0.6f, -0.6f, -0.4f, -0.2618f, -0.2618f, -1.5708f },
    {  1.2f,  0.6f,  0.4f,  0.2618f,  0.2618f,  1.5708f },
    2.6f,
    2, 0.035f, 1.5f,    /* touchdown on 2 loaded feet; knee clearance [m]; torque margin */
    0.04f, 0.82f,       /* check margins: joint limits [rad], speed fraction (docs/training.md) */
    0.80f,              /* speed fraction for shortened plans (docs/training.md, shortening) */
    0.05f, 0.02f,       /* down-jump step clearance: platform margin, foot clearance [m] */
    6.0f, 10.0f,        /* landing balance kv [1/s], kw [N m s/rad] (docs/training.md) */
    { 200.0f, 200.0f, 3000.0f },  /* lift-off stopping decelerations [rad/s^2] (docs/training.md, limits) */
    2,                  /* landing balance on >= 2 loaded feet (docs/training.md, on two feet) */
    0.046f              /* thigh housing radius [m] (go1.xml hip geom) */
};
