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
    R[0][0] = cy * cp; R[0][1] = cy * sp * sr - sy * cr; R[0][2] = cy * sp * cr + sy * sr;
    R[1][0] = sy * cp; R[1][1] = sy * sp * sr + cy * cr; R[1][2] = sy * sp * cr - cy * sr;
    R[2][0] = -sp;     R[2][1] = cp * sr;                R[2][2] = cp * cr;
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

int pke_fell(const double rpy[3])
{
    return fabs(rpy[0]) > PK_FALL_ANGLE || fabs(rpy[1]) > PK_FALL_ANGLE;
}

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

void pke_score_final(const pke_start_t *s, const double base_pos[3], const double quat[4],
                     const double foot_pos[][3], const float tg[6], float *out)
{
    double rpy[3], xy[2], ach[3], tgo[3], ex, ey, ez;
    pke_quat_to_rpy(quat, rpy);
    pke_heading_xy(s, base_pos, xy);
    out[PKE_F_ach_x] = (float)xy[0];
    out[PKE_F_ach_y] = (float)xy[1];
    out[PKE_F_ach_z] = (float)(mean_foot_z(foot_pos) - s->foot_z);
    out[PKE_F_ach_roll] = (float)rpy[0];
    out[PKE_F_ach_pitch] = (float)rpy[1];
    out[PKE_F_ach_yaw] = (float)pke_wrap_pi(rpy[2] - s->rpy[2]);
    ex = out[PKE_F_ach_x] - tg[0]; ey = out[PKE_F_ach_y] - tg[1]; ez = out[PKE_F_ach_z] - tg[2];
    out[PKE_F_xy_err] = (float)sqrt(ex * ex + ey * ey);
    out[PKE_F_pos_err] = (float)sqrt(ex * ex + ey * ey + ez * ez);
    out[PKE_F_yaw_err] = (float)fabs(pke_wrap_pi(out[PKE_F_ach_yaw] - tg[5]));
    /* Roll and pitch enter unrounded, the yaw as the stored float: the numbers every summary
     * has had (the former inline code read them back from the float row, but GCC 12's
     * vectorizer forwarded the unrounded doubles of roll and pitch). */
    ach[0] = rpy[0]; ach[1] = rpy[1]; ach[2] = out[PKE_F_ach_yaw];
    tgo[0] = tg[3]; tgo[1] = tg[4]; tgo[2] = tg[5];
    out[PKE_F_orient_err] = (float)pke_orient_angle(ach, tgo);
}

void pke_limits_init(pke_limits_t *l)
{
    l->max_tau = 0.0;
    l->max_dq = 0.0;
    l->min_margin = NO_MARGIN;
}

void pke_limits_add(pke_limits_t *l, const pk_robot_t *rb, const double tau[PK_NUM_JOINTS],
                    const float q[PK_NUM_JOINTS], const float dq[PK_NUM_JOINTS])
{
    int k;
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        int jt = k % 3;
        double tr = fabs(tau[k]) / rb->tau_max[jt], sr = fabs(dq[k]) / rb->dq_max[jt];
        double m = fmin(q[k] - rb->q_min[jt], rb->q_max[jt] - q[k]);
        if (tr > l->max_tau) l->max_tau = tr;
        if (sr > l->max_dq) l->max_dq = sr;
        if (m < l->min_margin) l->min_margin = m;
    }
}

void pke_limits_out(const pke_limits_t *l, int flown, float *out)
{
    out[PKE_F_max_torque_ratio] = (float)l->max_tau;
    out[PKE_F_max_speed_ratio] = (float)l->max_dq;
    out[PKE_F_joint_limit_margin] = (float)(l->min_margin > NO_MARGIN / 10 ? 0.0 : l->min_margin);
    if (!flown)   /* nothing flown (the standing ticks of a check that refused do not count) */
        out[PKE_F_max_torque_ratio] = out[PKE_F_max_speed_ratio] = out[PKE_F_joint_limit_margin] = 0.0f;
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
    pke_start_pose(s, g->base_pos + 3 * i, g->base_quat + 4 * i,
                   (const double (*)[3])(g->foot_pos + 12 * i));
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
        if ((*nonfoot || *fall) && g->tick[i] < *end) { *end = g->tick[i]; break; }
    }
}

int pke_score_log(const char *robot, const float target[6], int cmd_tick,
                  int n_gt, const long long *gt_tick, const double *gt_base_pos,
                  const double *gt_base_quat, const double *gt_foot_pos, const int *gt_nonfoot,
                  int n_js, const long long *js_id, const int *js_result, const int *js_reason,
                  const float *js_scale, const long long *js_tick_stand,
                  float *out, long long *tick_end)
{
    gt_log_t g;
    pke_start_t s0;
    long long end, stand, last;
    int i0, ie, c, nonfoot = 0, fall = 0;
    (void)robot;
    if (!target || !out || !tick_end || n_gt < 0 || n_js < 0 || (n_gt && (!gt_tick || !gt_base_pos
        || !gt_base_quat || !gt_foot_pos || !gt_nonfoot)) || (n_js && (!js_id || !js_result
        || !js_reason || !js_scale || !js_tick_stand)))
        return -1;
    memset(out, 0, sizeof(float) * PKE_F_COUNT);
    out[PKE_F_result] = (float)PKE_OUTCOME_NOT_SETTLED;
    c = command_status(n_js, js_id, js_result);
    out[PKE_F_scale] = c >= 0 ? js_scale[c] : 1.0f;
    if (c >= 0 && js_result[c] == PK_RESULT_REJECTED) {
        out[PKE_F_result] = (float)pke_classify(1, 0, 0);
        out[PKE_F_reason] = (float)js_reason[c];
        *tick_end = cmd_tick;
        return 0;
    }
    g.n = n_gt; g.tick = gt_tick; g.base_pos = gt_base_pos; g.base_quat = gt_base_quat;
    g.foot_pos = gt_foot_pos; g.nonfoot = gt_nonfoot;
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
                    (const double (*)[3])(gt_foot_pos + 12 * ie), target, out);
    out[PKE_F_nonfoot] = (float)nonfoot;
    out[PKE_F_fall] = (float)fall;
    out[PKE_F_result] = (float)pke_classify(0, nonfoot || fall, stand >= 0);
    *tick_end = end;
    return 0;
}

int pke_limit_ratios_log(const char *robot, int cmd_tick, long long end, int n_st,
                         const long long *st_tick, const float *st_q, const float *st_dq,
                         const float *st_tau, float out[3])
{
    static const double no_tau[PK_NUM_JOINTS];
    pke_limits_t l;
    float row[PKE_F_COUNT];
    int i, first = -1, n = 0;
    if (!robot || !out || n_st < 0 || (n_st && (!st_tick || !st_q || !st_dq || !st_tau))) return -1;
    for (i = 0; i < n_st; ++i)
        if (st_tick[i] >= cmd_tick && st_tick[i] <= end) { if (first < 0) first = i; ++n; }
    out[0] = out[1] = out[2] = 0.0f;
    if (!n) return 0;
    pke_limits_init(&l);
    for (i = first; i < first + n; ++i) {
        double tau[PK_NUM_JOINTS];
        int k;
        if (i + 1 >= first + n && n > 1) break;   /* the last row only carries the last torque */
        for (k = 0; k < PK_NUM_JOINTS; ++k) tau[k] = n > 1 ? st_tau[PK_NUM_JOINTS * (i + 1) + k] : no_tau[k];
        pke_limits_add(&l, pke_robot(robot), tau, st_q + PK_NUM_JOINTS * i, st_dq + PK_NUM_JOINTS * i);
    }
    pke_limits_out(&l, 1, row);
    out[0] = row[PKE_F_max_torque_ratio];
    out[1] = row[PKE_F_max_speed_ratio];
    out[2] = row[PKE_F_joint_limit_margin];
    return 0;
}
