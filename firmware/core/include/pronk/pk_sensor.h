/* pk_sensor.h - plausibility of one low_state reading (pk_low_state_t) before the controller
 * uses it.  A reading is bad when any value is NaN / inf, the IMU quaternion is not a unit
 * quaternion within PK_SENSOR_QUAT_TOL, a joint position lies more than PK_SENSOR_Q_MARGIN
 * outside the robot's joint limits, a joint speed exceeds PK_SENSOR_DQ_FACTOR x its limit, a
 * joint torque PK_SENSOR_TAU_FACTOR x its stall torque, a foot force is negative or above
 * PK_SENSOR_FOOT_WEIGHTS x the robot's weight, or a gyro / accelerometer axis reads past the
 * full scale of a MEMS IMU (a finite but absurd value would otherwise reach the landing's
 * balance feedback and overflow a feed-forward torque to inf).  The phase machine (pk_jump.c) holds its last command on a bad
 * reading for at most PK_SENSOR_HOLD_TICKS consecutive ticks, then damps (PK_REASON_SENSOR). */
#ifndef PK_SENSOR_H
#define PK_SENSOR_H

#include "pk_robot.h"

#define PK_SENSOR_QUAT_TOL     0.05f /* allowed | |quat| - 1 | [-] */
#define PK_SENSOR_Q_MARGIN     0.3f /* joint reading this far outside [q_min, q_max] is implausible [rad] */
#define PK_SENSOR_DQ_FACTOR    3.0f /* |dq| above this x dq_max is implausible [-] */
#define PK_SENSOR_TAU_FACTOR   2.0f /* |tau_est| above this x tau_max is implausible [-] */
#define PK_SENSOR_FOOT_WEIGHTS 10.0f /* a foot force above this x m g is implausible [-] */
#define PK_SENSOR_GYRO_MAX     34.9f /* |gyro| per axis: +-2000 deg/s full scale [rad/s] */
#define PK_SENSOR_ACCEL_MAX    156.9f /* |accel| per axis: +-16 g full scale [m/s^2] */
#define PK_SENSOR_HOLD_TICKS   10 /* consecutive bad readings answered with the last command [ticks] */

/* What is wrong with a reading (the first check that fails, in this order). */
typedef enum {
    PK_SENSOR_OK = 0,
    PK_SENSOR_NOT_FINITE, /* NaN / inf in any field */
    PK_SENSOR_QUAT_NORM, /* quaternion norm outside 1 +- PK_SENSOR_QUAT_TOL */
    PK_SENSOR_JOINT_RANGE, /* q outside the joint limits by more than PK_SENSOR_Q_MARGIN */
    PK_SENSOR_JOINT_SPEED, /* |dq| > PK_SENSOR_DQ_FACTOR x dq_max */
    PK_SENSOR_JOINT_TORQUE, /* |tau_est| > PK_SENSOR_TAU_FACTOR x tau_max */
    PK_SENSOR_FOOT_FORCE, /* foot_force < 0 or > PK_SENSOR_FOOT_WEIGHTS x m g */
    PK_SENSOR_IMU_RANGE /* |gyro| > PK_SENSOR_GYRO_MAX or |accel| > PK_SENSOR_ACCEL_MAX */
} pk_sensor_fault_t;

pk_sensor_fault_t pk_sensor_check(const pk_robot_t *rb, const pk_low_state_t *st);

#endif
