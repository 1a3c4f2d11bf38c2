// realtime.cpp - 1 kHz pacing with absolute clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME).
// Each period: wake at its deadline, take every pending message, apply the latest command
// (or damping when none for --damping-ms), step 1 ms, publish the new state.
#include <cerrno>
#include <cmath>
#include <ctime>
#include "host.h"
#include "pronk_channels.h"

namespace host {

static void add_ns(timespec &t, long ns) {
    t.tv_nsec += ns;
    while (t.tv_nsec >= 1000000000L) {
        t.tv_nsec -= 1000000000L;
        t.tv_sec += 1;
    }
}

static double ts_s(const timespec &t) { return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec; }

int Host::realtime() {
    const int64_t n_ticks = (int64_t)std::llround(opt.duration * 1000.0);
    pk_low_cmd_t damp;
    pks_damping_cmd(pks_robot(sim), &damp);
    timespec deadline;
    clock_gettime(CLOCK_MONOTONIC, &deadline);
    tick = 0;
    damping = true;  // until the first command arrives
    publish_status(true);
    publish_state(true);
    while (tick < n_ticks && !g_stop) {
        add_ns(deadline, 1000000L);  // end of the period of state `tick`
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR && !g_stop) {}
        drain();
        if (g_stop) break;
        const bool fresh = have_cmd && cmd.tick == tick;
        const bool alive = have_cmd && tick - cmd.tick < opt.damping_ms;
        if (!fresh) n.missing++;
        if (alive && !fresh) n.stale++;
        if (alive == damping) {  // state change: report at once (and log it)
            damping = !alive;
            publish_status(true);
        }
        if (damping) n.damping_ticks++;
        pks_step(sim, damping ? &damp : &cmd);
        tick++;
        publish_state(true);
        if (tick % 100 == 0) publish_status(true);
        // The period ends one period after this tick's wake-up deadline.
        timespec end = deadline, now;
        add_ns(end, 1000000L);
        clock_gettime(CLOCK_MONOTONIC, &now);
        const double late = ts_s(now) - ts_s(end);
        if (late > 0) {
            n.missed_deadlines++;
            if (late * 1e6 > n.max_late_us) n.max_late_us = late * 1e6;
        }
        if (late > 0.1) deadline = now;  // far behind (stopped, swapped): restart the schedule from now
    }
    publish_status(true);
    return 0;
}

}  // namespace host
