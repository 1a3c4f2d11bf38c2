// pks_noise.cpp - counter-based Gaussian noise: the value depends only on (seed, tick, channel),
// so sensor noise is reproducible whatever the call pattern.
#include <cmath>
#include "pks_internal.h"

namespace pks {

static uint64_t splitmix64(uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

// Uniform in (0, 1), 53 bits.
static double unit(uint64_t h) { return ((double)(h >> 11) + 0.5) * (1.0 / 9007199254740992.0); }

static uint64_t hash(uint64_t seed, int64_t tick, int channel) {
    return splitmix64(seed ^ splitmix64((uint64_t)tick * 64u + (uint64_t)channel));
}

double uniform(uint64_t seed, int64_t tick, int channel) { return unit(hash(seed, tick, channel)); }

double gauss(uint64_t seed, int64_t tick, int channel) {
    uint64_t h = hash(seed, tick, channel);
    double u1 = unit(h), u2 = unit(splitmix64(h));
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);  // Box-Muller
}

}  // namespace pks

extern "C" double pks_uniform(unsigned long long seed, int64_t tick, int channel) {
    return pks::uniform(seed, tick, channel);
}
