#include "core/guidance/map_scale.hpp"

#include <cmath>
#include <sstream>

// nlohmann/json (Debian's nlohmann-json3-dev): the section is a few numbers, and a JSON object keeps
// it readable and extendable without a format version of its own.
#include <nlohmann/json.hpp>

#include "core/common/error.hpp"

namespace blindnav::guidance {
namespace {

// A map unit is the first keyframes' median depth (metres to tens of metres on foot); anything
// outside this range is a typing error, not a scale.
constexpr double kMinMetresPerUnit = 1e-3, kMaxMetresPerUnit = 1e3;

void check_scale(double v, const std::string& what) {
    if (!std::isfinite(v) || v < kMinMetresPerUnit || v > kMaxMetresPerUnit) {
        std::ostringstream s;
        s << what << " must be between " << kMinMetresPerUnit << " and " << kMaxMetresPerUnit
          << " metres per map unit (it is " << v << ")";
        throw Error(s.str());
    }
}

const data::Keyframe& nearest_keyframe(const data::Map& map, double t, double max_gap_s) {
    const data::Keyframe* best = nullptr;
    double gap = 1e300;
    for (data::KeyframeId id : map.keyframes_in_order()) {
        const data::Keyframe* kf = map.keyframe(id);
        const double g = std::abs(kf->stamp().seconds() - t);
        if (g < gap) {
            gap = g;
            best = kf;
        }
    }
    if (best == nullptr || gap > max_gap_s) {
        std::ostringstream s;
        s << "no place of the recording at " << t << " s (the nearest keyframe is " << gap
          << " s away): give times within the recording";
        throw Error(s.str());
    }
    return *best;
}

}  // namespace

std::string StoredScale::describe() const {
    std::ostringstream s;
    s.precision(3);
    if (source == Source::check_points)
        s << "check points at " << t1 << " s and " << t2 << " s, " << distance_m << " m apart";
    else
        s << "set value " << metres_per_unit << " m per map unit";
    return s.str();
}

std::vector<std::uint8_t> encode_scale(const StoredScale& scale) {
    nlohmann::ordered_json j;
    j["source"] = scale.source == StoredScale::Source::check_points ? "check_points" : "explicit";
    j["metres_per_unit"] = scale.metres_per_unit;
    if (scale.source == StoredScale::Source::check_points) {
        j["t1"] = scale.t1;
        j["t2"] = scale.t2;
        j["distance_m"] = scale.distance_m;
    }
    const std::string text = j.dump();
    return {text.begin(), text.end()};
}

StoredScale decode_scale(const std::vector<std::uint8_t>& bytes, const std::string& origin) {
    const std::string prefix = origin + ": map scale section: ";
    nlohmann::json j = nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
    if (j.is_discarded() || !j.is_object())
        throw Error(prefix + "not a JSON object");
    auto number = [&](const char* key) {
        const auto it = j.find(key);
        if (it == j.end() || !it->is_number())
            throw Error(prefix + "\"" + key + "\" is missing or not a number");
        return it->get<double>();
    };
    const auto source = j.find("source");
    if (source == j.end() || !source->is_string())
        throw Error(prefix + "\"source\" is missing");
    StoredScale s;
    if (*source == "check_points") {
        s.source = StoredScale::Source::check_points;
        s.t1 = number("t1");
        s.t2 = number("t2");
        s.distance_m = number("distance_m");
        if (!std::isfinite(s.t1) || !std::isfinite(s.t2) || !std::isfinite(s.distance_m) || s.distance_m <= 0)
            throw Error(prefix + "the check points are not valid");
    } else if (*source == "explicit") {
        s.source = StoredScale::Source::explicit_value;
    } else {
        throw Error(prefix + "unknown source \"" + source->get<std::string>() + "\"");
    }
    s.metres_per_unit = number("metres_per_unit");
    try {
        check_scale(s.metres_per_unit, "metres_per_unit");
    } catch (const Error& e) {
        throw Error(prefix + e.what());
    }
    return s;
}

StoredScale scale_from_check_points(const data::Map& map, double t1, double t2, double distance_m,
                                    double max_gap_s) {
    if (!std::isfinite(distance_m) || distance_m < 1.0 || distance_m > 1000.0)
        throw Error("the measured distance must be between 1 and 1000 metres (a longer one is more exact)");
    const data::Keyframe& a = nearest_keyframe(map, t1, max_gap_s);
    const data::Keyframe& b = nearest_keyframe(map, t2, max_gap_s);
    if (a.segment() != b.segment())
        throw Error(
            "the two check points lie in parts of the route that were mapped apart (the route has a "
            "gap between them): choose both within one part");
    const double units = (a.centre() - b.centre()).norm();
    if (&a == &b || !(units > 1e-9))
        throw Error("the two check points are the same place of the recording: choose times further apart");
    StoredScale s;
    s.source = StoredScale::Source::check_points;
    s.t1 = t1;
    s.t2 = t2;
    s.distance_m = distance_m;
    s.metres_per_unit = distance_m / units;
    check_scale(s.metres_per_unit, "the scale from the check points");
    return s;
}

StoredScale explicit_scale(double metres_per_unit) {
    check_scale(metres_per_unit, "the scale");
    StoredScale s;
    s.source = StoredScale::Source::explicit_value;
    s.metres_per_unit = metres_per_unit;
    return s;
}

}  // namespace blindnav::guidance
