#pragma once
// A small, deterministic route map built straight from known geometry (no SLAM): keyframes along a
// line, points on two walls, each point's features placed at its exact projection. Map file tests
// and the fuzz seed use it.

#include "core/camera/camera_settings.hpp"
#include "core/data/map.hpp"

namespace blindnav::test {

camera::CameraSettings fixture_settings();
// `keyframes` keyframes 0.3 m apart looking down +z, `points` points spread along the walls of
// the whole route (those seen by fewer than two keyframes are left out).
void build_fixture_map(data::Map& map, int keyframes = 6, int points = 300, unsigned seed = 7);

}  // namespace blindnav::test
