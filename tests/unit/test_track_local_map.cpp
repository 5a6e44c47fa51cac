// Tracking of the local map (slam/map_tracking.hpp) leaves out the points local mapping has just
// triangulated and not yet adjusted (MapPoint::provisional, LocalMapper::process). The map is the
// fixture's exact geometry.
#include <set>

#include <gtest/gtest.h>

#include "core/slam/map_tracking.hpp"
#include "tests/support/map_fixture.hpp"
#include "tests/support/slam_context_fixture.hpp"

namespace blindnav::slam {
namespace {

// A frame seen from keyframe 3's own place with its features: tracking the local map from a few
// seed matches finds many of the others, but never a provisional point. Run twice on the same
// map, without and with every other point marked.
struct LocalMapRun {
    std::set<data::PointId> matched, marked;
    int inliers = 0;
};

LocalMapRun track_with_marks(bool mark) {
    const SlamContext ctx = test::fixture_slam_context();
    data::Map map;
    test::build_fixture_map(map, 8, 600);
    const data::Keyframe& kf = *map.keyframe(map.keyframes_in_order()[3]);
    Frame frame;
    frame.features = kf.features();
    frame.world_to_camera = kf.world_to_camera();
    index_features(frame, ctx.width, ctx.height);
    frame.reset_matches();
    LocalMapRun run;
    std::size_t linked = 0;
    for (std::size_t i = 0; i < kf.points().size(); ++i) {
        if (kf.point(i) == data::kNone)
            continue;
        ++linked;
        if (linked % 5 == 0) {
            frame.points[i] = kf.point(i);  // the seeds
        } else if (linked % 2 == 0) {
            run.marked.insert(kf.point(i));
            map.point(kf.point(i))->set_provisional(mark);
        }
    }
    run.inliers = track_local_map(ctx, map, frame).inliers;
    for (data::PointId id : frame.points) {
        if (id != data::kNone)
            run.matched.insert(id);
    }
    return run;
}

TEST(TrackLocalMap, LeavesProvisionalPointsOut) {
    const LocalMapRun plain = track_with_marks(false), marked = track_with_marks(true);
    ASSERT_EQ(plain.marked, marked.marked);  // the same points (the fixture is deterministic)
    std::size_t found_unmarked = 0, found_marked = 0, kept = 0;
    for (data::PointId id : plain.matched)
        (plain.marked.count(id) ? found_marked : found_unmarked)++;
    ASSERT_GT(found_marked, 50u);  // unmarked, tracking finds them
    for (data::PointId id : marked.matched) {
        EXPECT_EQ(marked.marked.count(id), 0u) << "provisional point " << id << " tracked";
        kept += plain.matched.count(id);
    }
    // The other points are found as before.
    EXPECT_GT(static_cast<double>(kept), 0.95 * static_cast<double>(found_unmarked));
    EXPECT_GE(marked.inliers, 30);
}

}  // namespace
}  // namespace blindnav::slam
