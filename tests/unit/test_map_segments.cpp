// data::Map segments: merge_segment carries one segment into another's coordinates by a Sim(3):
// every view stays the same view (each point projects to the same pixel in each keyframe), points
// land where the Sim(3) puts them, retired keyframes follow with their relative pose rescaled,
// and the other segment is not touched. Expected values are computed here from the poses and
// the Sim(3) the test sets.
#include <random>

#include <gtest/gtest.h>

#include "core/common/sim3.hpp"
#include "core/data/map.hpp"
#include "tests/support/random_pose.hpp"

namespace blindnav {
namespace {

using test::random_pose;

feature::Features features(std::size_t n) {
    feature::Features f;
    for (std::size_t i = 0; i < n; ++i) {
        f.keypoints.emplace_back(10.f * static_cast<float>(i), 10.f, 31.f, 0.f, 0.f, 0);
        f.undistorted.emplace_back(10.0 * static_cast<double>(i), 10.0);
        f.descriptors.push_back({});
    }
    return f;
}

// `count` keyframes at random poses with `features_each` features: the first two in segment 0, the
// rest in segment 1.
std::vector<data::KeyframeId> add_keyframes(data::Map& map, std::mt19937_64& rng, int count,
                                            std::size_t features_each) {
    std::vector<data::KeyframeId> kfs;
    for (int k = 0; k < count; ++k) {
        data::Keyframe& kf = map.add_keyframe(static_cast<std::uint64_t>(k), Timestamp::from_ns(k * 1000LL),
                                              features(features_each), random_pose(rng), 640, 480);
        kf.set_segment(k < 2 ? 0 : 1);
        kfs.push_back(kf.id());
    }
    return kfs;
}

Eigen::Vector2d projected(const Eigen::Isometry3d& world_to_camera, const Eigen::Vector3d& p) {
    const Eigen::Vector3d c = world_to_camera * p;
    return c.head<2>() / c.z();
}

TEST(MapSegments, AMergedSegmentKeepsEveryViewAndTakesTheNewCoordinates) {
    std::mt19937_64 rng(11);
    data::Map map;
    // Segment 0: two keyframes sharing a point. Segment 1: three keyframes sharing two points.
    const std::vector<data::KeyframeId> kfs = add_keyframes(map, rng, 5, 2);
    std::normal_distribution<double> n(0, 3);
    const data::PointId p0 = map.add_point({n(rng), n(rng), n(rng)}, kfs[0]).id();
    map.associate(kfs[0], 0, p0);
    map.associate(kfs[1], 0, p0);
    std::vector<data::PointId> moving;
    for (std::size_t f = 0; f < 2; ++f) {
        const data::PointId p = map.add_point({n(rng), n(rng), n(rng)}, kfs[2]).id();
        for (int k = 2; k < 5; ++k)
            map.associate(kfs[static_cast<std::size_t>(k)], f, p);
        moving.push_back(p);
    }
    // A keyframe of segment 1 retired into another of it.
    const Eigen::Isometry3d retired_before = map.keyframe(kfs[3])->world_to_camera();
    map.retire_keyframe(kfs[3], kfs[4]);

    Sim3 s;
    s.scale = 2.5;
    s.rotation = random_pose(rng).linear();
    s.translation = {1, -2, 0.5};
    std::map<data::KeyframeId, Eigen::Isometry3d> before;
    for (data::KeyframeId id : map.keyframes_in_order())
        before[id] = map.keyframe(id)->world_to_camera();
    std::map<data::PointId, Eigen::Vector3d> positions;
    for (data::PointId p : map.point_ids())
        positions[p] = map.point(p)->position();

    map.merge_segment(1, 0, s);

    EXPECT_EQ(map.keyframes_in_order(1).size(), 0u);
    EXPECT_EQ(map.keyframes_in_order(0).size(), 4u);  // one of the five is retired
    EXPECT_LT((map.point(p0)->position() - positions[p0]).norm(), 1e-12);
    for (data::KeyframeId id : {kfs[0], kfs[1]})
        EXPECT_LT((map.keyframe(id)->world_to_camera().matrix() - before[id].matrix()).norm(), 1e-12);
    for (data::PointId p : moving)
        EXPECT_LT((map.point(p)->position() - s.apply(positions[p])).norm(), 1e-9);
    for (data::KeyframeId id : {kfs[2], kfs[4]}) {
        const Eigen::Isometry3d& now = map.keyframe(id)->world_to_camera();
        EXPECT_LT((now.linear() * now.linear().transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
        for (data::PointId p : moving) {
            EXPECT_LT((projected(now, map.point(p)->position()) - projected(before[id], positions[p])).norm(),
                      1e-9);
            // Depths take the new scale.
            EXPECT_NEAR((now * map.point(p)->position()).z(), s.scale * (before[id] * positions[p]).z(),
                        1e-9);
        }
        // The camera centre lands where the Sim(3) puts the old one.
        EXPECT_LT((map.keyframe(id)->centre() - s.apply(Eigen::Vector3d(before[id].inverse().translation())))
                      .norm(),
                  1e-9);
    }
    const auto retired = map.keyframe_pose(kfs[3]);
    ASSERT_TRUE(retired.has_value());
    EXPECT_LT(
        (retired->inverse().translation() - s.apply(Eigen::Vector3d(retired_before.inverse().translation())))
            .norm(),
        1e-9);
    EXPECT_LT((retired->linear() - retired_before.linear() * s.rotation.transpose()).norm(), 1e-9);
}

TEST(MapSegments, ErasingASegmentLeavesTheOtherWhole) {
    std::mt19937_64 rng(12);
    data::Map map;
    const std::vector<data::KeyframeId> kfs = add_keyframes(map, rng, 4, 1);
    const data::PointId a = map.add_point({0, 0, 5}, kfs[0]).id();
    map.associate(kfs[0], 0, a);
    map.associate(kfs[1], 0, a);
    const data::PointId b = map.add_point({0, 1, 5}, kfs[2]).id();
    map.associate(kfs[2], 0, b);
    map.associate(kfs[3], 0, b);
    map.erase_segment(1);
    EXPECT_EQ(map.keyframe_count(), 2u);
    EXPECT_NE(map.point(a), nullptr);
    EXPECT_EQ(map.point(b), nullptr);
    EXPECT_EQ(map.point(a)->observations().size(), 2u);
}

}  // namespace
}  // namespace blindnav
