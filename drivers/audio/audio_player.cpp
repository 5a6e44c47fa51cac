#include "drivers/audio/audio_player.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

namespace blindnav::drivers {
AudioPlayer::AudioPlayer(PcmOutput& output, AudioPlayerOptions options)
    : output_(output), options_(options), thread_([this] { run(); }) {}

AudioPlayer::~AudioPlayer() {
    stop_.store(true, std::memory_order_release);
    thread_.join();
}

bool AudioPlayer::play(Sound sound) {
    std::lock_guard lock(producers_);
    return incoming_.push(std::move(sound));
}

std::vector<PlayedSound> AudioPlayer::history() const {
    std::lock_guard lock(history_mutex_);
    return history_;
}

void AudioPlayer::run() {
    const int rate = output_.sample_rate();
    const auto period = static_cast<std::size_t>(std::max(1.0, options_.period_s * rate));
    std::vector<std::int16_t> buffer(2 * period);
    Sound current;  // plain value + flag: gcc 12 misreads std::optional here (-Wmaybe-uninitialized)
    bool has_current = false;
    double position = 0, step = 1;
    float gain_left = 0, gain_right = 0;
    PlayedSound record;
    const auto finish = [&](bool interrupted) {
        record.end_frame = written_.load(std::memory_order_relaxed);
        record.interrupted = interrupted;
        std::lock_guard lock(history_mutex_);
        history_.push_back(record);
    };
    Sound next;  // one sound waiting for the current one to end
    bool has_next = false;
    std::chrono::steady_clock::time_point next_since{};
    const auto begin = [&](Sound&& sound) {
        current = std::move(sound);
        has_current = true;
        position = 0;
        step = static_cast<double>(current.clip.sample_rate) / rate;
        // Equal-power panning.
        const double angle = (std::clamp(current.pan, -1.0, 1.0) + 1) * std::numbers::pi / 4;
        gain_left =
            std::min(1.0f, static_cast<float>(options_.volume * std::cos(angle) * std::numbers::sqrt2));
        gain_right =
            std::min(1.0f, static_cast<float>(options_.volume * std::sin(angle) * std::numbers::sqrt2));
        record = {current.label, written_.load(std::memory_order_relaxed), 0, false};
        playing_.store(true, std::memory_order_release);
    };
    const auto start = std::chrono::steady_clock::now();
    while (!stop_.load(std::memory_order_acquire)) {
        // The most urgent newcomer (the newest among equals) competes with what is playing.
        Sound best;
        bool has_best = false;
        while (auto s = incoming_.pop()) {
            if (has_best && s->priority > best.priority) {
                dropped_.fetch_add(1, std::memory_order_relaxed);
                continue;
            }
            if (has_best)
                dropped_.fetch_add(1, std::memory_order_relaxed);
            best = std::move(*s);
            has_best = true;
        }
        if (has_best) {
            if (!has_current || best.priority < current.priority) {
                if (has_current)
                    finish(true);
                begin(std::move(best));
                if (has_next && next.priority > current.priority) {
                    has_next = false;  // less urgent than what now plays: stale by the time it could
                    dropped_.fetch_add(1, std::memory_order_relaxed);
                }
            } else if (best.priority == current.priority) {
                // As urgent as what plays: said right after it (one waits at most; a newer one
                // replaces it), not over it.
                if (has_next)
                    dropped_.fetch_add(1, std::memory_order_relaxed);
                next = std::move(best);
                has_next = true;
                next_since = std::chrono::steady_clock::now();
            } else {
                dropped_.fetch_add(1, std::memory_order_relaxed);
            }
        }
        // Keep the stream a little ahead of the clock: continuous for the device, bounded latency.
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const auto due = static_cast<std::uint64_t>((elapsed + options_.lead_s) * rate);
        while (!failed_.load(std::memory_order_relaxed) && written_.load(std::memory_order_relaxed) < due) {
            for (std::size_t i = 0; i < period; ++i) {
                float v = 0;
                if (has_current) {
                    const auto k = static_cast<std::size_t>(position);
                    if (k < current.clip.samples.size()) {
                        v = current.clip.samples[k];
                        position += step;
                    }
                }
                buffer[2 * i] = static_cast<std::int16_t>(v * gain_left);
                buffer[2 * i + 1] = static_cast<std::int16_t>(v * gain_right);
            }
            if (!output_.write(buffer.data(), period))
                failed_.store(true, std::memory_order_release);
            written_.fetch_add(period, std::memory_order_release);
            if (has_current && static_cast<std::size_t>(position) >= current.clip.samples.size()) {
                finish(false);
                has_current = false;
                if (has_next) {
                    has_next = false;
                    if (std::chrono::steady_clock::now() - next_since <
                        std::chrono::duration<double>(options_.max_wait_s))
                        begin(std::move(next));
                    else
                        dropped_.fetch_add(1, std::memory_order_relaxed);
                }
                playing_.store(has_current, std::memory_order_release);
            }
        }
        if (failed_.load(std::memory_order_relaxed) && has_current) {
            finish(true);  // the device is gone: nothing plays, and the player must not seem busy
            has_current = false;
            playing_.store(false, std::memory_order_release);
        }
        std::this_thread::sleep_for(std::chrono::duration<double>(options_.period_s / 2));
    }
    if (has_current)
        finish(true);
}

}  // namespace blindnav::drivers
