// Obstacles with the real detector (Yolo-Fastest from ../shared/models) on the synthetic routes'
// navigate walks, where life-size cut-outs of a person or a dog stand on the route and photo boards
// beside it: the bars (on-path obstacles warned before 1.5 m; distance within 15 % at 1-4 m),
// measured on the real pipeline (localization in the recorded map, its floor and scale) and, beside it, on
// the ground-truth poses with the same detections. Skipped with a message when the models are absent.
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/detect/detector.hpp"
#include "core/detect/model_manifest.hpp"
#include "core/feature/orb_extractor.hpp"
#include "core/geometry/ground_plane.hpp"
#include "core/guidance/obstacle_depth.hpp"
#include "core/guidance/obstacle_tracks.hpp"
#include "core/mapfile/map_file.hpp"
#include "core/session/navigation_session.hpp"
#include "core/session/route_session.hpp"
#include "core/sim/simulation.hpp"
#include "tests/support/recorded_route.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav {
namespace {

constexpr const char* kModel = "yolo-fastest-1.1-xl";

// Share of the detection's box inside the board's (the board is larger than the photo on it).
double inside(const cv::Rect2d& detection, const cv::Rect2d& board) {
    const double i = (detection & board).area();
    return i <= 0 ? 0 : i / detection.area();
}

struct Tally {
    std::vector<double> rel_errors;  // |estimate - truth| / truth, matched detections at 1-4 m
    int matched = 0, placed = 0, by_features = 0;
    void add(double estimate, double truth) { rel_errors.push_back(std::abs(estimate - truth) / truth); }
    double share_within(double bar) const {
        if (rel_errors.empty())
            return 0;
        return static_cast<double>(
                   std::count_if(rel_errors.begin(), rel_errors.end(), [&](double e) { return e <= bar; })) /
               static_cast<double>(rel_errors.size());
    }
    double median() const {
        std::vector<double> e = rel_errors;
        std::sort(e.begin(), e.end());
        return e.empty() ? 0 : e[e.size() / 2];
    }
};

// The labelled board a detection shows: a visible board holding most of its box. The class is not
// asked for: Yolo-Fastest on small grey photos calls the horses a dog now and then (the detector's
// accuracy is measured on the photos themselves, test_detector_models); distance is measured here.
const sim::ObstacleInView* board_of(const sim::FrameLabel& label, const session::DetectedObject& d) {
    const sim::ObstacleInView* best = nullptr;
    double best_share = 0.7;
    for (const sim::ObstacleInView& o : label.obstacles) {
        const double v = inside(cv::Rect2d(d.box.x, d.box.y, d.box.width, d.box.height), cv::Rect2d(o.box));
        if (v > best_share) {
            best_share = v;
            best = &o;
        }
    }
    return best;
}

// Whether this step's cue warns of board `k`: an obstacle cue, and of all the detections reported on
// the path within the warning distance (confirmed tracks), the nearest (the one the cue is about)
// shows that board.
bool warns_of(const session::NavigationStep& s, const sim::FrameLabel& label, int k) {
    if (!s.cue || s.cue->kind != guidance::CueKind::obstacle)
        return false;
    const session::ObstacleReport* nearest = nullptr;
    for (const session::ObstacleReport& r : s.obstacles) {
        if (r.estimate && r.confirmed && r.estimate->on_path &&
            r.estimate->distance_m < session::NavigationOptions{}.warn_distance_m &&
            (nearest == nullptr || r.estimate->distance_m < nearest->estimate->distance_m))
            nearest = &r;
    }
    const sim::ObstacleInView* board = nearest != nullptr ? board_of(label, nearest->object) : nullptr;
    return board != nullptr && board->obstacle == k;
}

struct RouteOutcome {
    Tally pipeline, truth;
    int on_route = 0;              // boards on the route
    int seen_in_time = 0;          // of them, seen face-on from beyond 1.5 m for at least 0.5 s
    int warned_in_time = 0;        // of those, warned of before 1.5 m
    int truth_warned_in_time = 0;  // the same with the true poses
};

// Records the route's map, then walks its navigate pass with the detector on every third frame.
RouteOutcome measure_route(const std::string& route, const std::string& model_dir,
                           const std::string& photos_dir) {
    RouteOutcome out;
    Tally& pipeline = out.pipeline;
    Tally& truth = out.truth;
    sim::Simulation sim(test::route_scene(route), {}, sim::load_photos(photos_dir));
    camera::CameraSettings settings;
    settings.camera = sim.camera().pinhole();

    // The route's map (tests/support/recorded_route.hpp), stored and loaded as the daemon would.
    test::TempDir dir;
    mapfile::write_atomically(dir.file("route.map"), test::recorded_route(route, sim).map_file);
    std::vector<Eigen::Vector2d> true_route;
    const auto& record_truth = sim.samples(sim::Pass::record);
    for (std::size_t i = 0; i < record_truth.size(); i += 6)
        true_route.push_back(geometry::to_ground(record_truth[i].camera_to_world.translation()));
    cv::Mat grey;
    const auto loaded = session::load_map(dir.file("route.map"), settings);
    session::NavigationSession navigation(*loaded,
                                          session::route_geometry(*loaded->file.map, 1.6, false, route));

    // Ground truth beside it: the same detections placed with the true poses and the true floor.
    const guidance::Route truth_route(true_route);
    const guidance::GroundFrame truth_frame = guidance::GroundFrame::world_y_up();
    const camera::PinholeCamera& cam = settings.camera;
    feature::OrbExtractor extractor(settings.orb, cam);
    struct TrueView {
        double t;
        Eigen::Isometry3d pose;
        feature::Features features;
    };
    std::deque<TrueView> true_views;

    detect::DetectorOptions detector_options;
    detector_options.classes = detect::walker_classes();
    detect::Detector detector(detect::find_model(detect::load_manifest(BLINDNAV_MANIFEST), kModel), model_dir,
                              detector_options);

    std::map<int, double> first_warning_m;  // on-route board -> true distance when first warned
    std::map<int, double> closest_m;        // on-route board -> nearest the walker came while it was ahead
    std::map<int, int> face_on_frames;      // on-route board -> frames in view, face-on, beyond 1.5 m
    // A detection placed with the true poses: triangulated features, else the box foot.
    const camera::PinholeCamera ideal(cam.fx(), cam.fy(), cam.cx(), cam.cy(), cam.width(), cam.height());
    auto true_estimate = [&](const guidance::ImageBox& box,
                             double route_s) -> std::optional<guidance::ObstacleEstimate> {
        const TrueView& now = true_views.back();
        const TrueView* before = nullptr;
        for (const TrueView& v : true_views) {
            if ((v.pose.translation() - now.pose.translation()).norm() >=
                session::NavigationOptions{}.min_baseline_m)
                before = &v;
        }
        if (before != nullptr) {
            if (auto depth = guidance::obstacle_from_features(ideal, {now.pose, &now.features},
                                                              {before->pose, &before->features}, box)) {
                if (auto e = guidance::estimate_obstacle_towards(truth_frame, now.pose, depth->point,
                                                                 depth->bearing, truth_route, route_s))
                    return e;
            }
        }
        return guidance::estimate_obstacle(truth_frame, cam, now.pose, box, truth_route, route_s);
    };
    // The warning the session would give on the true poses (index of the detection): the nearest
    // confirmed track on the path within the warning distance.
    guidance::ObstacleTracks true_tracks;
    std::map<int, double> first_true_warning_m;
    auto note_true_warning = [&](const std::vector<std::optional<guidance::ObstacleEstimate>>& estimates,
                                 const Eigen::Vector2d& walker, const sim::FrameLabel& label,
                                 double t) -> std::optional<std::size_t> {
        std::vector<Eigen::Vector2d> placements;
        std::vector<std::size_t> placed;
        for (std::size_t j = 0; j < estimates.size(); ++j) {
            if (estimates[j]) {
                placements.push_back(estimates[j]->ground);
                placed.push_back(j);
            }
        }
        const auto tracked = true_tracks.update(t, placements);
        double nearest = session::NavigationOptions{}.warn_distance_m;
        std::optional<std::size_t> warned;
        for (std::size_t n = 0; n < tracked.size(); ++n) {
            const guidance::ObstacleEstimate e =
                guidance::estimate_obstacle_on_ground(tracked[n].ground, walker, truth_route, label.route_s);
            if (tracked[n].confirmed && e.on_path && e.distance_m < nearest) {
                nearest = e.distance_m;
                warned = placed[n];
            }
        }
        return warned;
    };
    double hint = 0;
    for (std::size_t i = 0; i < sim.frame_count(sim::Pass::navigate); ++i) {
        const sim::RenderedFrame f = sim.frame(sim::Pass::navigate, i);
        cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
        const sim::FrameLabel label = sim.label(f.camera_to_world, hint, nullptr);
        hint = label.route_s;
        std::vector<session::DetectedObject> seen;
        // 10 Hz, as the daemon's detector thread at most; on the colour frame, as the daemon gives it
        // when the camera has colour (grey frames measured as good on these walks: figures at the end).
        const bool detect_now = i % 3 == 0;
        if (detect_now) {
            for (const auto& d : detector.detect(f.bgr))
                seen.push_back({d.label, d.score, {d.box.x, d.box.y, d.box.width, d.box.height}});
        }
        const session::NavigationStep s = navigation.step(grey, f.t, detect_now ? &seen : nullptr, f.t);

        // Warnings of the boards on the route (the walker steps round each of them).
        const Eigen::Vector2d walker = geometry::to_ground(f.camera_to_world.translation());
        const Eigen::Vector2d facing = truth_frame.heading(f.camera_to_world);
        for (std::size_t k = 0; k < sim.obstacles().size(); ++k) {
            const sim::Obstacle& o = sim.obstacles()[k];
            const Eigen::Vector2d to = o.centre - walker;
            if (!o.on_route || to.dot(facing) <= 0)
                continue;
            const double d = to.norm();
            const auto [closest, added] = closest_m.try_emplace(static_cast<int>(k), d);
            closest->second = std::min(closest->second, d);
            const bool in_view =
                std::any_of(f.label.obstacles.begin(), f.label.obstacles.end(),
                            [&](const sim::ObstacleInView& v) { return v.obstacle == static_cast<int>(k); });
            // Face-on: the walker within 45 deg of the board's normal (an edge-on board round a corner
            // shows a sliver that no detector can name).
            if (in_view && d >= 1.5 && o.facing.dot(-to) >= std::cos(std::numbers::pi / 4) * d)
                ++face_on_frames[static_cast<int>(k)];
            if (warns_of(s, f.label, static_cast<int>(k)) && !first_warning_m.count(static_cast<int>(k)))
                first_warning_m[static_cast<int>(k)] = d;
        }

        // Distances: every detection of a labelled board at 1-4 m.
        extractor.extract(grey, true_views.emplace_back(TrueView{f.t, f.camera_to_world, {}}).features);
        while (true_views.front().t < f.t - 1.5)
            true_views.pop_front();
        // The same detections placed with the true poses and followed by their own tracks.
        std::vector<std::optional<guidance::ObstacleEstimate>> true_estimates;
        for (const session::ObstacleReport& r : s.obstacles)
            true_estimates.push_back(true_estimate(r.object.box, label.route_s));
        if (const auto j =
                detect_now ? note_true_warning(true_estimates, walker, label, f.t) : std::nullopt) {
            if (const sim::ObstacleInView* b = board_of(f.label, s.obstacles[*j].object)) {
                const sim::Obstacle& o = sim.obstacles()[static_cast<std::size_t>(b->obstacle)];
                if (o.on_route && !first_true_warning_m.count(b->obstacle))
                    first_true_warning_m[b->obstacle] = (o.centre - walker).norm();
            }
        }
        for (std::size_t j = 0; j < s.obstacles.size(); ++j) {
            const session::ObstacleReport& r = s.obstacles[j];
            const sim::ObstacleInView* board = board_of(f.label, r.object);
            if (board == nullptr || board->distance_m < 1.0 || board->distance_m > 4.0)
                continue;
            ++pipeline.matched;
            if (r.estimate) {
                ++pipeline.placed;
                pipeline.by_features += std::string(r.method) == "features";
                pipeline.add(r.estimate->distance_m, board->distance_m);
            }
            ++truth.matched;
            if (true_estimates[j]) {
                ++truth.placed;
                truth.add(true_estimates[j]->distance_m, board->distance_m);
            }
        }
    }
    std::cerr << route << ", pipeline: " << pipeline.placed << "/" << pipeline.matched
              << " detections of boards at 1-4 m placed (" << pipeline.by_features << " by features), "
              << 100 * pipeline.share_within(0.15) << " % within 15 %, median error "
              << 100 * pipeline.median() << " %\n"
              << route << ", true poses: " << truth.placed << "/" << truth.matched << " placed, "
              << 100 * truth.share_within(0.15) << " % within 15 %, median error " << 100 * truth.median()
              << " %\n";
    for (std::size_t k = 0; k < sim.obstacles().size(); ++k) {
        if (!sim.obstacles()[k].on_route)
            continue;
        ++out.on_route;
        const int key = static_cast<int>(k);
        const double warned = first_warning_m.count(key) ? first_warning_m[key] : -1;
        const bool seen_in_time = face_on_frames[key] >= 15;
        const double true_warned = first_true_warning_m.count(key) ? first_true_warning_m[key] : -1;
        std::cerr << route << ": on-route " << sim.obstacles()[k].label << ": first warned at " << warned
                  << " m (true poses: " << true_warned << " m; nearest approach " << closest_m[key]
                  << " m; face-on beyond 1.5 m for " << face_on_frames[key] << " frames)\n";
        out.seen_in_time += seen_in_time;
        out.warned_in_time += seen_in_time && warned >= 1.5;
        out.truth_warned_in_time += seen_in_time && true_warned >= 1.5;
    }
    return out;
}

// The bars on the five routes, pooled (a route holds only 12-60 detections of boards at
// 1-4 m, too few for a per-route percentage to mean much), each route also held to a floor.
TEST(ObstaclesWithTheDetector, OnTheFiveRoutesBoardsArePlacedWithin15PercentAndWarnedBefore1_5m) {
    const auto model_dir = test::shared_path(std::string("models/") + kModel);
    const auto photos_dir = test::shared_path("photos");
    if (model_dir.empty() || photos_dir.empty())
        GTEST_SKIP() << "../shared/models/" << kModel
                     << " or ../shared/photos is absent: detector check skipped";
    Tally pipeline, truth;
    int on_route = 0, seen_in_time = 0, warned_in_time = 0, truth_warned_in_time = 0;
    for (const char* route : {"straight", "L", "U", "square", "zigzag"}) {
        const RouteOutcome r = measure_route(route, model_dir.string(), photos_dir.string());
        // Each route: most of its boards placed, and within the bar most of the time.
        ASSERT_GE(r.pipeline.matched, 5) << route;
        EXPECT_GE(static_cast<double>(r.pipeline.placed), 0.8 * r.pipeline.matched) << route;
        EXPECT_GE(r.pipeline.share_within(0.15), 0.5) << route;
        EXPECT_EQ(r.warned_in_time, r.seen_in_time)
            << route << ": an on-route board seen in time was not warned of";
        for (double e : r.pipeline.rel_errors)
            pipeline.rel_errors.push_back(e);
        for (double e : r.truth.rel_errors)
            truth.rel_errors.push_back(e);
        on_route += r.on_route;
        seen_in_time += r.seen_in_time;
        warned_in_time += r.warned_in_time;
        truth_warned_in_time += r.truth_warned_in_time;
    }
    std::cerr << "all routes: pipeline " << 100 * pipeline.share_within(0.15) << " % of "
              << pipeline.rel_errors.size() << " placements within 15 %, median error "
              << 100 * pipeline.median() << " %; true poses " << 100 * truth.share_within(0.15)
              << " %, median " << 100 * truth.median() << " %; on-route boards " << on_route
              << ", seen face-on in time " << seen_in_time << ", warned of before 1.5 m " << warned_in_time
              << " (true poses " << truth_warned_in_time << ")\n";
    // Placement, the bar: within 15 % at 1-4 m. Warnings, the bar: every on-route
    // board warned before 1.5 m, for each one the walker saw face-on from beyond 1.5 m for 0.5 s (one
    // that comes into view only round a corner, nearer than that, cannot be warned of earlier by any
    // camera: L's dog right after its corner is seen edge-on only). The on-route boards are life-size
    // cut-outs of a person or a dog (core/sim/cutouts.hpp); before them (0.4 m photos on 0.6 m
    // boards) the warnings came at 1.4 m. Measured (seed 3): pipeline 92.9 % of 155 placements within
    // 15 %, median error 4.3 % (true poses 96.1 %, 4.2 %); 3 boards seen in time, all 3 warned at
    // 2.4-2.5 m (true poses 2.4-2.6 m). On grey frames (a grey camera) 93.9 %, 5.2 %, warned at
    // 2.3-2.5 m.
    EXPECT_GE(pipeline.share_within(0.15), 0.85);
    EXPECT_LE(pipeline.median(), 0.08);
    EXPECT_GE(seen_in_time, 3);
    EXPECT_EQ(warned_in_time, seen_in_time);
    EXPECT_EQ(truth_warned_in_time, seen_in_time);
}

}  // namespace
}  // namespace blindnav
