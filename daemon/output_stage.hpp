#pragma once
// The output thread: takes announcements from the pipeline, turns them into sound (earcon, then the
// spoken prompt, synthesized once and cached) and vibration, and hands them to the players, which
// never block it. Every announcement is also printed, one line each, for the log and the demo.

#include <atomic>
#include <memory>
#include <ostream>
#include <thread>

#include "core/common/ring_buffer.hpp"
#include "daemon/announcement.hpp"
#include "daemon/pipeline_stats.hpp"
#include "drivers/audio/audio_player.hpp"
#include "drivers/audio/speech.hpp"
#include "drivers/haptics/haptic_player.hpp"

namespace blindnav::daemon {

class OutputStage {
  public:
    // `speech`, `audio` and `haptics` may be null (no earpiece, no motors); `log` gets one line each.
    OutputStage(drivers::Speech* speech, drivers::AudioPlayer* audio, drivers::HapticPlayer* haptics,
                std::ostream& log);
    ~OutputStage();
    OutputStage(const OutputStage&) = delete;
    OutputStage& operator=(const OutputStage&) = delete;

    // From one producer thread (the pipeline). False when the hand-over ring was full (counted).
    bool submit(Announcement a);
    const LatencyWindow& capture_to_cue() const { return capture_to_cue_; }
    std::uint64_t dropped() const { return ring_.dropped(); }
    std::uint64_t spoken() const { return spoken_.load(); }

  private:
    void run();

    drivers::Speech* speech_;
    drivers::AudioPlayer* audio_;
    drivers::HapticPlayer* haptics_;
    std::ostream& log_;
    RingBuffer<Announcement> ring_{16, Overflow::reject};
    LatencyWindow capture_to_cue_;
    std::atomic<std::uint64_t> spoken_{0};
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

}  // namespace blindnav::daemon
