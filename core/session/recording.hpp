#pragma once
// The end of a recording: what a finished Recorder leaves is made into a route map file (unmatched
// features dropped, a place-recognition vocabulary trained on the route's own descriptors) and
// written atomically.

#include <cstdint>
#include <string>

#include "core/camera/camera_settings.hpp"
#include "core/slam/recorder.hpp"

namespace blindnav::session {

struct SavedMap {
    std::uintmax_t bytes = 0;
    std::size_t keyframes = 0, points = 0, words = 0;
    double vocabulary_seconds = 0;
};

// `recorder.finish()` must have been called. Throws blindnav::Error when the recording never
// initialized (there is no map to save) or the file cannot be written; an older file at `path`
// is then left as it was.
SavedMap save_recording(slam::Recorder& recorder, const camera::CameraSettings& settings,
                        const std::string& path);

}  // namespace blindnav::session
