#pragma once
// The synthetic routes' recorded maps, shared between test programs. Recording a route takes 20-40 s
// and four programs need the same seed-3 maps (test_slam_record records and checks them; the
// localization, obstacle and guidance tests walk their navigate passes in them), so under ctest the
// recording test stores each map in $BLINDNAV_ROUTE_MAPS and the others read it back (ctest fixture
// `route_maps`, tests/integration/CMakeLists.txt). Without the variable, or when a file is missing,
// the map is recorded in the calling process: the same map, only slower. The files are rewritten on
// every ctest run, so a map from older code is never used.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/camera/camera_settings.hpp"
#include "core/common/sim3.hpp"
#include "core/data/map.hpp"
#include "core/io/trajectory_io.hpp"
#include "core/sim/scene_spec.hpp"
#include "core/sim/simulation.hpp"
#include "core/slam/recorder.hpp"

namespace blindnav::test {

// The scene every shared map is recorded in: the named route, seed 3, indoor, photo textures.
sim::SceneSpec route_scene(const std::string& route);

// The simulated camera as a camera file would give it: its pinhole and frame rate.
camera::CameraSettings camera_settings(const sim::Simulation& simulation);

// Records `simulation`'s record pass as `blindnav record` would (grey frames, finished); `truth`, if
// given, receives each frame's true pose. `max_frames` stops the walk early.
std::unique_ptr<slam::Recorder> record_pass(sim::Simulation& simulation, const slam::RecorderOptions& options,
                                            io::Trajectory* truth = nullptr,
                                            std::size_t max_frames = std::numeric_limits<std::size_t>::max());

// What a test needs of a recorded route: the map file as `blindnav record` writes it (with its
// place-recognition vocabulary, features without a map point dropped) and the record pass's own
// Sim(3) alignment to the ground truth (map coordinates -> world).
struct RecordedRoute {
    std::vector<std::uint8_t> map_file;
    Sim3 map_to_world;
};

// Encodes `map` the way `recorded_route` returns it; drops the map's unmatched features.
RecordedRoute encode_recorded_route(const camera::CameraSettings& settings, data::Map& map,
                                    const Sim3& map_to_world);

// Stores a route's map in $BLINDNAV_ROUTE_MAPS (atomically; nothing when the variable is unset).
void store_recorded_route(const std::string& route, const RecordedRoute& recorded);
// Removes a stored map, so that a failed recording cannot leave an older one behind.
void forget_recorded_route(const std::string& route);

// The route's map from $BLINDNAV_ROUTE_MAPS, or recorded now from `simulation`'s record pass
// (sequential, default options) when it is not stored. `simulation` must be route_scene(route)'s.
RecordedRoute recorded_route(const std::string& route, sim::Simulation& simulation);

}  // namespace blindnav::test
