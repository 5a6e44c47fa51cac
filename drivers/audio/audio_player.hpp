#pragma once
// The earpiece's one voice. A cue (earcon + prompt) is handed over without blocking the caller; the
// player's own thread streams it in short periods, panned toward the side the user should go. A
// more urgent cue cuts the one playing; a less urgent one arriving while
// another plays is dropped; one as urgent waits for it to end (one at most, for at most
// `max_wait_s`), so that "route saved" is not cut by "stopped". Nothing piles up: stale directions
// are worse than none.

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/common/ring_buffer.hpp"
#include "drivers/audio/clip.hpp"
#include "drivers/audio/pcm_output.hpp"

namespace blindnav::drivers {

struct Sound {
    Clip clip;
    int priority = 9;  // 0 most urgent
    double pan = 0;    // -1 left .. +1 right
    std::string label;
};

struct PlayedSound {  // for logs and tests
    std::string label;
    std::uint64_t start_frame = 0, end_frame = 0;  // in the output's stream, stereo frames
    bool interrupted = false;
};

struct AudioPlayerOptions {
    double period_s = 0.01;
    double volume = 0.9;
    double lead_s = 0.04;     // how far ahead of the clock samples are written
    double max_wait_s = 2.0;  // an equally urgent sound waits this long at most
};

class AudioPlayer {
  public:
    explicit AudioPlayer(PcmOutput& output, AudioPlayerOptions options = {});
    ~AudioPlayer();
    AudioPlayer(const AudioPlayer&) = delete;
    AudioPlayer& operator=(const AudioPlayer&) = delete;

    // Never blocks on the device. Returns false when the hand-over slot was full (counted).
    bool play(Sound sound);
    bool playing() const { return playing_.load(std::memory_order_acquire); }
    std::uint64_t frames_written() const { return written_.load(std::memory_order_acquire); }
    std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
    bool device_failed() const { return failed_.load(std::memory_order_acquire); }
    std::vector<PlayedSound> history() const;

  private:
    void run();

    PcmOutput& output_;
    AudioPlayerOptions options_;
    std::mutex producers_;  // play() may be called from several threads; the ring has one producer
    RingBuffer<Sound> incoming_{8, Overflow::drop_oldest};
    std::atomic<bool> stop_{false}, playing_{false}, failed_{false};
    std::atomic<std::uint64_t> written_{0}, dropped_{0};
    mutable std::mutex history_mutex_;
    std::vector<PlayedSound> history_;
    std::thread thread_;
};

}  // namespace blindnav::drivers
