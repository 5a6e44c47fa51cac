#pragma once
// Whether the frames reach the tracker at a camera's pace with time to spare, or the caller is
// waiting on it: the time between the end of one frame's processing and the start of the next,
// added up since the slack was last spent.
//
// The recorder lets mapping take a keyframe during its local adjustment only when tracking has
// banked the time that keyframe will cost it (Recorder::accepts_keyframe). Mapping holds the map
// while it triangulates, fuses and culls, and tracking waits for it then: 55-65 ms per keyframe on
// KITTI 07 and on the 800-frame synthetic route here. A camera at 10 Hz leaves that time in one
// frame (on KITTI 07 fed at its pace, tracking waited 60-90 ms of most 100 ms intervals); one at
// 30 fps leaves about 14 ms a frame, so it takes a few frames to bank it; a caller that hands frames
// over as fast as they are taken (an offline replay, or a tracker that has fallen behind) banks
// none. Spending only what was banked (and the next frame's wait) keeps tracking from falling
// behind the camera.

#include <chrono>
#include <optional>

#include "core/common/timestamp.hpp"

namespace blindnav::slam {

class FrameSlack {
  public:
    using Clock = std::chrono::steady_clock;
    // The least share of its interval that the caller must have waited for the current frame: a
    // frame that came late has no slack, whatever was banked before.
    static constexpr double kMinShare = 0.25;

    // A frame stamped `stamp` starts being processed at `now`: the time the caller waited since
    // the previous frame was done is banked (nothing for the first frame, or for a stamp that
    // does not advance).
    void started(Clock::time_point now, Timestamp stamp);
    // The frame's processing ended at `now`.
    void finished(Clock::time_point now);
    // Whether `needed_s` seconds are covered by what is banked and by the next frame's wait, taken
    // to be the current frame's, and the current frame did not come late. So tracking may fall at
    // most one frame's slack behind, and catches up on the next frame.
    bool has_slack(double needed_s) const;
    // The banked time was used (a keyframe was made): start banking again from nothing.
    void spend() { banked_s_ = 0; }
    double banked_s() const { return banked_s_; }

  private:
    std::optional<Clock::time_point> last_finished_;
    std::optional<Timestamp> last_stamp_;
    double banked_s_ = 0;
    double last_waited_s_ = 0;  // before the current frame
    bool on_time_ = false;      // the current frame: the caller waited kMinShare of its interval
};

}  // namespace blindnav::slam
