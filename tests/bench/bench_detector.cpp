// Detector speed per frame for each shared model at 1 and 2 OpenCV threads (issue 6: about 22 ms for
// Yolo-Fastest-1.1-xl at 320 and 49 ms for YOLOX-Nano at 416 single-threaded were measured here).
#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/detect/detector.hpp"

namespace {

void run(benchmark::State& state, const char* model) {
    const std::string dir = std::string(BLINDNAV_SHARED_DIR) + "/models/" + model;
    const cv::Mat image = cv::imread(std::string(BLINDNAV_SHARED_DIR) + "/photos/dog.jpg");
    if (image.empty()) {
        state.SkipWithError("../shared is absent");
        return;
    }
    cv::setNumThreads(static_cast<int>(state.range(0)));
    const auto manifest = blindnav::detect::load_manifest(BLINDNAV_MANIFEST);
    blindnav::detect::Detector detector(blindnav::detect::find_model(manifest, model), dir);
    detector.detect(image);  // warm-up: first inference allocates the network's buffers
    for (auto _ : state)
        benchmark::DoNotOptimize(detector.detect(image).size());
}
void BM_YoloFastest(benchmark::State& state) {
    run(state, "yolo-fastest-1.1-xl");
}
void BM_YoloxNano(benchmark::State& state) {
    run(state, "yolox-nano");
}
BENCHMARK(BM_YoloFastest)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_YoloxNano)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
