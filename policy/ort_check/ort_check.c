/* ort_check.c - ONNX Runtime C API conformance of the compiled-in policy networks.
 *
 *   ort_check <net> <policy.onnx> [n_obs=1000] [seed=20240601] [tol=1e-5]
 *
 * Loads policy.onnx with ONNX Runtime (OrtGetApiBase()->GetApi(ORT_API_VERSION)), checks its
 * interface ("obs" [N,10] float -> "raw" [N,13] float) and its pk_weights_sha256 metadata against
 * the compiled-in pk_policy_<net>, then evaluates n_obs observations built by pk_policy_obs from
 * targets in the training region (the 64 corners of the 6-D box first, then uniform random from a
 * fixed-seed splitmix64) both as one batch and, for the first 16, one by one, and compares the raw
 * outputs with pk_mlp_forward.  Prints the max abs difference; exit 0 iff it is <= tol.  Also
 * prints how far each side is from the same network evaluated in double precision (information
 * only: float32 rounding of both; they agree closely because they round in the same order, see
 * pk_affine in firmware/core/src/pk_policy.c and docs/evaluation.md "Conformance").
 * Host tool (not firmware): uses stdio and malloc. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "onnxruntime_c_api.h"
#include "pronk/pk_policy.h"
#include "pk_policy_testnet.h"
#ifdef PK_HAVE_POLICY_GO1
#include "pk_policy_go1.h"
#endif
#ifdef PK_HAVE_POLICY_ALIENGO
#include "pk_policy_aliengo.h"
#endif

typedef struct {
    const char *name;
    const pk_mlp_t *net;
} net_entry_t;

static const net_entry_t k_nets[] = {
    { "testnet", &pk_policy_testnet },
#ifdef PK_HAVE_POLICY_GO1
    { "go1", &pk_policy_go1 },
#endif
#ifdef PK_HAVE_POLICY_ALIENGO
    { "aliengo", &pk_policy_aliengo },
#endif
};

/* Training region: dx dy dz [m], droll dpitch dyaw [rad]. */
static const float k_lo[6] = { -0.6f, -0.6f, -0.4f, -0.26f, -0.26f, -1.5707963f };
static const float k_hi[6] = { 1.2f, 0.6f, 0.4f, 0.26f, 0.26f, 1.5707963f };

static const OrtApi *g_ort;

#define ORT_TRY(expr) \
    do { \
        OrtStatus *st_ = (expr); \
        if (st_ != NULL) { \
            fprintf(stderr, "ort_check: %s failed: %s\n", #expr, g_ort->GetErrorMessage(st_)); \
            g_ort->ReleaseStatus(st_); \
            exit(2); \
        } \
    } while (0)

/* splitmix64 -> uniform float in [0, 1) with 24-bit resolution. */
static uint64_t sm64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}
static float unif01(uint64_t *s) { return (float)(sm64(s) >> 40) / 16777216.0f; }

/* Target i: the 64 box corners first, then uniform random. */
static void make_target(int i, uint64_t *rng, pk_target_t *tg)
{
    float v[6];
    int k;
    for (k = 0; k < 6; ++k) {
        float u = (i < 64) ? (float)((i >> k) & 1) : unif01(rng);
        v[k] = k_lo[k] + u * (k_hi[k] - k_lo[k]);
    }
    tg->dx = v[0];
    tg->dy = v[1];
    tg->dz = v[2];
    tg->droll = v[3];
    tg->dpitch = v[4];
    tg->dyaw = v[5];
}

/* The same network in double precision: obs [PK_OBS_DIM] -> out [PK_ACTION_DIM]. */
static void forward_f64(const pk_mlp_t *net, const float *obs, double *out)
{
    static double h[2][PK_MLP_MAX_WIDTH];
    int l, o, k, cur = 0;
    for (k = 0; k < PK_OBS_DIM; ++k)
        h[0][k] = ((double)obs[k] - (double)net->obs_mean[k]) / (double)net->obs_std[k];
    for (l = 0; l < net->n_layers; ++l) {
        int n_in = net->sizes[l], n_out = net->sizes[l + 1], last = (l == net->n_layers - 1);
        for (o = 0; o < n_out; ++o) {
            double a = (double)net->b[l][o];
            for (k = 0; k < n_in; ++k) a += (double)net->W[l][(long)o * n_in + k] * h[cur][k];
            if (!last && !(a > 0.0)) a = expm1(a);
            if (last) out[o] = a;
            else h[1 - cur][o] = a;
        }
        cur = 1 - cur;
    }
}

/* Run the session on obs [n][10] -> raw [n][13]; checks the output shape. */
static void run_batch(OrtSession *sess, const OrtMemoryInfo *mi, float *obs, int n, float *raw)
{
    const char *in_names[1] = { "obs" }, *out_names[1] = { "raw" };
    int64_t shape[2];
    OrtValue *in = NULL, *out = NULL;
    OrtTensorTypeAndShapeInfo *info = NULL;
    size_t nd = 0;
    int64_t dims[2] = { 0, 0 };
    float *p = NULL;

    shape[0] = n;
    shape[1] = PK_OBS_DIM;
    ORT_TRY(g_ort->CreateTensorWithDataAsOrtValue(mi, obs, sizeof(float) * (size_t)n * PK_OBS_DIM, shape, 2,
                                                  ONNX_TENSOR_ELEMENT_DATA_TYPE_FLOAT, &in));
    ORT_TRY(g_ort->Run(sess, NULL, in_names, (const OrtValue *const *)&in, 1, out_names, 1, &out));
    ORT_TRY(g_ort->GetTensorTypeAndShape(out, &info));
    ORT_TRY(g_ort->GetDimensionsCount(info, &nd));
    if (nd != 2) {
        fprintf(stderr, "ort_check: output rank %zu != 2\n", nd);
        exit(2);
    }
    ORT_TRY(g_ort->GetDimensions(info, dims, 2));
    if (dims[0] != n || dims[1] != PK_ACTION_DIM) {
        fprintf(stderr, "ort_check: output shape [%lld, %lld] != [%d, %d]\n", (long long)dims[0],
                (long long)dims[1], n, PK_ACTION_DIM);
        exit(2);
    }
    g_ort->ReleaseTensorTypeAndShapeInfo(info);
    ORT_TRY(g_ort->GetTensorMutableData(out, (void **)&p));
    memcpy(raw, p, sizeof(float) * (size_t)n * PK_ACTION_DIM);
    g_ort->ReleaseValue(out);
    g_ort->ReleaseValue(in);
}

/* Checks that the model's single input/output are named as expected. */
static void check_name(OrtSession *sess, OrtAllocator *al, int input, const char *want)
{
    size_t count = 0;
    char *name = NULL;
    if (input) ORT_TRY(g_ort->SessionGetInputCount(sess, &count));
    else ORT_TRY(g_ort->SessionGetOutputCount(sess, &count));
    if (count != 1) {
        fprintf(stderr, "ort_check: %zu %s(s), expected 1\n", count, input ? "input" : "output");
        exit(2);
    }
    if (input) ORT_TRY(g_ort->SessionGetInputName(sess, 0, al, &name));
    else ORT_TRY(g_ort->SessionGetOutputName(sess, 0, al, &name));
    if (strcmp(name, want) != 0) {
        fprintf(stderr, "ort_check: name '%s' != '%s'\n", name, want);
        exit(2);
    }
    ORT_TRY(g_ort->AllocatorFree(al, name));
}

int main(int argc, char **argv)
{
    const pk_mlp_t *net = NULL;
    const char *onnx_path;
    int n = 1000, n_single = 16, i, k, bad = 0;
    uint64_t rng = 20240601ULL;
    double max_c_f64 = 0.0, max_ort_f64 = 0.0;
    double tol = 1e-5, max_diff = 0.0, max_diff_single = 0.0, max_abs_raw = 0.0;
    OrtEnv *env = NULL;
    OrtSessionOptions *so = NULL;
    OrtSession *sess = NULL;
    OrtMemoryInfo *mi = NULL;
    OrtAllocator *al = NULL;
    OrtModelMetadata *md = NULL;
    char *hash = NULL;
    float *obs, *raw_ort, *raw_c;
    pk_mlp_scratch_t scratch;

    if (argc < 3) {
        fprintf(stderr, "usage: %s <net> <policy.onnx> [n_obs] [seed] [tol]\n", argv[0]);
        return 2;
    }
    for (i = 0; i < (int)(sizeof k_nets / sizeof k_nets[0]); ++i)
        if (strcmp(k_nets[i].name, argv[1]) == 0) net = k_nets[i].net;
    if (net == NULL) {
        fprintf(stderr, "ort_check: no compiled-in net '%s'\n", argv[1]);
        return 2;
    }
    onnx_path = argv[2];
    if (argc > 3) n = atoi(argv[3]);
    if (argc > 4) rng = strtoull(argv[4], NULL, 10);
    if (argc > 5) tol = atof(argv[5]);
    if (n < 1) n = 1;
    if (n_single > n) n_single = n;

    g_ort = OrtGetApiBase()->GetApi(ORT_API_VERSION);
    if (g_ort == NULL) {
        fprintf(stderr, "ort_check: runtime %s does not provide API version %d\n",
                OrtGetApiBase()->GetVersionString(), ORT_API_VERSION);
        return 2;
    }
    ORT_TRY(g_ort->CreateEnv(ORT_LOGGING_LEVEL_WARNING, "ort_check", &env));
    ORT_TRY(g_ort->CreateSessionOptions(&so));
    ORT_TRY(g_ort->SetIntraOpNumThreads(so, 1));
    ORT_TRY(g_ort->SetSessionGraphOptimizationLevel(so, ORT_ENABLE_ALL));
    ORT_TRY(g_ort->CreateSession(env, onnx_path, so, &sess));
    ORT_TRY(g_ort->GetAllocatorWithDefaultOptions(&al));
    ORT_TRY(g_ort->CreateCpuMemoryInfo(OrtArenaAllocator, OrtMemTypeDefault, &mi));
    check_name(sess, al, 1, "obs");
    check_name(sess, al, 0, "raw");

    /* The ONNX and the C source must come from the same export. */
    ORT_TRY(g_ort->SessionGetModelMetadata(sess, &md));
    ORT_TRY(g_ort->ModelMetadataLookupCustomMetadataMap(md, al, "pk_weights_sha256", &hash));
    if (hash == NULL || net->weights_hash == NULL || strcmp(hash, net->weights_hash) != 0) {
        fprintf(stderr, "ort_check: %s: pk_weights_sha256 %s != compiled-in %s\n", onnx_path,
                hash ? hash : "(missing)", net->weights_hash ? net->weights_hash : "(null)");
        bad = 1;
    }
    if (hash) ORT_TRY(g_ort->AllocatorFree(al, hash));
    g_ort->ReleaseModelMetadata(md);

    obs = malloc(sizeof(float) * (size_t)n * PK_OBS_DIM);
    raw_ort = malloc(sizeof(float) * (size_t)n * PK_ACTION_DIM);
    raw_c = malloc(sizeof(float) * (size_t)n * PK_ACTION_DIM);
    if (!obs || !raw_ort || !raw_c) {
        fprintf(stderr, "ort_check: out of memory\n");
        return 2;
    }

    for (i = 0; i < n; ++i) {
        pk_target_t tg;
        make_target(i, &rng, &tg);
        pk_policy_obs(&tg, obs + (size_t)i * PK_OBS_DIM);
        if (pk_mlp_forward(net, obs + (size_t)i * PK_OBS_DIM, raw_c + (size_t)i * PK_ACTION_DIM, &scratch)
            != 0) {
            fprintf(stderr, "ort_check: pk_mlp_forward rejected net '%s'\n", argv[1]);
            return 1;
        }
    }

    /* One batch [n, 10]. */
    run_batch(sess, mi, obs, n, raw_ort);
    for (i = 0; i < n * PK_ACTION_DIM; ++i) {
        double d = fabs((double)raw_ort[i] - (double)raw_c[i]);
        if (!(d <= max_diff)) max_diff = d;   /* NaN propagates as a failure */
        if (fabs((double)raw_c[i]) > max_abs_raw) max_abs_raw = fabs((double)raw_c[i]);
    }
    for (i = 0; i < n; ++i) {
        double ref[PK_ACTION_DIM];
        forward_f64(net, obs + (size_t)i * PK_OBS_DIM, ref);
        for (k = 0; k < PK_ACTION_DIM; ++k) {
            double dc = fabs((double)raw_c[(size_t)i * PK_ACTION_DIM + k] - ref[k]);
            double dr = fabs((double)raw_ort[(size_t)i * PK_ACTION_DIM + k] - ref[k]);
            if (dc > max_c_f64) max_c_f64 = dc;
            if (dr > max_ort_f64) max_ort_f64 = dr;
        }
    }
    /* Batch size 1, the shape the firmware's single plan call has. */
    for (i = 0; i < n_single; ++i) {
        float one[PK_ACTION_DIM];
        run_batch(sess, mi, obs + (size_t)i * PK_OBS_DIM, 1, one);
        for (k = 0; k < PK_ACTION_DIM; ++k) {
            double d = fabs((double)one[k] - (double)raw_c[(size_t)i * PK_ACTION_DIM + k]);
            if (!(d <= max_diff_single)) max_diff_single = d;
        }
    }

    printf("ort_check %s: onnxruntime %s (C API %d), %s, %d obs (+%d single): "
           "max |onnx - c| = %.3g batch, %.3g single (tol %.1g), max |raw| = %.3g, sha256 %s\n",
           argv[1], OrtGetApiBase()->GetVersionString(), ORT_API_VERSION, onnx_path, n, n_single, max_diff,
           max_diff_single, tol, max_abs_raw, bad ? "MISMATCH" : "ok");
    printf("ort_check %s: against the network in double precision: max |c - f64| = %.3g, "
           "max |onnx - f64| = %.3g (float32 rounding; information only)\n",
           argv[1], max_c_f64, max_ort_f64);
    if (!(max_diff <= tol) || !(max_diff_single <= tol)) bad = 1;

    free(obs);
    free(raw_ort);
    free(raw_c);
    g_ort->ReleaseMemoryInfo(mi);
    g_ort->ReleaseSession(sess);
    g_ort->ReleaseSessionOptions(so);
    g_ort->ReleaseEnv(env);
    printf("ort_check %s: %s\n", argv[1], bad ? "FAIL" : "PASS");
    return bad ? 1 : 0;
}
