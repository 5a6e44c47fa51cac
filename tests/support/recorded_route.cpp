#include "tests/support/recorded_route.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "core/common/timestamp.hpp"
#include "core/eval/trajectory_error.hpp"
#include "core/mapfile/map_file.hpp"
#include "core/place/map_places.hpp"
#include "core/sim/route.hpp"

namespace blindnav::test {
namespace {

// The stored file: this tag, the alignment's 13 doubles (scale, rotation row-major, translation) in
// this machine's byte order (the file never leaves the build folder), then the map file.
constexpr char kTag[8] = {'r', 'o', 'u', 't', 'e', 'm', 'a', 'p'};
constexpr std::size_t kHeaderBytes = sizeof(kTag) + 13 * sizeof(double);

std::optional<std::filesystem::path> stored_path(const std::string& route) {
    const char* dir = std::getenv("BLINDNAV_ROUTE_MAPS");
    if (dir == nullptr || *dir == '\0')
        return std::nullopt;
    return std::filesystem::path(dir) / (route + "_seed3.bin");
}

std::vector<double> alignment_values(const Sim3& s) {
    std::vector<double> v{s.scale};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            v.push_back(s.rotation(r, c));
    for (int i = 0; i < 3; ++i)
        v.push_back(s.translation(i));
    return v;
}

std::optional<RecordedRoute> load_stored(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return std::nullopt;
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.size() <= kHeaderBytes || std::memcmp(bytes.data(), kTag, sizeof(kTag)) != 0)
        return std::nullopt;
    double v[13];
    std::memcpy(v, bytes.data() + sizeof(kTag), sizeof(v));
    RecordedRoute r;
    r.map_to_world.scale = v[0];
    for (int i = 0; i < 9; ++i)
        r.map_to_world.rotation(i / 3, i % 3) = v[1 + i];
    for (int i = 0; i < 3; ++i)
        r.map_to_world.translation(i) = v[10 + i];
    r.map_file.assign(bytes.begin() + static_cast<std::ptrdiff_t>(kHeaderBytes), bytes.end());
    return r;
}

RecordedRoute record_now(sim::Simulation& simulation) {
    io::Trajectory truth, estimate;
    const auto rec = record_pass(simulation, {.sequential = true}, &truth);
    for (const auto& [stamp, pose] : rec->trajectory())
        estimate.push_back({stamp.seconds(), pose});
    const Sim3 map_to_world = eval::absolute_trajectory_error(truth, estimate, {}).alignment;
    return encode_recorded_route(camera_settings(simulation), rec->map(), map_to_world);
}

}  // namespace

camera::CameraSettings camera_settings(const sim::Simulation& simulation) {
    return simulation.camera_settings();
}

std::unique_ptr<slam::Recorder> record_pass(sim::Simulation& simulation, const slam::RecorderOptions& options,
                                            io::Trajectory* truth, std::size_t max_frames) {
    auto rec = std::make_unique<slam::Recorder>(camera_settings(simulation), options);
    cv::Mat grey;
    const std::size_t frames = std::min(max_frames, simulation.frame_count(sim::Pass::record));
    for (std::size_t i = 0; i < frames; ++i) {
        const sim::RenderedFrame f = simulation.frame(sim::Pass::record, i);
        cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
        rec->process(grey, Timestamp::from_seconds(f.t));
        if (truth != nullptr)
            truth->push_back({Timestamp::from_seconds(f.t).seconds(), f.camera_to_world});
    }
    rec->finish();
    return rec;
}

sim::SceneSpec route_scene(const std::string& route) {
    sim::SceneSpec spec;
    spec.name = route;
    spec.route = sim::named_route(route);
    spec.seed = 3;
    return spec;
}

RecordedRoute encode_recorded_route(const camera::CameraSettings& settings, data::Map& map,
                                    const Sim3& map_to_world) {
    map.drop_unmatched_features();
    const place::Vocabulary vocabulary = place::train_vocabulary(map);
    return {
        mapfile::encode(settings, map, {{mapfile::tag(place::kVocabularySection), vocabulary.serialize()}}),
        map_to_world};
}

void store_recorded_route(const std::string& route, const RecordedRoute& recorded) {
    const auto path = stored_path(route);
    if (!path)
        return;
    std::filesystem::create_directories(path->parent_path());
    std::vector<std::uint8_t> bytes(kHeaderBytes);
    std::memcpy(bytes.data(), kTag, sizeof(kTag));
    const std::vector<double> v = alignment_values(recorded.map_to_world);
    std::memcpy(bytes.data() + sizeof(kTag), v.data(), v.size() * sizeof(double));
    bytes.insert(bytes.end(), recorded.map_file.begin(), recorded.map_file.end());
    mapfile::write_atomically(path->string(), bytes);
}

void forget_recorded_route(const std::string& route) {
    if (const auto path = stored_path(route)) {
        std::error_code ignored;
        std::filesystem::remove(*path, ignored);
    }
}

RecordedRoute recorded_route(const std::string& route, sim::Simulation& simulation) {
    if (const auto path = stored_path(route)) {
        if (auto stored = load_stored(*path))
            return std::move(*stored);
    }
    std::cerr << "recording " << route << " seed 3 here (no stored map: run under ctest to share it)\n";
    return record_now(simulation);
}

}  // namespace blindnav::test
