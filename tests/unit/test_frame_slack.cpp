// slam::FrameSlack: the time the caller left the tracker between frames (a camera at its own pace),
// banked until spent, or none when frames are handed over as fast as the tracker takes them.
// Driven here by a clock the test sets.
#include <gtest/gtest.h>

#include "core/slam/frame_slack.hpp"

namespace blindnav {
namespace {

using Clock = slam::FrameSlack::Clock;
using std::chrono::milliseconds;

Timestamp at(double s) {
    return Timestamp::from_seconds(s);
}

// Frames stamped `interval_ms` apart, started on time and processed in `busy_ms` each.
class Camera {
  public:
    Camera(int interval_ms, int busy_ms) : interval_ms_(interval_ms), busy_ms_(busy_ms) {}
    void next(slam::FrameSlack& slack) {
        const Clock::time_point start = Clock::time_point{} + milliseconds(interval_ms_ * i_);
        slack.started(start, at(interval_ms_ * i_ / 1000.0));
        slack.finished(start + milliseconds(busy_ms_));
        ++i_;
    }
    // The frame's slack, asked between its start and end (as the tracker asks).
    bool next_has_slack(slam::FrameSlack& slack, double needed_s) {
        const Clock::time_point start = Clock::time_point{} + milliseconds(interval_ms_ * i_);
        slack.started(start, at(interval_ms_ * i_ / 1000.0));
        const bool out = slack.has_slack(needed_s);
        slack.finished(start + milliseconds(busy_ms_));
        ++i_;
        return out;
    }

  private:
    int interval_ms_, busy_ms_, i_ = 0;
};

TEST(FrameSlack, TenHertzLeavesAKeyframesCostEveryFrame) {
    // KITTI-like: 100 ms frames tracked in 30 ms leave 70 ms each; with this frame's 70 banked and
    // the next frame's 70 expected, 140 ms are covered, spent at every frame.
    slam::FrameSlack slack;
    Camera camera(100, 30);
    camera.next(slack);  // the first frame has nothing to measure from
    for (int i = 0; i < 5; ++i) {
        EXPECT_TRUE(camera.next_has_slack(slack, 0.130)) << "frame " << i;
        slack.spend();
        EXPECT_FALSE(camera.next_has_slack(slack, 0.150)) << "frame " << i;
        slack.spend();
    }
}

TEST(FrameSlack, ThirtyFpsBanksItOverAFewFrames) {
    // 33 ms frames tracked in 19 ms leave 14 ms each: a keyframe that holds the map 63 ms is
    // covered only once 4 frames have banked their wait (4 x 14 + the next frame's 14 = 70).
    slam::FrameSlack slack;
    Camera camera(33, 19);
    camera.next(slack);
    slack.spend();
    for (int n = 1; n <= 3; ++n)
        EXPECT_FALSE(camera.next_has_slack(slack, 0.063)) << n << " frames banked";
    EXPECT_TRUE(camera.next_has_slack(slack, 0.063)) << "4 frames banked";
    slack.spend();
    EXPECT_FALSE(camera.next_has_slack(slack, 0.063)) << "after spending";
}

TEST(FrameSlack, FramesHandedOverAsFastAsTakenLeaveNone) {
    slam::FrameSlack slack;
    Clock::time_point now{};
    // 30 fps stamps, each frame given 1 ms after the last one is done (an offline replay): a
    // frame that comes that soon has no slack, however much the 1 ms waits add up to.
    for (int i = 0; i < 50; ++i) {
        slack.started(now, at(i / 30.0));
        EXPECT_FALSE(slack.has_slack(0.0)) << "frame " << i;
        now += milliseconds(12);
        slack.finished(now);
        now += milliseconds(1);
    }
    EXPECT_GT(slack.banked_s(), 0.04);
}

TEST(FrameSlack, ALateFrameHasNoneWhateverWasBanked) {
    slam::FrameSlack slack;
    Camera camera(100, 10);
    for (int i = 0; i < 4; ++i)
        camera.next(slack);  // 270 ms banked
    const double share = slam::FrameSlack::kMinShare;
    const Clock::time_point last_end = Clock::time_point{} + milliseconds(310);
    // The next frame (stamp 0.4 s) given less than kMinShare of its interval after the last one.
    const auto soon =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(0.5 * share * 0.1));
    slack.started(last_end + soon, at(0.4));
    EXPECT_GT(slack.banked_s(), 0.25);
    EXPECT_FALSE(slack.has_slack(0.0));
    slack.finished(last_end + soon + milliseconds(10));
    // And one given more than kMinShare after it has.
    const auto later =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.5 * share * 0.1));
    slack.started(last_end + soon + milliseconds(10) + later, at(0.5));
    EXPECT_TRUE(slack.has_slack(0.0));
}

TEST(FrameSlack, StampsThatDoNotAdvanceOrAnUnfinishedFrameBankNothing) {
    slam::FrameSlack slack;
    const Clock::time_point t0{};
    slack.started(t0, at(1.0));
    slack.finished(t0);
    slack.started(t0 + milliseconds(500), at(1.0));  // the same stamp, long after
    EXPECT_FALSE(slack.has_slack(0.0));
    slack.finished(t0 + milliseconds(500));
    slack.started(t0 + milliseconds(900), at(0.5));  // a stamp going back
    EXPECT_FALSE(slack.has_slack(0.0));
    // Started again without finishing the last frame: nothing to measure from.
    slack.started(t0 + milliseconds(2000), at(2.0));
    EXPECT_FALSE(slack.has_slack(0.0));
    EXPECT_EQ(slack.banked_s(), 0.0);
}

}  // namespace
}  // namespace blindnav
