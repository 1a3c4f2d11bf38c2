// wire.h - pk_* structs <-> generated LCM C types, encoded into caller-owned buffers.
#ifndef PRONK_SIM_WIRE_H
#define PRONK_SIM_WIRE_H

#include "pks_sim.h"
#include "pronk_ground_truth_t.h"
#include "pronk_host_control_t.h"
#include "pronk_host_status_t.h"
#include "pronk_low_cmd_t.h"
#include "pronk_low_state_t.h"

namespace host {

constexpr int kBufSize = 2048;  // larger than any fixed-size pronk message

// Encoders return the encoded length (< 0 on failure).
int encode_low_state(const pk_low_state_t &st, unsigned char *buf);
int encode_truth(const pks_truth_t &gt, unsigned char *buf);
int encode_status(const pronk_host_status_t &hs, unsigned char *buf);
// Decode a low_cmd; false if malformed.
bool decode_low_cmd(const void *data, int len, pk_low_cmd_t &cmd);

}  // namespace host

#endif
