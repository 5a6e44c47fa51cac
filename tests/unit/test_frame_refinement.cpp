// The end-of-recording frame refinement (slam/frame_refinement.hpp). The expected poses are the
// fixture's exact geometry: sightings are the exact projections of its points from a pose set here.
#include <set>

#include <gtest/gtest.h>

#include "core/slam/frame_refinement.hpp"
#include "core/slam/map_tracking.hpp"  // pixel_in_image
#include "tests/support/map_fixture.hpp"
#include "tests/support/slam_context_fixture.hpp"

namespace blindnav::slam {
namespace {

// A pose between the fixture's keyframes 2 and 3 (they are 0.3 m apart along +z).
Eigen::Isometry3d between_keyframes() {
    Eigen::Isometry3d camera_to_world = Eigen::Isometry3d::Identity();
    camera_to_world.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()).toRotationMatrix();
    camera_to_world.translation() = Eigen::Vector3d(0.025, 0.01, 0.75);
    return camera_to_world.inverse();
}

// Every map point in front of `world_to_camera` and inside the image, seen exactly.
std::vector<PointSighting> exact_sightings(const SlamContext& ctx, const data::Map& map,
                                           const Eigen::Isometry3d& world_to_camera) {
    std::vector<PointSighting> out;
    std::set<data::PointId> seen;
    for (data::KeyframeId kf : map.keyframes_in_order()) {
        for (data::PointId id : map.keyframe(kf)->points()) {
            const data::MapPoint* p = map.point(id);
            if (p == nullptr || !seen.insert(id).second)
                continue;
            if (const auto px = pixel_in_image(ctx, world_to_camera, p->position()))
                out.push_back({id, static_cast<float>(px->x()), static_cast<float>(px->y()), 0});
        }
    }
    return out;
}

// The fixture map and a frame between its keyframes 2 and 3 that sees its points exactly.
struct SeenFrame {
    data::Map map;
    SlamContext ctx = test::fixture_slam_context();
    Eigen::Isometry3d truth = between_keyframes();
    std::vector<PointSighting> sightings;

    SeenFrame() {
        test::build_fixture_map(map, 8, 600);
        sightings = exact_sightings(ctx, map, truth);
    }
};

double position_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return (a.inverse().translation() - b.inverse().translation()).norm();
}

double angle_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle();
}

TEST(FrameRefinement, SolvesThePoseAgainstThePointsWhereTheyAreNow) {
    SeenFrame f;
    auto& [map, ctx, truth, sightings] = f;
    ASSERT_GT(sightings.size(), 100u);

    // Started 6 cm and 3 degrees off, as a stale relative pose would put it.
    Eigen::Isometry3d start = truth;
    start.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, 2, 0).normalized()) * start.linear();
    start.translation() += Eigen::Vector3d(0.04, -0.02, 0.04);
    const auto refined = refine_frame_pose(ctx, map, sightings, start, 30);
    ASSERT_TRUE(refined);
    EXPECT_LT(position_error(*refined, truth), 1e-4);
    EXPECT_LT(angle_error(*refined, truth), 1e-5);
    EXPECT_NEAR(refined->linear().determinant(), 1.0, 1e-9);  // still a rotation

    // The map moves (a correction after the frame was tracked): the pose follows its points.
    Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
    moved.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix();
    moved.translation() = Eigen::Vector3d(0.3, 0, -0.2);
    for (const PointSighting& s : sightings) {
        data::MapPoint* p = map.point(s.point);
        p->set_position(moved * p->position());
    }
    const auto followed = refine_frame_pose(ctx, map, sightings, truth, 30);
    ASSERT_TRUE(followed);
    const Eigen::Isometry3d expected = truth * moved.inverse();
    EXPECT_LT(position_error(*followed, expected), 1e-4);
    EXPECT_LT(angle_error(*followed, expected), 1e-5);
}

TEST(FrameRefinement, KeepsNothingWhenTooFewOfItsPointsAreLeft) {
    SeenFrame f;
    auto& [map, ctx, truth, sightings] = f;
    ASSERT_GT(sightings.size(), 100u);
    // All but 20 of its points culled: below the 30 asked for.
    for (std::size_t i = 20; i < sightings.size(); ++i)
        map.erase_point(sightings[i].point);
    EXPECT_FALSE(refine_frame_pose(ctx, map, sightings, truth, 30));
    EXPECT_TRUE(refine_frame_pose(ctx, map, sightings, truth, 15));
}

}  // namespace
}  // namespace blindnav::slam
