#pragma once
// Stereo playback through alsa-lib. `device` is an ALSA PCM name ("default", "plughw:0,0", ...).
// `extra_config` is ALSA configuration text merged over the system's, for PCMs defined by the
// daemon's own config; the tests use it to define a PCM of type `file` that writes a WAV file.

#include <string>

#include "drivers/audio/pcm_output.hpp"

typedef struct _snd_pcm snd_pcm_t;
typedef struct _snd_config snd_config_t;

namespace blindnav::drivers {

struct AlsaSettings {
    std::string device = "default";
    int sample_rate = 22050;
    double latency_s = 0.05;  // device buffer: short, so an urgent cue starts quickly
    std::string extra_config;
};

class AlsaOutput final : public PcmOutput {
  public:
    // Throws blindnav::Error naming the device when it cannot be opened or configured.
    explicit AlsaOutput(const AlsaSettings& settings);
    ~AlsaOutput() override;
    AlsaOutput(const AlsaOutput&) = delete;
    AlsaOutput& operator=(const AlsaOutput&) = delete;

    int sample_rate() const override { return rate_; }
    bool write(const std::int16_t* interleaved, std::size_t frames) override;

  private:
    snd_pcm_t* pcm_ = nullptr;
    snd_config_t* config_ = nullptr;
    int rate_ = 0;
    std::string device_;
};

}  // namespace blindnav::drivers
