#pragma once
// A metric scale stored with the route map by a technician, instead of the automatic one from the
// eye height: either check points, as in the published method (two places of the recording and
// the tape-measured distance between them), or a value given outright. Kept in the map file's own
// section, so that the scale travels with the map.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/data/map.hpp"

namespace blindnav::guidance {

// Ancillary (lower case, see map_file.hpp): a reader that does not know it falls back on the eye
// height, which still guides correctly, only less exactly.
inline constexpr char kScaleSection[5] = "scal";

struct StoredScale {
    enum class Source { check_points, explicit_value };
    Source source = Source::explicit_value;
    double metres_per_unit = 1.0;
    // Check points only: recording times (seconds) of the two places and the measured distance.
    double t1 = 0, t2 = 0, distance_m = 0;

    // "check points 6.0 m apart" / "set value": for people reading the verify / navigate output.
    std::string describe() const;
};

// Section bytes (a small JSON object: readable with any tool, and versioned by its keys).
std::vector<std::uint8_t> encode_scale(const StoredScale& scale);
// Validates every field (finite, positive, within plausible bounds); throws blindnav::Error naming
// `origin` and the field otherwise.
StoredScale decode_scale(const std::vector<std::uint8_t>& bytes, const std::string& origin);

// The scale from two places of the recording, given by their recording times: the keyframes nearest
// those times (each within max_gap_s) and the distance between their camera centres. Throws
// blindnav::Error saying what is wrong (times outside the recording, places too close together, or
// in two parts of a route with a gap, whose coordinates differ). A stored scale is used only on a
// route without gaps (session::route_plan); each part of one with gaps is scaled by the eye height.
StoredScale scale_from_check_points(const data::Map& map, double t1, double t2, double distance_m,
                                    double max_gap_s = 1.0);

// A value given outright; throws blindnav::Error unless plausible.
StoredScale explicit_scale(double metres_per_unit);

}  // namespace blindnav::guidance
