// Writes a small valid map file (of a rolling-shutter camera: every section there is): the starting
// corpus of the map file fuzzer.
#include <fstream>

#include "core/mapfile/map_file.hpp"
#include "tests/support/map_fixture.hpp"

int main(int argc, char** argv) {
    if (argc != 2)
        return 2;
    blindnav::data::Map map;
    blindnav::test::build_fixture_map(map, 3, 40, 11);
    // A rolling shutter's map, so that the corpus reaches the readout section's reader too.
    blindnav::camera::CameraSettings settings = blindnav::test::fixture_settings();
    settings.readout_s = 0.5 / settings.fps;
    for (blindnav::data::KeyframeId id : map.keyframes_in_order()) {
        blindnav::data::Keyframe& kf = *map.keyframe(id);
        kf.set_readout_correction(Eigen::Vector3d(0.1, -1.0, 0.05), kf.features().undistorted);
    }
    const auto bytes = blindnav::mapfile::encode(settings, map);
    std::ofstream(argv[1], std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    return 0;
}
