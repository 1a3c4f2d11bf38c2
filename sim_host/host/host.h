// host.h - pronk_sim: one sim core behind LCM, in lockstep or real-time mode.
#ifndef PRONK_SIM_HOST_H
#define PRONK_SIM_HOST_H

#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <regex>
#include <string>
#include "faults.h"
#include "options.h"
#include "pks_sim.h"
#include "wire.h"

namespace host {

struct Counters {
    long long retransmits = 0;       // lockstep: low_state re-sent after a timeout
    long long missed_deadlines = 0;  // real time: tick finished after its 1 ms period ended
    long long stale = 0;             // real time: ticks applied with an older command
    long long missing = 0;           // real time: ticks with no command for that tick
    long long late = 0;              // real time: commands that arrived after their tick was stepped
    long long damping_ticks = 0;     // real time: ticks in the damping fallback
    long long ignored_cmds = 0;      // lockstep: duplicates / commands for other ticks
    long long malformed = 0;         // messages that failed to decode
    long long log_events = 0;
    long long faults = 0;            // injected faults (--fault-*; an outage counts its states)
    double max_late_us = 0;          // real time: worst finish time past the period end [us]
};

class Host {
public:
    explicit Host(const Options &o) : opt(o) {}
    ~Host();
    bool open(std::string &err);     // sim core, LCM, log, subscription
    int run();                       // exit status (0 ok, 3 lockstep gave up)

private:
    int lockstep();
    int realtime();
    static void on_message(const lcm_recv_buf_t *rb, const char *ch, void *user);
    void handle(const char *ch, const void *data, int len);
    void log_event(const char *ch, const void *data, int len);
    void publish(const char *ch, const unsigned char *buf, int len, bool log);
    void publish_state(bool log);      // ground_truth (opt) + low_state of the current tick
    void publish_status(bool log);
    bool outage(const pk_low_state_t &st);  // the state of `tick` falls in the outage (--fault-stop-*)
    bool wait_readable(double timeout_s);  // true if LCM has data
    void drain();                          // handle everything pending, no waiting
    void summary(double wall) const;

    Options opt;
    pks_sim_t *sim = nullptr;
    lcm_t *lcm = nullptr;
    lcm_eventlog_t *log = nullptr;
    bool log_filter = false;
    std::regex log_exclude;
    int64_t tick = 0;                  // tick of the current sim state
    int64_t want_tick = -1;            // lockstep: the tick we wait an answer for
    bool got_cmd = false;
    bool drop_cmd = false;             // fault: lose the next command that would be taken
    bool have_cmd = false;             // real time: any command yet
    bool damping = false;
    bool stood = false;                // all four feet loaded at some tick (before a lift-off)
    int64_t liftoff_tick = -1;         // first tick with every foot unloaded after that (-1: not yet)
    int64_t outage_from = -1;          // first tick of the state-stream outage (-1: not started)
    pk_low_cmd_t cmd{};                // latest accepted command
    unsigned char state_buf[kBufSize];
    int state_len = 0;
    unsigned char buf[kBufSize];
    double t0 = 0;                     // wall start (CLOCK_MONOTONIC) [s]
    Counters n;
};

extern volatile int g_stop;            // set by SIGINT / SIGTERM / host_control stop

}  // namespace host

#endif
