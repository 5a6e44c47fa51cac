// Decoding of every supported detector output layout, on hand-built tensors whose boxes are known,
// and class-aware non-maximum suppression.
#include <gtest/gtest.h>

#include "core/common/error.hpp"
#include "core/detect/decoders.hpp"

namespace blindnav::detect {
namespace {

constexpr int kClasses = 3;

TEST(Decoders, DarknetRowsAreNormalizedCentresWithClassScoresIncludingObjectness) {
    cv::Mat rows(2, 5 + kClasses, CV_32F, cv::Scalar(0));
    // A box centred at (0.5, 0.25) of a 320x320 input, 0.2 x 0.1 in size, class 2 at 0.8.
    float* r = rows.ptr<float>(0);
    r[0] = 0.5f, r[1] = 0.25f, r[2] = 0.2f, r[3] = 0.1f, r[4] = 0.9f, r[5 + 2] = 0.8f;
    rows.ptr<float>(1)[4] = 0.1f;  // below the threshold
    const auto out = decode(OutputLayout::darknet_yolo, {rows}, {320, 320}, 0.3f);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].class_id, 2);
    EXPECT_FLOAT_EQ(out[0].score, 0.8f);
    EXPECT_NEAR(out[0].box.x, 160 - 32, 1e-3);
    EXPECT_NEAR(out[0].box.y, 80 - 16, 1e-3);
    EXPECT_NEAR(out[0].box.width, 64, 1e-3);
    EXPECT_NEAR(out[0].box.height, 32, 1e-3);
}

TEST(Decoders, YoloxRowsAreGridOffsetsAndLogSizesPerStride) {
    const cv::Size input(64, 64);  // grids 8x8, 4x4, 2x2 = 84 rows
    const int sizes[] = {1, 84, 5 + kClasses};
    cv::Mat out(3, sizes, CV_32F, cv::Scalar(0));
    float* base = out.ptr<float>();
    // Row 8*8 + (1*4 + 2) = stride 16, cell (x=2, y=1).
    float* r = base + (64 + 6) * (5 + kClasses);
    r[0] = 0.5f, r[1] = 0.25f, r[2] = std::log(2.0f), r[3] = 0.0f, r[4] = 0.9f, r[5 + 1] = 0.5f;
    const auto boxes = decode(OutputLayout::yolox, {out}, input, 0.3f);
    ASSERT_EQ(boxes.size(), 1u);
    EXPECT_EQ(boxes[0].class_id, 1);
    EXPECT_FLOAT_EQ(boxes[0].score, 0.45f);  // objectness x class
    const float cx = (0.5f + 2) * 16, cy = (0.25f + 1) * 16, w = 2 * 16, h = 16;
    EXPECT_NEAR(boxes[0].box.x, cx - w / 2, 1e-3);
    EXPECT_NEAR(boxes[0].box.y, cy - h / 2, 1e-3);
    EXPECT_NEAR(boxes[0].box.width, w, 1e-3);
    EXPECT_NEAR(boxes[0].box.height, h, 1e-3);
    // A tensor that does not fit the input's grids is refused, not misread.
    EXPECT_THROW(decode(OutputLayout::yolox, {out}, cv::Size(96, 96), 0.3f), Error);
}

TEST(Decoders, Yolov5RowsArePixelCentres) {
    const int sizes[] = {1, 1, 5 + kClasses};
    cv::Mat out(3, sizes, CV_32F, cv::Scalar(0));
    float* r = out.ptr<float>();
    r[0] = 100, r[1] = 50, r[2] = 40, r[3] = 20, r[4] = 0.8f, r[5] = 0.5f;
    const auto boxes = decode(OutputLayout::yolov5, {out}, {640, 640}, 0.3f);
    ASSERT_EQ(boxes.size(), 1u);
    EXPECT_EQ(boxes[0].class_id, 0);
    EXPECT_FLOAT_EQ(boxes[0].score, 0.4f);
    EXPECT_NEAR(boxes[0].box.x, 80, 1e-3);
    EXPECT_NEAR(boxes[0].box.y, 40, 1e-3);
}

TEST(Decoders, Yolov8ColumnsAreTransposedWithoutObjectness) {
    const int n = 4;
    const int sizes[] = {1, 4 + kClasses, n};
    cv::Mat out(3, sizes, CV_32F, cv::Scalar(0));
    float* base = out.ptr<float>();
    const int i = 3;  // the fourth candidate
    base[0 * n + i] = 200, base[1 * n + i] = 100, base[2 * n + i] = 50, base[3 * n + i] = 30,
                 base[(4 + 2) * n + i] = 0.7f;
    const auto boxes = decode(OutputLayout::yolov8, {out}, {640, 640}, 0.3f);
    ASSERT_EQ(boxes.size(), 1u);
    EXPECT_EQ(boxes[0].class_id, 2);
    EXPECT_FLOAT_EQ(boxes[0].score, 0.7f);
    EXPECT_NEAR(boxes[0].box.x, 175, 1e-3);
    EXPECT_NEAR(boxes[0].box.height, 30, 1e-3);
}

TEST(Decoders, NmsIsPerClass) {
    const std::vector<RawBox> boxes = {
        {0, 0.9f, {0, 0, 100, 100}}, {0, 0.8f, {5, 5, 100, 100}}, {1, 0.7f, {5, 5, 100, 100}}};
    const auto kept = non_maximum_suppression(boxes, 0.45f);
    ASSERT_EQ(kept.size(), 2u);
    EXPECT_EQ(kept[0].class_id, 0);
    EXPECT_FLOAT_EQ(kept[0].score, 0.9f);
    EXPECT_EQ(kept[1].class_id, 1);  // overlapping, but another class: kept
}

TEST(Decoders, UnknownLayoutIsNamed) {
    EXPECT_THROW(parse_layout("yolov9"), Error);
}

}  // namespace
}  // namespace blindnav::detect
