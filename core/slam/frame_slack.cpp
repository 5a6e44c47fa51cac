#include "core/slam/frame_slack.hpp"

namespace blindnav::slam {

void FrameSlack::started(Clock::time_point now, Timestamp stamp) {
    on_time_ = false;
    last_waited_s_ = 0;
    if (last_finished_ && last_stamp_ && stamp > *last_stamp_) {
        const double interval = stamp - *last_stamp_;
        const double waited = std::chrono::duration<double>(now - *last_finished_).count();
        banked_s_ += waited;
        last_waited_s_ = waited;
        on_time_ = waited >= kMinShare * interval;
    }
    last_stamp_ = stamp;
    last_finished_.reset();
}

void FrameSlack::finished(Clock::time_point now) {
    last_finished_ = now;
}

bool FrameSlack::has_slack(double needed_s) const {
    return on_time_ && banked_s_ + last_waited_s_ >= needed_s;
}

}  // namespace blindnav::slam
