// faults.h - fault injection of pronk_sim (--fault-*): which tick gets which fault, decided
// from (seed, tick) by the sim core's counter hash (pks_uniform), so a run is reproducible.
// Lockstep hides every fault from the physics and the log: a lost state or answer is
// retransmitted (the same bytes), a duplicate is answered from the controller's cache and
// ignored, a delay only costs wall time.
#ifndef PRONK_SIM_FAULTS_H
#define PRONK_SIM_FAULTS_H

#include <cstdint>
#include "options.h"
#include "pks_sim.h"

namespace host {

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
