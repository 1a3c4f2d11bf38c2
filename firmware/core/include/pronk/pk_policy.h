/* pk_policy.h - MLP forward pass over compiled-in weights, observation building, action
 * clipping and affine scaling to the physical ranges (pk_robot_t action_min / action_max).
 * Weights come from a generated C source (policy/<robot>/ or policy/testnet/), never
 * hand-edited.  Hidden activation ELU; the output layer is linear. */
#ifndef PK_POLICY_H
#define PK_POLICY_H

#include "pk_robot.h"

#define PK_POLICY_ABI     1
#define PK_OBS_DIM        10     /* dx dy dz, droll dpitch dyaw, quat(w x y z) of the target rotation */
#define PK_MLP_MAX_LAYERS 6
#define PK_MLP_MAX_WIDTH  512

typedef struct {
    int abi_version;                       /* must equal PK_POLICY_ABI */
    int n_layers;                          /* number of affine layers */
    int sizes[PK_MLP_MAX_LAYERS + 1];      /* sizes[0] = PK_OBS_DIM, sizes[n_layers] = PK_ACTION_DIM */
    const float *W[PK_MLP_MAX_LAYERS];     /* row-major [out][in] */
    const float *b[PK_MLP_MAX_LAYERS];
    float obs_mean[PK_OBS_DIM], obs_std[PK_OBS_DIM];   /* obs normalisation: (o - mean) / std */
    float raw_clip;                        /* raw outputs are clipped to [-raw_clip, raw_clip] */
    const char *weights_hash;              /* hex digest written by the exporter */
} pk_mlp_t;

/* Scratch for the forward pass (caller-owned; no heap). */
typedef struct {
    float a[PK_MLP_MAX_WIDTH], b[PK_MLP_MAX_WIDTH];
} pk_mlp_scratch_t;

/* Returns 0, or nonzero if the network is malformed (ABI, sizes). */
int pk_mlp_forward(const pk_mlp_t *net, const float *obs, float *out, pk_mlp_scratch_t *s);
void pk_policy_obs(const pk_target_t *tg, float obs[PK_OBS_DIM]);
/* raw in [-raw_clip, raw_clip] maps affinely to [action_min, action_max]. */
void pk_policy_scale(const pk_robot_t *rb, const float *raw, float raw_clip, float action[PK_ACTION_DIM]);
/* Full plan call: obs -> MLP -> clip -> scale. Returns 0 on success. */
int pk_policy_act(const pk_mlp_t *net, const pk_robot_t *rb, const pk_target_t *tg,
                  float action[PK_ACTION_DIM], pk_mlp_scratch_t *s);

#endif
