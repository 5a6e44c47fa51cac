#include "core/feature/brief_pattern.hpp"

#include <cmath>

#include "core/common/splitmix64.hpp"

namespace blindnav::feature {
namespace {

std::array<BriefPair, kBriefPairs> make_pattern() {
    SplitMix64 rng{20261213};
    // Gaussian offsets (Box-Muller), sigma = 31 / 5, rejected outside the disk.
    auto sample = [&rng](std::int8_t& x, std::int8_t& y) {
        for (;;) {
            const double u1 = std::max(rng.uniform(), 1e-12), u2 = rng.uniform();
            const double r = std::sqrt(-2.0 * std::log(u1)) * (31.0 / 5.0);
            const int px = static_cast<int>(std::lround(r * std::cos(2 * M_PI * u2)));
            const int py = static_cast<int>(std::lround(r * std::sin(2 * M_PI * u2)));
            if (px * px + py * py <= kBriefRadius * kBriefRadius) {
                x = static_cast<std::int8_t>(px);
                y = static_cast<std::int8_t>(py);
                return;
            }
        }
    };
    std::array<BriefPair, kBriefPairs> pattern{};
    for (BriefPair& p : pattern) {
        do {
            sample(p.x1, p.y1);
            sample(p.x2, p.y2);
        } while (p.x1 == p.x2 && p.y1 == p.y2);
    }
    return pattern;
}

}  // namespace

const std::array<BriefPair, kBriefPairs>& brief_pattern() {
    static const std::array<BriefPair, kBriefPairs> pattern = make_pattern();
    return pattern;
}

}  // namespace blindnav::feature
