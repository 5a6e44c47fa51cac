#include "drivers/camera/replay_source.hpp"

#include <thread>

#include "core/common/error.hpp"

namespace blindnav::drivers {

ReplaySource::ReplaySource(const ReplaySettings& settings)
    : settings_(settings),
      sequence_(io::open_image_sequence(settings.path, {.fps = settings.fps, .colour = settings.colour})) {}

CaptureResult ReplaySource::next() {
    CaptureResult r;
    std::optional<io::SequenceImage> img;
    try {
        img = sequence_->next();
    } catch (const Error& e) {
        r.status = SourceStatus::disconnected;  // a hole in the sequence: like a camera that failed
        r.message = e.what();
        return r;
    }
    if (!img) {
        r.status = SourceStatus::ended;
        r.message = settings_.path + ": end of sequence";
        return r;
    }
    if (first_t_ < 0) {
        first_t_ = img->t;
        start_ = std::chrono::steady_clock::now();
    }
    if (settings_.real_time) {
        const auto due = start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>(img->t - first_t_));
        std::this_thread::sleep_until(due);
    }
    r.status = SourceStatus::frame;
    r.frame.grey = std::move(img->grey);
    r.frame.bgr = std::move(img->bgr);
    r.frame.t = img->t;
    r.frame.sequence = count_++;
    return r;
}

std::string ReplaySource::describe() const {
    return std::string("replay of ") + settings_.path + (settings_.real_time ? " (real time)" : " (fast)");
}

}  // namespace blindnav::drivers
