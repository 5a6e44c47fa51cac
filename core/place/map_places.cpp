#include "core/place/map_places.hpp"

namespace blindnav::place {

std::vector<feature::Descriptor> mapped_descriptors(const data::Keyframe& kf) {
    std::vector<feature::Descriptor> out;
    for (std::size_t i = 0; i < kf.features().size(); ++i) {
        if (kf.point(i) != data::kNone)
            out.push_back(kf.features().descriptors[i]);
    }
    return out;
}

Vocabulary train_vocabulary(const data::Map& map, const VocabularyOptions& options) {
    std::vector<std::vector<feature::Descriptor>> documents;
    for (data::KeyframeId id : map.keyframes_in_order())
        documents.push_back(mapped_descriptors(*map.keyframe(id)));
    return Vocabulary::train(documents, options);
}

KeyframeDatabase index_keyframes(const data::Map& map, const Vocabulary& vocabulary) {
    KeyframeDatabase db;
    for (data::KeyframeId id : map.keyframes_in_order())
        db.add(id, vocabulary.transform(mapped_descriptors(*map.keyframe(id))));
    return db;
}

}  // namespace blindnav::place
