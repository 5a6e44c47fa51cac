// The eye height in adjustments (optimize/eye_height_cost.hpp, slam/eye_height.hpp): a camera's
// height over a floor point, relative to a shared height, so that it holds the scale along a route
// without a say in the map's overall scale.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/optimize/bundle_adjuster.hpp"
#include "core/optimize/eye_height_cost.hpp"
#include "core/optimize/se3_params.hpp"
#include "core/slam/eye_height.hpp"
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
