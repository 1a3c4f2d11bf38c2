/* pke_score.h - the scoring of one jump episode, shared by the in-process episodes
 * (pke_env.c) and the LCM path (pke_score_log: the same numbers from a HIL event log).
 * Summary layout, attitude helpers, achieved displacement and errors, limit ratios,
 * classification into the episode outcome (pke_env.h, PKE_OUTCOME_LIST). */
#ifndef PKE_SCORE_H
#define PKE_SCORE_H

#include "pke_env.h"
#include "pronk/pk_robot.h"

/* The summary row, one float per field (names: pke_field_name; meaning: pke_env.h). */
#define PKE_SUMMARY_FIELDS(X) \
    X(result) \
    X(reason) \
    X(ach_x) \
    X(ach_y) \
    X(ach_z) \
    X(ach_roll) \
    X(ach_pitch) \
    X(ach_yaw) \
    X(xy_err) \
    X(pos_err) \
    X(yaw_err) \
    X(orient_err) \
    X(touchdown) \
    X(td_x) \
    X(td_y) \
    X(td_z) \
    X(td_angvel) \
    X(bounce) \
    X(c_qlim) \
    X(c_dqlim) \
    X(c_tau) \
    X(c_fric) \
    X(c_unil) \
    X(c_sing) \
    X(lo_pos_err) \
    X(lo_orient_err) \
    X(lo_vel_err) \
    X(lo_angvel_err) \
    X(nonfoot) \
    X(fall) \
    X(ticks) \
    X(max_torque_ratio) \
    X(max_speed_ratio) \
    X(joint_limit_margin) \
    X(pred_x) \
    X(pred_y) \
    X(t_thrust) \
    X(apex_z) \
    X(excess) \
    X(tick_thrust) \
    X(scale) \
    X(stretch) \
    X(bad_states)

enum {
#define PKE_F_ENUM_(n) PKE_F_##n,
    PKE_SUMMARY_FIELDS(PKE_F_ENUM_)
#undef PKE_F_ENUM_
        PKE_F_COUNT
};

/* ---- attitude ---- */
double pke_wrap_pi(double a);                                  /* into [-pi, pi] */
void pke_quat_to_rpy(const double q[4], double rpy[3]);      /* w x y z -> ZYX roll pitch yaw */
void pke_rot_zyx(double r, double p, double y, double R[3][3]);
double pke_orient_angle(const double a[3], const double b[3]); /* rotation angle between ZYX attitudes */
int pke_fell(const double rpy[3]);                          /* |roll| or |pitch| > PK_FALL_ANGLE */

/* ---- the start pose (ground truth at the command tick) ---- */
typedef struct {
    double base[3];       /* base origin, world [m] */
    double rpy[3];        /* base attitude */
    double foot_z;        /* mean foot-centre height [m] */
} pke_start_t;

void pke_start_pose(pke_start_t *s, const double base_pos[3], const double quat[4],
                    const double foot_pos[][3]);
/* World point p -> start heading frame offset of its xy from the start base. */
void pke_heading_xy(const pke_start_t *s, const double p[3], double out[2]);

/* Achieved displacement and errors vs the target from the final ground truth, res = ach_x
 * ach_y ach_z ach_roll ach_pitch ach_yaw xy_err pos_err yaw_err orient_err (the summary's
 * order from PKE_F_ach_x).  float_row 1: in the float precision of the summary row (pke_run:
 * the errors are of the stored floats, target float-valued); 0: in double (logs). */
#define PKE_FINAL_COUNT 10
void pke_score_final(const pke_start_t *s, const double base_pos[3], const double quat[4],
                     const double foot_pos[][3], const double target[6], int float_row,
                     double res[PKE_FINAL_COUNT]);

/* ---- limit ratios over the flown ticks ---- */
typedef struct {
    double max_tau, max_dq, min_margin;
} pke_limits_t;

void pke_limits_init(pke_limits_t *l);
/* One tick: applied torque tau, joint state q / dq of that tick.  float_margin 1: the
 * joint-limit margin in float arithmetic (pke_run), 0: in double (logs). */
void pke_limits_add(pke_limits_t *l, const pk_robot_t *rb, const double tau[PK_NUM_JOINTS],
                    const float q[PK_NUM_JOINTS], const float dq[PK_NUM_JOINTS], int float_margin);
/* out = max_torque_ratio, max_speed_ratio, joint_limit_margin; zeros when nothing was flown. */
void pke_limits_out(const pke_limits_t *l, int flown, double out[3]);

/* ---- classification ---- */
pke_outcome_t pke_classify(int rejected, int failed, int settled);

#endif
