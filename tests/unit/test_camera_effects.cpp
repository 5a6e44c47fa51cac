// The `realistic` preset's camera and walker, each effect measured against geometry computed here:
// a rolling shutter skews by the rotation during the readout, vignetting darkens the corners by
// its share, auto-exposure steps, a hand darkens the view and a passer-by covers half of it; the
// walker turns on the spot before walking and glances aside at up to 120 deg/s.

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/geometry/ground_plane.hpp"
#include "core/sim/camera_effects.hpp"
#include "core/sim/preset.hpp"
#include "core/sim/route.hpp"
#include "core/sim/walker.hpp"

namespace blindnav::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

camera::PinholeCamera test_camera() {
    return camera::PinholeCamera(500, 500, 320, 240, 640, 480);
}

// Column of the first dark-to-bright edge at or after x = 100 in row y.
double edge_in_row(const cv::Mat& bgr, int y) {
    const auto* row = bgr.ptr<cv::Vec3b>(y);
    for (int x = 100; x + 1 < bgr.cols; ++x) {
        const int a = row[x][0], b = row[x + 1][0];
        if (a < 128 && b >= 128)
            return x + (128.0 - a) / (b - a);  // sub-pixel crossing
    }
    return -1;
}

// A vertical edge at x = 320 under a yaw of 2 rad/s (115 deg/s) and a 30 ms readout: the middle row
// stays, the top and bottom rows move opposite ways by fx * w * readout / 2 = 15 px, linearly.
TEST(CameraEffects, ARollingShutterSkewsAVerticalEdgeByTheRotationDuringTheReadout) {
    EffectSettings settings;
    settings.exposure_s = 0;  // no blur
    settings.noise_sigma = 0;
    settings.rolling_shutter_s = 0.03;
    CameraEffects effects(test_camera(), settings, 1);
    cv::Mat image(480, 640, CV_8UC3, cv::Scalar::all(40));
    image.colRange(320, 640).setTo(cv::Scalar::all(220));
    const Eigen::Vector3d yaw(0, 2.0, 0);  // about the camera's y axis
    effects.apply(image, yaw, 0, 0);
    const double middle = edge_in_row(image, 240), top = edge_in_row(image, 0),
                 bottom = edge_in_row(image, 479);
    const double expected = 500 * 2.0 * 0.03 / 2;
    EXPECT_NEAR(middle, 319.5, 0.3);
    EXPECT_NEAR(top - middle, -(bottom - middle), 0.5);
    EXPECT_NEAR(std::abs(top - middle), expected, 1.0);
    EXPECT_NEAR(edge_in_row(image, 120) - middle, (top - middle) / 2, 0.5);  // linear in the row
}

TEST(CameraEffects, VignettingDarkensTheCornersByItsShare) {
    EffectSettings settings;
    settings.exposure_s = 0;
    settings.noise_sigma = 0;
    settings.vignetting = 0.35;
    CameraEffects effects(test_camera(), settings, 1);
    cv::Mat image(480, 640, CV_8UC3, cv::Scalar::all(200));
    effects.apply(image, Eigen::Vector3d::Zero(), 0, 0);
    EXPECT_NEAR(image.at<cv::Vec3b>(240, 320)[1], 200, 1);
    EXPECT_NEAR(image.at<cv::Vec3b>(0, 0)[1], 200 * 0.65, 1.5);
    EXPECT_GT(image.at<cv::Vec3b>(240, 0)[1], image.at<cv::Vec3b>(0, 0)[1]);  // the edge's middle less so
}

// Steps of up to 20 % every 3 s on average, each settled within half a second, beside the slow drift.
TEST(CameraEffects, AutoExposureStepsAndSettles) {
    EffectSettings settings;
    settings.exposure_drift = 0;
    settings.exposure_step = 0.2;
    CameraEffects effects(test_camera(), settings, 3);
    effects.plan_pass(30);
    int steps = 0;
    double last = effects.gain(0);
    EXPECT_FLOAT_EQ(last, 1.0f);
    for (double t = 0.5; t <= 30; t += 0.5) {
        const double g = effects.gain(t);
        if (std::abs(g / last - 1) > 0.07)
            ++steps;
        EXPECT_GT(g, 0.55);
        EXPECT_LT(g, 1.5);
        last = g;
    }
    EXPECT_GE(steps, 5);
    EXPECT_LE(steps, 20);
}

TEST(CameraEffects, AHandDarkensTheViewAndAPasserByCoversHalfOfIt) {
    EffectSettings settings;
    settings.exposure_s = 0;
    settings.noise_sigma = 0;
    settings.exposure_drift = 0;
    settings.hand_over_lens_s = 0.6;
    settings.passer_by_s = 1.0;
    CameraEffects effects(test_camera(), settings, 5);
    effects.plan_pass(30);
    ASSERT_EQ(effects.occlusions().size(), 2u);
    cv::Mat scene(480, 640, CV_8UC3);
    cv::randu(scene, cv::Scalar::all(60), cv::Scalar::all(250));
    for (const Occlusion& o : effects.occlusions()) {
        cv::Mat image = scene.clone();
        effects.apply(image, Eigen::Vector3d::Zero(), 7, o.from_s + 0.5 * o.seconds);  // fully in
        if (o.kind == Occlusion::Kind::hand) {
            EXPECT_LT(cv::mean(image)[0], 30) << "a hand over the lens leaves the view nearly black";
            continue;
        }
        const cv::Rect covered = o.from_left ? cv::Rect(0, 0, 300, 480) : cv::Rect(340, 0, 300, 480);
        const cv::Rect clear = o.from_left ? cv::Rect(340, 0, 300, 480) : cv::Rect(0, 0, 300, 480);
        cv::Mat diff;
        cv::absdiff(image, scene, diff);
        EXPECT_GT(cv::mean(diff(covered))[0], 40) << "the passer-by hides its half";
        EXPECT_EQ(cv::countNonZero(diff(clear).reshape(1)), 0) << "and nothing of the other";
        // Before and after, nothing.
        cv::Mat before = scene.clone();
        effects.apply(before, Eigen::Vector3d::Zero(), 7, o.from_s - 0.01);
        cv::absdiff(before, scene, diff);
        EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0);
    }
}

WalkPlan straight_plan() {
    WalkPlan plan;
    plan.centre = geometry::Polyline2d(named_route("straight"));
    plan.style = HeadStyle{};
    plan.style.yaw_sway_deg = 0;
    return plan;
}

// Heading of the walker's camera, degrees to the right of the route's first direction.
double heading_deg(const WalkPlan& plan, const WalkSample& w) {
    return geometry::signed_angle_right(plan.centre.direction_at(0),
                                        geometry::ground_heading(w.camera_to_world)) /
           kDeg;
}

TEST(Walker, AWalkThatStartsByTurningOnTheSpotStandsUntilItFacesTheRoute) {
    WalkPlan plan = straight_plan();
    plan.start_turn_deg = 90;
    const std::vector<WalkSample> samples = walk(plan);
    const double standing = plan.standing_s();
    EXPECT_NEAR(standing, 1.5, 1e-9);
    EXPECT_NEAR(heading_deg(plan, samples.front()), 90, 1.0);
    double peak_rate = 0;
    for (const WalkSample& w : samples) {
        if (w.t < standing) {
            EXPECT_LT((geometry::to_ground(w.camera_to_world.translation()) - plan.centre.point_at(0)).norm(),
                      0.03)
                << "the walker stands (head sway only) at " << w.t << " s";
            peak_rate = std::max(peak_rate, w.angular_velocity.norm() / kDeg);
        }
    }
    const auto walking =
        std::find_if(samples.begin(), samples.end(), [&](const WalkSample& w) { return w.t >= standing; });
    ASSERT_NE(walking, samples.end());
    EXPECT_NEAR(heading_deg(plan, *walking), 0, 2.0);
    EXPECT_NEAR(peak_rate, 90, 8);  // 1.5 x 60 deg/s at the middle of the turn
    // The walk itself is as long as without the turn.
    const std::vector<WalkSample> plain = walk(straight_plan());
    EXPECT_NEAR(samples.back().t - standing, plain.back().t, 2.0 / 30);
}

TEST(Walker, GlancesAsideTurnTheHeadAtUpTo120DegreesPerSecondAndBack) {
    WalkPlan plan = straight_plan();
    const LookAroundSpec spec{.every_s = 4, .max_yaw_deg = 60, .max_rate_deg_s = 120, .max_pitch_deg = 12};
    plan.looks = draw_look_bursts(spec, 40, 9);
    ASSERT_GE(plan.looks.size(), 4u);
    for (const LookBurst& b : plan.looks) {
        EXPECT_GE(std::abs(b.yaw_deg), 25);
        EXPECT_LE(std::abs(b.yaw_deg), 60);
        EXPECT_LE(std::numbers::pi * std::abs(b.yaw_deg) / b.duration, 120 + 1e-9);
    }
    const std::vector<WalkSample> samples = walk(plan);
    const LookBurst& first = plan.looks.front();
    const auto at = [&](double t) {
        return *std::min_element(
            samples.begin(), samples.end(),
            [&](const WalkSample& a, const WalkSample& b) { return std::abs(a.t - t) < std::abs(b.t - t); });
    };
    // At its middle the head is turned by the burst's yaw (with the walk's pitch and sway).
    EXPECT_NEAR(heading_deg(plan, at(first.t + first.duration / 2)), first.yaw_deg, 3.0);
    EXPECT_NEAR(heading_deg(plan, at(first.t + first.duration + 0.1)), 0, 3.0);
    double peak = 0;
    for (const WalkSample& w : samples)
        peak = std::max(peak, w.angular_velocity.norm() / kDeg);
    EXPECT_GT(peak, 60);
    EXPECT_LT(peak, 135);  // 120 from the glance, plus the walk's own sway
}

TEST(SimPreset, RealisticTurnsOnEveryHardshipAndCleanNone) {
    const SimPreset clean = sim_preset("clean");
    EXPECT_EQ(clean.effects.rolling_shutter_s, 0);
    EXPECT_EQ(clean.camera.distortion.k1, 0);
    const SimPreset real = sim_preset("realistic");
    EXPECT_LE(real.camera.distortion.k1, -0.3);
    EXPECT_GT(real.effects.rolling_shutter_s, 0.02);
    EXPECT_GT(real.effects.vignetting, 0);
    EXPECT_GT(real.effects.exposure_step, 0);
    EXPECT_GT(real.effects.hand_over_lens_s, 0);
    EXPECT_GT(real.effects.passer_by_s, 0);
    EXPECT_GT(real.look_around.every_s, 0);
    EXPECT_NE(real.start_turn_deg, 0);
    EXPECT_THROW(sim_preset("harsh"), Error);
    // One hardship at a time taken back to the clean preset's, the others kept.
    for (const std::string& hardship : hardship_names())
        EXPECT_NO_THROW(real.without(hardship)) << hardship;
    const SimPreset global_shutter = real.without("rolling_shutter");
    EXPECT_EQ(global_shutter.effects.rolling_shutter_s, 0);
    EXPECT_EQ(global_shutter.camera.distortion.k1, real.camera.distortion.k1);
    EXPECT_EQ(global_shutter.look_around.every_s, real.look_around.every_s);
    EXPECT_EQ(real.without("start_turn").without("glances").start_turn_deg, 0);
    EXPECT_THROW(real.without("rain"), Error);
    // Only one hardship kept: the shutter's readout, and nothing else of the realistic preset.
    const SimPreset shutter_only = real.with_only({"rolling_shutter"});
    EXPECT_EQ(shutter_only.effects.rolling_shutter_s, real.effects.rolling_shutter_s);
    EXPECT_EQ(shutter_only.camera.distortion.k1, sim_preset("clean").camera.distortion.k1);
    EXPECT_EQ(shutter_only.start_turn_deg, 0);
    EXPECT_EQ(shutter_only.effects.hand_over_lens_s, 0);
    EXPECT_THROW(real.with_only({"rain"}), Error);
}

}  // namespace
}  // namespace blindnav::sim
