#pragma once
// Where interleaved stereo 16-bit samples go: the earpiece through ALSA, or a test's sink.

#include <cstddef>
#include <cstdint>

namespace blindnav::drivers {

class PcmOutput {
  public:
    virtual ~PcmOutput() = default;
    virtual int sample_rate() const = 0;
    // Writes `frames` stereo frames (2 samples each). May block while the device buffer is full.
    // Returns false on an unrecoverable device error (the player then stays silent and says so).
    virtual bool write(const std::int16_t* interleaved, std::size_t frames) = 0;
};

}  // namespace blindnav::drivers
