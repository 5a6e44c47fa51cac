#pragma once
// Per-stage latency samples and drop counts, for the log, the status command and the benchmark.
// Samples are kept in a bounded window (the last 20 000), so a long walk does not grow memory.

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

#include <nlohmann/json.hpp>

namespace blindnav::daemon {

class LatencyWindow {
  public:
    void add(double ms);
    // Median and 99th percentile of the window; zeros when empty.
    nlohmann::json summary() const;
    std::size_t count() const;

  private:
    mutable std::mutex mutex_;
    std::vector<double> samples_;
    std::size_t next_ = 0;
    std::uint64_t total_ = 0;
};

}  // namespace blindnav::daemon
