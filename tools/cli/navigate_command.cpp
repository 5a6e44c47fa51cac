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
#include "core/io/image_sequence.hpp"
#include "core/session/events.hpp"
#include "core/session/navigation_session.hpp"
#include "core/session/route_session.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/model_paths.hpp"
#include "tools/cli/progress.hpp"

namespace blindnav::cli {
namespace {

struct NavigateArgs {
    std::string camera, map, images, events_out, detector = "none", method = "heading";
    std::string directions = "words";
    double eye_height = 1.6;
    double warn_m = 2.5;
    int detect_every = 3;
    double fps = 0;
    bool reverse = false;
};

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
    const auto loaded = session::load_map(a.map, camera::load_camera_settings(a.camera));
    session::RoutePlan plan =
        session::route_plan(*loaded->file.map, a.eye_height, a.reverse, a.map, loaded->scale);
    for (std::size_t k = 0; k < plan.legs.size(); ++k) {
        const session::RouteLeg& leg = plan.legs[k];
        const guidance::Route& route = leg.geometry.route;
        std::cerr << "navigate: "
                  << (plan.legs.size() > 1 ? "part " + std::to_string(k + 1) + " of the route"
                                           : std::string("route"))
                  << ": " << route.length() << " m, " << route.turns().points().size() - 2
                  << " turn points, scale " << leg.geometry.frame.metres_per_unit() << " m per map unit ("
                  << leg.geometry.scale_source << ")\n";
    }
    for (const std::string& gap : session::gap_sentences(plan))
        std::cerr << "navigate: " << gap << " Guidance pauses there until the next part is found.\n";
    const double route_m = plan.mapped_length_m();
    session::NavigationOptions options;
    options.guide.method = a.method == "paper" ? guidance::StepMethod::paper : guidance::StepMethod::heading;
    options.warn_distance_m = a.warn_m;
    options.cues.directions = *guidance::direction_words_from(a.directions);  // checked by CLI11
    options.with_detections = detector != nullptr;
    session::NavigationSession navigation(*loaded, std::move(plan), options);

    std::ofstream events;
    if (!a.events_out.empty()) {
        events.open(a.events_out);
        if (!events)
            throw Error(a.events_out + ": cannot write the events file");
    }
    const camera::CameraSettings& settings = loaded->settings;
    auto seq = io::open_image_sequence(a.images, {.fps = a.fps > 0 ? a.fps : settings.fps});
    Progress progress("navigate");
    const auto start = std::chrono::steady_clock::now();
    std::size_t frames = 0, trusted = 0;
    std::map<std::string, int> cue_counts;
    bool arrived = false;
    bool last_valid = false;
    while (auto img = seq->next()) {
        if (img->grey.cols != settings.camera.width() || img->grey.rows != settings.camera.height()) {
            throw Error(img->origin + ": image size does not match " + a.camera);
        }
        // Obstacles: detected on every few frames (a bounded rate), in this same frame (offline, the
        // detector does not lag behind), while the last frame had a trusted pose.
        std::vector<session::DetectedObject> seen;
        const bool detect_now =
            detector && last_valid && frames % static_cast<std::size_t>(a.detect_every) == 0;
        if (detect_now) {
            for (const auto& d : detector->detect(img->grey))
                seen.push_back({d.label, d.score, {d.box.x, d.box.y, d.box.width, d.box.height}});
        }
        const session::NavigationStep s =
            navigation.step(img->grey, img->t, detect_now ? &seen : nullptr, img->t);
        last_valid = s.guidance.valid;
        ++frames;
        trusted += s.quality == guidance::PoseQuality::trusted;
        arrived = arrived || s.guidance.arrived;
        if (events)
            events << session::frame_event(s, navigation.ground().metres_per_unit()).dump() << "\n";
        if (s.cue) {
            ++cue_counts[guidance::to_string(s.cue->kind)];
            std::cerr << "navigate: " << img->t << " s: \"" << s.cue->text << "\" ("
                      << guidance::to_string(s.cue->kind) << ")\n";
            if (events)
                events << session::cue_event(*s.cue).dump() << "\n";
        }
        progress.update(frames, std::max(frames, seq->size()));
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    nlohmann::ordered_json j;
    j["frames"] = frames;
    j["guided"] = trusted;
    j["route_m"] = route_m;
    j["gaps"] = navigation.plan().gaps();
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
    cmd->add_option("--directions", a->directions, "how turns are said: words (default), clock or degrees")
        ->check(CLI::IsMember({"words", "clock", "degrees"}));
    cmd->add_flag("--reverse", a->reverse, "walk the route backwards");
    cmd->add_option("--fps", a->fps, "frame rate of a plain image folder");
    cmd->callback([a] { run(*a); });
}

}  // namespace blindnav::cli
