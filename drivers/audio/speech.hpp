#pragma once
// Spoken prompts from espeak-ng (Debian's libespeak-ng: offline, small, many languages). A prompt
// is synthesized once and cached: the cue set is small and fixed-form, and synthesis (tens of ms)
// must not sit on the guidance path. espeak-ng keeps global state, so there is one synthesizer per
// process and calls are serialized.

#include <map>
#include <mutex>
#include <string>

#include "drivers/audio/clip.hpp"

namespace blindnav::drivers {

struct SpeechSettings {
    std::string voice = "en";
    int words_per_minute = 190;  // brisk: cues must be short
};

class Speech {
  public:
    // Throws blindnav::Error when espeak-ng or its voice data cannot be loaded.
    explicit Speech(const SpeechSettings& settings);
    ~Speech();
    Speech(const Speech&) = delete;
    Speech& operator=(const Speech&) = delete;

    int sample_rate() const { return rate_; }
    // The prompt for `text`, synthesized on first use.
    Clip say(const std::string& text);
    // Synthesizes ahead of need (start-up), so the first cue is not late.
    void warm(const std::string& text) { say(text); }

  private:
    std::mutex mutex_;
    int rate_ = 22050;
    std::map<std::string, Clip> cache_;
};

}  // namespace blindnav::drivers
