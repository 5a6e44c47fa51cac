#pragma once
// Where frames come from: a V4L2 camera on the glasses, or a recorded sequence replayed. The daemon
// sees only this interface; `core` never sees it at all.

#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core/mat.hpp>

namespace blindnav::drivers {

struct CapturedFrame {
    cv::Mat grey;                // CV_8UC1, the camera's size
    double t = 0;                // seconds; a monotonic clock (driver timestamp) or the sequence's stamps
    std::uint64_t sequence = 0;  // counts every frame the source produced, to see drops
    cv::Mat bgr;                 // CV_8UC3 for the detector, when the source was asked for colour and has it
};

enum class SourceStatus {
    frame,         // `frame` holds one
    timeout,       // nothing yet; try again
    ended,         // a replay reached its end
    disconnected,  // the device is gone (unplugged, failed); `message` says why
};

struct CaptureResult {
    SourceStatus status = SourceStatus::timeout;
    CapturedFrame frame;
    std::string message;
};

class FrameSource {
  public:
    virtual ~FrameSource() = default;
    // Waits at most about one frame period.
    virtual CaptureResult next() = 0;
    virtual std::string describe() const = 0;
};

}  // namespace blindnav::drivers
