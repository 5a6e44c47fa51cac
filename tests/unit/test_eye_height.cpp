// The eye height in adjustments (optimize/eye_height_cost.hpp, slam/eye_height.hpp): a camera's
// height over a floor point, relative to a shared height, so that it holds the scale along a route
// without a say in the map's overall scale.

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "core/optimize/bundle_adjuster.hpp"
#include "core/optimize/eye_height_cost.hpp"
#include "core/optimize/se3_params.hpp"
#include "core/slam/eye_height.hpp"
#include "core/slam/local_eye_height.hpp"
#include "core/slam/map_maintenance.hpp"
#include "tests/support/corridor_map.hpp"
#include "tests/support/random_pose.hpp"
#include "tests/support/slam_context_fixture.hpp"

namespace blindnav {
namespace {

double height_residual(const Eigen::Isometry3d& world_to_camera, const Eigen::Vector3d& point,
                       const Eigen::Vector3d& up, double height, double sigma) {
    const optimize::EyeHeightCost cost(up, sigma);
    const std::array<double, 6> camera = optimize::to_params(world_to_camera);
    double r = 0;
    cost(camera.data(), point.data(), &height, &r);
    return r;
}

TEST(EyeHeightCost, IsTheCameraHeightOverThePointAgainstTheSharedOneInSigmas) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 50; ++i) {
        const Eigen::Isometry3d camera_to_world = test::random_pose(rng);
        const Eigen::Vector3d up = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
        const Eigen::Vector3d centre = camera_to_world.translation();
        // A point 1.5 below the camera along `up`, moved anywhere across it.
        Eigen::Vector3d across = Eigen::Vector3d(u(rng), u(rng), u(rng));
        across -= across.dot(up) * up;
        const Eigen::Vector3d point = centre - 1.5 * up + across;
        const Eigen::Isometry3d world_to_camera = camera_to_world.inverse();
        EXPECT_NEAR(height_residual(world_to_camera, point, up, 1.5, 0.02), 0.0, 1e-9);
        // 1.5 over the point against a shared 1.6: 1/16 short, in sigmas of 2 %.
        EXPECT_NEAR(height_residual(world_to_camera, point, up, 1.6, 0.02), (1.5 / 1.6 - 1) / 0.02, 1e-9);
        // The same scene in another scale gives the same residual: it does not pull on the scale.
        const double s = 0.1 + 3 * std::abs(u(rng));
        Eigen::Isometry3d scaled = world_to_camera;
        scaled.translation() *= s;
        EXPECT_NEAR(height_residual(scaled, s * point, up, s * 1.6, 0.02),
                    height_residual(world_to_camera, point, up, 1.6, 0.02), 1e-9);
    }
}

// A walk along +z at eye height 1.6 over a floor at y = 0 (y down, as the camera's), in two halves that share
// no point, so that reprojections alone leave each half's scale where it starts. The second half starts 0.7
// times too small about the place where the halves meet.
struct TwoHalves {
    optimize::BaProblem problem;
    std::vector<Eigen::Vector3d> truth;
    std::size_t first_of_second_half = 0;

    TwoHalves() {
        const camera::PinholeCamera cam = camera();
        std::mt19937_64 rng(5);
        std::uniform_real_distribution<double> across(-1.5, 1.5), ahead(2.5, 6), height(0, 2.5);
        const int cameras = 40;
        for (int k = 0; k < cameras; ++k) {
            optimize::BaCamera c;
            c.world_to_camera = Eigen::Isometry3d::Identity();
            c.world_to_camera.translation() = -truth_centre(static_cast<std::size_t>(k));
            c.fixed = k == 0;
            problem.cameras.push_back(c);
        }
        first_of_second_half = cameras / 2;
        // Each camera sees points 2.5-6 m ahead: floor, and walls at x = +-1.5; of its own half only.
        for (int k = 0; k < cameras; ++k) {
            const bool second = k >= static_cast<int>(first_of_second_half);
            const double z0 = 0.3 * k;
            for (int i = 0; i < 40; ++i) {
                const bool floor = i % 2 == 0;
                const Eigen::Vector3d p =
                    floor ? Eigen::Vector3d(across(rng), 0, z0 + ahead(rng))
                          : Eigen::Vector3d(i % 4 == 1 ? 1.5 : -1.5, -height(rng), z0 + ahead(rng));
                const std::size_t index = truth.size();
                truth.push_back(p);
                for (int j = 0; j < cameras; ++j) {
                    if ((j >= static_cast<int>(first_of_second_half)) != second)
                        continue;
                    const Eigen::Vector3d pc =
                        problem.cameras[static_cast<std::size_t>(j)].world_to_camera * p;
                    if (pc.z() < 1 || !cam.in_image(cam.project(pc)))
                        continue;
                    problem.observations.push_back(
                        {.camera = static_cast<std::size_t>(j), .point = index, .pixel = cam.project(pc)});
                }
            }
        }
        // Start: the second half 0.7 times too small about where it begins.
        const Eigen::Vector3d centre = truth_centre(first_of_second_half);
        problem.points = truth;
        for (std::size_t k = first_of_second_half; k < problem.cameras.size(); ++k) {
            Eigen::Isometry3d camera_to_world = problem.cameras[k].world_to_camera.inverse();
            camera_to_world.translation() = centre + 0.7 * (camera_to_world.translation() - centre);
            problem.cameras[k].world_to_camera = camera_to_world.inverse();
        }
        for (const optimize::BaObservation& o : problem.observations) {
            if (o.camera >= first_of_second_half)
                problem.points[o.point] = centre + 0.7 * (truth[o.point] - centre);
        }
    }

    static camera::PinholeCamera camera() { return {525, 525, 320, 240, 640, 480}; }

    // Each camera held over the floor points of its half within 0.6 m of it across "up" (seen by
    // the cameras 2.5-6 m behind it).
    void add_floor_terms() {
        optimize::BaFloor floor{.up = -Eigen::Vector3d::UnitY(), .height = 1.6, .sigma = 0.02, .terms = {}};
        for (std::size_t k = 0; k < problem.cameras.size(); ++k) {
            std::vector<std::size_t> beneath;
            for (const optimize::BaObservation& o : problem.observations) {
                const bool same_half = (o.camera >= first_of_second_half) == (k >= first_of_second_half);
                const Eigen::Vector3d& p = truth[o.point];
                const Eigen::Vector3d c = truth_centre(k);
                if (same_half && p.y() == 0 && std::hypot(p.x() - c.x(), p.z() - c.z()) < 0.6)
                    beneath.push_back(o.point);
            }
            std::sort(beneath.begin(), beneath.end());
            beneath.erase(std::unique(beneath.begin(), beneath.end()), beneath.end());
            for (std::size_t p : beneath)
                floor.terms.push_back(
                    {.camera = k, .point = p, .share = 1.0 / static_cast<double>(beneath.size())});
        }
        problem.floor = floor;
    }

    static Eigen::Vector3d truth_centre(std::size_t k) { return {0, -1.6, 0.3 * static_cast<double>(k)}; }

    Eigen::Vector3d centre(std::size_t k) const {
        return problem.cameras[k].world_to_camera.inverse().translation();
    }

    // Metres per unit of the solution, by the first half's walk (the adjustment fixes one camera,
    // not the scale).
    double metres_per_unit() const {
        return (truth_centre(first_of_second_half - 1) - truth_centre(0)).norm() /
               (centre(first_of_second_half - 1) - centre(0)).norm();
    }

    // The length of the second half's walk over the first's, in the solution, against the truth's.
    double scale_of_second_half() const {
        const double first = (centre(first_of_second_half - 1) - centre(0)).norm();
        const double second = (centre(problem.cameras.size() - 1) - centre(first_of_second_half)).norm();
        const double first_truth = (truth_centre(first_of_second_half - 1) - truth_centre(0)).norm();
        const double second_truth =
            (truth_centre(problem.cameras.size() - 1) - truth_centre(first_of_second_half)).norm();
        return (second / first) / (second_truth / first_truth);
    }
};

TEST(EyeHeightAdjustment, HoldsTheScaleWhereReprojectionsLeaveItFree) {
    TwoHalves alone;
    ASSERT_GT(alone.problem.observations.size(), 500u);
    ASSERT_TRUE(optimize::bundle_adjust(TwoHalves::camera(), alone.problem, {.iterations = 50}));
    EXPECT_NEAR(alone.scale_of_second_half(), 0.7, 0.02);  // nothing ties the halves' scales

    TwoHalves held;
    held.add_floor_terms();
    ASSERT_GT(held.problem.floor->terms.size(), 100u);
    ASSERT_TRUE(optimize::bundle_adjust(TwoHalves::camera(), held.problem, {.iterations = 50}));
    EXPECT_NEAR(held.scale_of_second_half(), 1.0, 0.01);
    // The height is solved with the map, in its scale.
    EXPECT_NEAR(held.problem.floor->height * held.metres_per_unit(), 1.6, 0.02);
}

TEST(EyeHeightAdjustment, APriorOnTheHeightHoldsAWindowWhoseFixedKeyframesSeeNoFloor) {
    // A local adjustment: the first half's keyframes are fixed and have no floor in the window, the
    // second half (the window) jumped to 0.7. Its own terms only say that its keyframes share one
    // height, which a jumped window does; the prior on that height (the route's before the window)
    // is what pulls it back.
    for (const double prior_sigma : {0.0, 0.01}) {
        TwoHalves window;
        for (std::size_t k = 0; k < window.first_of_second_half; ++k)
            window.problem.cameras[k].fixed = true;
        window.add_floor_terms();
        std::erase_if(window.problem.floor->terms,
                      [&](const optimize::BaHeight& h) { return h.camera < window.first_of_second_half; });
        window.problem.floor->prior_sigma = prior_sigma;
        ASSERT_GT(window.problem.floor->terms.size(), 50u);
        ASSERT_TRUE(optimize::bundle_adjust(TwoHalves::camera(), window.problem, {.iterations = 50}));
        if (prior_sigma == 0) {
            EXPECT_NEAR(window.scale_of_second_half(), 0.7, 0.02);
            EXPECT_NEAR(window.problem.floor->height, 0.7 * 1.6, 0.03);
        } else {
            EXPECT_NEAR(window.scale_of_second_half(), 1.0, 0.02);
            EXPECT_NEAR(window.problem.floor->height, 1.6, 0.03);
        }
    }
}

TEST(LocalEyeHeight, HoldsAWindowAfterAJumpAtTheHeightTheRouteHadBeforeIt) {
    // The L corridor mapped 0.64 times too small from half way: a local window past the jump, its
    // neighbours before it fixed, held at the height of the route before the jump.
    const std::vector<Eigen::Vector2d> path{{0, 0}, {0, 9}, {-9, 9}};
    const test::Corridor corridor({.path = path,
                                   .floor_points = 1500,
                                   .wall_points = 8000,
                                   .second_half_scale = 0.64,
                                   .keyframes_see_ahead = true});
    const data::Map& map = corridor.map();
    const double half = corridor.length() / 2;
    std::set<data::KeyframeId> window;
    for (std::size_t k = 0; k < corridor.keyframes().size(); ++k) {
        const double s = corridor.arc_length_of(k);
        if (s > half + 1.5 && s < half + 4.5)
            window.insert(corridor.keyframes()[k]);
    }
    const double before = test::kEyeHeight / test::Corridor::true_scale();  // map units
    const Eigen::Vector3d up = (test::world_to_map().rotation * Eigen::Vector3d::UnitY()).normalized();

    slam::LocalEyeHeight held({.sigma = 0.02, .prior_sigma = 0.01});
    held.start(0, {.up = up, .height = before}, corridor.keyframes().size());
    // The floor beneath the window was mapped from behind it: the window's own keyframes, which
    // look 2.7-6 m ahead, see none of it.
    const slam::PreparedBundle alone =
        slam::prepare_bundle(test::fixture_slam_context(), map, window, corridor.keyframes().front());
    const std::vector<data::PointId> beneath = held.floor_beneath(map, window, 0);
    ASSERT_GT(beneath.size(), 3 * window.size());
    std::size_t new_points = 0, on_floor = 0;
    for (data::PointId p : beneath) {
        on_floor += corridor.is_floor(p);  // the rest: the foot of the walls, 1 m to the side
        new_points += std::find(alone.points.begin(), alone.points.end(), p) == alone.points.end();
    }
    EXPECT_GT(on_floor, 0.8 * static_cast<double>(beneath.size()));
    EXPECT_GT(new_points, beneath.size() / 2);
    slam::PreparedBundle fresh = slam::prepare_bundle(test::fixture_slam_context(), map, window,
                                                      corridor.keyframes().front(), beneath);
    ASSERT_TRUE(held.add_terms(map, fresh, 0));
    ASSERT_TRUE(fresh.problem.floor.has_value());
    const optimize::BaFloor& floor = *fresh.problem.floor;
    EXPECT_DOUBLE_EQ(floor.height, before);
    EXPECT_DOUBLE_EQ(floor.prior_sigma, 0.01);
    // Every window keyframe is held, over its own (jumped) floor: found although it lies at 0.64
    // of the height expected.
    std::set<std::size_t> cameras_held;
    for (const optimize::BaHeight& h : floor.terms) {
        const Eigen::Vector3d centre =
            fresh.problem.cameras[h.camera].world_to_camera.inverse().translation();
        if (window.count(fresh.cameras[h.camera]) == 0)
            continue;
        cameras_held.insert(h.camera);
        EXPECT_TRUE(corridor.is_floor(fresh.points[h.point]) ||
                    std::abs(floor.up.dot(centre - fresh.problem.points[h.point]) / (0.64 * before) - 1) <
                        0.05);
    }
    EXPECT_GE(cameras_held.size(), window.size() - 1);
    // Solved heights join the running ones: the next window is held at the median of the last five.
    fresh.problem.floor->height = 0.9 * before;
    held.solved(0, fresh);
    held.solved(0, fresh);
    EXPECT_DOUBLE_EQ(held.height(0), 0.9 * before);
    fresh.problem.floor->height = 0.8 * before;
    for (int i = 0; i < 3; ++i)
        held.solved(0, fresh);
    EXPECT_DOUBLE_EQ(held.height(0), 0.8 * before);
}

TEST(LocalEyeHeight, FitsTheSegmentsFloorOnceItHasEnoughKeyframes) {
    const test::Corridor corridor(
        {.path = {{0, 0}, {0, 12}}, .floor_points = 1500, .keyframes_see_ahead = true});
    const data::Map& map = corridor.map();
    std::set<data::KeyframeId> window(corridor.keyframes().end() - 8, corridor.keyframes().end());
    slam::LocalEyeHeight few({.min_keyframes = static_cast<int>(corridor.keyframes().size()) + 1});
    EXPECT_TRUE(few.floor_beneath(corridor.map(), window, 0).empty());
    slam::PreparedBundle bundle =
        slam::prepare_bundle(test::fixture_slam_context(), map, window, corridor.keyframes().front());
    EXPECT_FALSE(few.add_terms(map, bundle, 0));
    EXPECT_FALSE(bundle.problem.floor.has_value());
    EXPECT_EQ(few.height(0), 0);

    slam::LocalEyeHeight held;
    bundle = slam::prepare_bundle(test::fixture_slam_context(), map, window, corridor.keyframes().front(),
                                  held.floor_beneath(map, window, 0));
    ASSERT_TRUE(held.add_terms(map, bundle, 0));
    EXPECT_EQ(held.stats().floor_fits, 1);
    const Eigen::Vector3d up = (test::world_to_map().rotation * Eigen::Vector3d::UnitY()).normalized();
    EXPECT_GT(bundle.problem.floor->up.dot(up), std::cos(1.0 * M_PI / 180));
    EXPECT_NEAR(held.height(0) * test::Corridor::true_scale(), test::kEyeHeight, 0.03 * test::kEyeHeight);
    // Not fitted again until the segment has grown.
    slam::PreparedBundle again =
        slam::prepare_bundle(test::fixture_slam_context(), map, window, corridor.keyframes().front(),
                             held.floor_beneath(map, window, 0));
    ASSERT_TRUE(held.add_terms(map, again, 0));
    EXPECT_EQ(held.stats().floor_fits, 1);
}

TEST(LocalEyeHeight, HoldsNoFloorBeforeTheSegmentHasWalkedFourEyeHeights) {
    // 5 m walked is 3.1 eye heights: the floor is not taken yet (a map made standing or turning
    // on the spot has no path to tell "up" by); 8 m is 5.
    for (const double length : {5.0, 8.0}) {
        const test::Corridor corridor(
            {.path = {{0, 0}, {0, length}}, .floor_points = 1500, .keyframes_see_ahead = true});
        std::set<data::KeyframeId> window(corridor.keyframes().end() - 8, corridor.keyframes().end());
        slam::LocalEyeHeight held;
        const bool has_floor = !held.floor_beneath(corridor.map(), window, 0).empty();
        EXPECT_EQ(has_floor, length > 6.4) << length << " m";
        EXPECT_EQ(held.height(0) > 0, length > 6.4) << length << " m";
        EXPECT_EQ(held.stats().floor_fits, 1);
    }
}

TEST(EyeHeightTerms, FollowTheFloorBeneathEachKeyframeThroughAJumpOfTheScale) {
    // An L corridor whose second half is mapped 0.64 times too small (everything past half way
    // shrinks about the half-way point, as after a fast turn): the floor under each keyframe is
    // looked for near the height of the keyframes before it, so the jump does not lose it.
    const std::vector<Eigen::Vector2d> path{{0, 0}, {0, 9}, {-9, 9}};
    for (const double jump : {1.0, 0.64}) {
        const test::Corridor corridor({.path = path,
                                       .floor_points = 1500,
                                       .wall_points = 8000,
                                       .second_half_scale = jump,
                                       .keyframes_see_ahead = true});
        const data::Map& map = corridor.map();
        std::optional<slam::PreparedBundle> bundle =
            slam::prepare_global_bundle(test::fixture_slam_context(), map);
        ASSERT_TRUE(bundle.has_value());
        const slam::EyeHeightTerms added = slam::add_eye_height_terms(map, *bundle, -1);
        ASSERT_TRUE(bundle->problem.floor.has_value());
        const optimize::BaFloor& floor = *bundle->problem.floor;
        EXPECT_EQ(added.terms, static_cast<int>(floor.terms.size()));

        // The true height of the camera in map units where a keyframe stands.
        const double half = corridor.length() / 2;
        auto true_height = [&](double s) {
            return test::kEyeHeight / test::Corridor::true_scale() * (s > half ? jump : 1.0);
        };
        std::vector<int> terms_of(bundle->cameras.size(), 0);
        int on_floor = 0;
        for (const optimize::BaHeight& h : floor.terms) {
            on_floor += corridor.is_floor(bundle->points[h.point]);
            ++terms_of[h.camera];
        }
        // The rest are the foot of the walls, at the floor's height too (checked below).
        EXPECT_GT(on_floor, 0.9 * static_cast<double>(floor.terms.size()));
        // Every keyframe with floor mapped beneath it (from 3 m on: the floor is seen from 2.7 m
        // ahead) is held, away from the jump itself, over points at its own floor's height (within
        // the band of heights the floor is taken from).
        int expected = 0, held = 0;
        for (std::size_t k = 0; k < corridor.keyframes().size(); ++k) {
            const double s = corridor.arc_length_of(k);
            if (s < 3.5 || std::abs(s - half) < 1.5)
                continue;
            ++expected;
            const auto camera =
                std::find(bundle->cameras.begin(), bundle->cameras.end(), corridor.keyframes()[k]);
            ASSERT_NE(camera, bundle->cameras.end());
            const std::size_t c = static_cast<std::size_t>(camera - bundle->cameras.begin());
            if (terms_of[c] == 0)
                continue;
            ++held;
            const Eigen::Vector3d centre = map.keyframe(corridor.keyframes()[k])->centre();
            for (const optimize::BaHeight& h : floor.terms) {
                if (h.camera != c)
                    continue;
                EXPECT_NEAR(floor.up.dot(centre - bundle->problem.points[h.point]) / true_height(s), 1.0,
                            0.05)
                    << "keyframe at " << s << " m, jump " << jump;
            }
        }
        EXPECT_GE(held, 0.9 * expected) << "jump " << jump;
        EXPECT_GT(expected, 40);
    }
}

}  // namespace
}  // namespace blindnav
