/* pk_wbc.h - gravity compensation by the minimum-norm contact-force split
 * (thesis eq. 2.10-2.14) and the feed-forward joint torques tau_ff = -J^T f. */
#ifndef PK_WBC_H
#define PK_WBC_H

#include "pk_robot.h"

/* Minimum-norm forces f (4 feet x 3, world-aligned frame) with sum f = w_f and
 * sum (r_i x f_i) = w_m, where r_i = foot_i - CoM.  Feet with contact[i] == 0 get zero force.
 * f = G^T (G G^T)^-1 w (6x6 solve). Returns 0, or nonzero if G G^T is singular. */
int pk_wbc_force_split(const float r_foot[PK_NUM_LEGS][3], const int contact[PK_NUM_LEGS],
                       const float wrench[6], float f[PK_NUM_LEGS][3]);

/* The same, also on two contacts (landing on two feet), where the moment about the line
 * through the feet cannot be produced: sum f = w_f exactly, the moment normal to that line
 * exactly, the moment along it dropped, and the least-norm f doing so (closed form, checked
 * against Eigen).  Three or more contacts: pk_wbc_force_split.  Returns 0, or nonzero for
 * fewer than 2 contacts or feet closer than 1 mm (f = 0). */
int pk_wbc_force_split_ls(const float r_foot[PK_NUM_LEGS][3], const int contact[PK_NUM_LEGS],
                          const float wrench[6], float f[PK_NUM_LEGS][3]);

/* Gravity-compensation wrench (0, 0, m g, 0, 0, 0). */
void pk_wbc_gravity_wrench(const pk_robot_t *rb, float wrench[6]);

/* Eq. 2.14 for one leg whose Jacobian J (base frame, pk_kin_jacobian) the caller already has:
 * tau = -J^T (R^T f). */
void pk_wbc_leg_tau(const float J[3][3], const float R[3][3], const float f[3], float tau[3]);

/* Feed-forward torques for all legs: tau_leg = -J_leg^T (R^T f_leg), with R = base -> world
 * rotation (row-major) and f expressed in the world-aligned frame. */
void pk_wbc_tau_ff(const pk_robot_t *rb, const float q[PK_NUM_JOINTS], const float R[3][3],
                   const float f[PK_NUM_LEGS][3], float tau_ff[PK_NUM_JOINTS]);

/* Stance feed-forward from the measured configuration st: feet by FK, orientation R (B -> S),
 * the wrench split over the loaded feet (foot_force above 5 N; eq. 2.13) and mapped to torques
 * (eq. 2.14).  kv = kw = 0: gravity compensation, wrench (0, 0, m g, 0, 0, 0), on >= 3 loaded
 * feet (else tau = 0).  Landing balance (kv or kw > 0): the wrench also damps the trunk,
 * F = m (g - kv v), M = -kw w, all in S; v = base velocity from the loaded legs' kinematics,
 * v_B = -(J dq + w_B x p_foot) averaged, w from the gyro.  With rb->land_min_feet = 2 it is
 * split already on two loaded feet (least squares, pk_wbc_force_split_ls), so a jump that comes
 * down on two feet (touchdown_min_feet) is held and braked on them instead of sinking on the
 * landing PD alone (the shipped robots use 2, as the shipped policy's later training rounds;
 * docs/controller.md, landing balance).  kv [1/s], kw [N m s/rad]. */
void pk_wbc_stance_ff(const pk_robot_t *rb, const pk_low_state_t *st, const float R[3][3], float kv, float kw,
                      float tau[PK_NUM_JOINTS]);

/* Gravity compensation: pk_wbc_stance_ff with kv = kw = 0. */
void pk_wbc_gravity_comp(const pk_robot_t *rb, const pk_low_state_t *st, const float R[3][3],
                         float tau[PK_NUM_JOINTS]);

#endif
