#pragma once
// Whether the frames reach the tracker at a camera's pace with time to spare, or the caller is
// waiting on it: the time between the end of one frame's processing and the start of the next,
// against the interval of their timestamps.
//
// The recorder lets mapping take a keyframe during its local adjustment only when tracking has
// time to spare (Recorder::accepts_keyframe). Mapping holds the map while it triangulates and
// fuses, and tracking waits for it then. A camera at its own pace leaves that time: KITTI 07 fed
// at 10 Hz, tracking waited 60-90 ms of most 100 ms intervals. A caller that hands frames over as
// fast as they are taken (an offline replay, or a tracker that has fallen behind) leaves none, and
// more keyframes would only slow it further.

#include <chrono>
#include <optional>

#include "core/common/timestamp.hpp"

namespace blindnav::slam {

class FrameSlack {
  public:
    using Clock = std::chrono::steady_clock;
    // The share of the frame interval the caller must have waited for the tracker to have slack.
    static constexpr double kMinShare = 0.25;

    // A frame stamped `stamp` starts being processed at `now`.
    void started(Clock::time_point now, Timestamp stamp);
    // The frame's processing ended at `now`.
    void finished(Clock::time_point now);
    // Whether, before the frame now being processed started, the caller waited at least kMinShare
    // of the interval between its stamp and the previous frame's. False for the first frame, and
    // for stamps that do not advance.
    bool has_slack() const { return slack_; }

  private:
    std::optional<Clock::time_point> last_finished_;
    std::optional<Timestamp> last_stamp_;
    bool slack_ = false;
};

}  // namespace blindnav::slam
