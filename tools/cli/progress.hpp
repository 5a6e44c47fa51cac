#pragma once
// Progress of long offline jobs on stderr: a line that rewrites itself on a terminal, a line per
// tenth of the work otherwise (logs and CI).

#include <cstddef>
#include <cstdio>
#include <string>

#include <unistd.h>

namespace blindnav::cli {

class Progress {
  public:
    explicit Progress(std::string what) : what_(std::move(what)), tty_(isatty(STDERR_FILENO) == 1) {}

    void update(std::size_t done, std::size_t total) {
        if (total == 0)
            return;
        const int tenth = static_cast<int>(10 * done / total);
        if (tty_) {
            std::fprintf(stderr, "\r%s: %zu/%zu (%d%%)", what_.c_str(), done, total,
                         static_cast<int>(100 * done / total));
            if (done == total)
                std::fputc('\n', stderr);
        } else if (tenth != last_tenth_ || done == total) {
            std::fprintf(stderr, "%s: %zu/%zu (%d%%)\n", what_.c_str(), done, total,
                         static_cast<int>(100 * done / total));
        }
        last_tenth_ = tenth;
        std::fflush(stderr);
    }

  private:
    std::string what_;
    bool tty_;
    int last_tenth_ = -1;
};

}  // namespace blindnav::cli
