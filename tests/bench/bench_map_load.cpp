// Loading a large route map: 1000 keyframes with about 700 mapped features each (a 300 m route), from
// bytes to a localizer ready for its first frame (decode and validate, vocabulary, keyframe index).
// Bar (issue 5): at most 300 ms.
#include <chrono>

#include <benchmark/benchmark.h>

#include "core/mapfile/map_file.hpp"
#include "core/place/map_places.hpp"
#include "core/slam/localizer.hpp"
#include "tests/support/map_fixture.hpp"

namespace {

using namespace blindnav;

const std::vector<std::uint8_t>& big_map() {
    static const std::vector<std::uint8_t> bytes = [] {
        data::Map map;
        test::build_fixture_map(map, 1000, 60000, 3);
        const place::Vocabulary v = place::train_vocabulary(map);
        return mapfile::encode(test::fixture_settings(), map,
                               {{mapfile::tag(place::kVocabularySection), v.serialize()}});
    }();
    return bytes;
}

void BM_LoadMap1000Keyframes(benchmark::State& state) {
    const auto& bytes = big_map();
    std::size_t features = 0;
    double decode_ms = 0, vocabulary_ms = 0, index_ms = 0;
    using clock = std::chrono::steady_clock;
    auto ms = [](clock::time_point a) {
        return std::chrono::duration<double, std::milli>(clock::now() - a).count();
    };
    for (auto _ : state) {
        auto t = clock::now();
        mapfile::RouteMap route = mapfile::decode(bytes.data(), bytes.size(), "bench");
        decode_ms += ms(t);
        t = clock::now();
        place::Vocabulary v = place::Vocabulary::deserialize(
            route.extra_sections.at(mapfile::tag(place::kVocabularySection)), "bench");
        vocabulary_ms += ms(t);
        t = clock::now();
        slam::Localizer localizer(route.settings, *route.map, std::move(v));
        index_ms += ms(t);
        benchmark::DoNotOptimize(&localizer);
        features = 0;
        for (data::KeyframeId id : route.map->keyframes_in_order())
            features += route.map->keyframe(id)->features().size();
    }
    const double n = static_cast<double>(state.iterations());
    state.counters["decode_ms"] = decode_ms / n;
    state.counters["vocabulary_ms"] = vocabulary_ms / n;
    state.counters["localizer_ms"] = index_ms / n;
    state.counters["keyframes"] = 1000;
    state.counters["features_per_keyframe"] = static_cast<double>(features) / 1000.0;
    state.counters["megabytes"] = static_cast<double>(bytes.size()) / 1e6;
}
BENCHMARK(BM_LoadMap1000Keyframes)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
