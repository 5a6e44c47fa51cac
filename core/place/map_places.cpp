#include "core/place/map_places.hpp"

#include <algorithm>
#include <atomic>
#include <thread>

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
    // Loading a map waits on this (a 1000-keyframe map spends a third of its load here): the
    // keyframes' word vectors are independent, so they are computed on every core, then indexed in
    // route order (the database is the same whatever the thread count).
    const std::vector<data::KeyframeId> order = map.keyframes_in_order();
    std::vector<BowVector> vectors(order.size());
    const std::size_t workers = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1,
                                                        std::max<std::size_t>(1, order.size() / 64));
    std::atomic<std::size_t> next{0};
    const auto work = [&] {
        for (std::size_t k; (k = next.fetch_add(1)) < order.size();)
            vectors[k] = vocabulary.transform(mapped_descriptors(*map.keyframe(order[k])));
    };
    std::vector<std::thread> pool;
    for (std::size_t w = 1; w < workers; ++w)
        pool.emplace_back(work);
    work();
    for (std::thread& t : pool)
        t.join();
    KeyframeDatabase db;
    for (std::size_t k = 0; k < order.size(); ++k)
        db.add(order[k], std::move(vectors[k]));
    return db;
}

}  // namespace blindnav::place
