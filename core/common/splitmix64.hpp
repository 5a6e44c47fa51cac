#pragma once
// splitmix64: a tiny random generator with the same output on every platform and standard library,
// for everything that must be repeatable bit for bit (the BRIEF pattern, vocabularies, RANSAC).

#include <cstdint>

namespace blindnav {

struct SplitMix64 {
    std::uint64_t state;
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return z ^ (z >> 31);
    }
    double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
};

}  // namespace blindnav
