// lockstep.cpp - publish low_state(k), wait for low_cmd(k), step.  Sim time is the only clock
// that reaches the physics or the log, so identical runs give byte-identical logs.
// host_status carries wall time and retransmit counts, so in lockstep it is published but not
// logged.
#include <cmath>
#include <cstdio>
#include "host.h"
#include "pronk_channels.h"
#include "pronk_lcm.h"

namespace host {

int Host::lockstep() {
    const int64_t n_ticks = (int64_t)std::llround(opt.duration * 1000.0);
    const double timeout = 1e-3 * opt.timeout_ms;
    int rc = 0;
    for (tick = 0; tick < n_ticks && !g_stop; ++tick) {
        if (tick % 100 == 0) publish_status(false);
        publish_state(true);
        want_tick = tick;
        got_cmd = false;
        const double t_first = pronk_now_s();
        double t_sent = t_first;
        while (!got_cmd && !g_stop) {
            const double now = pronk_now_s();
            if (now - t_sent >= timeout) {
                if (now - t_first >= opt.giveup_s) {
                    std::fprintf(stderr,
                                 "pronk_sim: lockstep gave up: no low_cmd for tick %lld after %.1f s "
                                 "(%lld retransmits). Is the controller running on the same LCM URL?\n",
                                 (long long)tick, now - t_first, n.retransmits);
                    rc = 3;
                    break;
                }
                lcm_publish(lcm, PRONK_CH_LOW_STATE, state_buf, (unsigned)state_len);  // same bytes
                n.retransmits++;
                t_sent = now;
                continue;
            }
            if (wait_readable(timeout - (now - t_sent))) lcm_handle(lcm);
        }
        if (!got_cmd) break;
        pks_step(sim, &cmd);
    }
    if (rc == 0 && opt.truth) {  // final state, for the log
        pks_truth_t gt;
        pks_truth(sim, &gt);
        publish(PRONK_CH_GROUND_TRUTH, buf, encode_truth(gt, buf), true);
    }
    publish_status(false);
    return rc;
}

}  // namespace host
