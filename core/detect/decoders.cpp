#include "core/detect/decoders.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <opencv2/dnn.hpp>

#include "core/common/error.hpp"

namespace blindnav::detect {
namespace {

// The best class of a row of class scores.
std::pair<int, float> best_class(const float* scores, int count) {
    const float* best = std::max_element(scores, scores + count);
    return {static_cast<int>(best - scores), *best};
}

// A [1, N, K] or [N, K] tensor as N rows of K floats.
cv::Mat rows_of(const cv::Mat& m) {
    if (m.dims == 2)
        return m;
    if (m.dims == 3 && m.size[0] == 1)
        return cv::Mat(m.size[1], m.size[2], CV_32F,
                       const_cast<void*>(static_cast<const void*>(m.ptr<float>())));
    throw Error("detector output has an unexpected shape (" + std::to_string(m.dims) + " dimensions)");
}

}  // namespace

OutputLayout parse_layout(const std::string& name) {
    if (name == "darknet_yolo")
        return OutputLayout::darknet_yolo;
    if (name == "yolox")
        return OutputLayout::yolox;
    if (name == "yolov5")
        return OutputLayout::yolov5;
    if (name == "yolov8")
        return OutputLayout::yolov8;
    throw Error("unknown detector output layout '" + name + "' (darknet_yolo, yolox, yolov5, yolov8)");
}

std::vector<RawBox> decode(OutputLayout layout, const std::vector<cv::Mat>& outputs, cv::Size input,
                           float threshold) {
    std::vector<RawBox> out;
    const float iw = static_cast<float>(input.width), ih = static_cast<float>(input.height);
    for (const cv::Mat& raw : outputs) {
        if (raw.type() != CV_32F)
            throw Error("detector output is not float32");
        if (layout == OutputLayout::yolov8) {
            if (raw.dims != 3 || raw.size[0] != 1 || raw.size[1] < 5)
                throw Error("yolov8 output must be [1, 4 + classes, N]");
            const int k = raw.size[1], n = raw.size[2];
            const float* base = raw.ptr<float>();
            for (int i = 0; i < n; ++i) {
                int best = 0;
                float score = -1;
                for (int c = 0; c < k - 4; ++c) {
                    const float s = base[(4 + c) * n + i];
                    if (s > score) {
                        score = s;
                        best = c;
                    }
                }
                if (score < threshold)
                    continue;
                const float cx = base[i], cy = base[n + i], w = base[2 * n + i], h = base[3 * n + i];
                out.push_back({best, score, cv::Rect2f(cx - w / 2, cy - h / 2, w, h)});
            }
            continue;
        }
        const cv::Mat rows = rows_of(raw);
        const int k = rows.cols;
        if (k < 6)
            throw Error("detector output rows are too short (" + std::to_string(k) + ")");
        const int classes = k - 5;
        // YOLOX: the grid cell and stride of each row.
        std::vector<std::array<float, 3>> grid;
        if (layout == OutputLayout::yolox) {
            for (int stride : {8, 16, 32}) {
                const int gw = input.width / stride, gh = input.height / stride;
                for (int y = 0; y < gh; ++y) {
                    for (int x = 0; x < gw; ++x)
                        grid.push_back(
                            {static_cast<float>(x), static_cast<float>(y), static_cast<float>(stride)});
                }
            }
            if (static_cast<int>(grid.size()) != rows.rows) {
                throw Error("yolox output has " + std::to_string(rows.rows) + " rows, the " +
                            std::to_string(input.width) + "x" + std::to_string(input.height) +
                            " input's grids have " + std::to_string(grid.size()));
            }
        }
        for (int r = 0; r < rows.rows; ++r) {
            const float* p = rows.ptr<float>(r);
            const float objectness = p[4];
            if (objectness < threshold)
                continue;
            const auto [cls, cls_score] = best_class(p + 5, classes);
            // Darknet rows already hold objectness x class; the others hold the class alone.
            const float score = layout == OutputLayout::darknet_yolo ? cls_score : objectness * cls_score;
            if (score < threshold)
                continue;
            float cx = p[0], cy = p[1], w = p[2], h = p[3];
            if (layout == OutputLayout::darknet_yolo) {
                cx *= iw, cy *= ih, w *= iw, h *= ih;
            } else if (layout == OutputLayout::yolox) {
                const auto& g = grid[static_cast<std::size_t>(r)];
                cx = (cx + g[0]) * g[2];
                cy = (cy + g[1]) * g[2];
                w = std::exp(w) * g[2];
                h = std::exp(h) * g[2];
            }
            out.push_back({cls, score, cv::Rect2f(cx - w / 2, cy - h / 2, w, h)});
        }
    }
    return out;
}

std::vector<RawBox> non_maximum_suppression(const std::vector<RawBox>& boxes, float iou_threshold) {
    // OpenCV 4.6 has no batched NMS: run it per class.
    std::map<int, std::vector<std::size_t>> by_class;
    for (std::size_t i = 0; i < boxes.size(); ++i)
        by_class[boxes[i].class_id].push_back(i);
    std::vector<RawBox> kept;
    for (const auto& [cls, idx] : by_class) {
        std::vector<cv::Rect2d> rects;
        std::vector<float> scores;
        for (std::size_t i : idx) {
            rects.emplace_back(boxes[i].box);
            scores.push_back(boxes[i].score);
        }
        std::vector<int> keep;
        cv::dnn::NMSBoxes(rects, scores, 0.0f, iou_threshold, keep);
        for (int k : keep)
            kept.push_back(boxes[idx[static_cast<std::size_t>(k)]]);
    }
    std::sort(kept.begin(), kept.end(), [](const RawBox& a, const RawBox& b) { return a.score > b.score; });
    return kept;
}

}  // namespace blindnav::detect
