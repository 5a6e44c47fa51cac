#pragma once
// On/off outputs (the vibration motors' driver transistors). The GPIO backend drives real lines
// through libgpiod; the in-process backend records every change, for tests and for machines
// without GPIO.

#include <chrono>
#include <cstddef>
#include <mutex>
#include <vector>

namespace blindnav::drivers {

class OutputLines {
  public:
    virtual ~OutputLines() = default;
    virtual std::size_t count() const = 0;
    virtual void set(std::size_t line, bool on) = 0;
};

struct LineChange {
    std::chrono::steady_clock::time_point when;
    std::size_t line = 0;
    bool on = false;
};

class InProcessLines final : public OutputLines {
  public:
    explicit InProcessLines(std::size_t count) : state_(count, false) {}
    std::size_t count() const override { return state_.size(); }
    void set(std::size_t line, bool on) override;

    bool is_on(std::size_t line) const;
    std::vector<LineChange> changes() const;

  private:
    mutable std::mutex mutex_;
    std::vector<bool> state_;
    std::vector<LineChange> changes_;
};

}  // namespace blindnav::drivers
