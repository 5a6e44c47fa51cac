// data::Map::retire_keyframe / keyframe_pose: a culled keyframe keeps its place relative to the
// keyframe it was anchored to, through any later move of that keyframe and through chains of
// retirements. Expected poses are composed here from the poses the test set.
#include <random>

#include <gtest/gtest.h>

#include "core/data/map.hpp"
#include "tests/support/random_pose.hpp"

namespace blindnav {
namespace {

using test::random_pose;

data::KeyframeId add(data::Map& map, int k, const Eigen::Isometry3d& pose) {
    return map
        .add_keyframe(static_cast<std::uint64_t>(k), Timestamp::from_ns(k * 1'000'000LL), feature::Features{},
                      pose, 640, 480)
        .id();
}

void expect_near(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    EXPECT_LT((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), 1e-12) << a.matrix() << "\n vs\n"
                                                                      << b.matrix();
}

TEST(RetiredKeyframes, FollowTheirAnchorThroughMovesAndChains) {
    std::mt19937_64 rng(5);
    data::Map map;
    const Eigen::Isometry3d p0 = random_pose(rng), p1 = random_pose(rng), p2 = random_pose(rng);
    const data::KeyframeId k0 = add(map, 0, p0), k1 = add(map, 1, p1), k2 = add(map, 2, p2);

    map.retire_keyframe(k0, k1);
    EXPECT_EQ(map.keyframe(k0), nullptr);
    ASSERT_TRUE(map.keyframe_pose(k0));
    expect_near(*map.keyframe_pose(k0), p0);  // unchanged until the anchor moves

    // The anchor moves (an adjustment): the retired keyframe keeps its pose relative to it.
    const Eigen::Isometry3d p1_moved = random_pose(rng);
    map.keyframe(k1)->set_world_to_camera(p1_moved);
    const Eigen::Isometry3d k0_from_k1 = p0 * p1.inverse();
    expect_near(*map.keyframe_pose(k0), k0_from_k1 * p1_moved);

    // The anchor is retired in turn, to k2, which then moves: the chain holds both steps.
    map.retire_keyframe(k1, k2);
    const Eigen::Isometry3d p2_moved = random_pose(rng);
    map.keyframe(k2)->set_world_to_camera(p2_moved);
    const Eigen::Isometry3d k1_from_k2 = p1_moved * p2.inverse();
    expect_near(*map.keyframe_pose(k1), k1_from_k2 * p2_moved);
    const Eigen::Isometry3d k0_pose = *map.keyframe_pose(k0);
    expect_near(k0_pose, k0_from_k1 * k1_from_k2 * p2_moved);
    // Still a rigid motion.
    EXPECT_LT((k0_pose.linear() * k0_pose.linear().transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(k0_pose.linear().determinant(), 1.0, 1e-12);
    // A keyframe that exists is its own pose.
    expect_near(*map.keyframe_pose(k2), p2_moved);
}

TEST(RetiredKeyframes, WithoutAnAnchorThereIsNoPose) {
    std::mt19937_64 rng(6);
    data::Map map;
    const data::KeyframeId k0 = add(map, 0, random_pose(rng)), k1 = add(map, 1, random_pose(rng));
    const data::KeyframeId k2 = add(map, 2, random_pose(rng));
    map.erase_keyframe(k0);  // erased, not retired
    EXPECT_FALSE(map.keyframe_pose(k0));
    map.retire_keyframe(k1, k0);  // an anchor that is gone: erased without one
    EXPECT_EQ(map.keyframe(k1), nullptr);
    EXPECT_FALSE(map.keyframe_pose(k1));
    map.retire_keyframe(k2, k2);  // its own anchor: the same
    EXPECT_FALSE(map.keyframe_pose(k2));
    EXPECT_FALSE(map.keyframe_pose(data::kNone));
    EXPECT_EQ(map.keyframe_count(), 0u);
}

}  // namespace
}  // namespace blindnav
