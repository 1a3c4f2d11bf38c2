/* pronk protocol constants: the one place for channel names, joint order and units.
 * C, C++ and Python all read it (train/protocol.py parses the channel names). */
#ifndef PRONK_CHANNELS_H
#define PRONK_CHANNELS_H

#define PRONK_CH_LOW_STATE    "PRONK_LOW_STATE"     /* pronk.low_state_t,   host -> fw   */
#define PRONK_CH_LOW_CMD      "PRONK_LOW_CMD"       /* pronk.low_cmd_t,     fw -> host   */
#define PRONK_CH_GROUND_TRUTH "PRONK_GROUND_TRUTH"  /* pronk.ground_truth_t host -> log  */
#define PRONK_CH_JUMP_COMMAND "PRONK_JUMP_COMMAND"  /* pronk.jump_command_t op -> fw     */
#define PRONK_CH_JUMP_STATUS  "PRONK_JUMP_STATUS"   /* pronk.jump_status_t  fw -> op     */
#define PRONK_CH_HOST_CONTROL "PRONK_HOST_CONTROL"  /* pronk.host_control_t op -> host   */
#define PRONK_CH_HOST_STATUS  "PRONK_HOST_STATUS"   /* pronk.host_status_t  host -> op   */

/* Joint order (all 12-arrays): leg-major FR, FL, RR, RL; within a leg hip (abduction, about +x),
 * thigh (hip pitch, about +y), calf (knee, about +y).  Index = 3 * leg + joint. */
#define PRONK_NUM_LEGS    4
#define PRONK_NUM_JOINTS  12
#define PRONK_LEG_FR      0
#define PRONK_LEG_FL      1
#define PRONK_LEG_RR      2
#define PRONK_LEG_RL      3
#define PRONK_JOINT_HIP   0
#define PRONK_JOINT_THIGH 1
#define PRONK_JOINT_CALF  2

/* Units: SI everywhere (m, rad, s, N, N m). 1 tick = 1 ms. */
#define PRONK_TICK_US 1000

#endif
