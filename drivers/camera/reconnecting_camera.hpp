#pragma once
// Keeps a camera coming back: when the device is missing or vanishes (a loose USB cable on the
// glasses), it is reopened every `retry_s` until it answers again. The daemon hears of every change
// (to tell the user "camera disconnected" at once, and "camera back" after), and never a throw.

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "drivers/camera/frame_source.hpp"

namespace blindnav::drivers {

enum class CameraLink { connected, waiting };

class ReconnectingCamera final : public FrameSource {
  public:
    // `open` makes a fresh source or throws blindnav::Error; `on_change` hears each link change
    // with a message for the log.
    using Opener = std::function<std::unique_ptr<FrameSource>()>;
    using Listener = std::function<void(CameraLink, const std::string&)>;
    ReconnectingCamera(Opener open, double retry_s, Listener on_change);

    CaptureResult next() override;
    std::string describe() const override;
    CameraLink link() const { return source_ ? CameraLink::connected : CameraLink::waiting; }

  private:
    void try_open();

    Opener open_;
    std::chrono::duration<double> retry_;
    Listener on_change_;
    std::unique_ptr<FrameSource> source_;
    std::chrono::steady_clock::time_point next_try_{};
    bool ever_reported_ = false;
    std::string last_error_;
    std::uint64_t sequence_ = 0;
};

}  // namespace blindnav::drivers
