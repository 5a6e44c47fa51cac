#include "core/session/route_session.hpp"

#include <chrono>
#include <cmath>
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

RouteGeometry route_geometry(const data::Map& map, double eye_height_m, bool reverse,
                             const std::string& origin, const std::optional<guidance::StoredScale>& stored) {
    if (!stored && !(eye_height_m > 0.5 && eye_height_m < 2.5))
        throw Error("the eye height must be between 0.5 and 2.5 metres (it is " +
                    std::to_string(eye_height_m) + ")");
    std::string why;
    const auto floor = guidance::fit_floor(map, &why);
    if (!floor)
        throw Error(origin + ": cannot find the floor to " + (stored ? "level" : "scale") + " the map (" +
                    why + ")");
    std::string source;
    double metres_per_unit = 0;
    if (stored) {
        metres_per_unit = stored->metres_per_unit;
        source = stored->describe();
    } else {
        metres_per_unit = eye_height_m / floor->camera_height_units;
        std::ostringstream s;
        s.precision(3);
        s << "eye height " << eye_height_m << " m";
        source = s.str();
    }
    const guidance::GroundFrame frame = guidance::ground_frame_on_floor(map, *floor, metres_per_unit);
    std::vector<Eigen::Vector2d> ground;
    for (data::KeyframeId id : map.keyframes_in_order())
        ground.push_back(frame.to_ground(map.keyframe(id)->centre()));
    guidance::Route route(ground);
    if (reverse)
        route = route.reversed();
    return {frame, std::move(route), source, *floor};
}

std::vector<std::string> geometry_problems(const data::Map& map, double eye_height_m,
                                           const std::optional<guidance::StoredScale>& stored,
                                           std::optional<RouteGeometry>* geometry) {
    double spread = 0;
    try {
        RouteGeometry found = route_geometry(map, eye_height_m, false, "the map", stored);
        spread = found.floor.height_spread;
        if (geometry != nullptr)
            *geometry = std::move(found);
    } catch (const Error& e) {
        return {std::string(e.what()) + ": guidance cannot use it"};
    }
    if (!(spread > kMaxScaleSpread))
        return {};
    return {"the map's scale drifts by about " + std::to_string(static_cast<int>(std::lround(100 * spread))) +
            " % along the route, so distances would be off by as much"};
}

}  // namespace blindnav::session
