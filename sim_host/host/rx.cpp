// rx.cpp - one received message (rx.h).
#include "rx.h"
#include <cstring>
#include "host.h"
#include "pronk_channels.h"

namespace host {

static RxResult rx_low_cmd(RxState &s, const void *data, int len) {
    RxResult r;
    pk_low_cmd_t c;
    if (pronk_wire_decode_low_cmd(data, len, &c) < 0) {
        r.log = true;
        r.malformed = "low_cmd";
        s.n.malformed++;
        return r;
    }
    if (s.mode == Mode::Lockstep) {
        // Only the first answer to the awaited tick counts (and is logged): duplicates
        // answering retransmits arrive at wall-clock-dependent moments.
        if (s.got_cmd || c.tick != s.want_tick) {
            s.n.ignored_cmds++;
            return r;
        }
        if (s.drop_cmd) {  // injected loss: the retransmit brings the controller's cached answer
            s.drop_cmd = false;
            s.n.faults++;
            return r;
        }
        s.cmd = c;
        s.got_cmd = true;
        r.log = true;
        return r;
    }
    if (s.drop_cmd) {
        s.drop_cmd = false;
        s.n.faults++;
        return r;
    }
    r.log = true;
    if (c.tick > s.tick) {  // answers a state we never sent
        s.n.ignored_cmds++;
        return r;
    }
    if (c.tick < s.tick) s.n.late++;
    if (!s.have_cmd || c.tick > s.cmd.tick) {
        s.cmd = c;
        s.have_cmd = true;
    }
    return r;
}

RxResult rx_handle(RxState &s, const char *ch, const void *data, int len, bool excluded) {
    if (!std::strcmp(ch, PRONK_CH_LOW_CMD)) return rx_low_cmd(s, data, len);
    RxResult r;
    if (excluded) return r;
    r.log = true;
    if (!std::strcmp(ch, PRONK_CH_HOST_CONTROL)) {
        pronk_host_control_t hc;
        if (pronk_host_control_t_decode(data, 0, len, &hc) < 0) {
            r.malformed = "host_control";
            s.n.malformed++;
            return r;
        }
        if (hc.command == 1) r.stop = true;
    }
    return r;
}

}  // namespace host
