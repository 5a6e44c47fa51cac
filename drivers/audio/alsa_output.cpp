#include "drivers/audio/alsa_output.hpp"

#include <alsa/asoundlib.h>

#include "core/common/error.hpp"

namespace blindnav::drivers {

AlsaOutput::AlsaOutput(const AlsaSettings& s) : rate_(s.sample_rate), device_(s.device) {
    int err = 0;
    if (s.extra_config.empty()) {
        err = snd_pcm_open(&pcm_, s.device.c_str(), SND_PCM_STREAM_PLAYBACK, 0);
    } else {
        // The system configuration, then ours on top of it.
        if ((err = snd_config_update()) < 0 || (err = snd_config_copy(&config_, snd_config)) < 0)
            throw Error("audio: cannot read the ALSA configuration: " + std::string(snd_strerror(err)));
        snd_input_t* in = nullptr;
        if ((err = snd_input_buffer_open(&in, s.extra_config.data(),
                                         static_cast<ssize_t>(s.extra_config.size()))) < 0)
            throw Error("audio: " + std::string(snd_strerror(err)));
        err = snd_config_load(config_, in);
        snd_input_close(in);
        if (err < 0) {
            snd_config_delete(config_);
            config_ = nullptr;
            throw Error("audio: the ALSA configuration in the daemon's config is invalid: " +
                        std::string(snd_strerror(err)));
        }
        err = snd_pcm_open_lconf(&pcm_, s.device.c_str(), SND_PCM_STREAM_PLAYBACK, 0, config_);
    }
    if (err < 0) {
        if (config_)
            snd_config_delete(config_);
        throw Error("audio: cannot open ALSA device '" + s.device + "': " + snd_strerror(err));
    }
    err =
        snd_pcm_set_params(pcm_, SND_PCM_FORMAT_S16_LE, SND_PCM_ACCESS_RW_INTERLEAVED, 2,
                           static_cast<unsigned>(s.sample_rate), 1, static_cast<unsigned>(s.latency_s * 1e6));
    if (err < 0) {
        snd_pcm_close(pcm_);
        if (config_)
            snd_config_delete(config_);
        throw Error("audio: ALSA device '" + s.device + "' refuses 16-bit stereo at " +
                    std::to_string(s.sample_rate) + " Hz: " + snd_strerror(err));
    }
}

AlsaOutput::~AlsaOutput() {
    snd_pcm_drain(pcm_);
    snd_pcm_close(pcm_);
    if (config_)
        snd_config_delete(config_);
}

bool AlsaOutput::write(const std::int16_t* data, std::size_t frames) {
    while (frames > 0) {
        snd_pcm_sframes_t n = snd_pcm_writei(pcm_, data, frames);
        if (n < 0) {
            // An underrun (nothing to play for a while) or a suspend: recover and go on.
            if (snd_pcm_recover(pcm_, static_cast<int>(n), 1) < 0)
                return false;
            continue;
        }
        data += 2 * n;
        frames -= static_cast<std::size_t>(n);
    }
    return true;
}

}  // namespace blindnav::drivers
