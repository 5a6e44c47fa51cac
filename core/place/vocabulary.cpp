#include "core/place/vocabulary.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>

#include "core/common/error.hpp"
#include "core/common/splitmix64.hpp"
#include "core/mapfile/byte_stream.hpp"

namespace blindnav::place {
namespace {

// Bitwise majority of a set of descriptors: the binary "mean".
feature::Descriptor majority(const std::vector<const feature::Descriptor*>& members) {
    std::array<int, 256> ones{};
    for (const auto* d : members) {
        for (int w = 0; w < 4; ++w) {
            std::uint64_t bits = (*d)[static_cast<std::size_t>(w)];
            while (bits != 0) {
                ++ones[static_cast<std::size_t>(w * 64 + std::countr_zero(bits))];
                bits &= bits - 1;
            }
        }
    }
    feature::Descriptor out{};
    for (int b = 0; b < 256; ++b) {
        if (2 * ones[static_cast<std::size_t>(b)] > static_cast<int>(members.size()))
            out[static_cast<std::size_t>(b / 64)] |= 1ULL << (b % 64);
    }
    return out;
}

constexpr std::uint32_t kMaxNodes = 2'000'000;

}  // namespace

void Vocabulary::build(std::uint32_t node, std::vector<const feature::Descriptor*>& members, int level,
                       const VocabularyOptions& o, SplitMix64& rng) {
    nodes_[node].centre = majority(members);
    const auto k = static_cast<std::size_t>(o.branching);
    if (level == o.levels || members.size() <= k) {
        nodes_[node].word = static_cast<std::int32_t>(words_++);
        return;
    }
    // k-means++ seeding in Hamming space, then k-majority rounds.
    std::vector<feature::Descriptor> centres{*members[rng.next() % members.size()]};
    std::vector<int> dist(members.size());
    while (centres.size() < k) {
        long total = 0;
        for (std::size_t i = 0; i < members.size(); ++i) {
            int best = 256;
            for (const auto& c : centres)
                best = std::min(best, feature::hamming(*members[i], c));
            dist[i] = best * best;
            total += dist[i];
        }
        if (total == 0)
            break;
        long pick = static_cast<long>(rng.next() % static_cast<std::uint64_t>(total));
        std::size_t i = 0;
        while (pick >= dist[i])
            pick -= dist[i++];
        centres.push_back(*members[i]);
    }
    std::vector<std::vector<const feature::Descriptor*>> groups;
    for (int it = 0; it < o.iterations; ++it) {
        groups.assign(centres.size(), {});
        for (const auto* d : members) {
            std::size_t best = 0;
            int best_d = 257;
            for (std::size_t c = 0; c < centres.size(); ++c) {
                const int h = feature::hamming(*d, centres[c]);
                if (h < best_d) {
                    best_d = h;
                    best = c;
                }
            }
            groups[best].push_back(d);
        }
        groups.erase(std::remove_if(groups.begin(), groups.end(), [](const auto& g) { return g.empty(); }),
                     groups.end());
        std::vector<feature::Descriptor> updated;
        for (const auto& g : groups)
            updated.push_back(majority(g));
        if (updated == centres)
            break;
        centres = std::move(updated);
    }
    if (groups.size() < 2) {  // identical descriptors: nothing to split
        nodes_[node].word = static_cast<std::int32_t>(words_++);
        return;
    }
    const auto first = static_cast<std::uint32_t>(nodes_.size());
    nodes_[node].first_child = first;
    nodes_[node].child_count = static_cast<std::uint32_t>(groups.size());
    nodes_.resize(nodes_.size() + groups.size());
    for (std::size_t c = 0; c < groups.size(); ++c)
        build(first + static_cast<std::uint32_t>(c), groups[c], level + 1, o, rng);
}

Vocabulary Vocabulary::train(const std::vector<std::vector<feature::Descriptor>>& documents,
                             const VocabularyOptions& o) {
    Vocabulary v;
    std::vector<const feature::Descriptor*> all;
    for (const auto& doc : documents) {
        for (const auto& d : doc)
            all.push_back(&d);
    }
    if (all.empty())
        return v;
    SplitMix64 rng{o.seed};
    v.nodes_.resize(1);
    v.build(0, all, 0, o, rng);
    // idf: log(N / n_i), n_i the documents that contain word i.
    std::vector<int> containing(v.words_, 0);
    for (const auto& doc : documents) {
        std::vector<WordId> words;
        for (const auto& d : doc)
            words.push_back(v.word(d));
        std::sort(words.begin(), words.end());
        words.erase(std::unique(words.begin(), words.end()), words.end());
        for (WordId w : words)
            ++containing[w];
    }
    v.idf_.resize(v.words_);
    for (std::size_t w = 0; w < v.words_; ++w) {
        v.idf_[w] = std::log(static_cast<double>(documents.size()) / std::max(1, containing[w]));
    }
    return v;
}

WordId Vocabulary::word(const feature::Descriptor& d) const {
    std::uint32_t n = 0;
    while (nodes_[n].child_count > 0) {
        std::uint32_t best = nodes_[n].first_child;
        int best_d = 257;
        for (std::uint32_t c = nodes_[n].first_child; c < nodes_[n].first_child + nodes_[n].child_count;
             ++c) {
            const int h = feature::hamming(d, nodes_[c].centre);
            if (h < best_d) {
                best_d = h;
                best = c;
            }
        }
        n = best;
    }
    return static_cast<WordId>(nodes_[n].word);
}

BowVector Vocabulary::transform(const std::vector<feature::Descriptor>& descriptors) const {
    BowVector out;
    if (empty() || descriptors.empty())
        return out;
    std::vector<WordId> words;
    words.reserve(descriptors.size());
    for (const auto& d : descriptors)
        words.push_back(word(d));
    std::sort(words.begin(), words.end());
    double total = 0;
    for (std::size_t i = 0; i < words.size();) {
        std::size_t j = i;
        while (j < words.size() && words[j] == words[i])
            ++j;
        const double x = idf_[words[i]] * static_cast<double>(j - i);
        if (x > 0)
            out.emplace_back(words[i], x);
        total += x;
        i = j;
    }
    if (total <= 0)
        return {};
    for (auto& [w, x] : out)
        x /= total;
    return out;
}

double similarity(const BowVector& a, const BowVector& b) {
    // DBoW2's L1 score: 1 - |a - b|_1 / 2, summed over the common words only.
    double s = 0;
    auto i = a.begin();
    auto j = b.begin();
    while (i != a.end() && j != b.end()) {
        if (i->first < j->first) {
            ++i;
        } else if (j->first < i->first) {
            ++j;
        } else {
            s += std::abs(i->second) + std::abs(j->second) - std::abs(i->second - j->second);
            ++i;
            ++j;
        }
    }
    return 0.5 * s;
}

std::vector<std::uint8_t> Vocabulary::serialize() const {
    mapfile::ByteWriter w;
    w.put(static_cast<std::uint64_t>(nodes_.size()));
    for (const Node& n : nodes_) {
        w.put_bytes(n.centre.data(), sizeof(n.centre));
        w.put(n.first_child);
        w.put(n.child_count);
        w.put(n.word);
    }
    w.put(static_cast<std::uint64_t>(idf_.size()));
    for (double x : idf_)
        w.put(x);
    return w.bytes();
}

Vocabulary Vocabulary::deserialize(const std::vector<std::uint8_t>& bytes, const std::string& origin) {
    mapfile::ByteReader r(bytes.data(), bytes.size(), origin + " [plrc]");
    Vocabulary v;
    const auto n = r.count("vocabulary node count", 32 + 12, kMaxNodes);
    if (n == 0)
        r.fail("empty vocabulary");
    v.nodes_.resize(n);
    std::vector<bool> is_child(n, false);
    for (std::uint64_t i = 0; i < n; ++i) {
        Node& node = v.nodes_[i];
        r.get_bytes(node.centre.data(), sizeof(node.centre), "vocabulary node");
        node.first_child = r.get<std::uint32_t>("first child");
        node.child_count = r.get<std::uint32_t>("child count");
        node.word = r.get<std::int32_t>("word");
        if (node.child_count > 0) {
            // Children come after their parent (no cycles), inside the table, each with one parent.
            if (node.first_child <= i || node.child_count > 64 ||
                node.first_child + std::uint64_t{node.child_count} > n || node.word != -1) {
                r.fail("vocabulary node " + std::to_string(i) + " is malformed");
            }
        } else if (node.word < 0) {
            r.fail("vocabulary leaf " + std::to_string(i) + " has no word");
        }
    }
    for (std::uint64_t i = 0; i < n; ++i) {
        for (std::uint32_t c = v.nodes_[i].first_child; c < v.nodes_[i].first_child + v.nodes_[i].child_count;
             ++c) {
            if (is_child[c])
                r.fail("vocabulary node " + std::to_string(c) + " has two parents");
            is_child[c] = true;
        }
    }
    std::vector<bool> word_seen;
    for (std::uint64_t i = 0; i < n; ++i) {
        if (i > 0 && !is_child[i])
            r.fail("vocabulary node " + std::to_string(i) + " is not in the tree");
        if (v.nodes_[i].child_count == 0)
            ++v.words_;
    }
    word_seen.assign(v.words_, false);
    for (const Node& node : v.nodes_) {
        if (node.child_count > 0)
            continue;
        const auto w = static_cast<std::size_t>(node.word);
        if (w >= v.words_ || word_seen[w])
            r.fail("vocabulary words are not numbered 0..n-1 once each");
        word_seen[w] = true;
    }
    const auto ni = r.count("idf count", 8, kMaxNodes);
    if (ni != v.words_)
        r.fail("idf table does not match the words");
    v.idf_.resize(ni);
    for (double& x : v.idf_) {
        x = r.finite("idf weight");
        if (x < 0)
            r.fail("negative idf weight");
    }
    if (r.remaining() != 0)
        r.fail("unexpected bytes after the vocabulary");
    return v;
}

}  // namespace blindnav::place
