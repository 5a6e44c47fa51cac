#pragma once
// The frame that capture, tracking and detection share. The image is a reference-counted cv::Mat:
// passing a Frame between stages copies a pointer, never pixels.

#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "core/common/timestamp.hpp"

namespace blindnav {

struct Frame {
    std::uint64_t index = 0;  // position in the capture stream, counting dropped frames too
    Timestamp stamp;          // capture time (driver stamp, or sequence time on replay)
    Timestamp received;       // when the capture stage got it: the start of the latency budget
    cv::Mat grey;             // CV_8UC1
};

}  // namespace blindnav
