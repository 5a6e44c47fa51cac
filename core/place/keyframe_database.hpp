#pragma once
// Which keyframes look like this image: an inverted index from words to the keyframes that contain
// them, scored by bag-of-words similarity (only keyframes that share a word are ever looked at).

#include <unordered_map>
#include <vector>

#include "core/data/ids.hpp"
#include "core/place/vocabulary.hpp"

namespace blindnav::place {

struct PlaceCandidate {
    data::KeyframeId keyframe = data::kNone;
    double score = 0;
};

class KeyframeDatabase {
  public:
    void add(data::KeyframeId kf, BowVector bow);
    // Best `max_results` keyframes by similarity, best first, those below `min_score` left out.
    std::vector<PlaceCandidate> query(const BowVector& bow, std::size_t max_results,
                                      double min_score = 0.0) const;
    std::size_t size() const { return vectors_.size(); }
    const BowVector* vector_of(data::KeyframeId kf) const;

  private:
    std::unordered_map<data::KeyframeId, BowVector> vectors_;
    std::unordered_map<WordId, std::vector<data::KeyframeId>> inverted_;
};

}  // namespace blindnav::place
