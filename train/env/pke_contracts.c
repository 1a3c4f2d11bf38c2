/* pke_contracts.c - the contracts Python reads from the library instead of retyping them:
 * the enumerations (pk_codes.h, PKE_OUTCOME_LIST), named constants and the robot struct
 * (PK_ROBOT_FIELDS), the action vector (PK_ACTION_LIST, pk_types.h), the target fields
 * (PK_TARGET_FIELDS) and the policy's sizes (pk_policy.h), all generated from their one
 * definition. */
#include "pke_env.h"
#include "pke_scene.h"

#include <stddef.h>
#include <string.h>

#include "pronk/pk_codes.h"
#include "pronk/pk_jump.h"
#include "pronk/pk_policy.h"
#include "pks_sim.h"

/* ---------------- enumerations ---------------- */
#define NAME_(suffix, name) #name,
static const char *const phase_names[] = { PK_PHASE_LIST(NAME_) };
static const char *const result_names[] = { PK_RESULT_LIST(NAME_) };
static const char *const reason_names[] = { PK_REASON_LIST(NAME_) };
static const char *const outcome_names[] = { PKE_OUTCOME_LIST(NAME_) };
static const char *const action_names[] = { PK_ACTION_LIST(NAME_) };
#undef NAME_
#define TNAME_(name, unit) #name,
static const char *const target_names[] = { PK_TARGET_FIELDS(TNAME_) };
#undef TNAME_
#define N_NAMES_(a) ((int)(sizeof a / sizeof a[0]))

/* The dimensions are the lists' lengths; the action enum counts 0 .. PK_ACTION_DIM - 1. */
typedef char check_action_dim[N_NAMES_(action_names) == PK_ACTION_DIM ? 1 : -1];
typedef char check_action_enum[PK_A_D == PK_ACTION_DIM - 1 ? 1 : -1];
typedef char check_target_dim[N_NAMES_(target_names) == PK_TARGET_DIM ? 1 : -1];
typedef char check_target_size[sizeof(pk_target_t) == PK_TARGET_DIM * sizeof(float) ? 1 : -1];

typedef struct {
    const char *kind;
    const char *const *names;
    int count;
} enum_view_t;

static const enum_view_t enums[] = {
    { "phase", phase_names, PK_PHASE_COUNT },       /* PK_PHASE_LIST (pk_codes.h) */
    { "result", result_names, PK_RESULT_COUNT },    /* PK_RESULT_LIST */
    { "reason", reason_names, PK_REASON_COUNT },    /* PK_REASON_LIST */
    { "outcome", outcome_names, PKE_OUTCOME_COUNT }, /* PKE_OUTCOME_LIST (pke_env.h) */
    { "action", action_names, PK_ACTION_DIM },      /* PK_ACTION_LIST (pk_types.h) */
    { "target", target_names, PK_TARGET_DIM },      /* PK_TARGET_FIELDS (pk_types.h) */
};
#define N_ENUMS ((int)(sizeof enums / sizeof enums[0]))

static const enum_view_t *enum_of(const char *kind)
{
    int i;
    for (i = 0; kind && i < N_ENUMS; ++i)
        if (!strcmp(enums[i].kind, kind)) return &enums[i];
    return NULL;
}

int pke_enum_count(const char *kind)
{
    const enum_view_t *e = enum_of(kind);
    return e ? e->count : -1;
}

const char *pke_enum_name(const char *kind, int i)
{
    const enum_view_t *e = enum_of(kind);
    return (e && i >= 0 && i < e->count) ? e->names[i] : NULL;
}

/* ---------------- constants ---------------- */
#define CONSTANTS(X) \
    X(settle_ticks, PKE_SETTLE_TICKS)           /* command tick of every episode [tick] */ \
    X(after_stand_ticks, PKE_AFTER_STAND_TICKS) /* measured after "standing" [tick] */ \
    X(fall_angle, PK_FALL_ANGLE)                /* |roll| or |pitch| above: fall [rad] */ \
    X(reason_no_scene, PKE_REASON_NO_SCENE)     /* summary reason: no static scene */ \
    X(dt, PK_DT)                                /* controller period [s] */ \
    X(num_legs, PK_NUM_LEGS) \
    X(num_joints, PK_NUM_JOINTS) \
    X(action_dim, PK_ACTION_DIM)                /* physical action vector (pk_action_index_t) */ \
    X(target_dim, PK_TARGET_DIM)                /* target vector (pk_target_t) */ \
    X(obs_dim, PK_OBS_DIM)                      /* policy observation (pk_policy_obs) */ \
    X(policy_abi, PK_POLICY_ABI)                /* pk_mlp_t layout version */ \
    X(mlp_max_layers, PK_MLP_MAX_LAYERS)        /* affine layers of a compiled-in net, at most */ \
    X(mlp_max_width, PK_MLP_MAX_WIDTH)          /* widest layer of a compiled-in net */ \
    X(shorten_max, PK_SHORTEN_MAX)              /* largest max_shorten */ \
    X(shorten_step, PK_SHORTEN_STEP)            /* shortening step (fraction) */ \
    X(flat_dz, PKE_FLAT_DZ)                     /* |dz| below: flat scene [m] */ \
    X(sensor_hold_ticks, PK_SENSOR_HOLD_TICKS)  /* bad readings held before damping [tick] */

#define CNAME_(n, v)  #n,
#define CVALUE_(n, v) (double)(v),
static const char *const constant_names[] = { CONSTANTS(CNAME_) };
static const double constant_values[] = { CONSTANTS(CVALUE_) };
#define N_CONSTANTS ((int)(sizeof constant_values / sizeof constant_values[0]))

int pke_num_constants(void) { return N_CONSTANTS; }
const char *pke_constant_name(int i) { return (i >= 0 && i < N_CONSTANTS) ? constant_names[i] : NULL; }

int pke_constant(const char *name, double *value)
{
    int i;
    for (i = 0; name && i < N_CONSTANTS; ++i)
        if (!strcmp(constant_names[i], name)) {
            *value = constant_values[i];
            return 0;
        }
    return -1;
}

/* ---------------- robot struct ---------------- */
typedef enum { K_str, K_f32, K_i32, K_gain } field_kind_t;

typedef struct {
    const char *name, *kind, *unit;
    field_kind_t k;
    int count;
    size_t offset, size;
} robot_field_t;

#define RFIELD_(kind, name, dims, count, unit) \
    { #name, #kind, unit, K_##kind, count, offsetof(pk_robot_t, name), sizeof(((pk_robot_t *)0)->name) },
static const robot_field_t robot_fields[] = { PK_ROBOT_FIELDS(RFIELD_) };
#undef RFIELD_
#define N_RFIELDS ((int)(sizeof robot_fields / sizeof robot_fields[0]))

/* The exported count of every numeric field is its size in 4-byte scalars (compile time). */
#define RCHECK_(kind, name, dims, count, unit) \
    typedef char \
        check_count_##name[(K_##kind == K_str || sizeof(((pk_robot_t *)0)->name) == 4 * (count)) ? 1 : -1];
PK_ROBOT_FIELDS(RCHECK_)
#undef RCHECK_
typedef char check_gain_layout[sizeof(pk_gain_t) == 2 * sizeof(float) ? 1 : -1];

static const char *const robot_names[] = { "go1", "aliengo" };
static const pk_robot_t *const robots[] = { &pk_robot_go1, &pk_robot_aliengo };
#define N_ROBOTS ((int)(sizeof robots / sizeof robots[0]))

int pke_robot_num_fields(void) { return N_RFIELDS; }
const char *pke_robot_field_name(int i) { return (i >= 0 && i < N_RFIELDS) ? robot_fields[i].name : NULL; }
const char *pke_robot_field_kind(int i) { return (i >= 0 && i < N_RFIELDS) ? robot_fields[i].kind : NULL; }
int pke_robot_field_count(int i) { return (i >= 0 && i < N_RFIELDS) ? robot_fields[i].count : -1; }
const char *pke_robot_field_unit(int i) { return (i >= 0 && i < N_RFIELDS) ? robot_fields[i].unit : NULL; }
const char *pke_robot_list(int i) { return (i >= 0 && i < N_ROBOTS) ? robot_names[i] : NULL; }

int pke_robot_write_f32(pk_robot_t *rb, const char *name, int k, double value)
{
    int i;
    for (i = 0; rb && name && i < N_RFIELDS; ++i) {
        const robot_field_t *f = &robot_fields[i];
        float v = (float)value;
        if (strcmp(f->name, name) != 0) continue;
        if (f->k != K_f32 || k < 0 || k >= f->count) return -1;
        memcpy((unsigned char *)rb + f->offset + 4 * (size_t)k, &v, sizeof v);
        return 0;
    }
    return -1;
}

int pke_robot_values(const char *robot, int i, double *out, int max)
{
    const robot_field_t *f;
    const unsigned char *base = NULL;
    int r, k;
    for (r = 0; robot && r < N_ROBOTS; ++r)
        if (!strcmp(robot_names[r], robot)) base = (const unsigned char *)robots[r];
    if (!base || i < 0 || i >= N_RFIELDS || !out) return -1;
    f = &robot_fields[i];
    if (f->k == K_str) return 0;
    for (k = 0; k < f->count && k < max; ++k) {
        const unsigned char *p = base + f->offset + 4 * (size_t)k;
        if (f->k == K_i32) {
            int v;
            memcpy(&v, p, sizeof v);
            out[k] = v;
        } else {
            float v;
            memcpy(&v, p, sizeof v);
            out[k] = v;
        }   /* f32; gain = kp, kd floats */
    }
    return f->count;
}

/* ---------------- the sim core's perturbation table (PKS_PERTURB_FIELDS) ---------------- */
int pke_perturb_count(void) { return pks_perturb_count(); }
const char *pke_perturb_name(int i) { return pks_perturb_name(i); }
const char *pke_perturb_unit(int i) { return pks_perturb_unit(i); }
const char *pke_perturb_what(int i) { return pks_perturb_what(i); }
int pke_perturb_range(int i, double out[3]) { return out ? pks_perturb_range(i, out) : -1; }
