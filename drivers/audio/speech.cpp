#include "drivers/audio/speech.hpp"

#include <espeak-ng/speak_lib.h>

#include "core/common/error.hpp"

namespace blindnav::drivers {
namespace {

std::mutex g_espeak_mutex;  // espeak-ng is one global engine
int g_instances = 0;

int collect(short* samples, int count, espeak_EVENT* events) {
    if (samples && count > 0 && events && events->user_data) {
        auto* out = static_cast<std::vector<std::int16_t>*>(events->user_data);
        out->insert(out->end(), samples, samples + count);
    }
    return 0;  // continue
}

}  // namespace

Speech::Speech(const SpeechSettings& settings) {
    std::lock_guard lock(g_espeak_mutex);
    if (g_instances > 0)
        throw Error("speech: one synthesizer per process");
    rate_ = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr, espeakINITIALIZE_DONT_EXIT);
    if (rate_ <= 0)
        throw Error("speech: espeak-ng could not start (is espeak-ng-data installed?)");
    if (espeak_SetVoiceByName(settings.voice.c_str()) != EE_OK) {
        espeak_Terminate();
        throw Error("speech: espeak-ng has no voice '" + settings.voice + "'");
    }
    espeak_SetParameter(espeakRATE, settings.words_per_minute, 0);
    espeak_SetSynthCallback(collect);
    ++g_instances;
}

Speech::~Speech() {
    std::lock_guard lock(g_espeak_mutex);
    espeak_Terminate();
    --g_instances;
}

Clip Speech::say(const std::string& text) {
    std::lock_guard lock(mutex_);
    if (auto it = cache_.find(text); it != cache_.end())
        return it->second;
    Clip clip{rate_, {}};
    {
        std::lock_guard engine(g_espeak_mutex);
        const espeak_ERROR e = espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0,
                                            espeakCHARS_UTF8, nullptr, &clip.samples);
        if (e != EE_OK)
            throw Error("speech: espeak-ng could not say \"" + text + "\"");
        espeak_Synchronize();
    }
    return cache_.emplace(text, std::move(clip)).first->second;
}

}  // namespace blindnav::drivers
