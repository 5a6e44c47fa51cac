// Localization bars on every synthetic route: the navigate pass in the map its record pass built,
// and guidance on the real pipeline (localized poses, the map's own floor and scale) scored against
// the simulator's labels beside guidance on the ground-truth poses of the same frames.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/eval/trajectory_error.hpp"
#include "core/geometry/ground_plane.hpp"
#include "core/guidance/ground_frame.hpp"
#include "core/mapfile/map_file.hpp"
#include "core/place/map_places.hpp"
#include "core/sim/simulation.hpp"
#include "core/slam/localizer.hpp"
#include "tests/support/guidance_score.hpp"
#include "tests/support/recorded_route.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav {
namespace {

struct RouteCase {
    const char* route;
    double max_median_m, max_p95_m;
};
class LocalizeRoute : public ::testing::TestWithParam<RouteCase> {};
INSTANTIATE_TEST_SUITE_P(Routes, LocalizeRoute,
                         // The bars are 3 cm median and 10 cm p95. The positions are compared in the
                         // ground-truth frame, so the map's own distortion counts. U meets them since
                         // observations are aligned (measured 1.4/2.9 cm, 4.7/9.0 before); the square
                         // loop (not closed) since the final adjustment lets the floor choose the weight
                         // of aligned observations (slam/final_adjustment.hpp): 2.2/6.0 cm, against
                         // 3.1/8.9 cm with the default weight alone (map ATE 3.0 against 4.5 cm).
                         // Since alike views share their weight and the final candidate is 0.05
                         // (2026-12-22): U 1.2/2.5 cm, square 1.2/2.6 cm, the others under 1 cm median.
                         ::testing::Values(RouteCase{"straight", 0.03, 0.10}, RouteCase{"L", 0.03, 0.10},
                                           RouteCase{"U", 0.03, 0.10}, RouteCase{"square", 0.03, 0.10},
                                           RouteCase{"zigzag", 0.03, 0.10}),
                         [](const auto& info) { return std::string(info.param.route); });

cv::Mat grey_of(const cv::Mat& bgr) {
    cv::Mat g;
    cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
    return g;
}

TEST_P(LocalizeRoute, TheNavigatePassIsLocalizedInTheRecordedMap) {
    const std::string route = GetParam().route;
    sim::Simulation sim(test::route_scene(route), {}, sim::load_photos(test::shared_path("photos").string()));
    const test::RecordedRoute recorded = test::recorded_route(route, sim);
    const Sim3& map_to_world = recorded.map_to_world;
    const mapfile::RouteMap stored =
        mapfile::decode(recorded.map_file.data(), recorded.map_file.size(), route);
    const camera::CameraSettings& settings = stored.settings;
    const data::Map& map = *stored.map;
    slam::Localizer localizer(settings, map,
                              place::Vocabulary::deserialize(
                                  stored.extra_sections.at(mapfile::tag(place::kVocabularySection)), route));
    const auto& sim_truth = sim.samples(sim::Pass::record);

    // Guidance on the pipeline: the route from the map's keyframes, its floor and eye-height scale.
    std::string why;
    const auto ground = guidance::ground_frame_from_eye_height(map, 1.6, &why);  // the walker's eyes
    ASSERT_TRUE(ground.has_value()) << why;
    std::vector<Eigen::Vector2d> route_points;
    for (data::KeyframeId id : map.keyframes_in_order())
        route_points.push_back(ground->to_ground(map.keyframe(id)->centre()));
    guidance::Guide pipeline_guide(guidance::Route(route_points), *ground);
    // Beside it, the same on the ground-truth poses (the route from the record pass's true centres).
    std::vector<Eigen::Vector2d> true_points;
    for (std::size_t i = 0; i < sim_truth.size(); i += 6)
        true_points.push_back(geometry::to_ground(sim_truth[i].camera_to_world.translation()));
    guidance::Guide truth_guide(guidance::Route(true_points), guidance::GroundFrame::world_y_up());
    guidance::CuePolicy pipeline_cues, truth_cues;
    test::GuidanceScore pipeline_score(sim.recorded_path().length()),
        truth_score(sim.recorded_path().length());
    double hint = 0;

    std::size_t frames = 0, localized = 0, wrongly_trusted = 0;
    double first_fix = -1;
    std::vector<double> errors;
    std::vector<double> ms;
    for (std::size_t i = 0; i < sim.frame_count(sim::Pass::navigate); ++i) {
        const sim::RenderedFrame f = sim.frame(sim::Pass::navigate, i);
        const slam::LocalizationResult r = localizer.process(grey_of(f.bgr), Timestamp::from_seconds(f.t));
        ++frames;
        ms.push_back(r.ms);
        const sim::FrameLabel label = sim.label(f.camera_to_world, hint, nullptr);
        hint = label.route_s;
        const auto quality = r.state == slam::LocalizationState::localized ? guidance::PoseQuality::trusted
                             : r.state == slam::LocalizationState::lost
                                 ? guidance::PoseQuality::lost
                                 : guidance::PoseQuality::low_confidence;
        const guidance::Guidance g = pipeline_guide.update(r.world_to_camera.inverse(), quality);
        pipeline_score.add(f.t, label, f.camera_to_world.translation(), g,
                           pipeline_cues.update(f.t, quality, g, std::nullopt));
        const guidance::Guidance tg = truth_guide.update(f.camera_to_world, guidance::PoseQuality::trusted);
        truth_score.add(f.t, label, f.camera_to_world.translation(), tg,
                        truth_cues.update(f.t, guidance::PoseQuality::trusted, tg, std::nullopt));
        if (r.state != slam::LocalizationState::localized)
            continue;
        ++localized;
        if (first_fix < 0)
            first_fix = f.t - sim.samples(sim::Pass::navigate).front().t;
        const Eigen::Vector3d p =
            map_to_world.apply(Eigen::Vector3d(r.world_to_camera.inverse().translation()));
        errors.push_back((p - f.camera_to_world.translation()).norm());
        wrongly_trusted += errors.back() > 0.5;  // "localized" half a metre off would guide wrongly
    }
    ASSERT_FALSE(errors.empty());
    std::sort(ms.begin(), ms.end());
    const double median = eval::percentile(errors, 0.5), p95 = eval::percentile(errors, 0.95);
    std::cerr << GetParam().route << ": " << localized << "/" << frames << " localized, first fix "
              << first_fix << " s, error median " << median * 100 << " cm, p95 " << p95 * 100 << " cm, "
              << ms[ms.size() / 2] << " ms/frame median\n";
    EXPECT_GE(static_cast<double>(localized), 0.98 * static_cast<double>(frames));
    EXPECT_LE(first_fix, 1.0);
    EXPECT_LE(median, GetParam().max_median_m);
    EXPECT_LE(p95, GetParam().max_p95_m);
    EXPECT_EQ(wrongly_trusted, 0u);

    // Guidance: the bars on the pipeline; ground truth is reported beside it.
    const test::GuidanceResult p = pipeline_score.result(), t = truth_score.result();
    std::cerr << GetParam().route << " guidance, pipeline: " << p.summary() << "\n"
              << GetParam().route << " guidance, true poses: " << t.summary() << "\n";
    EXPECT_GE(p.step_rate(), 0.98);
    EXPECT_LE(p.lateral_error_median_m, 0.10);
    EXPECT_GT(p.excursions, 0);
    EXPECT_EQ(p.announced_in_time, p.excursions);
    EXPECT_LE(p.false_alerts, static_cast<int>(std::floor(p.walked_m / 100.0)));
}

}  // namespace
}  // namespace blindnav
