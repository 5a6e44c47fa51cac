#pragma once
// Place recognition data of a route map: a vocabulary trained on its keyframes' descriptors (those
// that see a map point: the ones localization can use) and the index of its keyframes.

#include "core/data/map.hpp"
#include "core/place/keyframe_database.hpp"
#include "core/place/vocabulary.hpp"

namespace blindnav::place {

// Section tag under which map files keep the vocabulary.
inline constexpr char kVocabularySection[5] = "plrc";

Vocabulary train_vocabulary(const data::Map& map, const VocabularyOptions& options = {});
// Descriptors of a keyframe's features that see a map point.
std::vector<feature::Descriptor> mapped_descriptors(const data::Keyframe& kf);
KeyframeDatabase index_keyframes(const data::Map& map, const Vocabulary& vocabulary);

}  // namespace blindnav::place
