#pragma once
// Buttons on a USB HID device through hidapi (Debian's libhidapi-hidraw). Which bit of which report
// byte is which button comes from the config, so any small keypad can be used. A device that goes
// away is reopened every `retry_s`; its absence is reported once, not every retry.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace blindnav::drivers {

struct HidButton {
    std::string name;
    std::size_t byte = 0;  // in the input report (report id included when the device numbers reports)
    std::uint8_t mask = 1;
};

struct HidSettings {
    std::uint16_t vendor_id = 0, product_id = 0;
    std::vector<HidButton> buttons;
    double retry_s = 2.0;
};

struct ButtonEdge {
    std::string button;
    bool down = false;
};

// One open HID device: reads input reports. The hidapi backend talks to the real device; the
// in-process backend is fed reports by a test (or a simulator) through the same interface.
class HidDevice {
  public:
    virtual ~HidDevice() = default;
    // Up to `size` bytes of one report: its length, 0 on timeout, < 0 when the device is gone.
    virtual int read(std::uint8_t* report, std::size_t size, int timeout_ms) = 0;
};

// Opens a device, or gives nothing when it is not there.
using HidOpener = std::function<std::unique_ptr<HidDevice>()>;
HidOpener hidapi_opener(std::uint16_t vendor_id, std::uint16_t product_id);

class InProcessHid final : public HidDevice {
  public:
    void feed(std::vector<std::uint8_t> report);
    void unplug();  // the next read reports the device gone
    int read(std::uint8_t* report, std::size_t size, int timeout_ms) override;

  private:
    std::mutex mutex_;
    std::condition_variable ready_;
    std::deque<std::vector<std::uint8_t>> reports_;
    bool gone_ = false;
};

// Which buttons changed between two reports (pure; tested without a device).
std::vector<ButtonEdge> decode_report(const std::vector<HidButton>& layout, const std::uint8_t* previous,
                                      const std::uint8_t* report, std::size_t size);

class HidButtons {
  public:
    using Listener = std::function<void(bool connected, const std::string& message)>;
    // `open` defaults to hidapi with the settings' vendor and product id.
    HidButtons(HidSettings settings, Listener on_change, HidOpener open = {});
    ~HidButtons();
    HidButtons(const HidButtons&) = delete;
    HidButtons& operator=(const HidButtons&) = delete;

    // Waits up to timeout_ms for a report; the edges it brings.
    std::vector<ButtonEdge> poll(int timeout_ms);

  private:
    void try_open();

    HidSettings settings_;
    Listener on_change_;
    HidOpener open_;
    std::unique_ptr<HidDevice> device_;
    std::vector<std::uint8_t> previous_;
    std::chrono::steady_clock::time_point next_try_{};
    bool reported_absent_ = false;
};

}  // namespace blindnav::drivers
