#pragma once
// A point in time in integer nanoseconds. Capture stamps come from a monotonic clock (or from the
// sequence file on replay); integers keep ordering and differences exact where doubles drift.

#include <chrono>
#include <cmath>
#include <compare>
#include <cstdint>

namespace blindnav {

class Timestamp {
  public:
    constexpr Timestamp() = default;

    static constexpr Timestamp from_ns(std::int64_t ns) { return Timestamp(ns); }
    static Timestamp from_seconds(double s) {
        return Timestamp(static_cast<std::int64_t>(std::llround(s * 1e9)));
    }
    static Timestamp now_monotonic() {
        const auto since = std::chrono::steady_clock::now().time_since_epoch();
        return Timestamp(std::chrono::duration_cast<std::chrono::nanoseconds>(since).count());
    }

    constexpr std::int64_t ns() const { return ns_; }
    constexpr double seconds() const { return static_cast<double>(ns_) * 1e-9; }

    constexpr auto operator<=>(const Timestamp&) const = default;
    // Signed difference in seconds.
    constexpr double operator-(const Timestamp& other) const {
        return static_cast<double>(ns_ - other.ns_) * 1e-9;
    }

  private:
    constexpr explicit Timestamp(std::int64_t ns) : ns_(ns) {}
    std::int64_t ns_ = 0;
};

}  // namespace blindnav
