// wire.h - the host's own messages (ground truth, host status) encoded into caller-owned
// buffers.  The messages the host shares with the firmware (low_state, low_cmd) go through
// msgs/pronk_wire.h.
#ifndef PRONK_SIM_WIRE_H
#define PRONK_SIM_WIRE_H

#include "pks_sim.h"
#include "pronk_ground_truth_t.h"
#include "pronk_host_control_t.h"
#include "pronk_host_status_t.h"
#include "pronk_wire.h"

namespace host {

constexpr int kBufSize = 2048;  // larger than any fixed-size pronk message

// Encoders return the encoded length (< 0 on failure).
int encode_truth(const pks_truth_t &gt, unsigned char *buf);
int encode_status(const pronk_host_status_t &hs, unsigned char *buf);

}  // namespace host

#endif
