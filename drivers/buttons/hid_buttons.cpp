#include "drivers/buttons/hid_buttons.hpp"

#include <thread>

#include <hidapi/hidapi.h>

namespace blindnav::drivers {

std::vector<ButtonEdge> decode_report(const std::vector<HidButton>& layout, const std::uint8_t* previous,
                                      const std::uint8_t* report, std::size_t size) {
    std::vector<ButtonEdge> edges;
    for (const HidButton& b : layout) {
        if (b.byte >= size)
            continue;  // a short report says nothing about this button
        const bool was = (previous[b.byte] & b.mask) != 0;
        const bool is = (report[b.byte] & b.mask) != 0;
        if (was != is)
            edges.push_back({b.name, is});
    }
    return edges;
}

HidButtons::HidButtons(HidSettings settings, Listener on_change)
    : settings_(std::move(settings)), on_change_(std::move(on_change)), previous_(64, 0) {
    hid_init();
    try_open();
}

HidButtons::~HidButtons() {
    if (device_)
        hid_close(device_);
    hid_exit();
}

void HidButtons::try_open() {
    next_try_ = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int>(settings_.retry_s * 1000));
    device_ = hid_open(settings_.vendor_id, settings_.product_id, nullptr);
    if (device_) {
        reported_absent_ = false;
        std::fill(previous_.begin(), previous_.end(), 0);
        on_change_(true, "buttons connected");
    } else if (!reported_absent_) {
        reported_absent_ = true;
        char id[32];
        std::snprintf(id, sizeof id, "%04x:%04x", settings_.vendor_id, settings_.product_id);
        on_change_(false, std::string("no button device ") + id);
    }
}

std::vector<ButtonEdge> HidButtons::poll(int timeout_ms) {
    if (!device_) {
        if (std::chrono::steady_clock::now() >= next_try_)
            try_open();
        if (!device_) {
            std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
            return {};
        }
    }
    std::uint8_t report[64] = {};
    const int n = hid_read_timeout(device_, report, sizeof report, timeout_ms);
    if (n < 0) {
        hid_close(device_);
        device_ = nullptr;
        // Every button is released when the device goes: nothing stays "held".
        std::vector<ButtonEdge> edges;
        for (const HidButton& b : settings_.buttons) {
            if (b.byte < previous_.size() && (previous_[b.byte] & b.mask))
                edges.push_back({b.name, false});
        }
        std::fill(previous_.begin(), previous_.end(), 0);
        on_change_(false, "button device went away");
        reported_absent_ = true;
        return edges;
    }
    auto edges = decode_report(settings_.buttons, previous_.data(), report, static_cast<std::size_t>(n));
    std::copy(report, report + n, previous_.begin());
    return edges;
}

}  // namespace blindnav::drivers
