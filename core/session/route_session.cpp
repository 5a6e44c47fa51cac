#include "core/session/route_session.hpp"

#include <chrono>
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
    std::string why, source;
    std::optional<guidance::GroundFrame> frame;
    if (stored) {
        frame = guidance::ground_frame_with_scale(map, stored->metres_per_unit, &why);
        source = stored->describe();
    } else {
        if (!(eye_height_m > 0.5 && eye_height_m < 2.5))
            throw Error("the eye height must be between 0.5 and 2.5 metres (it is " +
                        std::to_string(eye_height_m) + ")");
        frame = guidance::ground_frame_from_eye_height(map, eye_height_m, &why);
        std::ostringstream s;
        s.precision(3);
        s << "eye height " << eye_height_m << " m";
        source = s.str();
    }
    if (!frame)
        throw Error(origin + ": cannot find the floor to " + (stored ? "level" : "scale") + " the map (" +
                    why + ")");
    std::vector<Eigen::Vector2d> ground;
    for (data::KeyframeId id : map.keyframes_in_order())
        ground.push_back(frame->to_ground(map.keyframe(id)->centre()));
    guidance::Route route(ground);
    if (reverse)
        route = route.reversed();
    return {*frame, std::move(route), source};
}

}  // namespace blindnav::session
