#pragma once
// Keyframes and map points refer to each other by id, never by pointer: the map owns both, and a
// culled object leaves no dangling reference behind.

#include <cstdint>

namespace blindnav::data {

using KeyframeId = std::int64_t;
using PointId = std::int64_t;
inline constexpr std::int64_t kNone = -1;

}  // namespace blindnav::data
