#pragma once
// A mono 16-bit sound at a sample rate: a synthesized prompt or an earcon.

#include <cstdint>
#include <vector>

namespace blindnav::drivers {

struct Clip {
    int sample_rate = 22050;
    std::vector<std::int16_t> samples;

    double seconds() const { return sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0; }
};

// `a`, `gap_s` of silence, then `b` (same rate; `b` is resampled by nearest sample if not).
Clip concatenate(const Clip& a, double gap_s, const Clip& b);

}  // namespace blindnav::drivers
