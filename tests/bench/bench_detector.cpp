// Detector speed per frame for each shared model at 1 and 2 OpenCV threads (issue 6: about 22 ms for
// Yolo-Fastest-1.1-xl at 320 and 49 ms for YOLOX-Nano at 416 single-threaded were measured here).
#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "core/detect/detector.hpp"

namespace {

// The test photo, with OpenCV's thread count set from the benchmark's argument; empty (and the
// benchmark skipped) when ../shared is absent.
cv::Mat prepare(benchmark::State& state) {
    cv::Mat image = cv::imread(std::string(BLINDNAV_SHARED_DIR) + "/photos/dog.jpg");
    if (image.empty()) {
        state.SkipWithError("../shared is absent");
        return image;
    }
    cv::setNumThreads(static_cast<int>(state.range(0)));
    return image;
}

void run(benchmark::State& state, const char* model) {
    const std::string dir = std::string(BLINDNAV_SHARED_DIR) + "/models/" + model;
    const cv::Mat image = prepare(state);
    if (image.empty())
        return;
    const auto manifest = blindnav::detect::load_manifest(BLINDNAV_MANIFEST);
    blindnav::detect::Detector detector(blindnav::detect::find_model(manifest, model), dir);
    detector.detect(image);  // warm-up: first inference allocates the network's buffers
    for (auto _ : state)
        benchmark::DoNotOptimize(detector.detect(image).size());
}
// The bare OpenCV pipeline for the same model (preprocess + forward, no decoding): the baseline
// measured in the same run, so that a slow machine is not taken for a slow detector.
void run_bare(benchmark::State& state, const char* model) {
    const std::string dir = std::string(BLINDNAV_SHARED_DIR) + "/models/" + model;
    const cv::Mat image = prepare(state);
    if (image.empty())
        return;
    const auto manifest = blindnav::detect::load_manifest(BLINDNAV_MANIFEST);
    const auto& entry = blindnav::detect::find_model(manifest, model);
    cv::dnn::Net net = entry.format == "darknet"
                           ? cv::dnn::readNetFromDarknet(dir + "/" + entry.files.at("config").name,
                                                         dir + "/" + entry.files.at("weights").name)
                           : cv::dnn::readNetFromONNX(dir + "/" + entry.files.at("model").name);
    const cv::Size input(entry.input_width, entry.input_height);
    const auto once = [&] {
        cv::Mat blob;
        if (entry.resize == blindnav::detect::ResizeMode::letterbox_top_left) {
            const double r = std::min(input.width / double(image.cols), input.height / double(image.rows));
            cv::Mat canvas(input, CV_8UC3, cv::Scalar::all(entry.pad)), resized;
            cv::resize(image, resized, cv::Size(int(image.cols * r), int(image.rows * r)));
            resized.copyTo(canvas(cv::Rect(0, 0, resized.cols, resized.rows)));
            blob =
                cv::dnn::blobFromImage(canvas, entry.scale, cv::Size(), cv::Scalar(), entry.swap_rb, false);
        } else {
            blob = cv::dnn::blobFromImage(image, entry.scale, input, cv::Scalar(), entry.swap_rb, false);
        }
        net.setInput(blob);
        std::vector<cv::Mat> outs;
        net.forward(outs, net.getUnconnectedOutLayersNames());
        return outs.size();
    };
    once();
    for (auto _ : state)
        benchmark::DoNotOptimize(once());
}
void BM_BareOpenCV_YoloFastest(benchmark::State& state) {
    run_bare(state, "yolo-fastest-1.1-xl");
}
void BM_BareOpenCV_YoloxNano(benchmark::State& state) {
    run_bare(state, "yolox-nano");
}
BENCHMARK(BM_BareOpenCV_YoloFastest)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BareOpenCV_YoloxNano)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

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
