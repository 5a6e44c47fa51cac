#include "drivers/camera/reconnecting_camera.hpp"

#include <thread>

#include "core/common/error.hpp"

namespace blindnav::drivers {

ReconnectingCamera::ReconnectingCamera(Opener open, double retry_s, Listener on_change)
    : open_(std::move(open)), retry_(retry_s), on_change_(std::move(on_change)) {
    try_open();
}

void ReconnectingCamera::try_open() {
    next_try_ = std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(retry_);
    try {
        source_ = open_();
        last_error_.clear();
        ever_reported_ = true;
        on_change_(CameraLink::connected, source_->describe());
    } catch (const Error& e) {
        source_.reset();
        // Said once per distinct problem, not every retry.
        if (!ever_reported_ || e.what() != last_error_) {
            on_change_(CameraLink::waiting, e.what());
            ever_reported_ = true;
        }
        last_error_ = e.what();
    }
}

CaptureResult ReconnectingCamera::next() {
    if (!source_) {
        if (std::chrono::steady_clock::now() < next_try_) {
            // Wait in short steps so that a stop request is seen quickly by the caller.
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            return {SourceStatus::timeout, {}, {}};
        }
        try_open();
        if (!source_)
            return {SourceStatus::timeout, {}, {}};
    }
    CaptureResult r = source_->next();
    if (r.status == SourceStatus::disconnected) {
        source_.reset();
        last_error_ = r.message;
        on_change_(CameraLink::waiting, r.message);
        next_try_ = std::chrono::steady_clock::now() +
                    std::chrono::duration_cast<std::chrono::steady_clock::duration>(retry_);
        r.status = SourceStatus::timeout;  // the caller keeps going; the link state tells the rest
    } else if (r.status == SourceStatus::frame) {
        r.frame.sequence = sequence_++;
    }
    return r;
}

std::string ReconnectingCamera::describe() const {
    return source_ ? source_->describe() : "camera (waiting: " + last_error_ + ")";
}

}  // namespace blindnav::drivers
