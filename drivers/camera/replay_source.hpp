#pragma once
// A recorded sequence (TUM, KITTI, EuRoC, image folder, video) as a camera: paced in real time by
// its own timestamps, as a live camera would deliver it, or as fast as the consumer takes frames.

#include <chrono>
#include <memory>
#include <string>

#include "core/io/image_sequence.hpp"
#include "drivers/camera/frame_source.hpp"

namespace blindnav::drivers {

struct ReplaySettings {
    std::string path;
    double fps = 30;        // for image folders without stamps
    bool real_time = true;  // false: as fast as possible
    bool colour = false;    // also deliver colour frames (CapturedFrame::bgr) when the images have it
};

class ReplaySource final : public FrameSource {
  public:
    // Throws blindnav::Error when the sequence cannot be opened.
    explicit ReplaySource(const ReplaySettings& settings);

    CaptureResult next() override;
    std::string describe() const override;

  private:
    ReplaySettings settings_;
    std::unique_ptr<io::ImageSequence> sequence_;
    std::chrono::steady_clock::time_point start_;
    double first_t_ = -1;
    std::uint64_t count_ = 0;
};

}  // namespace blindnav::drivers
