// `blindnav navigate`: the blind user's walk, offline: localization in the stored route map, then
// guidance (off-route, next step, progress, arrival) and the cues a user would hear, written as
// JSON lines. The same code runs in the daemon; here it is repeatable and measurable.

#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "core/camera/camera_settings.hpp"
#include "core/common/error.hpp"
#include "core/detect/detector.hpp"
#include "core/guidance/cue_policy.hpp"
#include "core/guidance/guide.hpp"
#include "core/guidance/obstacle_distance.hpp"
#include "core/io/image_sequence.hpp"
#include "core/mapfile/map_file.hpp"
#include "core/place/map_places.hpp"
#include "core/slam/localizer.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/model_paths.hpp"
#include "tools/cli/progress.hpp"

namespace blindnav::cli {
namespace {

struct NavigateArgs {
    std::string camera, map, images, events_out, detector = "none", method = "heading";
    double eye_height = 1.6;
    double warn_m = 2.5;
    int detect_every = 3;
    double fps = 0;
    bool reverse = false;
};

guidance::PoseQuality quality_of(slam::LocalizationState s) {
    switch (s) {
        case slam::LocalizationState::localized:
            return guidance::PoseQuality::trusted;
        case slam::LocalizationState::low_confidence:
            return guidance::PoseQuality::low_confidence;
        case slam::LocalizationState::lost:
            return guidance::PoseQuality::lost;
    }
    return guidance::PoseQuality::lost;
}

void run(const NavigateArgs& a) {
    if (a.detect_every < 1 || a.detect_every > 30)
        throw Error("--detect-every must be in [1, 30] frames");
    std::unique_ptr<detect::Detector> detector;
    if (a.detector != "none") {
        const auto [name, dir] = resolve_model(a.detector);
        const auto manifest = detect::load_manifest(default_manifest());
        detect::DetectorOptions options;
        options.classes = detect::walker_classes();
        detector = std::make_unique<detect::Detector>(detect::find_model(manifest, name), dir, options);
        std::cerr << "navigate: obstacle detector " << name << ", every " << a.detect_every << " frames\n";
    }
    if (!(a.eye_height > 0.5 && a.eye_height < 2.5))
        throw Error("--eye-height must be between 0.5 and 2.5 metres");
    const camera::CameraSettings camera_settings = camera::load_camera_settings(a.camera);
    const mapfile::RouteMap route_map = mapfile::load(a.map);
    const data::Map& map = *route_map.map;
    camera::CameraSettings settings = camera_settings;
    settings.orb = route_map.settings.orb;
    place::Vocabulary vocabulary;
    if (auto it = route_map.extra_sections.find(mapfile::tag(place::kVocabularySection));
        it != route_map.extra_sections.end()) {
        vocabulary = place::Vocabulary::deserialize(it->second, a.map);
    }
    slam::Localizer localizer(settings, map, std::move(vocabulary));

    std::string why;
    const auto frame = guidance::ground_frame_from_eye_height(map, a.eye_height, &why);
    if (!frame)
        throw Error(a.map + ": cannot find the floor to scale the map (" + why + ")");
    std::vector<Eigen::Vector2d> ground;
    for (data::KeyframeId id : map.keyframes_in_order())
        ground.push_back(frame->to_ground(map.keyframe(id)->centre()));
    guidance::Route route(ground);
    if (a.reverse)
        route = route.reversed();
    guidance::GuideOptions options;
    options.method = a.method == "paper" ? guidance::StepMethod::paper : guidance::StepMethod::heading;
    guidance::Guide guide(route, *frame, options);
    guidance::CuePolicy cues;
    std::cerr << "navigate: route of " << route.length() << " m, " << route.turns().points().size() - 2
              << " turn points, scale " << frame->metres_per_unit() << " m per map unit (eye height "
              << a.eye_height << " m)\n";

    std::ofstream events;
    if (!a.events_out.empty()) {
        events.open(a.events_out);
        if (!events)
            throw Error(a.events_out + ": cannot write the events file");
    }
    auto seq = io::open_image_sequence(a.images, {.fps = a.fps > 0 ? a.fps : settings.fps});
    Progress progress("navigate");
    const auto start = std::chrono::steady_clock::now();
    std::size_t frames = 0, trusted = 0;
    std::map<std::string, int> cue_counts;
    bool arrived = false;
    while (auto img = seq->next()) {
        if (img->grey.cols != settings.camera.width() || img->grey.rows != settings.camera.height()) {
            throw Error(img->origin + ": image size does not match " + a.camera);
        }
        const slam::LocalizationResult r = localizer.process(img->grey, Timestamp::from_seconds(img->t));
        const guidance::PoseQuality q = quality_of(r.state);
        const Eigen::Isometry3d camera_to_world = r.world_to_camera.inverse();
        const guidance::Guidance g = guide.update(camera_to_world, q);
        // Obstacles: detected on every few frames (a bounded rate), placed by where they meet the floor.
        nlohmann::json obstacles = nlohmann::json::array();
        std::optional<guidance::ObstacleWarning> warning;
        if (detector && g.valid && frames % static_cast<std::size_t>(a.detect_every) == 0) {
            for (const auto& d : detector->detect(img->grey)) {
                const guidance::ImageBox box{d.box.x, d.box.y, d.box.width, d.box.height};
                const auto e = guidance::estimate_obstacle(*frame, settings.camera, camera_to_world, box,
                                                           guide.route(), g.route_s);
                nlohmann::json o{{"class", d.label},
                                 {"score", d.score},
                                 {"box", {d.box.x, d.box.y, d.box.width, d.box.height}}};
                if (e) {
                    o["distance_m"] = e->distance_m;
                    o["on_path"] = e->on_path;
                    if (e->on_path && e->distance_m < a.warn_m &&
                        (!warning || e->distance_m < warning->distance_m)) {
                        warning = guidance::ObstacleWarning{d.label, e->distance_m};
                    }
                }
                obstacles.push_back(o);
            }
        }
        const auto cue = cues.update(img->t, q, g, warning);
        ++frames;
        trusted += q == guidance::PoseQuality::trusted;
        arrived = arrived || g.arrived;
        if (events) {
            nlohmann::ordered_json f;
            f["type"] = "frame";
            f["t"] = img->t;
            f["state"] = slam::to_string(r.state);
            if (g.valid) {
                const Eigen::Vector3d p = camera_to_world.translation() * frame->metres_per_unit();
                f["position"] = {p.x(), p.y(), p.z()};
                f["route_s"] = g.route_s;
                f["route_left"] = g.route_left;
                f["lateral_m"] = g.lateral_m;
                f["off_route"] = g.off_route;
                f["heading_err_deg"] = g.heading_error_deg;
                f["next_step"] = guidance::to_string(g.next_step);
                f["paper_step"] = guidance::to_string(g.paper_step);
            } else {
                f["next_step"] = "unknown";
                f["reason"] = r.reason;
            }
            f["obstacles"] = obstacles;
            events << f.dump() << "\n";
        }
        if (cue) {
            ++cue_counts[guidance::to_string(cue->kind)];
            std::cerr << "navigate: " << img->t << " s: \"" << cue->text << "\" ("
                      << guidance::to_string(cue->kind) << ")\n";
            if (events) {
                nlohmann::ordered_json c;
                c["type"] = "cue";
                c["t"] = cue->t;
                c["kind"] = guidance::to_string(cue->kind);
                c["text"] = cue->text;
                c["priority"] = cue->priority;
                c["earcon"] = cue->earcon;
                c["haptic"] = cue->haptic;
                events << c.dump() << "\n";
            }
        }
        progress.update(frames, std::max(frames, seq->size()));
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    nlohmann::ordered_json j;
    j["frames"] = frames;
    j["guided"] = trusted;
    j["route_m"] = route.length();
    j["arrived"] = arrived;
    j["cues"] = cue_counts;
    j["fps"] = seconds > 0 ? frames / seconds : 0;
    std::cout << j.dump() << std::endl;
}

}  // namespace

void add_navigate_command(CLI::App& app) {
    auto a = std::make_shared<NavigateArgs>();
    CLI::App* cmd = app.add_subcommand("navigate", "guide a walk along a stored route (offline replay)");
    cmd->add_option("--camera", a->camera, "camera settings (ORB-SLAM or OpenCV YAML)")->required();
    cmd->add_option("--map", a->map, "route map from `blindnav record`")->required();
    cmd->add_option("--images", a->images, "image sequence (TUM, KITTI, EuRoC, folder or video)")->required();
    cmd->add_option("--events-out", a->events_out, "per-frame guidance and cues, JSON lines");
    cmd->add_option("--eye-height", a->eye_height, "camera height above the floor, metres (scales the map)");
    cmd->add_option("--detector", a->detector, "obstacle detector: manifest model name or folder, or none");
    cmd->add_option("--warn-distance", a->warn_m, "warn of obstacles on the path nearer than this, metres");
    cmd->add_option("--detect-every", a->detect_every, "run the detector on every N-th frame");
    cmd->add_option("--method", a->method, "next-step method: heading (default) or paper")
        ->check(CLI::IsMember({"heading", "paper"}));
    cmd->add_flag("--reverse", a->reverse, "walk the route backwards");
    cmd->add_option("--fps", a->fps, "frame rate of a plain image folder");
    cmd->callback([a] { run(*a); });
}

}  // namespace blindnav::cli
