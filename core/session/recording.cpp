#include "core/session/recording.hpp"

#include <chrono>
#include <filesystem>

#include "core/common/error.hpp"
#include "core/mapfile/map_file.hpp"
#include "core/place/map_places.hpp"

namespace blindnav::session {

SavedMap save_recording(slam::Recorder& recorder, const camera::CameraSettings& settings,
                        const std::string& path) {
    if (recorder.map().keyframe_count() < 2) {
        throw Error("the recording never initialized (no map was built), so " + path + " was not written");
    }
    recorder.map().drop_unmatched_features();
    SavedMap saved;
    const auto start = std::chrono::steady_clock::now();
    const place::Vocabulary vocabulary = place::train_vocabulary(recorder.map());
    saved.vocabulary_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    saved.words = vocabulary.word_count();
    mapfile::save(path, settings, recorder.map(),
                  {{mapfile::tag(place::kVocabularySection), vocabulary.serialize()}});
    saved.bytes = std::filesystem::file_size(path);
    saved.keyframes = recorder.map().keyframe_count();
    saved.points = recorder.map().point_count();
    return saved;
}

}  // namespace blindnav::session
