// faults.h - fault injection of pronk_sim (--fault-*): which tick gets which fault, decided
// from (seed, tick) by the sim core's counter hash (pks_uniform), so a run is reproducible.
// Lockstep hides every fault from the physics and the log: a lost state or answer is
// retransmitted (the same bytes), a duplicate is answered from the controller's cache and
// ignored, a delay only costs wall time.
// The state-stream outage (--fault-stop-*) is not random: from a given tick, or a given number
// of ticks after lift-off, no low_state for --fault-stop-ms (real time; the physics goes on),
// or one host pause of that much wall time (lockstep; the sim cannot advance without answers).
#ifndef PRONK_SIM_FAULTS_H
#define PRONK_SIM_FAULTS_H

#include <cstdint>
#include "options.h"
#include "pks_sim.h"

namespace host {

// Lift-off for --fault-stop-after-liftoff: the first tick at which every foot's normal force in
// low_state is below this [N] (a foot in the air carries exactly 0), after a tick at which all
// four carried at least this much.
constexpr double kLiftoffFootN = 1.0;

enum class Fault { DropState = 40, DupState = 41, DropCmd = 42, DelayState = 43 };  // hash channels

inline double fault_p(const Options &o, Fault f) {
    switch (f) {
    case Fault::DropState:  return o.fault_drop;
    case Fault::DupState:   return o.fault_dup;
    case Fault::DropCmd:    return o.fault_drop_cmd;
    case Fault::DelayState: return o.fault_delay;
    }
    return 0.0;
}

// Does tick get fault f?
inline bool fault_hit(const Options &o, int64_t tick, Fault f) {
    const double p = fault_p(o, f);
    return p > 0.0 && pks_uniform(o.seed, tick, (int)f) < p;
}

}  // namespace host

#endif
