#include "core/place/keyframe_database.hpp"

#include <algorithm>

namespace blindnav::place {

void KeyframeDatabase::add(data::KeyframeId kf, BowVector bow) {
    for (const auto& [w, x] : bow)
        inverted_[w].push_back(kf);
    vectors_[kf] = std::move(bow);
}

const BowVector* KeyframeDatabase::vector_of(data::KeyframeId kf) const {
    auto it = vectors_.find(kf);
    return it == vectors_.end() ? nullptr : &it->second;
}

std::vector<PlaceCandidate> KeyframeDatabase::query(const BowVector& bow, std::size_t max_results,
                                                    double min_score) const {
    std::unordered_map<data::KeyframeId, int> sharing;
    for (const auto& [w, x] : bow) {
        if (auto it = inverted_.find(w); it != inverted_.end()) {
            for (data::KeyframeId kf : it->second)
                ++sharing[kf];
        }
    }
    // Score only keyframes sharing a fair share of words with the best one (DBoW2's shortcut).
    int most = 0;
    for (const auto& [kf, n] : sharing)
        most = std::max(most, n);
    std::vector<PlaceCandidate> out;
    for (const auto& [kf, n] : sharing) {
        if (n < 0.5 * most)
            continue;
        const double s = similarity(bow, vectors_.at(kf));
        if (s >= min_score)
            out.push_back({kf, s});
    }
    std::sort(out.begin(), out.end(), [](const PlaceCandidate& a, const PlaceCandidate& b) {
        return a.score > b.score || (a.score == b.score && a.keyframe < b.keyframe);
    });
    if (out.size() > max_results)
        out.resize(max_results);
    return out;
}

}  // namespace blindnav::place
