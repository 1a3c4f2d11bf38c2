// fuzz_host_rx.cpp - pronk_sim's message handling (sim_host/host/rx.cpp) with arbitrary
// messages on its channels, in both modes.  Input: [mode] then records [op][len][bytes]:
// op % 4 = 0 raw low_cmd bytes, 1 low_cmd fingerprint + raw body, 2 raw host_control bytes,
// 3 the host's tick advances by len (odd len: the next command is lost, --fault-drop-cmd).  A command the host takes must be for a tick it sent (lockstep:
// the awaited tick; real time: not in the future).
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include "host.h"
#include "pronk_channels.h"
#include "rx.h"

static size_t take(const uint8_t *&p, size_t &n, void *dst, size_t k) {
    size_t m = k < n ? k : n;
    std::memset(dst, 0, k);
    std::memcpy(dst, p, m);
    p += m;
    n -= m;
    return k;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static unsigned char buf[host::kBufSize];
    bool got = false, have = false, drop = false;
    pk_low_cmd_t cmd{};
    host::Counters n;
    uint8_t mode = 0;
    take(data, size, &mode, 1);
    host::RxState s{(mode & 1) ? host::Mode::Realtime : host::Mode::Lockstep, 0, 0, got, drop, have, cmd, n};
    pk_low_cmd_t tmpl{};
    const int full = pronk_wire_encode_low_cmd(&tmpl, buf, sizeof buf);
    while (size >= 2) {
        uint8_t op, len;
        take(data, size, &op, 1);
        take(data, size, &len, 1);
        int k = len;
        const char *ch = PRONK_CH_LOW_CMD;
        switch (op % 4) {
        case 0: take(data, size, buf, k); break;
        case 1:
            pronk_wire_encode_low_cmd(&tmpl, buf, sizeof buf);
            take(data, size, buf + 8, (size_t)full - 8);
            k = full;
            break;
        case 2:
            take(data, size, buf, k);
            ch = PRONK_CH_HOST_CONTROL;
            break;
        default:
            s.tick += len;
            s.want_tick = s.tick;
            got = false;
            drop = (len & 1) != 0;
            continue;
        }
        const bool before = got || have;
        host::rx_handle(s, ch, buf, k, (op & 8) != 0);
        if ((got || have) && !before) {
            if (s.mode == host::Mode::Lockstep && cmd.tick != s.want_tick) std::abort();
            if (s.mode == host::Mode::Realtime && cmd.tick > s.tick) std::abort();
        }
    }
    return 0;
}
