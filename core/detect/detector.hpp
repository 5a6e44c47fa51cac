#pragma once
// A YOLO detector run through OpenCV's DNN module, preprocessed and decoded exactly as its manifest
// entry says. Buffers (the letterboxed image, the input blob, the outputs) are reused between frames:
// fresh multi-megabyte allocations per frame were measured to cost 7-8 ms here.

#include <set>
#include <string>
#include <vector>

#include <opencv2/dnn.hpp>

#include "core/detect/detection.hpp"
#include "core/detect/model_manifest.hpp"

namespace blindnav::detect {

// What matters to a walker among the COCO classes (COCO has no poles or walls).
const std::set<std::string>& walker_classes();

struct DetectorOptions {
    float score_threshold = 0.35f;
    float nms_iou = 0.45f;
    std::set<std::string> classes;  // empty: every class
};

class Detector {
  public:
    // Verifies the files' checksums first; throws blindnav::Error on any problem.
    Detector(const ModelEntry& entry, const std::string& dir, DetectorOptions options = {});

    // An 8-bit BGR (or grey) image of any size; boxes in its pixels, best first.
    std::vector<Detection> detect(const cv::Mat& image);
    const ModelEntry& entry() const { return entry_; }
    const std::vector<std::string>& labels() const { return labels_; }

  private:
    ModelEntry entry_;
    DetectorOptions options_;
    cv::dnn::Net net_;
    std::vector<std::string> labels_;
    std::vector<cv::String> output_names_;
    cv::Mat bgr_, canvas_, blob_;
    std::vector<cv::Mat> outputs_;
};

}  // namespace blindnav::detect
