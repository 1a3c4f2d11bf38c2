// options.h - pronk_sim command line.
#ifndef PRONK_SIM_OPTIONS_H
#define PRONK_SIM_OPTIONS_H

#include <string>
#include "pks_sim.h"

namespace host {

enum class Mode { Lockstep, Realtime };

struct Options {
    std::string robot = "go1";
    std::string model_dir = "sim_host/models";
    pks_scene_t scene = PKS_SCENE_FLAT;
    double platform_h = 0.0, platform_x = 0.0, platform_y = 0.0, platform_yaw = 0.0;
    double platform_sx = 1.0, platform_sy = 1.0;  // full size [m]
    double init_yaw = 0.0;                        // [rad]
    unsigned long long seed = 0;
    double imu_noise = 0.0;                       // gyro std [rad/s]; accel std 10x [m/s^2]
    int settle_ticks = 500;
    Mode mode = Mode::Lockstep;
    double duration = 10.0;                       // sim seconds
    std::string log;                              // event log path ("" = none)
    std::string log_exclude;                      // regex of received channels not to log
    std::string lcm_url;                          // "" = LCM default
    int timeout_ms = 20;                          // lockstep retransmit timeout (wall)
    double giveup_s = 5.0;                        // lockstep: no answer for this long -> error
    int damping_ms = 20;                          // real time: no command for this long -> damping
    bool truth = true;                            // publish ground_truth
    // Fault injection (faults.h): per-tick probabilities, decided from (seed, tick).
    double fault_drop = 0.0;                      // low_state: the first copy is not sent
    double fault_dup = 0.0;                       // low_state: sent twice
    double fault_drop_cmd = 0.0;                  // low_cmd: the first answer of the tick is lost
    double fault_delay = 0.0;                     // lockstep: low_state sent fault_delay_ms late
    int fault_delay_ms = 5;                       // [ms wall]
    // State-stream outage (faults.h): no low_state from a tick on, for fault_stop_ms.
    long long fault_stop_at_tick = -1;            // outage from this tick (-1: none)
    long long fault_stop_after_liftoff = -1;      // ... or this many ticks after lift-off (-1: none)
    int fault_stop_ms = 0;                        // real time: outage length [ticks = ms], 0 = to the
        // end; lockstep: the host pauses this long [ms wall]
    bool quiet = false;
    // A robot that is not the model (--mass-scale, --com-x, ...: PKS_PERTURB_FIELDS); the
    // controller is not told.
    pks_perturb_t perturb = nominal_perturb();

    static pks_perturb_t nominal_perturb() {
        pks_perturb_t p;
        pks_perturb_default(&p);
        return p;
    }
};

// Returns 0 on success, 1 if --help was printed, -1 on error (message in err).
int parse_options(int argc, char **argv, Options &o, std::string &err);
void print_usage(const char *prog);

} // namespace host

#endif
