// `blindnav verify`: walks a sequence through a stored route map in localization-only mode and says,
// in plain words, whether the map is good enough for a blind user to rely on (the published method's
// "offline tracking" check).

#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "core/camera/camera_settings.hpp"
#include "core/common/error.hpp"
#include "core/io/image_sequence.hpp"
#include "core/io/trajectory_io.hpp"
#include "core/mapfile/map_file.hpp"
#include "core/place/map_places.hpp"
#include "core/slam/localizer.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/progress.hpp"

namespace blindnav::cli {
namespace {

struct VerifyArgs {
    std::string camera, map, images, traj_out;
    double fps = 0;
};

void run(const VerifyArgs& a) {
    const camera::CameraSettings camera_settings = camera::load_camera_settings(a.camera);
    const auto load_start = std::chrono::steady_clock::now();
    const mapfile::RouteMap route = mapfile::load(a.map);
    const auto& map = *route.map;
    if (camera_settings.camera.width() != route.settings.camera.width() ||
        camera_settings.camera.height() != route.settings.camera.height()) {
        throw Error(a.camera + ": the camera is " + std::to_string(camera_settings.camera.width()) + "x" +
                    std::to_string(camera_settings.camera.height()) + " but " + a.map + " was recorded at " +
                    std::to_string(route.settings.camera.width()) + "x" +
                    std::to_string(route.settings.camera.height()));
    }
    place::Vocabulary vocabulary;
    if (auto it = route.extra_sections.find(mapfile::tag(place::kVocabularySection));
        it != route.extra_sections.end()) {
        vocabulary = place::Vocabulary::deserialize(it->second, a.map);
    } else {
        std::cerr << "verify: the map has no place recognition vocabulary; training one from it\n";
    }
    // The map's ORB settings, so that features match the recording's; the given camera's calibration.
    camera::CameraSettings settings = camera_settings;
    settings.orb = route.settings.orb;
    slam::Localizer localizer(settings, map, std::move(vocabulary));
    const double load_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count();
    std::cerr << "verify: map " << a.map << ": " << map.keyframe_count() << " keyframes, "
              << map.point_count() << " points, loaded in " << load_s << " s\n";

    const auto order = map.keyframes_in_order();
    std::vector<Eigen::Vector3d> centres;
    for (data::KeyframeId id : order)
        centres.push_back(map.keyframe(id)->centre());
    std::vector<bool> covered(order.size(), false);

    auto seq = io::open_image_sequence(a.images, {.fps = a.fps > 0 ? a.fps : settings.fps});
    Progress progress("verify");
    const auto start = std::chrono::steady_clock::now();
    std::size_t frames = 0, localized = 0, low = 0, lost = 0, relocalizations = 0;
    double first_t = -1, first_fix = -1, longest_gap_s = 0, gap_start = -1;
    slam::LocalizationState last_state = slam::LocalizationState::lost;
    std::string last_reason;
    std::vector<double> ms, extract_ms;
    std::size_t place_queries = 0;
    io::Trajectory trajectory;
    while (auto img = seq->next()) {
        if (img->grey.cols != settings.camera.width() || img->grey.rows != settings.camera.height()) {
            throw Error(img->origin + ": image size does not match " + a.camera);
        }
        if (first_t < 0)
            first_t = img->t;
        const slam::LocalizationResult r = localizer.process(img->grey, Timestamp::from_seconds(img->t));
        ++frames;
        ms.push_back(r.ms);
        extract_ms.push_back(r.extract_ms);
        if (r.tried_place_recognition)
            ++place_queries;
        switch (r.state) {
            case slam::LocalizationState::localized:
                ++localized;
                break;
            case slam::LocalizationState::low_confidence:
                ++low;
                break;
            case slam::LocalizationState::lost:
                ++lost;
                break;
        }
        if (r.relocalized)
            ++relocalizations;
        if (r.state == slam::LocalizationState::localized) {
            if (first_fix < 0)
                first_fix = img->t - first_t;
            if (gap_start >= 0)
                longest_gap_s = std::max(longest_gap_s, img->t - gap_start);
            gap_start = -1;
            const Eigen::Vector3d c = r.world_to_camera.inverse().translation();
            // The route keyframe nearest to the camera is covered (sideways steps still count).
            std::size_t nearest = 0;
            for (std::size_t k = 1; k < centres.size(); ++k) {
                if ((centres[k] - c).squaredNorm() < (centres[nearest] - c).squaredNorm())
                    nearest = k;
            }
            if (!centres.empty())
                covered[nearest] = true;
            trajectory.push_back({img->t, r.world_to_camera.inverse()});
        } else if (gap_start < 0 && first_fix >= 0) {
            gap_start = img->t;
        }
        if (r.state != last_state || r.reason != last_reason) {
            std::cerr << "verify: frame " << frames - 1 << " (" << img->t - first_t << " s) "
                      << slam::to_string(r.state) << (r.reason.empty() ? "" : ": " + r.reason) << "\n";
            last_state = r.state;
            last_reason = r.reason;
        }
        progress.update(frames, std::max(frames, seq->size()));
    }
    if (gap_start >= 0)
        longest_gap_s = std::max(
            longest_gap_s,
            seq->size() > 0 ? (first_t + static_cast<double>(frames) / settings.fps) - gap_start : 0.0);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!a.traj_out.empty())
        io::write_tum(a.traj_out, trajectory);
    const double coverage = order.empty()
                                ? 0
                                : static_cast<double>(std::count(covered.begin(), covered.end(), true)) /
                                      static_cast<double>(order.size());
    std::sort(ms.begin(), ms.end());
    std::sort(extract_ms.begin(), extract_ms.end());
    std::cerr << "verify: median " << (ms.empty() ? 0 : ms[ms.size() / 2])
              << " ms per frame, of which extraction "
              << (extract_ms.empty() ? 0 : extract_ms[extract_ms.size() / 2])
              << " ms; place recognition tried on " << place_queries << " frames\n";

    // The verdict, in words a helper can act on.
    std::vector<std::string> problems;
    const double share = frames == 0 ? 0 : static_cast<double>(localized) / static_cast<double>(frames);
    if (first_fix < 0)
        problems.push_back("the walk was never localized in this map");
    if (first_fix > 2.0)
        problems.push_back("the first position fix took " + std::to_string(first_fix) + " s");
    if (share < 0.9)
        problems.push_back("only " + std::to_string(static_cast<int>(100 * share)) +
                           " % of frames were localized");
    if (coverage < 0.9)
        problems.push_back("only " + std::to_string(static_cast<int>(100 * coverage)) +
                           " % of the route was localized along");
    if (longest_gap_s > 2.0)
        problems.push_back("the position was unsure for " + std::to_string(longest_gap_s) +
                           " s in one stretch");
    if (problems.empty()) {
        std::cerr << "verify: the map is usable: localized on " << static_cast<int>(100 * share)
                  << " % of frames along " << static_cast<int>(100 * coverage) << " % of the route\n";
    } else {
        std::cerr << "verify: the map is NOT good enough for guidance:\n";
        for (const auto& p : problems)
            std::cerr << "  - " << p << "\n";
        if (first_fix < 0) {
            std::cerr << "  check that the walk is on this map's route; if it is, record the route again\n";
        } else {
            std::cerr << "  record the route again (steady walk, good light, textured surroundings)\n";
        }
    }
    nlohmann::ordered_json j;
    j["frames"] = frames;
    j["localized"] = localized;
    j["low_confidence"] = low;
    j["lost"] = lost;
    j["first_fix_s"] = first_fix < 0 ? nlohmann::json(nullptr) : nlohmann::json(first_fix);
    j["relocalizations"] = relocalizations;
    j["route_coverage"] = coverage;
    j["fps"] = seconds > 0 ? frames / seconds : 0;
    j["median_ms"] = ms.empty() ? 0 : ms[ms.size() / 2];
    j["usable"] = problems.empty();
    std::cout << j.dump() << std::endl;
}

}  // namespace

void add_verify_command(CLI::App& app) {
    auto a = std::make_shared<VerifyArgs>();
    CLI::App* cmd = app.add_subcommand("verify", "check a route map by localizing a walk in it");
    cmd->add_option("--camera", a->camera, "camera settings (ORB-SLAM or OpenCV YAML)")->required();
    cmd->add_option("--map", a->map, "route map from `blindnav record`")->required();
    cmd->add_option("--images", a->images, "image sequence (TUM, KITTI, EuRoC, folder or video)")->required();
    cmd->add_option("--traj-out", a->traj_out, "localized frames, TUM form (camera-to-world, map frame)");
    cmd->add_option("--fps", a->fps, "frame rate of a plain image folder");
    cmd->callback([a] { run(*a); });
}

}  // namespace blindnav::cli
