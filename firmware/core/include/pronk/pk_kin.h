/* pk_kin.h - leg kinematics: FK, analytic IK, leg Jacobian, workspace checks.
 * All positions are foot centres in the base frame [m]; q = (hip, thigh, calf) [rad].
 * Axes: hip about +x, thigh and calf about +y (all legs, no flips); left legs have the
 * abduction offset at +y, right legs at -y. */
#ifndef PK_KIN_H
#define PK_KIN_H

#include "pk_robot.h"

typedef enum {
    PK_KIN_OK = 0,
    PK_KIN_UNREACHABLE = 1,   /* target outside [leg_reach_min, leg_reach_max] or lateral offset */
    PK_KIN_JOINT_LIMIT = 2    /* solution exists but violates q_min/q_max */
} pk_kin_status_t;

/* Foot position in the base frame for leg `leg` at joint angles q. */
void pk_kin_fk(const pk_robot_t *rb, int leg, const float q[3], float p_foot[3]);

/* Knee (calf joint) centre in the base frame for leg `leg` at joint angles q. */
void pk_kin_knee(const pk_robot_t *rb, int leg, const float q[3], float p_knee[3]);
/* Thigh joint centre (hip_offset out along the abduction-rotated y) in the base frame for leg
 * `leg` at hip angle q_hip. */
void pk_kin_thigh_joint(const pk_robot_t *rb, int leg, float q_hip, float p[3]);

/* Analytic IK: joint angles placing the foot at p_foot (base frame). Knee-backward
 * branch (calf < 0) as on the Go1. Returns PK_KIN_OK, or a status with q still filled with
 * the closest solution (clamped). */
pk_kin_status_t pk_kin_ik(const pk_robot_t *rb, int leg, const float p_foot[3], float q[3]);

/* Leg Jacobian d p_foot / d q (3x3, row-major J[r][c]) in the base frame. */
void pk_kin_jacobian(const pk_robot_t *rb, int leg, const float q[3], float J[3][3]);

/* Joint velocity from a foot velocity (base frame) by damped least squares
 * dq = J^T (J J^T + lambda^2 I)^-1 v (eq. 2.9 with damping near the knee singularity). */
void pk_kin_dq_from_v(const float J[3][3], const float v[3], float lambda, float dq[3]);

/* 1 if every joint is within [q_min + margin, q_max - margin]. */
int pk_kin_joints_ok(const pk_robot_t *rb, const float q[PK_NUM_JOINTS], float margin);

/* Distance from the thigh (hip pitch) axis origin to the foot, and workspace test
 * (1 when within [leg_reach_min, leg_reach_max]). */
float pk_kin_leg_reach(const pk_robot_t *rb, int leg, const float p_foot[3]);
int pk_kin_in_workspace(const pk_robot_t *rb, int leg, const float p_foot[3]);

/* Rotation helpers (ZYX Euler: R = Rz(yaw) Ry(pitch) Rx(roll)); R is row-major 3x3. */
void pk_rot_from_euler(float roll, float pitch, float yaw, float R[3][3]);
void pk_rot_from_quat(const float q_wxyz[4], float R[3][3]);
void pk_euler_from_quat(const float q_wxyz[4], float rpy[3]);
/* World angular velocity w [rad/s] from ZYX Euler angles e = (roll, pitch, yaw) [rad] and their
 * rates de [rad/s]. */
void pk_omega_from_euler_rates(const float e[3], const float de[3], float w[3]);
/* R_sb: body -> stance frame rotation from the IMU quaternion (body -> world) and the stance
 * heading yaw0 [rad] (the stance frame is the world yawed by yaw0). */
void pk_rot_stance(float yaw0, const float quat[4], float R_sb[3][3]);

#endif
