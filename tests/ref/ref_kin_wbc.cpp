// ref_kin_wbc.cpp - independent double-precision reference (Eigen 3.4) for the firmware
// kinematics, Jacobian, DLS, rotation helpers and the minimum-norm force split.
//
// Written differently from the C code on purpose:
//   * FK chains rigid transforms (Eigen::Translation * AngleAxis) exactly as the URDF tree
//     of the published chain reads, instead of the closed-form leg-plane expressions;
//   * the Jacobian comes from forward-mode automatic differentiation of that chain
//     (Eigen::AutoDiffScalar), not from the hand-derived columns;
//   * the force split is f = pinv(G) w with G built as a dense 6 x 3n matrix and the
//     pseudo-inverse from a complete orthogonal decomposition (eq. 2.13), instead of the
//     6 x 6 normal-equation elimination;
//   * DLS via an LDLT solve, rotations from AngleAxis / Quaterniond.
// Inputs are generated in float and passed identically to both sides (converted exactly to
// double for Eigen), so the differences measure only the C code's float arithmetic.
//
// Tolerance: |c - ref| <= ATOL + RTOL * scale, scale = max |ref| of that quantity.
//   ATOL = 1e-5 (m, rad, unitless): float epsilon 6e-8 times the ~10-100 operations of a
//     chain is ~1e-6; 1e-5 leaves a 10x margin while catching any modelling error
//     (a wrong sign or a dropped offset is >= 1e-3).
//   RTOL = 1e-5: the force split solves a 6x6 system whose condition number is ~1e2 here
//     (unit force block vs 0.01-0.1 m^2 moment block), so float round-off is ~kappa * eps
//     ~ 1e-5 relative to the largest force; the same relative bound covers the torques.
//     Where a sample is worse conditioned than that (DLS near a folded knee: J J^T squares
//     the leg's conditioning; a 3-foot tripod with the CoM near an edge), the relative
//     tolerance becomes 4 * FLT_EPSILON * kappa, kappa the condition number of the matrix
//     the C code actually factorises (a backward-stable solve has relative error
//     <= c * kappa * eps; c = 4 covers forming the matrix and the back substitution).
// Reported per quantity: the largest |diff| and the largest |diff| / tolerance (< 1 passes).
#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

extern "C" {
#include "pronk/pk_kin.h"
#include "pronk/pk_wbc.h"
}

namespace {

constexpr double ATOL = 1e-5;
constexpr double RTOL = 1e-5;
// Ill-conditioned samples: relative tolerance c * kappa * eps_float with c = 4.
double cond_factor(double kappa) { return std::max(1.0, 4.0 * FLT_EPSILON * kappa / RTOL); }

template <typename S> using Vec3 = Eigen::Matrix<S, 3, 1>;

// Foot centre in the base frame by chaining the URDF joint transforms (generic scalar).
template <typename S>
Vec3<S> fk_chain(const pk_robot_t &rb, int leg, const Vec3<S> &q)
{
    using Tr = Eigen::Transform<S, 3, Eigen::Isometry>;
    const double side = (leg == PRONK_LEG_FL || leg == PRONK_LEG_RL) ? 1.0 : -1.0;
    Tr T = Tr::Identity();
    T.translate(Vec3<S>(S(rb.hip_pos[leg][0]), S(rb.hip_pos[leg][1]), S(rb.hip_pos[leg][2])));
    T.rotate(Eigen::AngleAxis<S>(q(0), Vec3<S>::UnitX()));                 // hip (abduction)
    T.translate(Vec3<S>(S(0), S(side * rb.hip_offset), S(0)));             // thigh joint origin
    T.rotate(Eigen::AngleAxis<S>(q(1), Vec3<S>::UnitY()));                 // thigh (hip pitch)
    T.translate(Vec3<S>(S(0), S(0), S(-rb.thigh_len)));                     // knee
    T.rotate(Eigen::AngleAxis<S>(q(2), Vec3<S>::UnitY()));                 // calf (knee)
    T.translate(Vec3<S>(S(0), S(0), S(-rb.calf_len)));                      // foot centre
    return T * Vec3<S>::Zero();
}

Eigen::Matrix3d jacobian_autodiff(const pk_robot_t &rb, int leg, const Eigen::Vector3d &q)
{
    using AD = Eigen::AutoDiffScalar<Eigen::Vector3d>;
    Vec3<AD> qa;
    for (int i = 0; i < 3; ++i) qa(i) = AD(q(i), 3, i);
    const Vec3<AD> p = fk_chain<AD>(rb, leg, qa);
    Eigen::Matrix3d J;
    for (int r = 0; r < 3; ++r) J.row(r) = p(r).derivatives().transpose();
    return J;
}

struct Stat {
    std::string name;
    double max_abs = 0.0, max_ratio = 0.0;   // worst |diff| and worst |diff| / tolerance
    long n = 0, bad = 0;
    // sc: scale of the quantity (max |ref| of the vector); extra: >= 1 conditioning factor
    void add(double c, double ref, double sc, double extra = 1.0)
    {
        const double e = std::fabs(c - ref);
        const double tol = ATOL + RTOL * sc * extra;
        if (!(e <= tol)) {
            if (bad < 5) std::printf("  MISMATCH %s: c %.9g ref %.9g |diff| %.3g tol %.3g\n", name.c_str(), c, ref, e, tol);
            ++bad;
        }
        if (e > max_abs) max_abs = e;
        if (e / tol > max_ratio) max_ratio = e / tol;
        ++n;
    }
    void report() const
    {
        std::printf("%-26s n=%-6ld max|diff| = %-9.3g worst diff/tol = %-6.3f %s\n", name.c_str(), n,
                    max_abs, max_ratio, bad ? "FAIL" : "ok");
    }
};

Eigen::Matrix3d skew(const Eigen::Vector3d &r)
{
    Eigen::Matrix3d S;
    S << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    return S;
}

} // namespace

int main()
{
    std::mt19937 gen(12345u);
    auto U = [&gen](double lo, double hi) {
        return static_cast<float>(std::uniform_real_distribution<double>(lo, hi)(gen));
    };
    const pk_robot_t *robots[2] = { &pk_robot_go1, &pk_robot_aliengo };
    Stat s_fk{ "FK [m]" }, s_jac{ "Jacobian [m/rad]" }, s_ik{ "IK -> ref FK [m]" },
        s_ikq{ "IK joint angles [rad]" }, s_dls{ "DLS dq [rad/s]" }, s_rot{ "rotations [-]" },
        s_f4{ "force split 4 feet [N]" }, s_f3{ "force split 3 feet [N]" },
        s_f2{ "2-foot ls split [N]" }, s_tau{ "tau_ff [N m]" };
    const int N = 2000;
    double s_kappa_max = 0.0;

    for (int r = 0; r < 2; ++r) {
        const pk_robot_t &rb = *robots[r];
        for (int k = 0; k < N; ++k) {
            const int leg = k % PK_NUM_LEGS;
            float q[3];
            for (int i = 0; i < 3; ++i) q[i] = U(rb.q_min[i], rb.q_max[i]);
            const Eigen::Vector3d qd(q[0], q[1], q[2]);

            // FK
            float p[3];
            pk_kin_fk(&rb, leg, q, p);
            const Eigen::Vector3d pe = fk_chain<double>(rb, leg, qd);
            for (int i = 0; i < 3; ++i) s_fk.add(p[i], pe(i), pe.cwiseAbs().maxCoeff());

            // Jacobian
            float J[3][3];
            pk_kin_jacobian(&rb, leg, q, J);
            const Eigen::Matrix3d Je = jacobian_autodiff(rb, leg, qd);
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) s_jac.add(J[i][j], Je(i, j), Je.cwiseAbs().maxCoeff());

            // DLS with lambda 0.01, Eigen LDLT of J J^T + lambda^2 I
            float v[3] = { U(-1, 1), U(-1, 1), U(-1, 1) }, dq[3];
            const double lam = 0.01;
            pk_kin_dq_from_v(J, v, static_cast<float>(lam), dq);
            const Eigen::Vector3d ve(v[0], v[1], v[2]);
            const Eigen::Matrix3d Jf = Je;
            const Eigen::Vector3d dqe =
                Jf.transpose() * (Jf * Jf.transpose() + lam * lam * Eigen::Matrix3d::Identity()).ldlt().solve(ve);
            // DLS solves with A = J J^T + lambda^2 I, whose condition number kappa(A) (up to ~1e4
            // for a folded knee) multiplies the float round-off (see cond_factor).
            const Eigen::Matrix3d A = Jf * Jf.transpose() + lam * lam * Eigen::Matrix3d::Identity();
            const Eigen::Vector3d ev = A.selfadjointView<Eigen::Lower>().eigenvalues();
            const double kappa = ev.maxCoeff() / ev.minCoeff();
            for (int i = 0; i < 3; ++i)
                s_dls.add(dq[i], dqe(i), dqe.cwiseAbs().maxCoeff(), cond_factor(kappa));

            // IK on reachable targets of the modelled branch (foot below the thigh axis)
            const double zl = -rb.thigh_len * std::cos(qd(1)) - rb.calf_len * std::cos(qd(1) + qd(2));
            const double reach = std::hypot(-rb.thigh_len * std::sin(qd(1)) - rb.calf_len * std::sin(qd(1) + qd(2)), zl);
            if (zl < -0.02 && reach > rb.leg_reach_min + 1e-3 && reach < rb.leg_reach_max - 1e-3) {
                float pt[3] = { static_cast<float>(pe(0)), static_cast<float>(pe(1)), static_cast<float>(pe(2)) };
                float qi[3];
                const pk_kin_status_t st = pk_kin_ik(&rb, leg, pt, qi);
                if (st != PK_KIN_OK) {
                    std::printf("  IK status %d for %s leg %d\n", static_cast<int>(st), rb.name, leg);
                    s_ik.bad++;
                }
                const Eigen::Vector3d pr = fk_chain<double>(rb, leg, Eigen::Vector3d(qi[0], qi[1], qi[2]));
                for (int i = 0; i < 3; ++i) s_ik.add(pr(i), pt[i], 1.0);
                for (int i = 0; i < 3; ++i) s_ikq.add(qi[i], qd(i), 0.0 /* q near limits: no relative slack */);
            }
        }
    }

    // Rotation helpers vs AngleAxis / Quaterniond
    for (int k = 0; k < 2000; ++k) {
        const float roll = U(-1.5, 1.5), pitch = U(-1.5, 1.5), yaw = U(-3.1, 3.1);
        float R[3][3];
        pk_rot_from_euler(roll, pitch, yaw, R);
        const Eigen::Matrix3d Re = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX())).toRotationMatrix();
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) s_rot.add(R[i][j], Re(i, j), 1.0);
        Eigen::Quaterniond qe(Re);
        const float qf[4] = { static_cast<float>(qe.w()), static_cast<float>(qe.x()),
                              static_cast<float>(qe.y()), static_cast<float>(qe.z()) };
        float Rq[3][3], rpy[3];
        pk_rot_from_quat(qf, Rq);
        const Eigen::Matrix3d Rqe =
            Eigen::Quaterniond(qf[0], qf[1], qf[2], qf[3]).normalized().toRotationMatrix();
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) s_rot.add(Rq[i][j], Rqe(i, j), 1.0);
        pk_euler_from_quat(qf, rpy);
        const Eigen::Matrix3d Rb = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX())).toRotationMatrix();
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) s_rot.add(Rb(i, j), Rqe(i, j), 1.0);
    }

    // Force split and feed-forward torques on random stances, orientations and wrenches
    for (int r = 0; r < 2; ++r) {
        const pk_robot_t &rb = *robots[r];
        for (int k = 0; k < 1000; ++k) {
            float qa[PK_NUM_JOINTS];
            for (int j = 0; j < PK_NUM_JOINTS; ++j) qa[j] = rb.q_stand[j] + U(-0.3, 0.3);
            float R[3][3];
            pk_rot_from_euler(U(-0.4, 0.4), U(-0.4, 0.4), U(-3.1, 3.1), R);
            Eigen::Matrix3d Re;
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) Re(i, j) = R[i][j];
            float rf[PK_NUM_LEGS][3];
            for (int leg = 0; leg < PK_NUM_LEGS; ++leg) {
                float pb[3];
                pk_kin_fk(&rb, leg, &qa[3 * leg], pb);
                const Eigen::Vector3d pw = Re * (fk_chain<double>(rb, leg, Eigen::Vector3d(qa[3 * leg], qa[3 * leg + 1], qa[3 * leg + 2])) -
                                                 Eigen::Vector3d(rb.com_offset[0], rb.com_offset[1], rb.com_offset[2]));
                for (int i = 0; i < 3; ++i) rf[leg][i] = static_cast<float>(pw(i));
            }
            float w[6];
            pk_wbc_gravity_wrench(&rb, w);
            for (int i = 0; i < 6; ++i) w[i] += U(-5, 5);
            const Eigen::Map<const Eigen::Matrix<float, 6, 1>> wf(w);
            const Eigen::Matrix<double, 6, 1> we = wf.cast<double>();

            for (int pass = 0; pass < 2; ++pass) {
                int contact[PK_NUM_LEGS] = { 1, 1, 1, 1 };
                if (pass == 1) contact[k % PK_NUM_LEGS] = 0;
                std::vector<int> idx;
                for (int leg = 0; leg < PK_NUM_LEGS; ++leg)
                    if (contact[leg]) idx.push_back(leg);
                Eigen::MatrixXd G(6, 3 * static_cast<int>(idx.size()));
                for (size_t c = 0; c < idx.size(); ++c) {
                    const Eigen::Vector3d ri(rf[idx[c]][0], rf[idx[c]][1], rf[idx[c]][2]);
                    G.block<3, 3>(0, 3 * c).setIdentity();
                    G.block<3, 3>(3, 3 * c) = skew(ri);
                }
                const Eigen::VectorXd fe = G.completeOrthogonalDecomposition().pseudoInverse() * we;
                float f[PK_NUM_LEGS][3];
                const int rc = pk_wbc_force_split(rf, contact, w, f);
                Stat &s = pass == 0 ? s_f4 : s_f3;
                if (rc != 0) { std::printf("  force split returned %d\n", rc); s.bad++; }
                const double sc = fe.cwiseAbs().maxCoeff();
                // conditioning of the (lever-equilibrated) 6x6 system the C code solves
                double L2 = 0.0;
                for (int leg : idx) L2 += Eigen::Vector3d(rf[leg][0], rf[leg][1], rf[leg][2]).squaredNorm();
                Eigen::MatrixXd Gs = G;
                Gs.bottomRows<3>() /= std::sqrt(L2 / static_cast<double>(idx.size()));
                const Eigen::VectorXd sv = Gs.jacobiSvd().singularValues();
                const double kappa = (sv(0) * sv(0)) / (sv(5) * sv(5));
                if (kappa > s_kappa_max) s_kappa_max = kappa;
                const double extra = cond_factor(kappa);
                Eigen::VectorXd fall = Eigen::VectorXd::Zero(12);
                for (size_t c = 0; c < idx.size(); ++c) fall.segment<3>(3 * idx[c]) = fe.segment<3>(3 * c);
                for (int leg = 0; leg < PK_NUM_LEGS; ++leg)
                    for (int i = 0; i < 3; ++i) s.add(f[leg][i], fall(3 * leg + i), sc, extra);

                if (pass == 1) {
                    // two feet (pk_wbc_force_split_ls): among the splits with sum f = w_f
                    // (f = f0 + N z, N an orthonormal null-space basis of [I I]) the least-
                    // norm minimiser of |G_m f - w_m|, z = (G_m N)^+ (w_m - G_m f0)
                    static const int pairs[6][2] = { { 0, 1 }, { 0, 2 }, { 0, 3 }, { 1, 2 }, { 1, 3 }, { 2, 3 } };
                    const int a = pairs[k % 6][0], b = pairs[k % 6][1];
                    int c2[PK_NUM_LEGS] = { 0, 0, 0, 0 };
                    c2[a] = c2[b] = 1;
                    Eigen::Matrix<double, 3, 6> Gm;
                    Gm.leftCols<3>() = skew(Eigen::Vector3d(rf[a][0], rf[a][1], rf[a][2]));
                    Gm.rightCols<3>() = skew(Eigen::Vector3d(rf[b][0], rf[b][1], rf[b][2]));
                    Eigen::Matrix<double, 6, 1> f0;
                    f0 << 0.5 * we.head<3>(), 0.5 * we.head<3>();
                    Eigen::Matrix<double, 6, 3> N;
                    N << Eigen::Matrix3d::Identity(), -Eigen::Matrix3d::Identity();
                    N /= std::sqrt(2.0);
                    const Eigen::Matrix<double, 3, 3> GN = Gm * N;
                    const Eigen::Vector3d z = GN.completeOrthogonalDecomposition().pseudoInverse() * (we.tail<3>() - Gm * f0);
                    const Eigen::Matrix<double, 6, 1> f2e = f0 + N * z;
                    float f2[PK_NUM_LEGS][3];
                    if (pk_wbc_force_split_ls(rf, c2, w, f2) != 0) { std::printf("  two-foot split refused\n"); s_f2.bad++; }
                    const double sc2 = f2e.cwiseAbs().maxCoeff();
                    for (int i = 0; i < 3; ++i) {
                        s_f2.add(f2[a][i], f2e(i), sc2);
                        s_f2.add(f2[b][i], f2e(3 + i), sc2);
                    }
                }

                if (pass == 0) {
                    // tau_ff from the same (C) forces: -J^T R^T f with the autodiff Jacobian
                    float tau[PK_NUM_JOINTS];
                    pk_wbc_tau_ff(&rb, qa, R, f, tau);
                    Eigen::VectorXd te(12);
                    for (int leg = 0; leg < PK_NUM_LEGS; ++leg) {
                        const Eigen::Matrix3d Jl = jacobian_autodiff(rb, leg, Eigen::Vector3d(qa[3 * leg], qa[3 * leg + 1], qa[3 * leg + 2]));
                        const Eigen::Vector3d fl(f[leg][0], f[leg][1], f[leg][2]);
                        te.segment<3>(3 * leg) = -Jl.transpose() * (Re.transpose() * fl);
                    }
                    const double tsc = te.cwiseAbs().maxCoeff();
                    for (int j = 0; j < 12; ++j) s_tau.add(tau[j], te(j), tsc);
                }
            }
        }
    }

    const Stat *all[] = { &s_fk, &s_jac, &s_ik, &s_ikq, &s_dls, &s_rot, &s_f4, &s_f3, &s_f2, &s_tau };
    long bad = 0;
    std::printf("ref_kin_wbc: C (float) vs Eigen (double), tol = %.0e + %.0e * scale\n", ATOL, RTOL);
    for (const Stat *s : all) {
        s->report();
        bad += s->bad;
        if (s->n == 0) { std::printf("  %s: no samples\n", s->name.c_str()); bad++; }
    }
    std::printf("(max condition number of the equilibrated G G^T solved by the C code: %.3g)\n", s_kappa_max);
    std::printf(bad ? "ref_kin_wbc: FAILED (%ld)\n" : "ref_kin_wbc: all within tolerance\n", bad);
    return bad ? 1 : 0;
}
