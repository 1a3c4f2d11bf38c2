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

#endif
