#include "drivers/haptics/output_lines.hpp"

namespace blindnav::drivers {

void InProcessLines::set(std::size_t line, bool on) {
    std::lock_guard lock(mutex_);
    if (line >= state_.size() || state_[line] == on)
        return;
    state_[line] = on;
    changes_.push_back({std::chrono::steady_clock::now(), line, on});
}

bool InProcessLines::is_on(std::size_t line) const {
    std::lock_guard lock(mutex_);
    return line < state_.size() && state_[line];
}

std::vector<LineChange> InProcessLines::changes() const {
    std::lock_guard lock(mutex_);
    return changes_;
}

}  // namespace blindnav::drivers
