#pragma once
// Buttons on a USB HID device through hidapi (Debian's libhidapi-hidraw). Which bit of which report
// byte is which button comes from the config, so any small keypad can be used. A device that goes
// away is reopened every `retry_s`; its absence is reported once, not every retry.

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

typedef struct hid_device_ hid_device;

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

// Which buttons changed between two reports (pure; tested without a device).
std::vector<ButtonEdge> decode_report(const std::vector<HidButton>& layout, const std::uint8_t* previous,
                                      const std::uint8_t* report, std::size_t size);

class HidButtons {
  public:
    using Listener = std::function<void(bool connected, const std::string& message)>;
    HidButtons(HidSettings settings, Listener on_change);
    ~HidButtons();
    HidButtons(const HidButtons&) = delete;
    HidButtons& operator=(const HidButtons&) = delete;

    // Waits up to timeout_ms for a report; the edges it brings.
    std::vector<ButtonEdge> poll(int timeout_ms);

  private:
    void try_open();

    HidSettings settings_;
    Listener on_change_;
    hid_device* device_ = nullptr;
    std::vector<std::uint8_t> previous_;
    std::chrono::steady_clock::time_point next_try_{};
    bool reported_absent_ = false;
};

}  // namespace blindnav::drivers
