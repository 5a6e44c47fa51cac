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

namespace {

class HidapiDevice final : public HidDevice {
  public:
    explicit HidapiDevice(hid_device* device) : device_(device) {}
    ~HidapiDevice() override { hid_close(device_); }
    HidapiDevice(const HidapiDevice&) = delete;
    HidapiDevice& operator=(const HidapiDevice&) = delete;
    int read(std::uint8_t* report, std::size_t size, int timeout_ms) override {
        return hid_read_timeout(device_, report, size, timeout_ms);
    }

  private:
    hid_device* device_;
};

}  // namespace

HidOpener hidapi_opener(std::uint16_t vendor_id, std::uint16_t product_id) {
    return [vendor_id, product_id]() -> std::unique_ptr<HidDevice> {
        hid_init();
        hid_device* d = hid_open(vendor_id, product_id, nullptr);
        if (!d)
            return nullptr;
        return std::make_unique<HidapiDevice>(d);
    };
}

void InProcessHid::feed(std::vector<std::uint8_t> report) {
    std::lock_guard lock(mutex_);
    reports_.push_back(std::move(report));
    ready_.notify_one();
}

void InProcessHid::unplug() {
    std::lock_guard lock(mutex_);
    gone_ = true;
    ready_.notify_one();
}

int InProcessHid::read(std::uint8_t* report, std::size_t size, int timeout_ms) {
    std::unique_lock lock(mutex_);
    ready_.wait_for(lock, std::chrono::milliseconds(timeout_ms), [&] { return gone_ || !reports_.empty(); });
    if (!reports_.empty()) {
        const auto r = std::move(reports_.front());
        reports_.pop_front();
        const std::size_t n = std::min(size, r.size());
        std::copy(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(n), report);
        return static_cast<int>(n);
    }
    return gone_ ? -1 : 0;
}

HidButtons::HidButtons(HidSettings settings, Listener on_change, HidOpener open)
    : settings_(std::move(settings)),
      on_change_(std::move(on_change)),
      open_(open ? std::move(open) : hidapi_opener(settings_.vendor_id, settings_.product_id)),
      previous_(64, 0) {
    try_open();
}

HidButtons::~HidButtons() = default;

void HidButtons::try_open() {
    next_try_ = std::chrono::steady_clock::now() +
                std::chrono::milliseconds(static_cast<int>(settings_.retry_s * 1000));
    device_ = open_();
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
    const int n = device_->read(report, sizeof report, timeout_ms);
    if (n < 0) {
        device_.reset();
        next_try_ = std::chrono::steady_clock::now() +
                    std::chrono::milliseconds(static_cast<int>(settings_.retry_s * 1000));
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
