// Record-mode SLAM on worlds the project did not make (../shared/data/foreign: walks rendered by an
// independent renderer, exact ground truth; skipped with a message when absent), and its recovery
// from a hand over the lens: quick, safe initialization, a new map segment when tracking is lost
// for good, and the merge that joins it to the route. Sequential mapping, for repeatable figures;
// the same bars at the camera's rate are measured with `blindnav eval sequences --real-time`
// (docs/measurements.md).
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/camera/camera_settings.hpp"
#include "core/eval/trajectory_error.hpp"
#include "core/io/image_sequence.hpp"
#include "core/io/trajectory_io.hpp"
#include "core/slam/recorder.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav {
namespace {

struct Walk {
    std::vector<std::pair<double, cv::Mat>> images;
    io::Trajectory truth;
    camera::CameraSettings settings;
    double length_m = 0;
    std::size_t walking_from = 0;  // the first frame 5 cm from the start (the walker stands first)
};

Walk load_walk(const std::filesystem::path& dir) {
    Walk w;
    w.settings = camera::load_camera_settings((dir / "camera.yaml").string());
    w.truth = io::read_trajectory((dir / "groundtruth.txt").string(), io::TrajectoryFormat::tum);
    auto seq = io::open_image_sequence(dir.string(), {.fps = w.settings.fps});
    while (auto img = seq->next())
        w.images.emplace_back(img->t, img->grey);
    const Eigen::Vector3d start = w.truth.front().camera_to_world.translation();
    for (std::size_t i = 1; i < w.truth.size(); ++i) {
        w.length_m +=
            (w.truth[i].camera_to_world.translation() - w.truth[i - 1].camera_to_world.translation()).norm();
        if (w.walking_from == 0 && (w.truth[i].camera_to_world.translation() - start).norm() > 0.05)
            w.walking_from = i;
    }
    return w;
}

struct Outcome {
    std::size_t frames = 0, posed = 0, dark_posed = 0, after_init = 0, posed_after_init = 0;
    long first_ok = -1;
    double ate_share = 1;  // of the walked length
    slam::SegmentReport segments;
};

// Records the walk; frames [dark_from, dark_to) are black (a hand over the lens) and left out
// of the counts, but a pose given to one is counted.
Outcome record(const Walk& w, std::size_t dark_from = 0, std::size_t dark_to = 0) {
    slam::Recorder rec(w.settings, {.sequential = true});
    const cv::Mat black = cv::Mat::zeros(w.images.front().second.size(), CV_8U);
    auto dark = [&](std::size_t i) { return i >= dark_from && i < dark_to; };
    for (std::size_t i = 0; i < w.images.size(); ++i)
        rec.process(dark(i) ? black : w.images[i].second, Timestamp::from_seconds(w.images[i].first));
    rec.finish();
    Outcome o;
    for (const slam::FrameRecord& f : rec.frames()) {
        const bool ok = f.state == slam::TrackingState::ok;
        if (dark(f.index)) {
            o.dark_posed += ok;
            continue;
        }
        ++o.frames;
        o.posed += ok;
        if (o.first_ok < 0 && ok && !f.backfilled)
            o.first_ok = static_cast<long>(f.index);
        if (o.first_ok >= 0) {
            ++o.after_init;
            o.posed_after_init += ok;
        }
    }
    io::Trajectory estimate;
    for (const auto& [stamp, pose] : rec.trajectory())
        estimate.push_back({stamp.seconds(), pose});
    if (estimate.size() >= 3)
        o.ate_share = eval::absolute_trajectory_error(w.truth, estimate, {}).stats.rmse / w.length_m;
    o.segments = rec.segments();
    return o;
}

class ForeignWalk : public ::testing::TestWithParam<const char*> {};

// Issue 31's bars, sequential: a pose for at least 95 % of the frames, the map within 1 s of the
// walker setting off, at least 98 % posed after it, ATE at most 0.3 % of the walk. Before
// (2026-12-24, at the camera's rate): outdoor_straight never initialized, outdoor_zigzag at frame
// 166 keeping 80 of 480, outdoor_U 0-256 of 337, indoor_square at frame 46.
TEST_P(ForeignWalk, InitializesWithinASecondOfWalkingAndKeepsItsPose) {
    const auto dir = test::shared_path(std::string("data/foreign/") + GetParam());
    if (dir.empty())
        GTEST_SKIP() << "../shared/data/foreign is absent: foreign-world check skipped";
    const Walk w = load_walk(dir);
    const Outcome o = record(w);
    std::cerr << GetParam() << ": " << o.posed << "/" << o.frames << " posed, map at frame " << o.first_ok
              << " (walking from " << w.walking_from << "), ATE " << 100 * o.ate_share << " %\n";
    EXPECT_GE(static_cast<double>(o.posed), 0.95 * static_cast<double>(o.frames));
    ASSERT_GE(o.first_ok, 0);
    EXPECT_LE(static_cast<double>(o.first_ok), static_cast<double>(w.walking_from) + w.settings.fps);
    EXPECT_GE(static_cast<double>(o.posed_after_init), 0.98 * static_cast<double>(o.after_init));
    EXPECT_LE(o.ate_share, 0.003);
}

INSTANTIATE_TEST_SUITE_P(Walks, ForeignWalk,
                         ::testing::Values("outdoor_straight", "outdoor_zigzag", "outdoor_U",
                                           "indoor_square"));

void expect_one_map(const Outcome& o, const char* what) {
    std::cerr << what << ": " << o.posed << "/" << o.frames << " posed, segments started "
              << o.segments.started << ", merged " << o.segments.merged << ", dropped " << o.segments.dropped
              << ", ATE " << 100 * o.ate_share << " %\n";
    EXPECT_EQ(o.dark_posed, 0u) << "a black frame got a pose";
    EXPECT_EQ(o.segments.dropped, 0) << "part of the walk was left out of the map";
    EXPECT_EQ(o.segments.unjoined, 0) << "part of the walk was mapped apart, never joined";
    EXPECT_GE(static_cast<double>(o.posed), 0.95 * static_cast<double>(o.frames));
    EXPECT_LE(o.ate_share, 0.003);
}

// A 2 s blackout half way round the square, across a corner: the view after it shares nothing
// with the one before, so relocalization fails for a second and a new segment is started; it is
// merged once its keyframes see a place the route mapped. Without the merge it would be dropped at
// the end (the frames after the blackout unposed).
TEST(ForeignWalkBlackout, ANewSegmentAfterACornerIsMergedIntoTheRoute) {
    const auto dir = test::shared_path("data/foreign/indoor_square");
    if (dir.empty())
        GTEST_SKIP() << "../shared/data/foreign is absent: foreign-world check skipped";
    const Walk w = load_walk(dir);
    const std::size_t from = w.images.size() / 2, to = from + static_cast<std::size_t>(2 * w.settings.fps);
    const Outcome o = record(w, from, to);
    expect_one_map(o, "2 s blackout at a corner");
    EXPECT_GE(o.segments.started, 2);
    EXPECT_GE(o.segments.merged, 1);
}

// A 4 s blackout on a straight walk (5 m walked in the dark): the walk goes on in one map, by
// relocalization or by a merge.
TEST(ForeignWalkBlackout, AStraightWalkGoesOnInOneMapAfterFourSecondsDark) {
    const auto dir = test::shared_path("data/foreign/outdoor_straight");
    if (dir.empty())
        GTEST_SKIP() << "../shared/data/foreign is absent: foreign-world check skipped";
    const Walk w = load_walk(dir);
    const std::size_t from = w.images.size() * 3 / 10,
                      to = from + static_cast<std::size_t>(4 * w.settings.fps);
    expect_one_map(record(w, from, to), "4 s blackout on a straight walk");
}

}  // namespace
}  // namespace blindnav
