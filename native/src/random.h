// The run's random numbers: a seeded 64-bit Mersenne Twister with its own
// mapping to [0, 1), because std::uniform_real_distribution may differ between
// standard libraries and the same seed must give the same lights everywhere.
#pragma once

#include <cstdint>
#include <random>

namespace lightopt {

class Random {
public:
    explicit Random(uint64_t seed) : engine_(seed) {}

    // Uniform in [0, 1) with 53 random bits.
    double uniform() { return double(engine_() >> 11) * 0x1.0p-53; }

    // Uniform integer in [0, n), n > 0, without modulo bias.
    uint64_t below(uint64_t n) {
        const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
        uint64_t x;
        do x = engine_();
        while (x >= limit);
        return x % n;
    }

private:
    std::mt19937_64 engine_;
};

}  // namespace lightopt
