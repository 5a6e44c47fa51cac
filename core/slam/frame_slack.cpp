#include "core/slam/frame_slack.hpp"

namespace blindnav::slam {

void FrameSlack::started(Clock::time_point now, Timestamp stamp) {
    slack_ = false;
    if (last_finished_ && last_stamp_) {
        const double interval = stamp - *last_stamp_;
        const double waited = std::chrono::duration<double>(now - *last_finished_).count();
        slack_ = interval > 0 && waited >= kMinShare * interval;
    }
    last_stamp_ = stamp;
    last_finished_.reset();
}

void FrameSlack::finished(Clock::time_point now) {
    last_finished_ = now;
}

}  // namespace blindnav::slam
