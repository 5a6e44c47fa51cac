// SLAM speed at 640x480 on one core: ORB extraction (ours, and OpenCV's ORB on the same frames as the
// baseline measured in the same run) and localization-only tracking per frame in a recorded map.
// Bars (issues 4 and 5): tracking median <= 13 ms at 2000 features; localization <= 15 ms;
// threaded recording at least real time. Issue 31: what correcting a rolling shutter costs a frame
// (the same walk read by one, tracked with its readout known and ignored, in the same run).
#include <algorithm>
#include <chrono>

#include <benchmark/benchmark.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/feature/image_sharpness.hpp"
#include "core/place/map_places.hpp"
#include "core/sim/preset.hpp"
#include "core/sim/route.hpp"
#include "core/sim/simulation.hpp"
#include "core/slam/localizer.hpp"
#include "core/slam/recorder.hpp"

namespace {

using namespace blindnav;

struct Fixture {
    std::unique_ptr<sim::Simulation> sim;
    camera::CameraSettings settings;
    std::vector<cv::Mat> record, navigate;
    std::unique_ptr<slam::Recorder> recorder;
};

cv::Mat grey_of(const cv::Mat& bgr) {
    cv::Mat g;
    cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
    return g;
}

Fixture& fixture() {
    static Fixture f = [] {
        Fixture x;
        sim::SceneSpec spec;
        spec.route = sim::named_route("straight");
        spec.seed = 3;
        x.sim = std::make_unique<sim::Simulation>(spec, sim::SimCamera{},
                                                  sim::load_photos(BLINDNAV_SHARED_DIR "/photos"));
        x.settings.camera = x.sim->camera().pinhole();
        for (std::size_t i = 0; i < x.sim->frame_count(sim::Pass::record); ++i)
            x.record.push_back(grey_of(x.sim->frame(sim::Pass::record, i).bgr));
        for (std::size_t i = 0; i < x.sim->frame_count(sim::Pass::navigate); ++i)
            x.navigate.push_back(grey_of(x.sim->frame(sim::Pass::navigate, i).bgr));
        return x;
    }();
    return f;
}

void BM_OrbExtract(benchmark::State& state) {
    auto& f = fixture();
    camera::OrbSettings orb;
    orb.n_features = static_cast<int>(state.range(0));
    feature::OrbExtractor extractor(orb, f.settings.camera);
    feature::Features out;
    std::size_t i = 0;
    for (auto _ : state) {
        extractor.extract(f.navigate[i++ % f.navigate.size()], out);
        benchmark::DoNotOptimize(out.descriptors.data());
    }
}
BENCHMARK(BM_OrbExtract)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);

void BM_OpenCvOrbBaseline(benchmark::State& state) {
    auto& f = fixture();
    auto orb = cv::ORB::create(static_cast<int>(state.range(0)));
    std::vector<cv::KeyPoint> kps;
    cv::Mat desc;
    std::size_t i = 0;
    for (auto _ : state) {
        orb->detectAndCompute(f.navigate[i++ % f.navigate.size()], cv::noArray(), kps, desc);
        benchmark::DoNotOptimize(desc.data);
    }
}
BENCHMARK(BM_OpenCvOrbBaseline)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);

// The localizer's blur measure (feature::fine_detail), taken on failing frames and every 5th
// localized one: against a frame's ORB extraction above.
void BM_FineDetail(benchmark::State& state) {
    auto& f = fixture();
    std::size_t i = 0;
    for (auto _ : state)
        benchmark::DoNotOptimize(feature::fine_detail(f.navigate[i++ % f.navigate.size()]));
}
BENCHMARK(BM_FineDetail)->Unit(benchmark::kMillisecond);

// Record mode over the whole straight route, sequential: the per-frame figure includes mapping.
void BM_RecordRoutePerFrame(benchmark::State& state) {
    auto& f = fixture();
    for (auto _ : state) {
        slam::Recorder rec(f.settings, {.sequential = true});
        for (std::size_t i = 0; i < f.record.size(); ++i)
            rec.process(f.record[i], Timestamp::from_seconds(i / 30.0));
        rec.finish();
        benchmark::DoNotOptimize(rec.map().point_count());
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(f.record.size()));
}
BENCHMARK(BM_RecordRoutePerFrame)->Unit(benchmark::kSecond)->Iterations(1);

// Record mode as the daemon runs it (mapping in its thread), frames fed as fast as it takes them.
// The bar: an N-frame walk at 30 fps is recorded in at most N/30 s, the final adjustment included;
// `realtime` is (N/30 s) / wall time, at least 1.
void BM_RecordRouteThreaded(benchmark::State& state) {
    auto& f = fixture();
    for (auto _ : state) {
        const auto start = std::chrono::steady_clock::now();
        slam::Recorder rec(f.settings, {.sequential = false});
        for (std::size_t i = 0; i < f.record.size(); ++i)
            rec.process(f.record[i], Timestamp::from_seconds(i / 30.0));
        rec.finish();
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        state.counters["realtime"] = static_cast<double>(f.record.size()) / 30.0 / wall;
        benchmark::DoNotOptimize(rec.map().point_count());
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(f.record.size()));
}
BENCHMARK(BM_RecordRouteThreaded)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_LocalizeFrame(benchmark::State& state) {
    auto& f = fixture();
    static slam::Recorder* rec = [&f] {
        auto* r = new slam::Recorder(f.settings, {.sequential = true});
        for (std::size_t i = 0; i < f.record.size(); ++i)
            r->process(f.record[i], Timestamp::from_seconds(i / 30.0));
        r->finish();
        r->map().drop_unmatched_features();
        return r;
    }();
    slam::Localizer localizer(f.settings, rec->map(), place::train_vocabulary(rec->map()));
    std::size_t i = 0;
    for (auto _ : state) {
        const auto r = localizer.process(f.navigate[i % f.navigate.size()],
                                         Timestamp::from_seconds(static_cast<double>(i) / 30.0));
        ++i;
        benchmark::DoNotOptimize(r.inliers);
    }
}
BENCHMARK(BM_LocalizeFrame)->Unit(benchmark::kMillisecond)->Iterations(300);

// The straight walk (seed 3) read by the realistic preset's rolling shutter (30 ms readout) and
// nothing else of the preset. Arg 1: recorded with the readout known, so each frame is tracked from
// its rows as read and solved again corrected (slam/readout_correction); arg 0: the readout ignored
// (as a global shutter). `track_median_ms` is the median tracking time per frame (extraction
// included, mapping not: sequential mapping runs outside FrameRecord::track_ms).
struct ShutterFixture {
    camera::CameraSettings settings;
    std::vector<cv::Mat> record;
};

ShutterFixture& shutter_fixture() {
    static ShutterFixture f = [] {
        const sim::SimPreset preset = sim::sim_preset("realistic").with_only({"rolling_shutter"});
        sim::SceneSpec spec;
        spec.route = sim::named_route("straight");
        spec.seed = 3;
        sim::Simulation simulation(preset.applied_to(spec), preset.camera,
                                   sim::load_photos(BLINDNAV_SHARED_DIR "/photos"), preset.effects);
        ShutterFixture x;
        x.settings = simulation.camera_settings();
        for (std::size_t i = 0; i < simulation.frame_count(sim::Pass::record); ++i)
            x.record.push_back(grey_of(simulation.frame(sim::Pass::record, i).bgr));
        return x;
    }();
    return f;
}

void BM_RollingShutterTracking(benchmark::State& state) {
    auto& f = shutter_fixture();
    camera::CameraSettings settings = f.settings;
    if (state.range(0) == 0)
        settings.readout_s = 0;
    for (auto _ : state) {
        slam::Recorder rec(settings, {.sequential = true});
        for (std::size_t i = 0; i < f.record.size(); ++i)
            rec.process(f.record[i], Timestamp::from_seconds(static_cast<double>(i) / 30.0));
        std::vector<double> ms;
        for (const slam::FrameRecord& r : rec.frames())
            ms.push_back(r.track_ms);
        std::nth_element(ms.begin(), ms.begin() + static_cast<long>(ms.size() / 2), ms.end());
        state.counters["track_median_ms"] = ms.empty() ? 0.0 : ms[ms.size() / 2];
        benchmark::DoNotOptimize(rec.map().point_count());
    }
}
BENCHMARK(BM_RollingShutterTracking)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
