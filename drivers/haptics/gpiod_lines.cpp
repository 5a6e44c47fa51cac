#include "drivers/haptics/gpiod_lines.hpp"

#include <cerrno>
#include <cstring>

#include <gpiod.h>

#include "core/common/error.hpp"

namespace blindnav::drivers {

GpiodLines::GpiodLines(const std::string& chip, const std::vector<unsigned>& offsets) {
    chip_ = gpiod_chip_open_lookup(chip.c_str());
    if (!chip_)
        throw Error("haptics: no GPIO chip '" + chip + "' (" + std::strerror(errno) + ")");
    for (unsigned offset : offsets) {
        gpiod_line* line = gpiod_chip_get_line(chip_, offset);
        if (!line || gpiod_line_request_output(line, "blindnavd", 0) != 0) {
            const std::string why = std::strerror(errno);
            for (gpiod_line* l : lines_)
                gpiod_line_release(l);
            gpiod_chip_close(chip_);
            throw Error("haptics: cannot drive line " + std::to_string(offset) + " of " + chip + " (" + why +
                        ")");
        }
        lines_.push_back(line);
    }
}

GpiodLines::~GpiodLines() {
    for (gpiod_line* l : lines_) {
        gpiod_line_set_value(l, 0);
        gpiod_line_release(l);
    }
    gpiod_chip_close(chip_);
}

void GpiodLines::set(std::size_t line, bool on) {
    if (line < lines_.size())
        gpiod_line_set_value(lines_[line], on ? 1 : 0);
}

}  // namespace blindnav::drivers
