#include "daemon/pipeline_stats.hpp"

#include <algorithm>

namespace blindnav::daemon {

namespace {
constexpr std::size_t kWindow = 20000;
}

void LatencyWindow::add(double ms) {
    std::lock_guard lock(mutex_);
    if (samples_.size() < kWindow) {
        samples_.push_back(ms);
    } else {
        samples_[next_] = ms;
        next_ = (next_ + 1) % kWindow;
    }
    ++total_;
}

std::size_t LatencyWindow::count() const {
    std::lock_guard lock(mutex_);
    return total_;
}

nlohmann::json LatencyWindow::summary() const {
    std::vector<double> s;
    std::uint64_t total;
    {
        std::lock_guard lock(mutex_);
        s = samples_;
        total = total_;
    }
    if (s.empty())
        return {{"n", 0}, {"median_ms", 0}, {"p99_ms", 0}, {"max_ms", 0}};
    std::sort(s.begin(), s.end());
    const auto at = [&](double q) {
        return s[std::min(s.size() - 1, static_cast<std::size_t>(q * static_cast<double>(s.size())))];
    };
    return {{"n", total}, {"median_ms", at(0.5)}, {"p99_ms", at(0.99)}, {"max_ms", s.back()}};
}

}  // namespace blindnav::daemon
