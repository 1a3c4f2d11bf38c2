/* pke_score.c - scoring of one jump episode (pke_score.h). */
#include "pke_score.h"

#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include <string.h>

#include "pke_scene.h"
#include "pronk/pk_jump.h"

#define NO_MARGIN 1e9   /* joint-limit margin before any tick was booked [rad] */

/* pke_score_final's results are the summary fields ach_x .. orient_err, in that order. */
typedef char check_final_fields[PKE_F_orient_err - PKE_F_ach_x + 1 == PKE_FINAL_COUNT ? 1 : -1];

double pke_wrap_pi(double a)
{
    while (a > M_PI) a -= 2.0 * M_PI;
    while (a < -M_PI) a += 2.0 * M_PI;
    return a;
}

void pke_quat_to_rpy(const double q[4], double rpy[3])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double s = 2.0 * (w * y - z * x);
    rpy[0] = atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
    rpy[1] = s >= 1.0 ? M_PI / 2 : (s <= -1.0 ? -M_PI / 2 : asin(s));
    rpy[2] = atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

void pke_rot_zyx(double r, double p, double y, double R[3][3])
{
    double cr = cos(r), sr = sin(r), cp = cos(p), sp = sin(p), cy = cos(y), sy = sin(y);
    /* clang-format off */ /* one matrix row per line */
    R[0][0] = cy * cp; R[0][1] = cy * sp * sr - sy * cr; R[0][2] = cy * sp * cr + sy * sr;
    R[1][0] = sy * cp; R[1][1] = sy * sp * sr + cy * cr; R[1][2] = sy * sp * cr - cy * sr;
    R[2][0] = -sp;     R[2][1] = cp * sr;                R[2][2] = cp * cr;
    /* clang-format on */
}

double pke_orient_angle(const double a[3], const double b[3])
{
    double Ra[3][3], Rb[3][3], tr = 0.0, c;
    int i, k;
    pke_rot_zyx(a[0], a[1], a[2], Ra);
    pke_rot_zyx(b[0], b[1], b[2], Rb);
    for (i = 0; i < 3; ++i)
        for (k = 0; k < 3; ++k) tr += Ra[k][i] * Rb[k][i];
    c = 0.5 * (tr - 1.0);
    c = c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c);
    return acos(c);
}

int pke_fell(const double rpy[3]) { return fabs(rpy[0]) > PK_FALL_ANGLE || fabs(rpy[1]) > PK_FALL_ANGLE; }

static double mean_foot_z(const double foot_pos[][3])
{
    double z = 0.0;
    int leg;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) z += foot_pos[leg][2] / PK_NUM_LEGS;
    return z;
}

void pke_start_pose(pke_start_t *s, const double base_pos[3], const double quat[4],
                    const double foot_pos[][3])
{
    int k;
    for (k = 0; k < 3; ++k) s->base[k] = base_pos[k];
    pke_quat_to_rpy(quat, s->rpy);
    s->foot_z = mean_foot_z(foot_pos);
}

void pke_heading_xy(const pke_start_t *s, const double p[3], double out[2])
{
    double c = cos(-s->rpy[2]), sn = sin(-s->rpy[2]);
    double bx = p[0] - s->base[0], by = p[1] - s->base[1];
    out[0] = c * bx - sn * by;
    out[1] = sn * bx + c * by;
}

/* Errors of the achieved pose vs the target, in the summary row's float precision: the
 * differences are taken of the stored floats (float arithmetic), as every summary has had. */
static void errors_row(const float ach[6], const double rp[2], const double target[6], double res[10])
{
    float tg[6];
    double ex, ey, ez, a[3], t[3];
    float dyaw;
    int k;
    for (k = 0; k < 6; ++k) tg[k] = (float)target[k];
    ex = ach[0] - tg[0];
    ey = ach[1] - tg[1];
    ez = ach[2] - tg[2];
    dyaw = ach[5] - tg[5];
    /* Roll and pitch enter the orientation error unrounded, the yaw as the stored float: the
     * numbers every summary has had (the former inline code read them back from the float
     * row, but GCC 12's vectorizer forwarded the unrounded doubles of roll and pitch). */
    a[0] = rp[0];
    a[1] = rp[1];
    a[2] = ach[5];
    t[0] = tg[3];
    t[1] = tg[4];
    t[2] = tg[5];
    res[6] = (float)sqrt(ex * ex + ey * ey);
    res[7] = (float)sqrt(ex * ex + ey * ey + ez * ez);
    res[8] = (float)fabs(pke_wrap_pi(dyaw));
    res[9] = (float)pke_orient_angle(a, t);
}

/* The same errors in double precision (logs: nothing is rounded to a float row). */
static void errors_double(const double ach[6], const double tg[6], double res[10])
{
    double ex = ach[0] - tg[0], ey = ach[1] - tg[1], ez = ach[2] - tg[2], t[3];
    t[0] = tg[3];
    t[1] = tg[4];
    t[2] = tg[5];
    res[6] = sqrt(ex * ex + ey * ey);
    res[7] = sqrt(ex * ex + ey * ey + ez * ez);
    res[8] = fabs(pke_wrap_pi(ach[5] - tg[5]));
    res[9] = pke_orient_angle(ach + 3, t);
}

void pke_score_final(const pke_start_t *s, const double base_pos[3], const double quat[4],
                     const double foot_pos[][3], const double tg[6], int float_row, double res[10])
{
    double rpy[3], xy[2], ach[6];
    int k;
    pke_quat_to_rpy(quat, rpy);
    pke_heading_xy(s, base_pos, xy);
    ach[0] = xy[0];
    ach[1] = xy[1];
    ach[2] = mean_foot_z(foot_pos) - s->foot_z;
    ach[3] = rpy[0];
    ach[4] = rpy[1];
    ach[5] = pke_wrap_pi(rpy[2] - s->rpy[2]);
    if (float_row) {
        float achf[6];
        for (k = 0; k < 6; ++k) res[k] = achf[k] = (float)ach[k];
        errors_row(achf, rpy, tg, res);
    } else {
        for (k = 0; k < 6; ++k) res[k] = ach[k];
        errors_double(ach, tg, res);
    }
}

void pke_limits_init(pke_limits_t *l)
{
    l->max_tau = 0.0;
    l->max_dq = 0.0;
    l->min_margin = NO_MARGIN;
}

void pke_limits_add(pke_limits_t *l, const pk_robot_t *rb, const double tau[PK_NUM_JOINTS],
                    const float q[PK_NUM_JOINTS], const float dq[PK_NUM_JOINTS], int float_margin)
{
    int k;
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        int jt = k % 3;
        double tr = fabs(tau[k]) / rb->tau_max[jt], sr = fabs(dq[k]) / rb->dq_max[jt];
        double m = float_margin ? fmin(q[k] - rb->q_min[jt], rb->q_max[jt] - q[k])
                                : fmin((double)q[k] - rb->q_min[jt], (double)rb->q_max[jt] - q[k]);
        if (tr > l->max_tau) l->max_tau = tr;
        if (sr > l->max_dq) l->max_dq = sr;
        if (m < l->min_margin) l->min_margin = m;
    }
}

void pke_limits_out(const pke_limits_t *l, int flown, double out[3])
{
    out[0] = l->max_tau;
    out[1] = l->max_dq;
    out[2] = l->min_margin > NO_MARGIN / 10 ? 0.0 : l->min_margin;
    if (!flown)   /* nothing flown (the standing ticks of a check that refused do not count) */
        out[0] = out[1] = out[2] = 0.0;
}

pke_outcome_t pke_classify(int rejected, int failed, int settled)
{
    if (rejected) return PKE_OUTCOME_REJECTED;
    if (failed) return PKE_OUTCOME_FAILED;
    if (!settled) return PKE_OUTCOME_NOT_SETTLED;
    return PKE_OUTCOME_LANDED;
}

/* ---------------- a logged episode (pke_env.h, pke_score_log) ---------------- */
typedef struct {
    int n;
    const long long *tick;
    const double *base_pos, *base_quat, *foot_pos;
    const int *nonfoot;
} gt_log_t;

static int gt_row(const gt_log_t *g, long long tick)
{
    int i;
    for (i = 0; i < g->n; ++i)
        if (g->tick[i] == tick) return i;
    return -1;
}

static void gt_start(const gt_log_t *g, int i, pke_start_t *s)
{
    pke_start_pose(s, g->base_pos + 3 * i, g->base_quat + 4 * i, (const double(*)[3])(g->foot_pos + 12 * i));
}

/* The last status about command 1 that accepted or refused it; -1 when none. */
static int command_status(int n_js, const long long *js_id, const int *js_result)
{
    int i, last = -1;
    for (i = 0; i < n_js; ++i)
        if (js_id[i] == 1 && (js_result[i] == PK_RESULT_ACCEPTED || js_result[i] == PK_RESULT_REJECTED))
            last = i;
    return last;
}

/* The first tick_stand reported with the jump landed; -1 when it never stood again. */
static long long stand_tick(int n_js, const int *js_result, const long long *js_tick_stand)
{
    int i;
    for (i = 0; i < n_js; ++i)
        if (js_result[i] == PK_RESULT_LANDED && js_tick_stand[i] >= 0) return js_tick_stand[i];
    return -1;
}

/* Non-foot contact (after the command tick) and falls from the command tick on; the scored
 * tick moves to the first of them when that comes before *end. */
static void scan_failures(const gt_log_t *g, int cmd_tick, long long *end, int *nonfoot, int *fall)
{
    int i;
    for (i = 0; i < g->n; ++i) {
        double rpy[3];
        if (g->tick[i] < cmd_tick) continue;
        pke_quat_to_rpy(g->base_quat + 4 * i, rpy);
        if (g->nonfoot[i] && g->tick[i] > cmd_tick) *nonfoot = 1;
        if (pke_fell(rpy)) *fall = 1;
        if ((*nonfoot || *fall) && g->tick[i] < *end) {
            *end = g->tick[i];
            break;
        }
    }
}

int pke_score_log(const char *robot, const double target[6], int cmd_tick, int n_gt, const long long *gt_tick,
                  const double *gt_base_pos, const double *gt_base_quat, const double *gt_foot_pos,
                  const int *gt_nonfoot, int n_js, const long long *js_id, const int *js_result,
                  const int *js_reason, const float *js_scale, const long long *js_tick_stand, double *out,
                  long long *tick_end)
{
    gt_log_t g;
    pke_start_t s0;
    long long end, stand, last;
    int i0, ie, c, nonfoot = 0, fall = 0;
    (void)robot;
    if (!target || !out || !tick_end || n_gt < 0 || n_js < 0
        || (n_gt && (!gt_tick || !gt_base_pos || !gt_base_quat || !gt_foot_pos || !gt_nonfoot))
        || (n_js && (!js_id || !js_result || !js_reason || !js_scale || !js_tick_stand)))
        return -1;
    for (c = 0; c < PKE_F_COUNT; ++c) out[c] = 0.0;
    out[PKE_F_result] = PKE_OUTCOME_NOT_SETTLED;
    c = command_status(n_js, js_id, js_result);
    out[PKE_F_scale] = c >= 0 ? js_scale[c] : 1.0f;
    if (c >= 0 && js_result[c] == PK_RESULT_REJECTED) {
        out[PKE_F_result] = pke_classify(1, 0, 0);
        out[PKE_F_reason] = js_reason[c];
        *tick_end = cmd_tick;
        return 0;
    }
    g.n = n_gt;
    g.tick = gt_tick;
    g.base_pos = gt_base_pos;
    g.base_quat = gt_base_quat;
    g.foot_pos = gt_foot_pos;
    g.nonfoot = gt_nonfoot;
    i0 = gt_row(&g, cmd_tick);
    if (i0 < 0) return -2;
    gt_start(&g, i0, &s0);
    last = gt_tick[n_gt - 1];
    stand = stand_tick(n_js, js_result, js_tick_stand);
    end = stand >= 0 ? stand + PKE_AFTER_STAND_TICKS + 1 : last;
    scan_failures(&g, cmd_tick, &end, &nonfoot, &fall);
    ie = gt_row(&g, end < last ? end : last);
    if (ie < 0) return -2;
    pke_score_final(&s0, gt_base_pos + 3 * ie, gt_base_quat + 4 * ie,
                    (const double(*)[3])(gt_foot_pos + 12 * ie), target, 0, out + PKE_F_ach_x);
    out[PKE_F_nonfoot] = nonfoot;
    out[PKE_F_fall] = fall;
    out[PKE_F_result] = pke_classify(0, nonfoot || fall, stand >= 0);
    *tick_end = end;
    return 0;
}

int pke_limit_ratios_log(const char *robot, int cmd_tick, long long end, int n_st, const long long *st_tick,
                         const float *st_q, const float *st_dq, const float *st_tau, double out[3])
{
    static const double no_tau[PK_NUM_JOINTS];
    const pk_robot_t *rb = pke_robot(robot);
    pke_limits_t l;
    int i, k, prev = -1, n = 0;
    if (!robot || !out || n_st < 0 || (n_st && (!st_tick || !st_q || !st_dq || !st_tau))) return -1;
    out[0] = out[1] = out[2] = 0.0;
    pke_limits_init(&l);
    for (i = 0; i < n_st; ++i) {      /* the state of each booked row, the torque of the next */
        double tau[PK_NUM_JOINTS];
        if (st_tick[i] < cmd_tick || st_tick[i] > end) continue;
        if (prev >= 0) {
            for (k = 0; k < PK_NUM_JOINTS; ++k) tau[k] = st_tau[PK_NUM_JOINTS * i + k];
            pke_limits_add(&l, rb, tau, st_q + PK_NUM_JOINTS * prev, st_dq + PK_NUM_JOINTS * prev, 0);
        }
        prev = i;
        ++n;
    }
    if (!n) return 0;
    if (n == 1) pke_limits_add(&l, rb, no_tau, st_q + PK_NUM_JOINTS * prev, st_dq + PK_NUM_JOINTS * prev, 0);
    pke_limits_out(&l, 1, out);
    return 0;
}
