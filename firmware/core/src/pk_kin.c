/* pk_kin.c - Unitree leg kinematics (Unitree's published joint chain), thesis eq. 2.8 (IK) and 2.9 (J, DLS).
 * Base frame: x forward, y left, z up [m].  Leg chain, all joint frames unrotated at q = 0:
 *   hip_pos --Rx(q_hip)--> (0, s*hip_offset, 0) --Ry(q_thigh)--> (0, 0, -thigh_len)
 *           --Ry(q_calf)--> (0, 0, -calf_len) = foot centre,   s = +1 left (FL, RL), -1 right.
 * In the "leg plane" (the hip-rotated frame) the foot is
 *   x = -l1 sin(q1) - l2 sin(q1 + q2),  y = s*ho,  z = -l1 cos(q1) - l2 cos(q1 + q2).
 * Only float math, no state. */
#include <math.h>
#include <float.h>
#include "pronk/pk_kin.h"
#include "pronk/pk_linalg.h"

/* +1 for the left legs (FL, RL), -1 for the right legs (FR, RR). */
#define PK_KIN_LIMIT_EPS 1e-5f   /* [rad] IK tolerance at the joint limits */

static float leg_side(int leg) { return (leg == PRONK_LEG_FL || leg == PRONK_LEG_RL) ? 1.0f : -1.0f; }

/* Wrap an angle to (-pi, pi] [rad]. */
static float wrap_pi(float a)
{
    while (a > PK_PI) a -= 2.0f * PK_PI;
    while (a <= -PK_PI) a += 2.0f * PK_PI;
    return a;
}

/* Forward kinematics: foot centre in the base frame [m] (the published joint chain). */
void pk_kin_fk(const pk_robot_t *rb, int leg, const float q[3], float p_foot[3])
{
    const float l1 = rb->thigh_len, l2 = rb->calf_len;
    const float y = leg_side(leg) * rb->hip_offset;
    const float x = -l1 * sinf(q[1]) - l2 * sinf(q[1] + q[2]);
    const float z = -l1 * cosf(q[1]) - l2 * cosf(q[1] + q[2]);
    const float c0 = cosf(q[0]), s0 = sinf(q[0]);
    /* rotate the leg-plane point about +x by the hip angle */
    p_foot[0] = rb->hip_pos[leg][0] + x;
    p_foot[1] = rb->hip_pos[leg][1] + c0 * y - s0 * z;
    p_foot[2] = rb->hip_pos[leg][2] + s0 * y + c0 * z;
}

/* Thigh joint centre: the chain stopped at the abduction offset. */
void pk_kin_thigh_joint(const pk_robot_t *rb, int leg, float q_hip, float p[3])
{
    const float y = leg_side(leg) * rb->hip_offset;
    p[0] = rb->hip_pos[leg][0];
    p[1] = rb->hip_pos[leg][1] + cosf(q_hip) * y;
    p[2] = rb->hip_pos[leg][2] + sinf(q_hip) * y;
}

/* Knee centre: the FK chain stopped after the thigh (calf length 0). */
void pk_kin_knee(const pk_robot_t *rb, int leg, const float q[3], float p_knee[3])
{
    const float y = leg_side(leg) * rb->hip_offset;
    const float x = -rb->thigh_len * sinf(q[1]);
    const float z = -rb->thigh_len * cosf(q[1]);
    const float c0 = cosf(q[0]), s0 = sinf(q[0]);
    p_knee[0] = rb->hip_pos[leg][0] + x;
    p_knee[1] = rb->hip_pos[leg][1] + c0 * y - s0 * z;
    p_knee[2] = rb->hip_pos[leg][2] + s0 * y + c0 * z;
}

/* Analytic IK (eq. 2.8), knee-backward branch (calf < 0), foot below the thigh axis in the
 * leg plane (leg-plane z < 0).  Unreachable targets are projected onto the closest reachable
 * solution; every joint is finally clamped to [q_min, q_max]. */
pk_kin_status_t pk_kin_ik(const pk_robot_t *rb, int leg, const float p_foot[3], float q[3])
{
    const float l1 = rb->thigh_len, l2 = rb->calf_len;
    const float ho = leg_side(leg) * rb->hip_offset;
    const float px = p_foot[0] - rb->hip_pos[leg][0];
    const float py = p_foot[1] - rb->hip_pos[leg][1];
    const float pz = p_foot[2] - rb->hip_pos[leg][2];
    pk_kin_status_t st = PK_KIN_OK;
    float L2, zl, D2, D, c2;
    int j;

    /* Abduction: |(py, pz)|^2 = ho^2 + zl^2 (rotation about x keeps the distance). */
    L2 = py * py + pz * pz - ho * ho;
    if (L2 < 0.0f) {             /* target inside the lateral offset cylinder */
        L2 = 0.0f;
        st = PK_KIN_UNREACHABLE;
    }
    zl = -sqrtf(L2);
    /* (py, pz) = Rx(q0) (ho, zl)  ->  q0 = angle(py, pz) - angle(ho, zl) */
    q[0] = wrap_pi(atan2f(pz, py) - atan2f(zl, ho));

    /* Sagittal 2-link problem in the leg plane: foot at (px, zl) from the thigh axis. */
    D2 = px * px + zl * zl;
    D = sqrtf(D2);
    if (D < rb->leg_reach_min || D > rb->leg_reach_max) st = PK_KIN_UNREACHABLE;
    c2 = (D2 - l1 * l1 - l2 * l2) / (2.0f * l1 * l2);
    c2 = pk_clampf(c2, -1.0f, 1.0f);
    q[2] = -acosf(c2);                                   /* knee backward: calf <= 0 */
    /* angle of the foot vector measured from -z towards -x, minus the knee's contribution */
    q[1] = atan2f(-px, -zl) - atan2f(l2 * sinf(q[2]), l1 + l2 * cosf(q[2]));
    q[1] = wrap_pi(q[1]);
    if (q[1] < rb->q_min[1] && q[1] + 2.0f * PK_PI <= rb->q_max[1])
        q[1] += 2.0f * PK_PI;                            /* thigh range can exceed pi */

    for (j = 0; j < 3; ++j) {
        /* within PK_KIN_LIMIT_EPS of a limit counts as on the limit (float rounding) */
        if (q[j] < rb->q_min[j] - PK_KIN_LIMIT_EPS || q[j] > rb->q_max[j] + PK_KIN_LIMIT_EPS) {
            q[j] = pk_clampf(q[j], rb->q_min[j], rb->q_max[j]);
            if (st == PK_KIN_OK) st = PK_KIN_JOINT_LIMIT;
        } else if (q[j] < rb->q_min[j] || q[j] > rb->q_max[j]) {
            q[j] = pk_clampf(q[j], rb->q_min[j], rb->q_max[j]);
        }
    }
    return st;
}

/* Analytic leg Jacobian d p_foot / d q [m/rad], base frame (eq. 2.9). */
void pk_kin_jacobian(const pk_robot_t *rb, int leg, const float q[3], float J[3][3])
{
    const float l1 = rb->thigh_len, l2 = rb->calf_len;
    const float y = leg_side(leg) * rb->hip_offset;
    const float s1 = sinf(q[1]), c1 = cosf(q[1]);
    const float s12 = sinf(q[1] + q[2]), c12 = cosf(q[1] + q[2]);
    const float c0 = cosf(q[0]), s0 = sinf(q[0]);
    const float z = -l1 * c1 - l2 * c12;
    /* leg-plane derivatives (x, z) of the thigh and calf columns */
    const float dx1 = -l1 * c1 - l2 * c12, dz1 = l1 * s1 + l2 * s12;
    const float dx2 = -l2 * c12, dz2 = l2 * s12;
    /* hip column: e_x x (Rx(q0) (x, y, z)) = (0, -pz_rel, py_rel) */
    const float py_rel = c0 * y - s0 * z, pz_rel = s0 * y + c0 * z;

    /* clang-format off */ /* one matrix row per line */
    J[0][0] = 0.0f;    J[0][1] = dx1;       J[0][2] = dx2;
    J[1][0] = -pz_rel; J[1][1] = -s0 * dz1; J[1][2] = -s0 * dz2;
    J[2][0] = py_rel;  J[2][1] = c0 * dz1;  J[2][2] = c0 * dz2;
    /* clang-format on */
}

/* Damped least squares (eq. 2.9 with damping): dq = J^T (J J^T + lambda^2 I)^-1 v.
 * v [m/s] base frame -> dq [rad/s]; lambda [m] (0 gives the plain inverse). */
void pk_kin_dq_from_v(const float J[3][3], const float v[3], float lambda, float dq[3])
{
    float A[3][3], b[3], y[3];
    int i, j, k;
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 3; ++j) {
            float s = 0.0f;
            for (k = 0; k < 3; ++k) s += J[i][k] * J[j][k];
            A[i][j] = s;
        }
        A[i][i] += lambda * lambda;
        b[i] = v[i];
    }
    if (pk_solve(3, &A[0][0], b, y, 0.0f)) {
        dq[0] = dq[1] = dq[2] = 0.0f;
        return;
    }
    for (i = 0; i < 3; ++i) dq[i] = J[0][i] * y[0] + J[1][i] * y[1] + J[2][i] * y[2];
}

/* 1 if all 12 joints lie in [q_min + margin, q_max - margin] [rad] (and are finite). */
int pk_kin_joints_ok(const pk_robot_t *rb, const float q[PK_NUM_JOINTS], float margin)
{
    int i;
    for (i = 0; i < PK_NUM_JOINTS; ++i) {
        const int j = i % 3;
        if (!(q[i] >= rb->q_min[j] + margin && q[i] <= rb->q_max[j] - margin)) return 0;
    }
    return 1;
}

/* Thigh-axis origin -> foot distance [m].  The thigh origin sits at hip_offset from the hip
 * axis, perpendicular to it, so the distance is sqrt(|p - hip|^2 - ho^2) for any hip angle
 * (0 when the foot is inside the offset cylinder). */
float pk_kin_leg_reach(const pk_robot_t *rb, int leg, const float p_foot[3])
{
    const float dx = p_foot[0] - rb->hip_pos[leg][0];
    const float dy = p_foot[1] - rb->hip_pos[leg][1];
    const float dz = p_foot[2] - rb->hip_pos[leg][2];
    const float L2 = dy * dy + dz * dz - rb->hip_offset * rb->hip_offset;
    return sqrtf(dx * dx + (L2 > 0.0f ? L2 : 0.0f));
}

int pk_kin_in_workspace(const pk_robot_t *rb, int leg, const float p_foot[3])
{
    const float dy = p_foot[1] - rb->hip_pos[leg][1];
    const float dz = p_foot[2] - rb->hip_pos[leg][2];
    const float r = pk_kin_leg_reach(rb, leg, p_foot);
    if (dy * dy + dz * dz < rb->hip_offset * rb->hip_offset) return 0;
    return r >= rb->leg_reach_min && r <= rb->leg_reach_max;
}

/* R = Rz(yaw) Ry(pitch) Rx(roll), row-major, body -> world. */
void pk_rot_from_euler(float roll, float pitch, float yaw, float R[3][3])
{
    const float cr = cosf(roll), sr = sinf(roll);
    const float cp = cosf(pitch), sp = sinf(pitch);
    const float cy = cosf(yaw), sy = sinf(yaw);
    /* clang-format off */ /* one matrix row per line */
    R[0][0] = cy * cp; R[0][1] = cy * sp * sr - sy * cr; R[0][2] = cy * sp * cr + sy * sr;
    R[1][0] = sy * cp; R[1][1] = sy * sp * sr + cy * cr; R[1][2] = sy * sp * cr - cy * sr;
    R[2][0] = -sp;     R[2][1] = cp * sr;                R[2][2] = cp * cr;
    /* clang-format on */
}

/* Rotation matrix of the unit quaternion (w, x, y, z); the input is normalised first
 * (identity for a zero quaternion). */
void pk_rot_from_quat(const float q_wxyz[4], float R[3][3])
{
    float w = q_wxyz[0], x = q_wxyz[1], y = q_wxyz[2], z = q_wxyz[3];
    const float n2 = w * w + x * x + y * y + z * z;
    if (!(n2 > FLT_MIN)) {
        w = 1.0f;
        x = y = z = 0.0f;
    } else {
        const float inv = 1.0f / sqrtf(n2);
        w *= inv;
        x *= inv;
        y *= inv;
        z *= inv;
    }
    /* clang-format off */ /* one matrix row per line */
    R[0][0] = 1.0f - 2.0f * (y * y + z * z); R[0][1] = 2.0f * (x * y - w * z); R[0][2] = 2.0f * (x * z + w * y);
    R[1][0] = 2.0f * (x * y + w * z); R[1][1] = 1.0f - 2.0f * (x * x + z * z); R[1][2] = 2.0f * (y * z - w * x);
    R[2][0] = 2.0f * (x * z - w * y); R[2][1] = 2.0f * (y * z + w * x); R[2][2] = 1.0f - 2.0f * (x * x + y * y);
    /* clang-format on */
}

/* ZYX Euler angles (roll, pitch, yaw) [rad] of a quaternion; pitch in [-pi/2, pi/2]. */
void pk_euler_from_quat(const float q_wxyz[4], float rpy[3])
{
    float R[3][3];
    pk_rot_from_quat(q_wxyz, R);
    rpy[0] = atan2f(R[2][1], R[2][2]);
    rpy[1] = asinf(pk_clampf(-R[2][0], -1.0f, 1.0f));
    rpy[2] = atan2f(R[1][0], R[0][0]);
}

/* World angular velocity from ZYX Euler angles (roll, pitch, yaw) and their rates. */
void pk_omega_from_euler_rates(const float e[3], const float de[3], float w[3])
{
    float cy = cosf(e[2]), sy = sinf(e[2]), cp = cosf(e[1]), sp = sinf(e[1]);
    w[0] = cy * cp * de[0] - sy * de[1];
    w[1] = sy * cp * de[0] + cy * de[1];
    w[2] = -sp * de[0] + de[2];
}

/* R_sb = Rz(-yaw0) R_wb. */
void pk_rot_stance(float yaw0, const float quat[4], float R_sb[3][3])
{
    float R_wb[3][3], Rz[3][3];
    pk_rot_from_quat(quat, R_wb);
    pk_rot_from_euler(0.0f, 0.0f, -yaw0, Rz);
    pk_mat_mul(PK_C3(Rz), PK_C3(R_wb), R_sb);
}
