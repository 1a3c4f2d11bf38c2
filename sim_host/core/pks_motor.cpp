// pks_motor.cpp - motor model: PD + feed-forward clipped to the torque-speed envelope tau_max (1 - dq / dq_max).
#include <cmath>
#include "pks_sim.h"

static double clampd(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

extern "C" void pks_motor_envelope(const pk_robot_t *rb, int jt, double dq, double *lo, double *hi) {
    const double tmax = rb->tau_max[jt], vmax = rb->dq_max[jt];
    const double r = dq / vmax; // speed as a fraction of the no-load speed
    *hi = clampd(tmax * (1.0 - r), 0.0, tmax); // [N m]
    *lo = clampd(tmax * (-1.0 - r), -tmax, 0.0);
}

extern "C" double pks_motor_torque(const pk_robot_t *rb, int jt, double q, double dq, double q_des,
                                   double dq_des, double kp, double kd, double tau_ff) {
    double tau = kp * (q_des - q) + kd * (dq_des - dq) + tau_ff;
    if (!std::isfinite(tau)) tau = 0.0; // a NaN command must not poison the physics
    double lo, hi;
    pks_motor_envelope(rb, jt, dq, &lo, &hi);
    return clampd(tau, lo, hi);
}
