#include "drivers/haptics/haptic_player.hpp"

#include <algorithm>

namespace blindnav::drivers {

std::optional<HapticPattern> haptic_pattern(const std::string& id) {
    constexpr unsigned left = 1, right = 2, both = 3;
    const auto repeat = [](unsigned mask, int n, double on, double off) {
        return HapticPattern(static_cast<std::size_t>(n), HapticStep{mask, on, off});
    };
    if (id == "short")
        return repeat(both, 1, 0.08, 0);
    if (id == "long")
        return repeat(both, 1, 0.4, 0);
    if (id == "triple")
        return repeat(both, 3, 0.12, 0.1);
    if (id == "both_fast")
        return repeat(both, 4, 0.08, 0.06);
    if (id == "both_long")
        return repeat(both, 2, 0.3, 0.15);
    for (const auto& [side, mask] :
         {std::pair{std::string("left"), left}, std::pair{std::string("right"), right}}) {
        if (id == side + "_single")
            return repeat(mask, 1, 0.15, 0);
        if (id == side + "_double")
            return repeat(mask, 2, 0.12, 0.1);
        if (id == side + "_long")
            return repeat(mask, 1, 0.4, 0);
    }
    return std::nullopt;
}

HapticPlayer::HapticPlayer(OutputLines& lines, HapticOptions options)
    : lines_(lines), options_(options), thread_([this] { run(); }) {}

HapticPlayer::~HapticPlayer() {
    stop_.store(true, std::memory_order_release);
    thread_.join();
    all_off();
}

void HapticPlayer::play(const HapticPattern& pattern, int priority) {
    std::lock_guard lock(mutex_);
    if (priority > playing_priority_.load(std::memory_order_acquire))
        return;
    if (pending_ && priority > pending_priority_)
        return;
    pending_ = pattern;
    pending_priority_ = priority;
}

void HapticPlayer::all_off() {
    for (std::size_t i = 0; i < lines_.count(); ++i)
        lines_.set(i, false);
}

void HapticPlayer::run() {
    using clock = std::chrono::steady_clock;
    using seconds = std::chrono::duration<double>;
    HapticPattern pattern;
    std::size_t step = 0;
    bool in_on = false;
    clock::time_point phase_end{}, on_since{};
    bool active = false;
    while (!stop_.load(std::memory_order_acquire)) {
        {
            std::lock_guard lock(mutex_);
            if (pending_) {
                pattern = std::move(*pending_);
                pending_.reset();
                playing_priority_.store(pending_priority_, std::memory_order_release);
                pending_priority_ = 99;
                step = 0;
                in_on = false;
                active = !pattern.empty();
                phase_end = clock::now();
                all_off();
            }
        }
        const auto now = clock::now();
        // Off at the step's end, or at the hard limit, whichever comes first.
        if (in_on && (now >= phase_end || seconds(now - on_since).count() >= options_.max_on_s)) {
            all_off();
            in_on = false;
            phase_end = now + std::chrono::duration_cast<clock::duration>(seconds(pattern[step].off_s));
            ++step;
        } else if (active && !in_on && now >= phase_end) {
            if (step >= pattern.size()) {
                active = false;
                playing_priority_.store(99, std::memory_order_release);
            } else {
                const HapticStep& s = pattern[step];
                for (std::size_t i = 0; i < lines_.count() && i < 2; ++i)
                    lines_.set(i, (s.mask >> i) & 1u);
                in_on = true;
                on_since = now;
                phase_end = now + std::chrono::duration_cast<clock::duration>(
                                      seconds(std::min(s.on_s, options_.max_on_s)));
            }
        }
        std::this_thread::sleep_for(seconds(options_.tick_s));
    }
    all_off();
}

}  // namespace blindnav::drivers
