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

// A recording whose map segments never met (slam::SegmentReport::unjoined) leaves a route in
// parts, each in its own coordinates and scale, with a stretch between them that no map covers.
// One mapped part: a run of route keyframes of one segment, with the floor and ground frame of
// that segment (parts of one segment share them).
struct RouteLeg {
    int segment = 0;
    RouteGeometry geometry;
    double start_m = 0;       // where it begins along the route, metres (the gaps counting nothing)
    double gap_before_s = 0;  // seconds of the walk between the previous part's end and its start
};

// The route as guidance walks it: one leg for a map without gaps, else the legs in walking order.
struct RoutePlan {
    std::vector<RouteLeg> legs;
    double mapped_length_m() const;
    std::size_t gaps() const { return legs.empty() ? 0 : legs.size() - 1; }
    // The leg of a map segment nearest after `from` (legs of one segment can appear twice, when a
    // segment met an earlier one only after a part that never met it); -1 when none.
    int leg_of_segment(int segment, int from = 0) const;
};

// How many gaps the map's route has (stretches between parts that never met), floor or not.
std::size_t route_gaps(const data::Map& map);

// "The route has a gap after 12 metres: walk that part again." for each gap, in walking order;
// `advice` is what follows the colon (for the helper who recorded it; a walker hears another).
std::vector<std::string> gap_sentences(const RoutePlan& plan,
                                       const std::string& advice = "walk that part again");

// How far the map's scale drifts along the route (the camera height over the floor, keyframe by
// keyframe: floor.height_spread) before verify calls the map unfit: distances said along the route
// would be off by as much.
inline constexpr double kMaxScaleSpread = 0.04;

// What verify says of a map before any walk, in sentences for the helper: no floor found (guidance
// could not level or scale it), or a scale that drifts beyond kMaxScaleSpread. Empty when neither.
// `plan`, when given, receives the route's legs if every floor was found. A route with gaps gets
// gap_sentences among its problems: guidance pauses across each gap.
std::vector<std::string> geometry_problems(const data::Map& map, double eye_height_m,
                                           const std::optional<guidance::StoredScale>& stored,
                                           std::optional<RoutePlan>* plan = nullptr);

// The floor and the route of a loaded map, scaled by `stored` when the map has a scale of its own,
// else from the user's eye height. Throws blindnav::Error when the floor cannot be found, the eye
// height is implausible or the map has gaps (route_plan then).
RouteGeometry route_geometry(const data::Map& map, double eye_height_m, bool reverse,
                             const std::string& origin,
                             const std::optional<guidance::StoredScale>& stored = std::nullopt);

// The route in legs, each scaled by the eye height over its own floor (a stored scale is used for a
// map without gaps only: it was measured in one segment's units). Throws as route_geometry does
// when any leg's floor cannot be found.
RoutePlan route_plan(const data::Map& map, double eye_height_m, bool reverse, const std::string& origin,
                     const std::optional<guidance::StoredScale>& stored = std::nullopt);

}  // namespace blindnav::session
