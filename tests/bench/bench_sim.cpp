// Synthetic-route rendering speed at 640x480 on one core: the renderer alone, and a whole frame
// (render, labels, camera effects). The bar is 60 frames/s (16.7 ms).
#include <benchmark/benchmark.h>

#include "core/sim/route.hpp"
#include "core/sim/simulation.hpp"

namespace {

blindnav::sim::Simulation& simulation() {
    static blindnav::sim::Simulation sim = [] {
        blindnav::sim::SceneSpec spec;
        spec.route = blindnav::sim::named_route("L");
        spec.seed = 3;
        return blindnav::sim::Simulation(spec, {}, blindnav::sim::load_photos(BLINDNAV_SHARED_DIR "/photos"));
    }();
    return sim;
}

void BM_RenderIdeal(benchmark::State& state) {
    auto& sim = simulation();
    const auto& samples = sim.samples(blindnav::sim::Pass::navigate);
    blindnav::sim::Renderer renderer(sim.world(blindnav::sim::Pass::navigate), sim.camera().pinhole());
    blindnav::sim::RenderTarget target;
    std::size_t i = 0;
    for (auto _ : state) {
        renderer.render(samples[i++ % samples.size()].camera_to_world, target);
        benchmark::DoNotOptimize(target.bgr.data);
    }
    state.counters["fps"] =
        benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderIdeal)->Unit(benchmark::kMillisecond);

void BM_FullFrame(benchmark::State& state) {
    auto& sim = simulation();
    std::size_t i = 0;
    for (auto _ : state) {
        auto f =
            sim.frame(blindnav::sim::Pass::navigate, i++ % sim.frame_count(blindnav::sim::Pass::navigate));
        benchmark::DoNotOptimize(f.bgr.data);
    }
    state.counters["fps"] =
        benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FullFrame)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
