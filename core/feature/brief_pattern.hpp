#pragma once
// The sampling pattern of the steered-BRIEF descriptor: 256 point pairs inside a disk, drawn once
// from an isotropic Gaussian (BRIEF's "G II" layout) with a fixed portable generator, so that every
// build computes the same descriptors and stored maps stay valid. Bumping the pattern means bumping
// kBriefPatternVersion, which map files record.

#include <array>
#include <cstdint>

namespace blindnav::feature {

inline constexpr int kBriefPatternVersion = 1;
inline constexpr int kBriefPairs = 256;
inline constexpr int kBriefRadius = 13;  // all points lie within this radius (pixels)

struct BriefPair {
    std::int8_t x1, y1, x2, y2;
};

const std::array<BriefPair, kBriefPairs>& brief_pattern();

}  // namespace blindnav::feature
