#pragma once
// A binary bag-of-words vocabulary for place recognition: a k-ary tree of ORB descriptors trained by
// k-majority clustering (the DBoW2 scheme), with tf-idf word weights. It is trained from the
// route's own keyframes when recording ends, so nothing is downloaded and the words fit the place;
// the map file keeps it (section "plrc").

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/common/splitmix64.hpp"
#include "core/feature/features.hpp"

namespace blindnav::place {

using WordId = std::uint32_t;
// Sparse, L1-normalized word weights, sorted by word.
using BowVector = std::vector<std::pair<WordId, double>>;

struct VocabularyOptions {
    int branching = 10;
    int levels = 4;      // up to branching^levels words
    int iterations = 8;  // k-majority rounds per node
    std::uint64_t seed = 1;
};

class Vocabulary {
  public:
    Vocabulary() = default;
    // `documents`: the descriptors of each training image (keyframe), for the idf weights.
    static Vocabulary train(const std::vector<std::vector<feature::Descriptor>>& documents,
                            const VocabularyOptions& options = {});

    bool empty() const { return words_ == 0; }
    std::size_t word_count() const { return words_; }
    WordId word(const feature::Descriptor& d) const;
    BowVector transform(const std::vector<feature::Descriptor>& descriptors) const;

    std::vector<std::uint8_t> serialize() const;
    // Validates the tree fully; throws blindnav::Error naming `origin` on anything malformed.
    static Vocabulary deserialize(const std::vector<std::uint8_t>& bytes, const std::string& origin);

    bool operator==(const Vocabulary& o) const = default;

  private:
    struct Node {
        feature::Descriptor centre{};
        std::uint32_t first_child = 0;  // children are contiguous; 0 children: a leaf
        std::uint32_t child_count = 0;
        std::int32_t word = -1;  // leaves only
        bool operator==(const Node& o) const = default;
    };
    void build(std::uint32_t node, std::vector<const feature::Descriptor*>& members, int level,
               const VocabularyOptions& options, SplitMix64& rng);

    std::vector<Node> nodes_;  // nodes_[0] is the root
    std::vector<double> idf_;  // per word
    std::size_t words_ = 0;
};

// L1 similarity of two bag-of-words vectors, in [0, 1] (1: identical).
double similarity(const BowVector& a, const BowVector& b);

}  // namespace blindnav::place
