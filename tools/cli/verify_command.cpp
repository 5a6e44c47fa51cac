// `blindnav verify`: walks a sequence through a stored route map in localization-only mode and says,
// in plain words, whether the map is good enough for a blind user to rely on (the published method's
// "offline tracking" check).

#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/camera/camera_settings.hpp"
#include "core/common/error.hpp"
#include "core/io/image_sequence.hpp"
#include "core/io/trajectory_io.hpp"
#include "core/session/route_session.hpp"
#include "core/session/verification.hpp"
#include "core/slam/localizer.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/progress.hpp"

namespace blindnav::cli {
namespace {

struct VerifyArgs {
    std::string camera, map, images, traj_out;
    double fps = 0;
    double eye_height = 1.6;
};

void run(const VerifyArgs& a) {
    const auto loaded = session::load_map(a.map, camera::load_camera_settings(a.camera));
    const data::Map& map = *loaded->file.map;
    const camera::CameraSettings& settings = loaded->settings;
    if (loaded->vocabulary.word_count() == 0)
        std::cerr << "verify: the map has no place recognition vocabulary; training one from it\n";
    slam::Localizer localizer(settings, map, loaded->vocabulary);
    std::cerr << "verify: map " << a.map << ": " << map.keyframe_count() << " keyframes, "
              << map.point_count() << " points, loaded in " << loaded->load_seconds << " s\n";

    session::VerificationTally tally(map);
    // The map's own faults first: without its floor, or with a drifting scale, no walk makes it usable.
    std::optional<session::RoutePlan> plan;
    for (std::string& problem : session::geometry_problems(map, a.eye_height, loaded->scale, &plan))
        tally.add_map_problem(std::move(problem));
    std::optional<double> spread;
    if (plan) {
        for (std::size_t k = 0; k < plan->legs.size(); ++k) {
            const session::RouteGeometry& g = plan->legs[k].geometry;
            if (k > 0 && plan->legs[k].segment == plan->legs[k - 1].segment)
                continue;  // the same floor as the part before
            std::cerr << "verify: " << (plan->legs.size() > 1 ? "part " + std::to_string(k + 1) + ": " : "")
                      << "floor found under " << g.floor.local_heights << " of " << g.floor.keyframes
                      << " keyframes; scale " << g.frame.metres_per_unit() << " m per map unit ("
                      << g.scale_source << "), drifting by about " << 100 * g.floor.height_spread
                      << " % along the route\n";
            spread = std::max(spread.value_or(0), g.floor.height_spread);
        }
    }
    auto seq = io::open_image_sequence(a.images, {.fps = a.fps > 0 ? a.fps : settings.fps});
    Progress progress("verify");
    const auto start = std::chrono::steady_clock::now();
    slam::LocalizationState last_state = slam::LocalizationState::lost;
    std::string last_reason;
    std::vector<double> ms, extract_ms;
    std::size_t place_queries = 0;
    double first_t = -1;
    io::Trajectory trajectory;
    while (auto img = seq->next()) {
        if (img->grey.cols != settings.camera.width() || img->grey.rows != settings.camera.height()) {
            throw Error(img->origin + ": image size does not match " + a.camera);
        }
        if (first_t < 0)
            first_t = img->t;
        const slam::LocalizationResult r = localizer.process(img->grey, Timestamp::from_seconds(img->t));
        tally.add(r, img->t);
        ms.push_back(r.ms);
        extract_ms.push_back(r.extract_ms);
        place_queries += r.tried_place_recognition;
        if (r.state == slam::LocalizationState::localized)
            trajectory.push_back({img->t, r.world_to_camera.inverse()});
        if (r.state != last_state || r.reason != last_reason) {
            std::cerr << "verify: frame " << tally.frames() - 1 << " (" << img->t - first_t << " s) "
                      << slam::to_string(r.state) << (r.reason.empty() ? "" : ": " + r.reason) << "\n";
            last_state = r.state;
            last_reason = r.reason;
        }
        progress.update(tally.frames(), std::max(tally.frames(), seq->size()));
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!a.traj_out.empty())
        io::write_tum(a.traj_out, trajectory);
    std::sort(ms.begin(), ms.end());
    std::sort(extract_ms.begin(), extract_ms.end());
    std::cerr << "verify: median " << (ms.empty() ? 0 : ms[ms.size() / 2])
              << " ms per frame, of which extraction "
              << (extract_ms.empty() ? 0 : extract_ms[extract_ms.size() / 2])
              << " ms; place recognition tried on " << place_queries << " frames\n";

    // The verdict, in words a helper can act on.
    const session::Verdict verdict = tally.verdict();
    if (verdict.usable) {
        std::cerr << "verify: " << verdict.summary << "\n";
    } else {
        std::cerr << "verify: the map is NOT good enough for guidance:\n";
        for (const auto& p : verdict.problems)
            std::cerr << "  - " << p << "\n";
        std::cerr << "  " << verdict.advice << "\n";
    }
    nlohmann::ordered_json j;
    j["frames"] = tally.frames();
    j["localized"] = tally.localized();
    j["low_confidence"] = tally.low_confidence();
    j["lost"] = tally.lost();
    j["first_fix_s"] =
        tally.first_fix_s() < 0 ? nlohmann::json(nullptr) : nlohmann::json(tally.first_fix_s());
    j["relocalizations"] = tally.relocalizations();
    j["route_coverage"] = tally.route_coverage();
    j["fps"] = seconds > 0 ? tally.frames() / seconds : 0;
    j["median_ms"] = ms.empty() ? 0 : ms[ms.size() / 2];
    j["scale_spread"] = spread ? nlohmann::json(*spread) : nlohmann::json(nullptr);
    j["gaps"] = session::route_gaps(map);
    j["usable"] = verdict.usable;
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
    cmd->add_option("--eye-height", a->eye_height, "camera height above the floor, metres (scales the map)")
        ->check(CLI::Range(0.5, 2.5));
    cmd->callback([a] { run(*a); });
}

}  // namespace blindnav::cli
