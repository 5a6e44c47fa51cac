// `blindnav trial`: closed-loop walks. A simulated blind walker is guided along a recorded route
// only by what the navigate session says (core/trial/closed_loop.hpp); the walks are judged
// against the simulator's truth.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/session/navigation_session.hpp"
#include "core/session/recording.hpp"
#include "core/session/route_session.hpp"
#include "core/sim/preset.hpp"
#include "core/sim/simulation.hpp"
#include "core/slam/recorder.hpp"
#include "core/trial/closed_loop.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/photo_paths.hpp"
#include "tools/cli/progress.hpp"
#include "tools/cli/scene_choice.hpp"

namespace blindnav::cli {
namespace {

struct TrialArgs {
    std::string route = "L", scene, map, out, textures, directions = "words";
    std::uint64_t seed = 1;
    int walkers = 1;
    bool outdoor = false, no_guidance = false, no_photos = false;
};

// The route's map: recorded now from the scene's record pass, as `blindnav record` would, unless
// one is given.
std::string record_map(sim::Simulation& simulation, const std::string& path) {
    slam::Recorder recorder(simulation.camera_settings(), {.sequential = true});
    Progress progress("trial: recording the route");
    const std::size_t n = simulation.frame_count(sim::Pass::record);
    cv::Mat grey;
    for (std::size_t i = 0; i < n; ++i) {
        const sim::RenderedFrame f = simulation.frame(sim::Pass::record, i);
        cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
        recorder.process(grey, Timestamp::from_seconds(f.t));
        progress.update(i + 1, n);
    }
    recorder.finish();
    session::save_recording(recorder, simulation.camera_settings(), path);
    return path;
}

nlohmann::ordered_json to_json(const trial::TrialResult& r, std::uint64_t walker_seed) {
    const double minutes = r.seconds / 60;
    return {{"type", "walk"},
            {"walker_seed", walker_seed},
            {"reached", r.reached},
            {"ended", r.ended},
            {"seconds", r.seconds},
            {"path_m", r.path_m},
            {"end_distance_m", r.end_distance_m},
            {"lateral_median_m", r.lateral_median_m},
            {"lateral_p95_m", r.lateral_p95_m},
            {"lateral_max_m", r.lateral_max_m},
            {"off_route_seconds", r.off_route_seconds},
            {"collisions", r.collisions.size()},
            {"cues", r.cues.size()},
            {"cues_per_minute", minutes > 0 ? static_cast<double>(r.cues.size()) / minutes : 0.0},
            {"wrong_cues", r.wrong_cues},
            {"lost_seconds", r.lost_seconds}};
}

void write_walk(const std::string& dir, std::uint64_t walker_seed, const trial::TrialResult& r, double fps) {
    const std::string stem = dir + "/walk" + std::to_string(walker_seed);
    std::ofstream path(stem + "_path.txt");
    path << "# t x z (ground metres, the simulator's world)\n";
    for (std::size_t i = 0; i < r.path.size(); ++i)
        path << static_cast<double>(i) / fps << " " << r.path[i].x() << " " << r.path[i].y() << "\n";
    std::ofstream cues(stem + "_cues.jsonl");
    for (const trial::TrialCue& c : r.cues) {
        cues << nlohmann::ordered_json{{"t", c.t},
                                       {"kind", c.kind},
                                       {"text", c.text},
                                       {"x", c.where.x()},
                                       {"z", c.where.y()},
                                       {"wrong", c.wrong},
                                       {"pointed_error_deg", c.pointed_error_deg}}
                    .dump()
             << "\n";
    }
    std::ofstream collisions(stem + "_collisions.jsonl");
    for (const trial::Collision& c : r.collisions)
        collisions << nlohmann::ordered_json{{"t", c.t},
                                             {"x", c.where.x()},
                                             {"z", c.where.y()},
                                             {"obstacle", c.obstacle}}
                          .dump()
                   << "\n";
}

void run(const TrialArgs& a) {
    if (a.walkers < 1 || a.walkers > 1000)
        throw Error("--walkers must be in [1, 1000]");
    const auto directions = guidance::direction_words_from(a.directions);
    if (!directions)
        throw Error("--directions must be words, clock or degrees");
    if (!a.out.empty())
        std::filesystem::create_directories(a.out);
    sim::SceneSpec spec = chosen_scene(a.scene, a.route, a.outdoor, a.seed);
    spec.seed = a.seed;  // a scene file's seed too: walker k has seed N + k
    const std::string photos = find_photos(a.textures, a.no_photos);
    sim::Simulation simulation(spec, sim::SimCamera{}, sim::load_photos(photos));
    const std::string map_path =
        !a.map.empty()
            ? a.map
            : record_map(simulation,
                         (std::filesystem::path(
                              a.out.empty() ? std::filesystem::temp_directory_path().string() : a.out) /
                          ("trial_" + spec.name + "_seed" + std::to_string(spec.seed) + ".map"))
                             .string());
    const auto loaded = session::load_map(map_path, simulation.camera_settings());
    std::cerr << "trial: route " << spec.name << ", " << simulation.recorded_path().length() << " m, map "
              << map_path << (a.no_guidance ? ", walkers hear nothing (baseline)" : "") << "\n";

    int reached = 0, collisions = 0, wrong = 0;
    std::vector<double> p95s;
    double cues_per_minute = 0;
    for (int k = 0; k < a.walkers; ++k) {
        const std::uint64_t walker_seed = a.seed + static_cast<std::uint64_t>(k);
        session::NavigationOptions options;
        options.cues.directions = *directions;
        options.with_detections = false;
        session::NavigationSession navigation(
            *loaded, session::route_plan(*loaded->file.map, spec.eye_height, false, map_path, loaded->scale),
            options);
        Progress progress("trial: walker " + std::to_string(walker_seed));
        const trial::TrialResult r = trial::run_trial(
            simulation, navigation, trial::WalkerTraits::random(walker_seed), walker_seed,
            {.guided = !a.no_guidance}, [&](double t, double limit) {
                progress.update(static_cast<std::size_t>(t * 10), static_cast<std::size_t>(limit * 10));
            });
        progress.update(1, 1);
        const nlohmann::ordered_json j = to_json(r, walker_seed);
        std::cout << j.dump() << std::endl;
        if (!a.out.empty())
            write_walk(a.out, walker_seed, r, simulation.camera().fps);
        reached += r.reached;
        collisions += static_cast<int>(r.collisions.size());
        wrong += r.wrong_cues;
        p95s.push_back(r.lateral_p95_m);
        cues_per_minute += j["cues_per_minute"].get<double>();
    }
    std::sort(p95s.begin(), p95s.end());
    std::cout << nlohmann::ordered_json{{"type", "summary"},
                                        {"route", spec.name},
                                        {"guided", !a.no_guidance},
                                        {"directions", a.directions},
                                        {"walks", a.walkers},
                                        {"reached", reached},
                                        {"reached_percent", 100.0 * reached / a.walkers},
                                        {"collisions", collisions},
                                        {"wrong_cues", wrong},
                                        {"lateral_p95_m_median", p95s[p95s.size() / 2]},
                                        {"cues_per_minute_mean", cues_per_minute / a.walkers}}
                     .dump()
              << std::endl;
}

}  // namespace

void add_trial_command(CLI::App& app) {
    auto a = std::make_shared<TrialArgs>();
    CLI::App* cmd = app.add_subcommand("trial",
                                       "closed-loop walks: a simulated blind walker guided only by the cues "
                                       "along a recorded route (JSON lines)");
    cmd->add_option("--route", a->route, "straight, L, U, square or zigzag")
        ->check(CLI::IsMember({"straight", "L", "U", "square", "zigzag"}));
    cmd->add_option("--scene", a->scene, "scene file (JSON or YAML) instead of --route");
    cmd->add_option("--seed", a->seed, "scene seed; walker k has seed N + k");
    cmd->add_flag("--outdoor", a->outdoor, "open square with scattered walls, boxes and posts");
    cmd->add_option("--walkers", a->walkers, "walks, one walker each (seeds N .. N + K - 1)");
    cmd->add_option("--directions", a->directions, "how turns are said: words, clock or degrees")
        ->check(CLI::IsMember({"words", "clock", "degrees"}));
    cmd->add_flag("--no-guidance", a->no_guidance, "the walkers hear nothing: the baseline");
    cmd->add_option("--map", a->map,
                    "route map recorded in this scene (default: record its record pass now)");
    cmd->add_option("--out", a->out,
                    "folder for each walk's true path, cues and collisions (and the recorded map)");
    cmd->add_option("--textures", a->textures, "folder of photos for textures (default ../shared/photos)");
    cmd->add_flag("--no-photos", a->no_photos, "procedural textures only");
    cmd->callback([a] { run(*a); });
}

}  // namespace blindnav::cli
