// pks_perturb.cpp - a robot that is not the model (pks_perturb_t, PKS_PERTURB_FIELDS in
// pks_sim.h): the table, its range check, and the changes to the compiled model and the motor
// model's robot struct.  A field at its nominal value changes nothing.
#include <cmath>
#include <cstdio>
#include "pks_internal.h"

namespace {

struct Row {
    const char *name, *unit, *what;
    double nominal, lo, hi;
};

const Row kRows[] = {
#define PKS_PERTURB_ROW_(n, nom, lo, hi, unit, what) {#n, unit, what, nom, lo, hi},
    PKS_PERTURB_FIELDS(PKS_PERTURB_ROW_)
#undef PKS_PERTURB_ROW_
};
constexpr int kCount = (int)(sizeof kRows / sizeof kRows[0]);

double value(const pks_perturb_t &p, int i) { return reinterpret_cast<const double *>(&p)[i]; }

}  // namespace

extern "C" int pks_perturb_count(void) { return kCount; }
extern "C" const char *pks_perturb_name(int i) { return i >= 0 && i < kCount ? kRows[i].name : nullptr; }
extern "C" const char *pks_perturb_unit(int i) { return i >= 0 && i < kCount ? kRows[i].unit : nullptr; }
extern "C" const char *pks_perturb_what(int i) { return i >= 0 && i < kCount ? kRows[i].what : nullptr; }

extern "C" int pks_perturb_range(int i, double out[3]) {
    if (i < 0 || i >= kCount) return -1;
    out[0] = kRows[i].nominal;
    out[1] = kRows[i].lo;
    out[2] = kRows[i].hi;
    return 0;
}

extern "C" double *pks_perturb_field(pks_perturb_t *p, int i) {
    static_assert(sizeof(pks_perturb_t) == kCount * sizeof(double), "pks_perturb_t: doubles only");
    return i >= 0 && i < kCount ? reinterpret_cast<double *>(p) + i : nullptr;
}

extern "C" void pks_perturb_default(pks_perturb_t *p) {
    for (int i = 0; i < kCount; ++i) *pks_perturb_field(p, i) = kRows[i].nominal;
}

extern "C" int pks_perturb_check(const pks_perturb_t *p, char *err, int errlen) {
    for (int i = 0; i < kCount; ++i) {
        const double v = value(*p, i);
        if (v == kRows[i].nominal || (v >= kRows[i].lo && v <= kRows[i].hi)) continue;  // NaN fails
        if (err && errlen > 0)
            std::snprintf(err, (size_t)errlen, "perturbation %s = %g %s outside [%g, %g] (nominal %g)",
                          kRows[i].name, v, kRows[i].unit, kRows[i].lo, kRows[i].hi, kRows[i].nominal);
        return -1;
    }
    return 0;
}

namespace pks {

// Mass scale and CoM shift of the robot bodies (every body but the world).
static void perturb_mass(mjModel *m, int trunk, const pks_perturb_t &p) {
    double total = 0.0;
    for (int b = 1; b < m->nbody; ++b) {
        m->body_mass[b] *= p.mass_scale;
        for (int a = 0; a < 3; ++a) m->body_inertia[3 * b + a] *= p.mass_scale;
        total += m->body_mass[b];
    }
    const double lever = total / m->body_mass[trunk];  // trunk CoM shift per whole-robot shift
    m->body_ipos[3 * trunk + 0] += lever * p.com_x;
    m->body_ipos[3 * trunk + 1] += lever * p.com_y;
}

void slope_quat(const pks_perturb_t &p, double q[4]) {
    const double qx[4] = {std::cos(0.5 * p.slope_x), std::sin(0.5 * p.slope_x), 0, 0};
    const double qy[4] = {std::cos(0.5 * p.slope_y), 0, std::sin(0.5 * p.slope_y), 0};
    mju_mulQuat(q, qx, qy);  // the ground's frame in the world: about x, then about y
}

bool perturb_model(mjModel *m, const Index &ix, const pks_perturb_t &p) {
    const pks_perturb_t nom = [] {
        pks_perturb_t n;
        pks_perturb_default(&n);
        return n;
    }();
    const bool mass = p.mass_scale != nom.mass_scale || p.com_x != nom.com_x || p.com_y != nom.com_y;
    if (mass) perturb_mass(m, ix.trunk_body, p);
    for (int l = 0; l < PK_NUM_LEGS; ++l) m->geom_friction[3 * ix.foot_geom[l]] = p.friction;
    if (p.contact_tc != nom.contact_tc)
        for (int g = 0; g < m->ngeom; ++g) m->geom_solref[mjNREF * g] = p.contact_tc;
    if (p.slope_x != nom.slope_x || p.slope_y != nom.slope_y) {
        double q[4], g[3];
        slope_quat(p, q);
        const double gw[3] = {0.0, 0.0, -std::sqrt(mju_dot3(m->opt.gravity, m->opt.gravity))};
        double qi[4];
        mju_negQuat(qi, q);
        mju_rotVecQuat(g, gw, qi);  // true gravity in the ground's frame
        mju_copy3(m->opt.gravity, g);
    }
    return mass;
}

void perturb_robot(pk_robot_t *rb, const pks_perturb_t &p) {
    pks_perturb_t nom;
    pks_perturb_default(&nom);
    if (p.motor_scale == nom.motor_scale) return;
    for (int j = 0; j < 3; ++j) rb->tau_max[j] = (float)(rb->tau_max[j] * p.motor_scale);
}

}  // namespace pks
