#pragma once
// Vibration motor lines on a GPIO chip through libgpiod (Debian's libgpiod 1.6 API). Lines are
// requested as outputs, initially off, under the consumer name "blindnavd", and driven off again
// when released.

#include <string>
#include <vector>

#include "drivers/haptics/output_lines.hpp"

struct gpiod_chip;
struct gpiod_line;

namespace blindnav::drivers {

class GpiodLines final : public OutputLines {
  public:
    // `chip` is a name ("gpiochip0"), a path or a number. Throws blindnav::Error naming the chip and
    // line when one cannot be had (missing chip, line in use, no permission).
    GpiodLines(const std::string& chip, const std::vector<unsigned>& offsets);
    ~GpiodLines() override;
    GpiodLines(const GpiodLines&) = delete;
    GpiodLines& operator=(const GpiodLines&) = delete;

    std::size_t count() const override { return lines_.size(); }
    void set(std::size_t line, bool on) override;

  private:
    gpiod_chip* chip_ = nullptr;
    std::vector<gpiod_line*> lines_;
};

}  // namespace blindnav::drivers
