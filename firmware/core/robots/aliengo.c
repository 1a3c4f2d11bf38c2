/* Unitree Aliengo parameters (../shared/facts/go1_aliengo_facts.md section 3, UR HEAD).
 * Mass 24.94 kg: URDF trunk + 4 hip rotors + lumped legs (facts 3.7). Thigh range from
 * const.xacro (the URDF leaves it continuous).  Used for zero-shot transfer (thesis 4.1.6). */
#include "pronk/pk_robot.h"

#define HX 0.2407f
#define HY 0.051f

const pk_robot_t pk_robot_aliengo = {
    "aliengo",
    24.936f,
    { -0.0044f, 0.0018f, -0.0131f },           /* CoM in base frame at q_stand (from the MJCF, test_sim_model) */
    { { HX, -HY, 0.0f }, { HX, HY, 0.0f }, { -HX, -HY, 0.0f }, { -HX, HY, 0.0f } },
    0.0868f, 0.25f, 0.25f, 0.0265f,
    { -1.2217f, -2.0944f, -2.7751f }, { 1.2217f, 4.1888f, -0.6458f },
    { 20.0f, 20.0f, 15.89f },
    { 35.278f, 35.278f, 44.4f },
    { -0.1f, 0.8f, -1.5f,   0.1f, 0.8f, -1.5f,   -0.1f, 1.0f, -1.5f,   0.1f, 1.0f, -1.5f },
    { -0.29f, 1.48f, -2.61f, 0.29f, 1.48f, -2.61f, -0.25f, 1.81f, -2.48f, 0.25f, 1.81f, -2.48f },
    0.3770f,            /* base origin over the support at q_stand, feet touching (test_sim_model) */
    { 80.0f, 4.5f },
    { 60.0f, 4.5f },    /* reference Aliengo thrust gains */
    { 40.0f, 4.5f },    /* Kp / 1.5 after lift-off */
    { 40.0f, 4.5f },
    { 0.0f, 4.5f },
    10.0f, 3, 8.0f,
    0.15f, 0.20f, 0.60f,
    0.12f, 0.49f,
    { 0.4f, 0.20f, 0.785398f, 0.5f, 0.523599f, -0.523599f, -0.523599f, -0.785398f, -1.0f, -1.0f, -4.0f, 1.0f, 0.0f },
    { 1.0f, 0.60f, 1.570796f, 5.0f, 1.570796f,  0.523599f,  0.523599f,  0.785398f,  1.0f,  1.0f,  4.0f, 3.0f, 0.3f },
    { -0.6f, -0.6f, -0.4f, -0.2618f, -0.2618f, -1.5708f },
    {  1.2f,  0.6f,  0.4f,  0.2618f,  0.2618f,  1.5708f },
    2.6f,
    2, 0.04f, 1.5f,    /* touchdown on 2 loaded feet; knee clearance [m]; torque margin */
    0.04f, 0.85f,      /* check margins: joint limits [rad], speed fraction (the Go1's until 2026-12-17) */
    0.80f,             /* speed fraction for shortened plans (as the Go1) */
    0.05f, 0.02f,      /* down-jump step clearance (as the Go1) */
    6.0f, 20.0f,        /* landing balance kv [1/s], kw [N m s/rad] (docs/training.md) */
    { 200.0f, 200.0f, 3000.0f },  /* lift-off stopping decelerations (as the Go1, not measured) */
    2,                  /* landing balance on >= 2 loaded feet (as the Go1) */
    0.05f              /* thigh housing radius [m] (aliengo.xml hip geom) */
};
