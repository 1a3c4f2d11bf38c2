/* pks_bench - sim core alone: create, then step a stand PD (kp 50, kd 1.5) for N s of sim time.
 * Prints the wall time, the real-time factor and the final base height / foot forces.
 * usage: pks_bench [robot] [seconds] [settle_ticks] */
#include <stdio.h>
#include <stdlib.h>
#include "pks_sim.h"
#include "pronk_clock.h"

int main(int argc, char **argv) {
    pks_config_t cfg;
    pks_config_default(&cfg);
    if (argc > 1) cfg.robot = argv[1];
    double secs = argc > 2 ? atof(argv[2]) : 10.0;
    if (argc > 3) cfg.settle_ticks = atoi(argv[3]);
    char err[512];
    pks_sim_t *s = pks_create(&cfg, err, sizeof err);
    if (!s) {
        fprintf(stderr, "pks_bench: %s\n", err);
        return 1;
    }
    pks_truth_t gt;
    pks_truth(s, &gt);
    printf("start: base z %.5f pitch-quat y %.5f\n", gt.base_pos[2], gt.base_quat[2]);
    pk_low_cmd_t cmd;
    pks_stand_cmd(pks_robot(s), 50.0f, 1.5f, &cmd);
    pk_low_state_t st;
    long n = (long)(secs * 1000.0 + 0.5);
    double zmin = 1e9, zmax = -1e9;
    double t0 = pronk_now_s();
    for (long k = 0; k < n; ++k) {
        pks_low_state(s, &st);
        cmd.tick = st.tick;
        pks_step(s, &cmd);
        pks_truth(s, &gt);
        if (gt.base_pos[2] < zmin) zmin = gt.base_pos[2];
        if (gt.base_pos[2] > zmax) zmax = gt.base_pos[2];
    }
    double wall = pronk_now_s() - t0;
    pks_low_state(s, &st);
    printf("robot %s: %.1f s sim in %.3f s wall: %.1f x real time, %.2f us/tick\n", cfg.robot, secs, wall,
           secs / wall, 1e6 * wall / n);
    printf("final: base z %.5f (min %.5f max %.5f), com z %.5f, foot fn %.2f %.2f %.2f %.2f (sum %.2f), "
           "fz sum %.2f, nonfoot %d\n",
           gt.base_pos[2], zmin, zmax, gt.com_pos[2], st.foot_force[0], st.foot_force[1], st.foot_force[2],
           st.foot_force[3], st.foot_force[0] + st.foot_force[1] + st.foot_force[2] + st.foot_force[3],
           gt.foot_force[0][2] + gt.foot_force[1][2] + gt.foot_force[2][2] + gt.foot_force[3][2],
           gt.nonfoot_contact);
    printf("accel %.4f %.4f %.4f quat %.5f %.5f %.5f %.5f\n", st.accel[0], st.accel[1], st.accel[2],
           st.quat[0], st.quat[1], st.quat[2], st.quat[3]);
    pks_destroy(s);
    return 0;
}
