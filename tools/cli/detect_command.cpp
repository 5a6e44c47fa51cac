// `blindnav detect`: runs a detector model from the manifest on one image (JSON detections, optional
// annotated copy) or over a sequence (ms per frame).

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/detect/detector.hpp"
#include "core/io/image_file.hpp"
#include "core/io/image_sequence.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/model_paths.hpp"
#include "tools/cli/progress.hpp"

namespace blindnav::cli {
namespace {

struct DetectArgs {
    std::string model, image, images, out, manifest;
    float threshold = 0.35f;
    int threads = 1;
    bool all_classes = false;
};

nlohmann::json to_json(const std::vector<detect::Detection>& ds) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& d : ds) {
        out.push_back(
            {{"class", d.label}, {"score", d.score}, {"box", {d.box.x, d.box.y, d.box.width, d.box.height}}});
    }
    return out;
}

void run(const DetectArgs& a) {
    if (a.image.empty() == a.images.empty())
        throw Error("give exactly one of --image and --images");
    if (a.threads < 1 || a.threads > 64)
        throw Error("--threads must be in [1, 64]");
    cv::setNumThreads(a.threads);
    const auto [name, dir] = resolve_model(a.model);
    const auto manifest = detect::load_manifest(a.manifest.empty() ? default_manifest() : a.manifest);
    detect::DetectorOptions options;
    options.score_threshold = a.threshold;
    if (!a.all_classes)
        options.classes = detect::walker_classes();
    detect::Detector detector(detect::find_model(manifest, name), dir, options);
    if (!a.image.empty()) {
        const cv::Mat image =
            io::read_colour_image(a.image);  // the detector takes colour; throws, naming the file
        const auto ds = detector.detect(image);
        if (!a.out.empty()) {
            cv::Mat annotated = image.clone();
            for (const auto& d : ds) {
                cv::rectangle(annotated, d.box, cv::Scalar(0, 255, 0), 2);
                cv::putText(annotated, d.label,
                            cv::Point(static_cast<int>(d.box.x), static_cast<int>(d.box.y) + 14),
                            cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 255, 0), 1);
            }
            io::write_image(a.out, annotated);
        }
        std::cout << nlohmann::json{{"model", name}, {"detections", to_json(ds)}}.dump() << std::endl;
        return;
    }
    auto seq = io::open_image_sequence(a.images, {});
    Progress progress("detect");
    std::vector<double> ms;
    std::size_t frames = 0, detections = 0;
    while (auto img = seq->next()) {
        // Sequences are read in grey (SLAM's input); the detector takes it as it is.
        const auto t0 = std::chrono::steady_clock::now();
        detections += detector.detect(img->grey).size();
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        progress.update(++frames, std::max(frames, seq->size()));
    }
    std::sort(ms.begin(), ms.end());
    std::cout << nlohmann::json{{"model", name},
                                {"frames", frames},
                                {"detections", detections},
                                {"threads", a.threads},
                                {"median_ms", ms.empty() ? 0 : ms[ms.size() / 2]}}
                     .dump()
              << std::endl;
}

}  // namespace

void add_detect_command(CLI::App& app) {
    auto a = std::make_shared<DetectArgs>();
    CLI::App* cmd = app.add_subcommand("detect", "run an obstacle detector on an image or a sequence");
    cmd->add_option("--model", a->model, "manifest model name or model folder")->required();
    cmd->add_option("--image", a->image, "one image: prints JSON detections");
    cmd->add_option("--images", a->images, "a sequence: reports ms per frame");
    cmd->add_option("--out", a->out, "annotated copy of --image");
    cmd->add_option("--manifest", a->manifest, "model manifest (default models/manifest.json)");
    cmd->add_option("--threshold", a->threshold, "score threshold");
    cmd->add_option("--threads", a->threads, "OpenCV threads");
    cmd->add_flag("--all-classes", a->all_classes,
                  "every COCO class, not only those that matter to a walker");
    cmd->callback([a] { run(*a); });
}

}  // namespace blindnav::cli
