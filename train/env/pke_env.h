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
 *  result        0 landed, 1 rejected (firmware refused the plan), 2 failed (non-foot
 *                contact or fall), 3 no_touchdown (timeout in the air / never came down)
 *  reason        pk_reason_t when rejected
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
 */
int         pke_num_fields(void);
const char *pke_field_name(int i);

typedef struct pke_pool pke_pool_t;

/* robot "go1" | "aliengo"; model_dir NULL = sim_host/models relative to the cwd. */
pke_pool_t *pke_create(const char *robot, const char *model_dir, int n_threads,
                       char *err, int errlen);
void        pke_destroy(pke_pool_t *p);

/* pk_jump_cmd_t.max_shorten of the commands of later pke_run / pke_run_traj calls (default
 * 0: fly as commanded or refuse).  Returns 0, or -1 outside [0, PK_SHORTEN_MAX]. */
int pke_set_max_shorten(pke_pool_t *p, float max_shorten);

/* Training knob: the landing balance of later runs splits on n loaded feet (pk_robot_t
 * land_min_feet: 2 or 3..4; 0 = the robot's own value, which the firmware flies).  Only the
 * environment's copy of the robot struct changes.  Returns 0, or -1 for n = 1 or > 4. */
int pke_set_land_min_feet(pke_pool_t *p, int n);

/* Run n whole jumps.  targets: n x 6 (dx dy dz droll dpitch dyaw); actions: n x 13.
 * action_mode 0: raw policy outputs, clipped to [-raw_clip, raw_clip] and scaled by the
 * firmware (pk_policy_scale); 1: physical values.  2: use the compiled-in policy
 * (actions ignored).  Scenes with platforms are built per episode from dz.
 * out: n x pke_num_fields().  max_ticks: episode cap (e.g. 2000).  Returns 0 on success. */
int pke_run(pke_pool_t *p, int n, const float *targets, const float *actions,
            int action_mode, float raw_clip, int max_ticks, float *out);

/* Run one episode and record its per-tick trajectory: rows of pke_traj_cols() floats
 * (tick, base xyz, rpy, q[12], q_des[12], tau[12], foot_force[4], phase); returns ticks
 * written (<= max_rows) or < 0 on error. */
int         pke_traj_cols(void);
const char *pke_traj_col_name(int i);
int pke_run_traj(pke_pool_t *p, const float target[6], const float action[13],
                 int action_mode, float raw_clip, int max_ticks,
                 float *rows, int max_rows, float *summary);

#ifdef __cplusplus
}
#endif
#endif
