// slam::FrameSlack: whether the caller waited for frames (a camera at its own pace) or hands them
// over as fast as the tracker takes them. Driven here by a clock the test sets.
#include <gtest/gtest.h>

#include "core/slam/frame_slack.hpp"

namespace blindnav {
namespace {

using Clock = slam::FrameSlack::Clock;
using std::chrono::milliseconds;

Timestamp at(double s) {
    return Timestamp::from_seconds(s);
}

TEST(FrameSlack, ACameraAtItsPaceLeavesSlack) {
    slam::FrameSlack slack;
    const Clock::time_point t0{};
    // 10 Hz frames, each processed in 30 ms: the tracker then waits 70 ms for the next.
    for (int i = 0; i < 5; ++i) {
        const Clock::time_point start = t0 + milliseconds(100 * i);
        slack.started(start, at(0.1 * i));
        EXPECT_EQ(slack.has_slack(), i > 0) << "frame " << i;
        slack.finished(start + milliseconds(30));
    }
}

TEST(FrameSlack, FramesHandedOverAsFastAsTakenLeaveNone) {
    slam::FrameSlack slack;
    Clock::time_point now{};
    // 30 fps stamps, each frame given 1 ms after the last one is done (an offline replay).
    for (int i = 0; i < 5; ++i) {
        slack.started(now, at(i / 30.0));
        EXPECT_FALSE(slack.has_slack()) << "frame " << i;
        now += milliseconds(12);
        slack.finished(now);
        now += milliseconds(1);
    }
}

TEST(FrameSlack, TheShareOfTheIntervalDecides) {
    const double share = slam::FrameSlack::kMinShare;
    for (const double waited_share : {0.5 * share, 1.5 * share}) {
        slam::FrameSlack slack;
        const Clock::time_point t0{};
        slack.started(t0, at(0));
        slack.finished(t0 + milliseconds(10));
        const auto waited =
            std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(waited_share * 0.2));
        slack.started(t0 + milliseconds(10) + waited, at(0.2));
        EXPECT_EQ(slack.has_slack(), waited_share >= share)
            << "waited " << waited_share << " of the interval";
    }
}

TEST(FrameSlack, StampsThatDoNotAdvanceOrAnUnfinishedFrameGiveNone) {
    slam::FrameSlack slack;
    const Clock::time_point t0{};
    slack.started(t0, at(1.0));
    slack.finished(t0);
    slack.started(t0 + milliseconds(500), at(1.0));  // the same stamp, long after
    EXPECT_FALSE(slack.has_slack());
    slack.finished(t0 + milliseconds(500));
    slack.started(t0 + milliseconds(900), at(0.5));  // a stamp going back
    EXPECT_FALSE(slack.has_slack());
    // Started again without finishing the last frame: nothing to measure from.
    slack.started(t0 + milliseconds(2000), at(2.0));
    EXPECT_FALSE(slack.has_slack());
}

}  // namespace
}  // namespace blindnav
