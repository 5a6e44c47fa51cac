// `blindnav eval routes`: record-mode accuracy over several synthetic routes and seeds. One run of one
// route says little (the same route rendered twice with tiny differences gave 7.6 and 22 mm), so SLAM
// changes are judged on the median and the worst of several seeds per route.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/eval/alignment.hpp"
#include "core/eval/trajectory_error.hpp"
#include "core/feature/orb_extractor.hpp"
#include "core/io/trajectory_io.hpp"
#include "core/place/map_places.hpp"
#include "core/session/route_session.hpp"
#include "core/sim/camera_effects.hpp"
#include "core/sim/preset.hpp"
#include "core/sim/route.hpp"
#include "core/sim/simulation.hpp"
#include "core/slam/aligned_error_model.hpp"
#include "core/slam/localizer.hpp"
#include "core/slam/recorder.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/photo_paths.hpp"
#include "tools/cli/progress.hpp"
#include "tools/cli/recorder_research_options.hpp"
#include "tools/cli/truth_check.hpp"

namespace blindnav::cli {
namespace {

struct EvalRoutesArgs {
    std::vector<std::string> routes{"straight", "L", "U", "square", "zigzag"};
    std::vector<std::uint64_t> seeds{1, 2, 3};
    std::string textures, traj_dir, preset = "clean";
    std::vector<std::string> without;  // hardships of the preset left out (sim::SimPreset::without)
    bool no_photos = false, threaded = false, truth_check = false, localize = false;
    bool real_time = false;       // threaded: frames rendered first, then given at the camera's rate
    bool ignore_readout = false;  // research: SLAM told of no rolling shutter
    int features = 0;             // 0: the camera default (2000)
    int supersampling = sim::SimCamera{}.supersampling;
    int grey_jitter = 0;  // 0: off; else the seed of a one-level perturbation of each frame
    RecorderResearchArgs research;
};

// The navigate pass localized in the run's map (issue 5's bars), positions compared with the truth
// through the record pass's Sim(3), as the localization tests do.
struct LocalizationRun {
    std::size_t frames = 0, localized = 0;
    double first_fix_s = -1, median_m = -1, p95_m = -1;  // -1: never localized (null in the JSON)
};

struct RunResult {
    std::string route;
    std::uint64_t seed = 0;
    std::size_t frames = 0, tracked = 0, keyframes = 0;
    // Frames under a hand over the lens (the realistic preset): counted apart, as no pose is owed.
    std::size_t covered = 0, covered_posed = 0;
    int parts = 1;  // segments in the saved map (1: one connected map)
    int first_ok = -1, loops = 0;
    int walking_from = 0;  // the first frame 5 cm from the start (a walk may begin turning on the spot)
    double length_m = 0, ate_m = 0, seconds = 0;
    slam::AlignedErrorStats aligned_errors;  // against the map (core/slam/aligned_error_model.hpp)
    // The weight the final adjustment kept, and the floor under each (slam/final_adjustment.hpp).
    slam::FinalAdjustment final_adjustment;
    slam::LocalMapperStats mapping;  // how often the local adjustment was cut short or skipped
    std::size_t refined_frames = 0;  // poses solved again against the final map
    double true_scale = 0;           // metres per map unit, from the alignment with the truth
    // The median of the scales of 3 s stretches, each aligned alone: where the map bends, the
    // whole route's alignment shrinks the scale below every stretch's (square seed 5: by 1.5 %).
    double true_local_scale = 0;
    double scale_spread = -1;  // the floor's local heights: how far the map's scale drifts, share
    // The same from the floor and the eye height, as navigate finds it (0: none).
    double eye_height_scale = 0;
    std::optional<TruthCheck> truth_check;
    std::optional<LocalizationRun> localization;
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0
                     : (v.size() % 2 == 1 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

double median_local_scale(const io::Trajectory& truth, const io::Trajectory& estimate,
                          const std::vector<eval::Association>& pairs) {
    constexpr double kHalfWindow = 1.5;  // seconds
    std::vector<double> scales;
    for (std::size_t centre = 0; centre < pairs.size(); centre += 15) {
        const double t0 = estimate[pairs[centre].est].t;
        std::vector<Eigen::Vector3d> from, to;
        for (const auto& p : pairs) {
            if (std::abs(estimate[p.est].t - t0) <= kHalfWindow) {
                from.push_back(estimate[p.est].camera_to_world.translation());
                to.push_back(truth[p.gt].camera_to_world.translation());
            }
        }
        if (from.size() >= 20)
            scales.push_back(eval::align_points(from, to, eval::AlignMode::sim3).scale);
    }
    return median(scales);
}

LocalizationRun localize_navigate_pass(sim::Simulation& simulation, const camera::CameraSettings& settings,
                                       data::Map& map, const Sim3& map_to_world) {
    map.drop_unmatched_features();  // as a saved map has them
    slam::Localizer localizer(settings, map, place::train_vocabulary(map));
    LocalizationRun out;
    std::vector<double> errors;
    cv::Mat grey;
    const std::size_t n = simulation.frame_count(sim::Pass::navigate);
    Progress progress("  localize");
    for (std::size_t i = 0; i < n; ++i) {
        const sim::RenderedFrame f = simulation.frame(sim::Pass::navigate, i);
        cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
        const slam::LocalizationResult r = localizer.process(grey, Timestamp::from_seconds(f.t));
        ++out.frames;
        progress.update(i + 1, n);
        if (r.state != slam::LocalizationState::localized)
            continue;
        ++out.localized;
        if (out.first_fix_s < 0)
            out.first_fix_s = f.t - simulation.samples(sim::Pass::navigate).front().t;
        const Eigen::Vector3d p =
            map_to_world.apply(Eigen::Vector3d(r.world_to_camera.inverse().translation()));
        errors.push_back((p - f.camera_to_world.translation()).norm());
    }
    if (!errors.empty()) {
        out.median_m = eval::percentile(errors, 0.5);
        out.p95_m = eval::percentile(errors, 0.95);
    }
    return out;
}

RunResult record_one(const std::string& route, std::uint64_t seed, const std::string& photos,
                     const EvalRoutesArgs& a) {
    sim::SceneSpec spec;
    spec.name = route;
    spec.route = sim::named_route(route);
    spec.seed = seed;
    sim::SimPreset preset = sim::sim_preset(a.preset);
    for (const std::string& hardship : a.without)
        preset = preset.without(hardship);
    sim::SimCamera camera = preset.camera;
    camera.supersampling = a.supersampling;
    sim::Simulation simulation(preset.applied_to(spec), camera, sim::load_photos(photos), preset.effects);
    camera::CameraSettings settings = simulation.camera_settings();
    if (a.ignore_readout)
        settings.readout_s = 0;
    if (a.features > 0)
        settings.orb.n_features = a.features;
    slam::Recorder recorder(settings, a.research.applied_to({.sequential = !a.threaded}));
    RunResult r;
    r.route = route;
    r.seed = seed;
    io::Trajectory truth;
    cv::Mat grey;
    Progress progress(route + " seed " + std::to_string(seed));
    const std::size_t n = simulation.frame_count(sim::Pass::record);
    auto render = [&](std::size_t i, cv::Mat& out) {
        const sim::RenderedFrame f = simulation.frame(sim::Pass::record, i);
        cv::cvtColor(f.bgr, out, cv::COLOR_BGR2GRAY);
        if (a.grey_jitter > 0)
            sim::add_grey_jitter(out, static_cast<std::uint64_t>(a.grey_jitter), i);
        truth.push_back({Timestamp::from_seconds(f.t).seconds(), f.camera_to_world});
        return f.t;
    };
    // In real time the renderer must not share the CPU with the recording (a camera does not), so
    // the walk is rendered first: about 0.3 MB per frame.
    std::vector<std::pair<double, cv::Mat>> rendered;
    if (a.real_time) {
        Progress rendering(route + " seed " + std::to_string(seed) + " rendering");
        rendered.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            rendered[i].first = render(i, rendered[i].second);
            rendering.update(i + 1, n);
        }
    }
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < n; ++i) {
        double t = 0;
        if (a.real_time) {
            t = rendered[i].first;
            grey = rendered[i].second;
            // As a camera delivers them: frame k not before its time since the first frame.
            std::this_thread::sleep_until(start +
                                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                              std::chrono::duration<double>(t - rendered[0].first)));
        } else {
            t = render(i, grey);
        }
        recorder.process(grey, Timestamp::from_seconds(t));
        progress.update(i + 1, n);
    }
    recorder.finish();
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // Counted at the end: the frames seen while initializing are tracked once the map exists.
    const auto& occlusions = simulation.occlusions(sim::Pass::record);
    for (const slam::FrameRecord& fr : recorder.frames()) {
        const double t = fr.stamp.seconds();
        const bool covered = std::any_of(occlusions.begin(), occlusions.end(), [&](const sim::Occlusion& o) {
            // Fully covered: the fifths it takes to come and go leave part of the view.
            const double u = (t - o.from_s) / o.seconds;
            return o.kind == sim::Occlusion::Kind::hand && u >= 0.2 && u <= 0.8;
        });
        r.covered += covered;
        if (fr.state != slam::TrackingState::ok)
            continue;
        if (covered) {
            ++r.covered_posed;
            continue;
        }
        ++r.tracked;
        if (r.first_ok < 0 && !fr.backfilled)
            r.first_ok = static_cast<int>(fr.index);
    }
    for (std::size_t i = 1; i < truth.size(); ++i) {
        if ((truth[i].camera_to_world.translation() - truth[0].camera_to_world.translation()).norm() > 0.05) {
            r.walking_from = static_cast<int>(i);
            break;
        }
    }
    io::Trajectory estimate;
    // A recording left in parts that never met: the largest part's coordinates (and a clear "no
    // automatic scale" below, since the route has a gap).
    const slam::SegmentReport& parts = recorder.segments();
    for (const auto& [stamp, pose] : recorder.trajectory(parts.unjoined > 0 ? parts.largest : -1))
        estimate.push_back({stamp.seconds(), pose});
    if (!a.traj_dir.empty()) {
        const std::string stem = a.traj_dir + "/" + route + "_seed" + std::to_string(seed);
        io::write_tum(stem + "_est.txt", estimate);
        io::write_tum(stem + "_truth.txt", truth);
        // The map's keyframes alone: tells an error of the map from one of the frames tracked in it.
        io::Trajectory keyframes;
        for (const auto& [stamp, pose] : recorder.keyframe_trajectory())
            keyframes.push_back({stamp.seconds(), pose});
        io::write_tum(stem + "_kf.txt", keyframes);
    }
    r.frames = n - r.covered;
    r.parts = 1 + recorder.segments().unjoined;
    r.keyframes = recorder.map().keyframe_count();
    r.loops = recorder.loops();
    r.aligned_errors = slam::measure_aligned_errors(recorder.context(), recorder.map());
    r.final_adjustment = recorder.final_adjustment();
    r.mapping = recorder.mapping_stats();
    r.refined_frames = recorder.refined_frames();
    r.length_m = simulation.recorded_path().length();
    std::optional<Sim3> map_to_world;
    if (estimate.size() >= 3) {
        const eval::AteResult ate = eval::absolute_trajectory_error(truth, estimate, {});
        map_to_world = ate.alignment;
        r.ate_m = ate.stats.rmse;
        r.true_scale = ate.alignment.scale;
        r.true_local_scale = median_local_scale(truth, estimate, ate.pairs);
        if (a.truth_check) {
            const feature::OrbExtractor levels(settings.orb, settings.camera);  // its pixel variances
            r.truth_check = check_against_truth(simulation, recorder.map(), ate.alignment, levels.sigma2());
        }
    } else {
        r.ate_m = -1;  // nothing to align: reported, and counted as a failure
    }
    try {
        // What a user's guidance would use: every metre said depends on it.
        const session::RouteGeometry geometry =
            session::route_geometry(recorder.map(), spec.eye_height, false, route);
        r.eye_height_scale = geometry.frame.metres_per_unit();
        if (geometry.floor.height_spread > 0)
            r.scale_spread = geometry.floor.height_spread;
    } catch (const Error& e) {
        std::cerr << route << " seed " << seed << ": no automatic scale: " << e.what() << "\n";
    }
    if (a.localize && map_to_world)
        r.localization = localize_navigate_pass(simulation, settings, recorder.map(), *map_to_world);
    return r;
}

nlohmann::ordered_json percent_or_null(const std::optional<double>& share) {
    return share ? nlohmann::ordered_json(100 * *share) : nlohmann::ordered_json();
}

nlohmann::ordered_json to_json(const RunResult& r) {
    nlohmann::ordered_json j{
        {"route", r.route},
        {"seed", r.seed},
        {"frames", r.frames},
        {"tracked", r.tracked},
        {"tracked_percent",
         r.frames > 0 ? 100.0 * static_cast<double>(r.tracked) / static_cast<double>(r.frames) : 0.0},
        {"covered", {{"frames", r.covered}, {"posed", r.covered_posed}}},
        {"parts", r.parts},
        {"first_ok", r.first_ok},
        {"walking_from", r.walking_from},
        {"keyframes", r.keyframes},
        {"refined_frames", r.refined_frames},
        {"loops", r.loops},
        {"final_aligned_sigma", r.final_adjustment.aligned_sigma},
        {"final_floor_spread_percent",
         {{"default", percent_or_null(r.final_adjustment.spread_default)},
          {"candidate", percent_or_null(r.final_adjustment.spread_candidate)}}},
        {"eye_height",
         {{"keyframes", r.final_adjustment.eye_height.keyframes},
          {"terms", r.final_adjustment.eye_height.terms}}},
        {"local_adjustments",
         {{"cut_short", r.mapping.bundles_interrupted},
          {"skipped", r.mapping.bundles_skipped},
          {"held_to_height", r.mapping.bundles_held_to_height}}},
        {"length_m", r.length_m},
        {"ate_mm", 1000 * r.ate_m},
        {"ate_percent", r.ate_m < 0 ? -1.0 : 100 * r.ate_m / r.length_m},
        {"scale_error_percent",
         r.true_scale > 0 && r.eye_height_scale > 0 ? 100 * (r.eye_height_scale / r.true_scale - 1) : 100.0},
        {"local_scale_error_percent", r.true_local_scale > 0 && r.eye_height_scale > 0
                                          ? 100 * (r.eye_height_scale / r.true_local_scale - 1)
                                          : 100.0},
        {"scale_spread_percent",
         r.scale_spread < 0 ? nlohmann::ordered_json() : nlohmann::ordered_json(100 * r.scale_spread)},
        {"seconds", r.seconds},
        {"aligned_errors",
         {{"rms_level_sigmas", r.aligned_errors.rms},
          {"lag1_correlation", r.aligned_errors.lag1_correlation},
          {"observations", r.aligned_errors.observations}}}};
    if (r.truth_check) {
        const TruthCheck& t = *r.truth_check;
        j["truth_check"] = {{"median_error_px", t.median_error_px},
                            {"share_beyond_3_sigma", t.share_beyond_3_sigma},
                            {"points", t.points},
                            {"frame_mean_error_px", t.frame_mean_error_px},
                            {"frame_mean_expected_px", t.frame_mean_expected_px},
                            {"keyframe_ate_mm", 1000 * t.keyframe_ate_m},
                            {"truth_start_ate_mm", 1000 * t.truth_start_ate_m}};
    }
    if (r.localization) {
        const LocalizationRun& l = *r.localization;
        j["localization"] = {
            {"localized_share",
             l.frames > 0 ? static_cast<double>(l.localized) / static_cast<double>(l.frames) : 0.0},
            {"first_fix_s",
             l.first_fix_s < 0 ? nlohmann::ordered_json() : nlohmann::ordered_json(l.first_fix_s)},
            {"median_cm",
             l.median_m < 0 ? nlohmann::ordered_json() : nlohmann::ordered_json(100 * l.median_m)},
            {"p95_cm", l.p95_m < 0 ? nlohmann::ordered_json() : nlohmann::ordered_json(100 * l.p95_m)}};
    }
    return j;
}

void run(const EvalRoutesArgs& a) {
    const std::string photos = find_photos(a.textures, a.no_photos);
    // Said aloud: the figures differ between the two, and a run without photos must not pass for one with.
    std::cerr << "textures: " << (photos.empty() ? "procedural only" : "photos from " + photos) << "\n";
    std::map<std::string, std::vector<double>> shares;        // route -> ATE % per seed
    std::map<std::string, std::vector<double>> scale_errors;  // route -> |automatic scale error| %
    std::map<std::string, std::vector<double>> local_scale_errors;
    std::vector<double> all;
    for (const std::string& route : a.routes) {
        for (const std::uint64_t seed : a.seeds) {
            const RunResult r = record_one(route, seed, photos, a);
            nlohmann::ordered_json j = to_json(r);
            j["type"] = "run";
            std::cout << j.dump() << std::endl;
            const double share = r.ate_m < 0 ? 100.0 : 100 * r.ate_m / r.length_m;
            shares[route].push_back(share);
            scale_errors[route].push_back(std::abs(j["scale_error_percent"].get<double>()));
            local_scale_errors[route].push_back(std::abs(j["local_scale_error_percent"].get<double>()));
            all.push_back(share);
        }
    }
    nlohmann::ordered_json summary{{"type", "summary"},
                                   {"seeds", a.seeds},
                                   {"preset", a.preset},
                                   {"without", a.without},
                                   {"threaded", a.threaded},
                                   {"real_time", a.real_time},
                                   {"aligned_observations", !a.research.no_align},
                                   {"aligned_sigma", a.research.aligned_sigma},
                                   {"shared_view_deg", a.research.shared_view_deg},
                                   {"supersampling", a.supersampling},
                                   {"grey_jitter", a.grey_jitter},
                                   {"textures", photos.empty() ? "procedural" : "photos"}};
    for (const std::string& route : a.routes) {
        const auto& v = shares[route];
        summary["routes"][route] = {
            {"median_ate_percent", median(v)},
            {"max_ate_percent", *std::max_element(v.begin(), v.end())},
            {"max_scale_error_percent",
             *std::max_element(scale_errors[route].begin(), scale_errors[route].end())},
            {"max_local_scale_error_percent",
             *std::max_element(local_scale_errors[route].begin(), local_scale_errors[route].end())}};
    }
    summary["median_ate_percent"] = median(all);
    summary["max_ate_percent"] = *std::max_element(all.begin(), all.end());
    std::cout << summary.dump() << std::endl;
}

}  // namespace

void add_eval_routes(CLI::App* eval) {
    auto a = std::make_shared<EvalRoutesArgs>();
    CLI::App* cmd = eval->add_subcommand(
        "routes",
        "record synthetic routes over several seeds: ATE per run and its median and worst (JSON lines)");
    // CLI11 splits the lists and checks each route name (its message names a wrong one).
    cmd->add_option("--routes", a->routes, "comma-separated: straight,L,U,square,zigzag")
        ->delimiter(',')
        ->check(CLI::IsMember(sim::route_names()));
    cmd->add_option("--seeds", a->seeds, "comma-separated scene seeds")->delimiter(',');
    cmd->add_option("--preset", a->preset, "simulated camera and walker: clean or realistic (blindnav sim)")
        ->check(CLI::IsMember(sim::preset_names()));
    cmd->add_option("--without", a->without,
                    "hardships of the preset left out, comma-separated (what each costs)")
        ->delimiter(',')
        ->check(CLI::IsMember(sim::hardship_names()));
    cmd->add_option("--textures", a->textures, "folder of photos for textures (default ../shared/photos)");
    cmd->add_flag("--no-photos", a->no_photos, "procedural textures only");
    cmd->add_flag("--ignore-readout", a->ignore_readout,
                  "research: record as if the camera had a global shutter (its rolling shutter stays in the "
                  "images), to measure what correcting it gives");
    cmd->add_option("--traj-dir", a->traj_dir,
                    "write each run's estimate, keyframes and truth here (TUM: ROUTE_seedN_est.txt, _kf.txt, "
                    "_truth.txt)")
        ->check(CLI::ExistingDirectory);
    cmd->add_flag("--threaded", a->threaded,
                  "mapping and loop closing in their threads (default: sequential)");
    cmd->add_flag("--real-time", a->real_time,
                  "with --threaded: render each walk first, then give its frames at the camera's rate, "
                  "as a camera would (otherwise frames come as fast as they are rendered, and the "
                  "renderer takes CPU from mapping)")
        ->needs("--threaded");
    cmd->add_flag("--localize", a->localize,
                  "also localize each scene's navigate pass in the run's map: share localized, first fix, "
                  "position error median and 95th percentile against the truth (issue 5's bars)");
    cmd->add_flag("--truth-check", a->truth_check,
                  "also measure each map's observations against the scene's truth, and the drift of an "
                  "adjustment started from the truth (see tools/cli/truth_check.hpp)");
    cmd->add_option(
           "--supersampling", a->supersampling,
           "render the colour at N times the resolution and average it down (default 2, as blindnav sim)")
        ->check(CLI::Range(1, 4));
    cmd->add_option("--grey-jitter", a->grey_jitter,
                    "add one grey level to a pseudo-random half of each recorded frame's pixels (not the "
                    "navigate pass's), drawn from this seed (0: off): how much of a run's ATE is luck")
        ->check(CLI::Range(0, 1000000));
    cmd->add_option("--features", a->features, "ORB features per frame (default: the camera default)")
        ->check(CLI::Range(100, 10000));
    add_recorder_research_options(cmd, a->research);
    cmd->callback([a] { run(*a); });
}

}  // namespace blindnav::cli
