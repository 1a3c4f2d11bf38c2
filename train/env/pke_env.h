/* pke_env.h - libpronk_env.so: N jump episodes in one process, each = the sim core
 * (sim_host/core) + the firmware core (firmware/core), no LCM.  Threads over the cores.
 * The Python side (train/harness/envlib.py) wraps it with ctypes + numpy.  Prefix: pke_. */
#ifndef PKE_ENV_H
#define PKE_ENV_H

#ifdef __cplusplus
extern "C" {
#endif

/* Per-episode summary: a flat float row of pke_num_fields() values; names from
 * pke_field_name(i) so Python and C never disagree on a struct layout. Fields (SI units):
 *  result        pke_outcome_t (PKE_OUTCOME_LIST below: landed, rejected, failed, not_settled)
 *  reason        pk_reason_t when rejected (PK_REASON_LIST in pk_codes.h), or
 *                PKE_REASON_NO_SCENE (pke_scene.h) for a target no static scene realises
 *  ach_x ach_y ach_z ach_roll ach_pitch ach_yaw   achieved displacement at settle, start
 *                heading frame; z = foot-level height change; angles ZYX relative to start
 *  xy_err pos_err yaw_err orient_err              vs the target (orient_err: rotation angle)
 *  touchdown td_x td_y td_z td_angvel bounce      touchdown flag, base xy/z at touchdown,
 *                |omega| at touchdown, horizontal base drift touchdown -> end
 *  c_qlim c_dqlim c_tau c_fric c_unil c_sing      path-constraint costs summed over thrust ticks
 *  lo_pos_err lo_orient_err lo_vel_err lo_angvel_err   lift-off tracking errors vs plan
 *  nonfoot fall ticks
 *  max_torque_ratio max_speed_ratio joint_limit_margin   over the whole episode (0 when
 *                rejected: nothing was flown)
 *  pred_x pred_y t_thrust apex_z                    ballistic landing prediction (stance frame),
 *                planned thrust duration, predicted apex CoM height
 *  excess tick_thrust   rejected: how far past the violated limit (pk_jump_status_t.excess);
 *                ticks from the command to the first thrust tick (predictive check)
 *  scale         fraction of the target the flown plan was made for (1; < 1 shortened,
 *                pke_set_max_shorten); pred_x .. apex_z are that plan's
 *  bad_states    low_state readings the firmware found implausible (pk_sensor.h) over the
 *                episode: 0 on a nominal flight (no false sensor alarm)
 */
int pke_num_fields(void);
const char *pke_field_name(int i);

/* ---------------- contracts shared with Python (defined once, exported) ----------------
 * X(ENUM_SUFFIX, name): the outcome of one episode, the summary field `result`.  The firmware's
 * pk_result_t (pk_codes.h) is another numbering: the mapping goes by name (pke_score.c). */
#define PKE_OUTCOME_LIST(X) \
    X(LANDED, landed)           /* touched down and stands again (pk_result_t landed) */ \
    X(REJECTED, rejected)       /* the firmware refused the plan; nothing flown */ \
    X(FAILED, failed)           /* non-foot contact or fall */ \
    X(NOT_SETTLED, not_settled) /* no touchdown, or not standing again before the end */

#define PKE_OUTCOME_ENUM_(s, n) PKE_OUTCOME_##s,
typedef enum { PKE_OUTCOME_LIST(PKE_OUTCOME_ENUM_) PKE_OUTCOME_COUNT } pke_outcome_t;
#undef PKE_OUTCOME_ENUM_

#define PKE_SETTLE_TICKS      600 /* the firmware stands this long before the command (0.6 s > 0.5 s boot blend) */
#define PKE_AFTER_STAND_TICKS 200 /* keep measuring after the firmware reports "standing" */

/* Enumerations by kind: "phase", "result", "reason" (pk_codes.h) and "outcome" (above).
 * pke_enum_count: -1 for an unknown kind; pke_enum_name: NULL outside [0, count). */
int pke_enum_count(const char *kind);
const char *pke_enum_name(const char *kind, int i);

/* Named constants (settle_ticks, after_stand_ticks, fall_angle [rad], reason_no_scene,
 * dt [s], ...): pke_num_constants / pke_constant_name list them; pke_constant(name, &v)
 * returns 0 and sets v, or -1 for an unknown name. */
int pke_num_constants(void);
const char *pke_constant_name(int i);
int pke_constant(const char *name, double *value);

/* The robot struct pk_robot_t (PK_ROBOT_FIELDS in pk_robot.h), field by field: name, kind
 * ("str", "f32", "i32", "gain" = kp, kd), exported count, unit.  pke_robot_values writes the
 * field's values (floats widened; gains as kp, kd) of robot "go1" | "aliengo" to out
 * (max entries) and returns the count, 0 for the str field, -1 for an unknown robot or field.
 * pke_robot_list(i): the robot names, NULL past the last. */
int pke_robot_num_fields(void);
const char *pke_robot_field_name(int i);
const char *pke_robot_field_kind(int i);
int pke_robot_field_count(int i);
const char *pke_robot_field_unit(int i);
int pke_robot_values(const char *robot, int i, double *out, int max);
const char *pke_robot_list(int i);

typedef struct pke_pool pke_pool_t;

/* robot "go1" | "aliengo"; model_dir NULL = sim_host/models relative to the cwd. */
pke_pool_t *pke_create(const char *robot, const char *model_dir, int n_threads, char *err, int errlen);
void pke_destroy(pke_pool_t *p);

/* pk_jump_cmd_t.max_shorten of the commands of later pke_run / pke_run_traj calls (default
 * 0: fly as commanded or refuse).  Returns 0, or -1 outside [0, PK_SHORTEN_MAX]. */
int pke_set_max_shorten(pke_pool_t *p, float max_shorten);

/* Research knob (the envelope study, train/analysis/envelope.py): on = 0 flies every plan of
 * later runs without the firmware's predictive refusals - pk_plan_make's lift-off speed cap
 * (max_liftoff_speed) and ballistic test, and the refusals of the predictive check's samples
 * (workspace, joint limit, joint speed, torque, step clearance), which still run, so a plan the
 * check accepts flies the same either way.  Command validation (targets and actions inside
 * their ranges) stays.  Sets pk_jump_t.unchecked of each episode; the firmware's own code path
 * and the robot struct are unchanged.  Default 1 (the firmware as shipped).  Returns 0, or -1
 * for on not 0 / 1. */
int pke_set_check(pke_pool_t *p, int on);

/* Training knob: the landing balance of later runs splits on n loaded feet (pk_robot_t
 * land_min_feet: 2 or 3..4; 0 = the robot's own value, which the firmware flies).  Only the
 * environment's copy of the robot struct changes.  Returns 0, or -1 for n = 1 or > 4. */
int pke_set_land_min_feet(pke_pool_t *p, int n);

/* Research knob: entry k of the f32 robot-struct field `name` of the environment's copy of the
 * robot struct (the firmware's view; the simulated robot is unchanged) for later runs, e.g. a
 * check margin.  value NAN restores the robot's own value.  Returns 0, or -1 for an unknown or
 * non-f32 field or k out of range. */
int pke_set_robot_value(pke_pool_t *p, const char *name, int k, double value);
/* A robot that is not the model (the robustness study): the sim core's perturbation
 * (pks_perturb_t, PKS_PERTURB_FIELDS in sim_host/core/pks_sim.h) of later runs; the firmware
 * flies the nominal robot struct, it is not told.  values: pke_perturb_count() numbers in the
 * table's order (pke_perturb_name), each its field's nominal value or inside its range.
 * Returns 0; -1 (nothing changed, a message naming the field and its range in err) for a value
 * out of range or n != pke_perturb_count().  All nominal = the model as compiled, bit for bit. */
int pke_set_perturbation(pke_pool_t *p, const double *values, int n, char *err, int errlen);
/* The table: number of fields; name, unit and meaning of field i (NULL outside); its nominal,
 * lo and hi in out[3] (returns 0, -1 outside). */
int pke_perturb_count(void);
const char *pke_perturb_name(int i);
const char *pke_perturb_unit(int i);
const char *pke_perturb_what(int i);
int pke_perturb_range(int i, double out[3]);

/* Run n whole jumps.  targets: n x 6 (dx dy dz droll dpitch dyaw); actions: n x 13.
 * action_mode 0: raw policy outputs, clipped to [-raw_clip, raw_clip] and scaled by the
 * firmware (pk_policy_scale); 1: physical values.  2: use the compiled-in policy
 * (actions ignored).  Scenes with platforms are built per episode from dz.
 * out: n x pke_num_fields().  max_ticks: episode cap (e.g. 2000).  Returns 0 on success. */
int pke_run(pke_pool_t *p, int n, const float *targets, const float *actions, int action_mode, float raw_clip,
            int max_ticks, float *out);

/* Run one episode and record its per-tick trajectory: rows of pke_traj_cols() floats
 * (tick, base xyz, rpy, q[12], q_des[12], tau[12], foot_force[4], phase); returns ticks
 * written (<= max_rows) or < 0 on error. */
int pke_traj_cols(void);
const char *pke_traj_col_name(int i);
int pke_run_traj(pke_pool_t *p, const float target[6], const float action[13], int action_mode,
                 float raw_clip, int max_ticks, float *rows, int max_rows, float *summary);

/* ---------------- scoring of a logged episode (the LCM path) ----------------
 * The summary of a HIL event log, with the same scoring code as pke_run: ground truth rows
 * (n_gt, ascending tick: base_pos 3, base_quat 4, foot_pos 12, nonfoot), jump_status rows
 * (n_js, in log order: id, result, reason, scale, tick_stand), command tick cmd_tick.
 * Writes result, reason, scale, ach_* .. orient_err, nonfoot, fall into out
 * (pke_num_fields() doubles in the summary's order, the rest 0; computed in double, as a
 * log carries double ground truth) and the tick the episode is scored at into *tick_end.
 * Returns 0, -1 on bad arguments, -2 when there is no ground truth at cmd_tick. */
int pke_score_log(const char *robot, const double target[6], int cmd_tick, int n_gt, const long long *gt_tick,
                  const double *gt_base_pos, const double *gt_base_quat, const double *gt_foot_pos,
                  const int *gt_nonfoot, int n_js, const long long *js_id, const int *js_result,
                  const int *js_reason, const float *js_scale, const long long *js_tick_stand, double *out,
                  long long *tick_end);

/* max_torque_ratio, max_speed_ratio, joint_limit_margin (out[3]) of low_state rows (n_st,
 * log order: q 12, dq 12, tau_est 12) with cmd_tick <= tick <= end: torques of the
 * steps cmd_tick .. end-1 arrive as tau_est one tick later: the state of each row in that
 * range, in log order, with the torque of the next one.  Zeros without rows.
 * Returns 0, or -1 on bad arguments. */
int pke_limit_ratios_log(const char *robot, int cmd_tick, long long end, int n_st, const long long *st_tick,
                         const float *st_q, const float *st_dq, const float *st_tau, double out[3]);

#ifdef __cplusplus
}
#endif
#endif
