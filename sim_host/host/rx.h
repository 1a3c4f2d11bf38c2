// rx.h - the host's handling of one received message, without a socket or a log: what
// Host::handle (host.cpp) does with a low_cmd or host_control body, on the host state it
// touches.  The fuzz target tests/fuzz/fuzz_host_rx.cpp calls it directly.
#ifndef PRONK_SIM_RX_H
#define PRONK_SIM_RX_H

#include <cstdint>
#include "options.h"
#include "pronk/pk_types.h"

namespace host {

struct Counters;

// The host state a received message reads and changes.
struct RxState {
    Mode mode;
    int64_t tick;          // tick of the current sim state
    int64_t want_tick;     // lockstep: the tick an answer is awaited for
    bool &got_cmd;
    bool &drop_cmd;        // fault injection: lose the next command that would be taken
    bool &have_cmd;
    pk_low_cmd_t &cmd;
    Counters &n;
};

// What the caller does next.
struct RxResult {
    bool log = false;                  // write the message to the event log
    bool stop = false;                 // host_control stop
    const char *malformed = nullptr;   // type name when the body did not decode (counted)
};

// One message on channel ch (not one of the host's own channels).  `excluded`: the channel
// matches --log-exclude (consulted for channels other than low_cmd only).
RxResult rx_handle(RxState &s, const char *ch, const void *data, int len, bool excluded);

}  // namespace host

#endif
