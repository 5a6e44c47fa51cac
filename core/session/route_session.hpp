#pragma once
// A stored route made ready for a walk: the map file loaded and checked against the camera, its
// place-recognition vocabulary, the floor (which fixes "up" and the metric scale) and the route in
// the ground plane. One place for what `verify`, `navigate` and the daemon all need first.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/camera/camera_settings.hpp"
#include "core/guidance/ground_frame.hpp"
#include "core/guidance/map_scale.hpp"
#include "core/guidance/route.hpp"
#include "core/mapfile/map_file.hpp"
#include "core/place/vocabulary.hpp"

namespace blindnav::session {

struct LoadedMap {
    mapfile::RouteMap file;                      // owns the map
    camera::CameraSettings settings;             // the given camera's calibration with the map's ORB settings
    place::Vocabulary vocabulary;                // empty when the map has none (the localizer trains one)
    std::optional<guidance::StoredScale> scale;  // set with `blindnav scale`; else the eye height's
    double load_seconds = 0;
};

// Loads and validates `map_path`; the camera must have the map's image size. Throws blindnav::Error
// with a message for the user (names the file and what is wrong).
std::unique_ptr<LoadedMap> load_map(const std::string& map_path, const camera::CameraSettings& camera);

struct RouteGeometry {
    guidance::GroundFrame frame;  // map -> ground plane, metres
    guidance::Route route;        // in recording order, or reversed
    std::string scale_source;     // where the metric scale came from, in words
    guidance::FloorFit floor;     // what "up" and the automatic scale rest on
};

// How far the map's scale drifts along the route (the camera height over the floor, keyframe by
// keyframe: floor.height_spread) before verify calls the map unfit: distances said along the route
// would be off by as much.
inline constexpr double kMaxScaleSpread = 0.04;

// What verify says of a map before any walk, in sentences for the helper: no floor found (guidance
// could not level or scale it), or a scale that drifts beyond kMaxScaleSpread. Empty when neither.
// `geometry`, when given, receives the route geometry if the floor was found.
std::vector<std::string> geometry_problems(const data::Map& map, double eye_height_m,
                                           const std::optional<guidance::StoredScale>& stored,
                                           std::optional<RouteGeometry>* geometry = nullptr);

// The floor and the route of a loaded map, scaled by `stored` when the map has a scale of its own,
// else from the user's eye height. Throws blindnav::Error when the floor cannot be found or the eye
// height is implausible.
RouteGeometry route_geometry(const data::Map& map, double eye_height_m, bool reverse,
                             const std::string& origin,
                             const std::optional<guidance::StoredScale>& stored = std::nullopt);

}  // namespace blindnav::session
