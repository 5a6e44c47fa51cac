#pragma once
// Output decoding of the supported YOLO layouts, as pure functions on the network's output tensors:
// boxes come back in network-input pixels (before letterbox/stretch is undone). Each layout is
// unit-tested on hand-built tensors.
//
//   darknet_yolo  OpenCV's darknet "Region"/YOLO layer output: rows [cx, cy, w, h (0..1 of the
//                 input), objectness, class scores x C] (YOLOv3/v4, tiny variants, Yolo-Fastest)
//   yolox         [1, N, 5 + C] raw grid outputs: cx = (c0 + gx) * s, cy = (c1 + gy) * s,
//                 w = exp(c2) * s, h = exp(c3) * s, objectness and classes already sigmoid;
//                 grids for strides 8, 16, 32 in that order
//   yolov5        [1, N, 5 + C]: cx, cy, w, h in input pixels, objectness, class scores
//   yolov8        [1, 4 + C, N]: cx, cy, w, h in input pixels, class scores (no objectness)

#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/detect/detection.hpp"

namespace blindnav::detect {

enum class OutputLayout { darknet_yolo, yolox, yolov5, yolov8 };
OutputLayout parse_layout(const std::string& name);  // throws blindnav::Error

struct RawBox {
    int class_id;
    float score;
    cv::Rect2f box;  // network-input pixels
};

// Candidates above `score_threshold`, best class per row. `input` is the network's input size.
std::vector<RawBox> decode(OutputLayout layout, const std::vector<cv::Mat>& outputs, cv::Size input,
                           float score_threshold);

// Class-aware non-maximum suppression (boxes of different classes never suppress each other).
std::vector<RawBox> non_maximum_suppression(const std::vector<RawBox>& boxes, float iou_threshold);

}  // namespace blindnav::detect
