#include "core/detect/detector.hpp"

#include <filesystem>
#include <fstream>

#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"

namespace blindnav::detect {

const std::set<std::string>& walker_classes() {
    static const std::set<std::string> classes = {
        "person", "bicycle",      "car",           "motorbike",    "motorcycle",   "bus",
        "truck",  "train",        "traffic light", "fire hydrant", "stop sign",    "parking meter",
        "bench",  "dog",          "cat",           "horse",        "chair",        "couch",
        "sofa",   "potted plant", "pottedplant",   "suitcase",     "dining table", "diningtable",
        "toilet", "umbrella",     "backpack",      "skateboard",   "cow"};
    return classes;
}

Detector::Detector(const ModelEntry& entry, const std::string& dir, DetectorOptions options)
    : entry_(entry), options_(std::move(options)) {
    verify_model_files(entry_, dir);
    auto file = [&](const char* role) {
        return (std::filesystem::path(dir) / entry_.files.at(role).name).string();
    };
    try {
        net_ = entry_.format == "darknet" ? cv::dnn::readNetFromDarknet(file("config"), file("weights"))
                                          : cv::dnn::readNetFromONNX(file("model"));
    } catch (const cv::Exception& e) {
        throw Error(dir + ": OpenCV could not load model '" + entry_.name + "': " + e.what());
    }
    net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
    output_names_ = net_.getUnconnectedOutLayersNames();
    std::ifstream names(file("names"));
    for (std::string line; std::getline(names, line);) {
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        if (!line.empty())
            labels_.push_back(line);
    }
    if (labels_.empty())
        throw Error(file("names") + ": no class names");
}

std::vector<Detection> Detector::detect(const cv::Mat& image) {
    if (image.empty() || image.depth() != CV_8U)
        throw Error("detector: expects an 8-bit image");
    const cv::Mat* bgr = &image;
    if (image.channels() == 1) {
        cv::cvtColor(image, bgr_, cv::COLOR_GRAY2BGR);
        bgr = &bgr_;
    }
    const cv::Size input(entry_.input_width, entry_.input_height);
    // Preprocessing into reused buffers; map_back undoes it for the boxes.
    double sx = 1, sy = 1;
    if (entry_.resize == ResizeMode::stretch) {
        cv::resize(*bgr, canvas_, input, 0, 0, cv::INTER_LINEAR);
        sx = static_cast<double>(bgr->cols) / input.width;
        sy = static_cast<double>(bgr->rows) / input.height;
    } else {
        const double r = std::min(static_cast<double>(input.width) / bgr->cols,
                                  static_cast<double>(input.height) / bgr->rows);
        const cv::Size scaled(static_cast<int>(std::lround(bgr->cols * r)),
                              static_cast<int>(std::lround(bgr->rows * r)));
        canvas_.create(input, CV_8UC3);
        canvas_.setTo(cv::Scalar::all(entry_.pad));
        cv::Mat top_left = canvas_(cv::Rect(0, 0, scaled.width, scaled.height));
        cv::resize(*bgr, top_left, scaled, 0, 0, cv::INTER_LINEAR);
        sx = sy = 1.0 / r;
    }
    cv::dnn::blobFromImage(canvas_, blob_, entry_.scale, cv::Size(), cv::Scalar(), entry_.swap_rb, false,
                           CV_32F);
    net_.setInput(blob_);
    net_.forward(outputs_, output_names_);
    const auto raw = non_maximum_suppression(decode(entry_.layout, outputs_, input, options_.score_threshold),
                                             options_.nms_iou);
    std::vector<Detection> out;
    const cv::Rect2f bounds(0, 0, static_cast<float>(bgr->cols), static_cast<float>(bgr->rows));
    for (const RawBox& b : raw) {
        Detection d;
        d.class_id = b.class_id;
        d.label = b.class_id >= 0 && b.class_id < static_cast<int>(labels_.size())
                      ? labels_[static_cast<std::size_t>(b.class_id)]
                      : "?";
        if (!options_.classes.empty() && options_.classes.count(d.label) == 0)
            continue;
        d.score = b.score;
        d.box = cv::Rect2f(static_cast<float>(b.box.x * sx), static_cast<float>(b.box.y * sy),
                           static_cast<float>(b.box.width * sx), static_cast<float>(b.box.height * sy)) &
                bounds;
        if (d.box.area() <= 0)
            continue;
        out.push_back(d);
    }
    return out;
}

}  // namespace blindnav::detect
