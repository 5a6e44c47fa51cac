#pragma once
// A V4L2 capture device: opens it, negotiates a format we can convert (GREY, then YUYV, then MJPEG)
// at the wanted size and frame rate, streams through mmap buffers and returns grey frames with the
// driver's monotonic timestamps. A vanished device is reported as `disconnected`, never thrown from
// next(); ReconnectingCamera brings it back.

#include <cstdint>
#include <string>
#include <vector>

#include "drivers/camera/frame_source.hpp"
#include "drivers/camera/pixel_format.hpp"

namespace blindnav::drivers {

struct V4l2Settings {
    std::string device = "/dev/video0";
    int width = 640, height = 480;
    double fps = 30;
    unsigned buffers = 4;
    // Also deliver colour frames (CapturedFrame::bgr): YUYV and MJPEG are then preferred to GREY.
    bool colour = false;
};

class V4l2Camera final : public FrameSource {
  public:
    // Throws blindnav::Error naming the device and what failed (missing, not a capture device, no
    // convertible format at this size).
    explicit V4l2Camera(const V4l2Settings& settings);
    ~V4l2Camera() override;
    V4l2Camera(const V4l2Camera&) = delete;
    V4l2Camera& operator=(const V4l2Camera&) = delete;

    CaptureResult next() override;
    std::string describe() const override;

  private:
    struct Buffer {
        void* start = nullptr;
        std::size_t length = 0;
    };
    void negotiate();
    void start_streaming();
    void close_device();

    V4l2Settings settings_;
    int fd_ = -1;
    PixelFormat format_ = PixelFormat::grey;
    std::size_t stride_ = 0;
    std::vector<Buffer> buffers_;
    bool streaming_ = false;
    std::uint64_t sequence_ = 0;
};

}  // namespace blindnav::drivers
