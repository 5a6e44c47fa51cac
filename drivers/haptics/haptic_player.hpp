#pragma once
// Vibration patterns on two motors (line 0 left temple, line 1 right temple), played by their own
// thread. Safety: no line stays on longer than `max_on_s` whatever the pattern says (a motor stuck
// on is painful and drains the battery), every line is off between patterns, and all are off when
// the player stops.

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "drivers/haptics/output_lines.hpp"

namespace blindnav::drivers {

struct HapticStep {
    unsigned mask = 0;  // bit 0 left motor, bit 1 right motor
    double on_s = 0, off_s = 0;
};
using HapticPattern = std::vector<HapticStep>;

// The cue policy's `haptic` ids; nothing for "none" or an unknown id.
std::optional<HapticPattern> haptic_pattern(const std::string& id);

struct HapticOptions {
    double max_on_s = 0.5;
    double tick_s = 0.005;
};

class HapticPlayer {
  public:
    explicit HapticPlayer(OutputLines& lines, HapticOptions options = {});
    ~HapticPlayer();
    HapticPlayer(const HapticPlayer&) = delete;
    HapticPlayer& operator=(const HapticPlayer&) = delete;

    // A more or equally urgent pattern cuts the one playing; a less urgent one is dropped.
    void play(const HapticPattern& pattern, int priority);

  private:
    void run();
    void all_off();

    OutputLines& lines_;
    HapticOptions options_;
    std::mutex mutex_;
    std::optional<HapticPattern> pending_;
    int pending_priority_ = 99;
    std::atomic<int> playing_priority_{99};
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

}  // namespace blindnav::drivers
