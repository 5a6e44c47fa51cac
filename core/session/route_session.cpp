#include "core/session/route_session.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>
#include <vector>

#include "core/common/error.hpp"
#include "core/place/map_places.hpp"

namespace blindnav::session {

std::unique_ptr<LoadedMap> load_map(const std::string& map_path, const camera::CameraSettings& camera) {
    const auto start = std::chrono::steady_clock::now();
    auto loaded = std::make_unique<LoadedMap>();
    loaded->file = mapfile::load(map_path);
    const auto& recorded = loaded->file.settings.camera;
    if (camera.camera.width() != recorded.width() || camera.camera.height() != recorded.height()) {
        throw Error(map_path + ": recorded at " + std::to_string(recorded.width()) + "x" +
                    std::to_string(recorded.height()) + " but the camera is " +
                    std::to_string(camera.camera.width()) + "x" + std::to_string(camera.camera.height()));
    }
    // Features must be extracted as in the recording; the calibration is this camera's.
    loaded->settings = camera;
    loaded->settings.orb = loaded->file.settings.orb;
    if (auto it = loaded->file.extra_sections.find(mapfile::tag(place::kVocabularySection));
        it != loaded->file.extra_sections.end()) {
        loaded->vocabulary = place::Vocabulary::deserialize(it->second, map_path);
    }
    if (auto it = loaded->file.extra_sections.find(mapfile::tag(guidance::kScaleSection));
        it != loaded->file.extra_sections.end()) {
        loaded->scale = guidance::decode_scale(it->second, map_path);
    }
    loaded->load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return loaded;
}

namespace {

// Maximal runs of route keyframes in one segment, in recording order.
std::vector<std::pair<int, std::vector<data::KeyframeId>>> segment_runs(const data::Map& map) {
    std::vector<std::pair<int, std::vector<data::KeyframeId>>> runs;
    for (data::KeyframeId id : map.keyframes_in_order()) {
        const int segment = map.keyframe(id)->segment();
        if (runs.empty() || runs.back().first != segment)
            runs.push_back({segment, {}});
        runs.back().second.push_back(id);
    }
    // A part of one keyframe has no direction to guide along: its stretch joins the gap.
    std::erase_if(runs, [](const auto& run) { return run.second.size() < 2; });
    return runs;
}

struct SegmentGround {
    guidance::GroundFrame frame;
    guidance::FloorFit floor;
    std::string source;
};

SegmentGround ground_of(const data::Map& map, int segment, double eye_height_m, const std::string& origin,
                        const std::optional<guidance::StoredScale>& stored) {
    if (!stored && !(eye_height_m > 0.5 && eye_height_m < 2.5))
        throw Error("the eye height must be between 0.5 and 2.5 metres (it is " +
                    std::to_string(eye_height_m) + ")");
    std::string why;
    guidance::FloorFitOptions options;
    options.segment = segment;
    const auto floor = guidance::fit_floor(map, &why, options);
    if (!floor)
        throw Error(origin + ": cannot find the floor to " + (stored ? "level" : "scale") + " the map" +
                    (segment >= 0 ? " (in one of its parts)" : "") + " (" + why + ")");
    SegmentGround g;
    double metres_per_unit = 0;
    if (stored) {
        metres_per_unit = stored->metres_per_unit;
        g.source = stored->describe();
    } else {
        metres_per_unit = eye_height_m / floor->camera_height_units;
        std::ostringstream s;
        s.precision(3);
        s << "eye height " << eye_height_m << " m";
        g.source = s.str();
    }
    g.frame = guidance::ground_frame_on_floor(map, *floor, metres_per_unit, segment);
    g.floor = *floor;
    return g;
}

guidance::Route route_through(const data::Map& map, const std::vector<data::KeyframeId>& keyframes,
                              const guidance::GroundFrame& frame) {
    std::vector<Eigen::Vector2d> ground;
    for (data::KeyframeId id : keyframes)
        ground.push_back(frame.to_ground(map.keyframe(id)->centre()));
    return guidance::Route(ground);
}

}  // namespace

std::size_t route_gaps(const data::Map& map) {
    const std::size_t parts = segment_runs(map).size();
    return parts == 0 ? 0 : parts - 1;
}

double RoutePlan::mapped_length_m() const {
    double length = 0;
    for (const RouteLeg& leg : legs)
        length += leg.geometry.route.length();
    return length;
}

int RoutePlan::leg_of_segment(int segment, int from) const {
    for (std::size_t k = static_cast<std::size_t>(std::max(from, 0)); k < legs.size(); ++k) {
        if (legs[k].segment == segment)
            return static_cast<int>(k);
    }
    for (std::size_t k = 0; k < legs.size(); ++k) {
        if (legs[k].segment == segment)
            return static_cast<int>(k);
    }
    return -1;
}

std::vector<std::string> gap_sentences(const RoutePlan& plan, const std::string& advice) {
    std::vector<std::string> out;
    for (std::size_t k = 1; k < plan.legs.size(); ++k) {
        const long metres = std::lround(plan.legs[k].start_m);
        out.push_back("The route has a gap after " + std::to_string(metres) +
                      (metres == 1 ? " metre" : " metres") + ": " + advice + ".");
    }
    return out;
}

RouteGeometry route_geometry(const data::Map& map, double eye_height_m, bool reverse,
                             const std::string& origin, const std::optional<guidance::StoredScale>& stored) {
    if (segment_runs(map).size() > 1)
        throw Error(origin + ": the route has gaps; it is guided in parts (route_plan)");
    SegmentGround g = ground_of(map, -1, eye_height_m, origin, stored);
    guidance::Route route = route_through(map, map.keyframes_in_order(), g.frame);
    if (reverse)
        route = route.reversed();
    return {g.frame, std::move(route), std::move(g.source), std::move(g.floor)};
}

RoutePlan route_plan(const data::Map& map, double eye_height_m, bool reverse, const std::string& origin,
                     const std::optional<guidance::StoredScale>& stored) {
    const auto runs = segment_runs(map);
    RoutePlan plan;
    if (runs.size() <= 1) {
        plan.legs.push_back({runs.empty() ? 0 : runs.front().first,
                             route_geometry(map, eye_height_m, reverse, origin, stored), 0, 0});
        return plan;
    }
    std::map<int, SegmentGround> grounds;
    for (const auto& [segment, keyframes] : runs) {
        if (!grounds.count(segment))
            grounds.emplace(segment, ground_of(map, segment, eye_height_m, origin, std::nullopt));
        const SegmentGround& g = grounds.at(segment);
        plan.legs.push_back(
            {segment, {g.frame, route_through(map, keyframes, g.frame), g.source, g.floor}, 0, 0});
    }
    // The time between parts, from their keyframes' stamps (walking order of the recording).
    std::vector<double> gap_after(runs.size(), 0);
    for (std::size_t k = 0; k + 1 < runs.size(); ++k)
        gap_after[k] = map.keyframe(runs[k + 1].second.front())->stamp().seconds() -
                       map.keyframe(runs[k].second.back())->stamp().seconds();
    if (reverse) {
        std::reverse(plan.legs.begin(), plan.legs.end());
        std::reverse(gap_after.begin(), gap_after.end() - 1);
        for (RouteLeg& leg : plan.legs)
            leg.geometry.route = leg.geometry.route.reversed();
    }
    double s = 0;
    for (std::size_t k = 0; k < plan.legs.size(); ++k) {
        plan.legs[k].start_m = s;
        plan.legs[k].gap_before_s = k == 0 ? 0 : gap_after[k - 1];
        s += plan.legs[k].geometry.route.length();
    }
    return plan;
}

std::vector<std::string> geometry_problems(const data::Map& map, double eye_height_m,
                                           const std::optional<guidance::StoredScale>& stored,
                                           std::optional<RoutePlan>* plan) {
    std::optional<RoutePlan> found;
    try {
        found = route_plan(map, eye_height_m, false, "the map", stored);
    } catch (const Error& e) {
        return {std::string(e.what()) + ": guidance cannot use it"};
    }
    std::vector<std::string> problems;
    double spread = 0;
    for (const RouteLeg& leg : found->legs)
        spread = std::max(spread, leg.geometry.floor.height_spread);
    if (spread > kMaxScaleSpread)
        problems.push_back("the map's scale drifts by about " +
                           std::to_string(static_cast<int>(std::lround(100 * spread))) +
                           " % along the route, so distances would be off by as much");
    for (std::string gap : gap_sentences(*found)) {
        // As the other problems read: in lower case, without the full stop.
        gap[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(gap[0])));
        gap.pop_back();
        problems.push_back(std::move(gap));
    }
    if (plan != nullptr)
        *plan = std::move(found);
    return problems;
}

}  // namespace blindnav::session
