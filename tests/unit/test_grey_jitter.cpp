#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "core/sim/camera_effects.hpp"

namespace blindnav::sim {
namespace {

cv::Mat ramp() {
    cv::Mat grey(120, 160, CV_8UC1);
    for (int r = 0; r < grey.rows; ++r)
        for (int c = 0; c < grey.cols; ++c)
            grey.at<uchar>(r, c) = static_cast<uchar>((r * 7 + c * 3) % 256);
    return grey;
}

cv::Mat jittered(std::uint64_t jitter, std::uint64_t frame) {
    cv::Mat grey = ramp();
    add_grey_jitter(grey, jitter, frame);
    return grey;
}

TEST(GreyJitter, AddsOneLevelToAboutHalfThePixelsAndSaturates) {
    const cv::Mat before = ramp(), after = jittered(1, 0);
    int raised = 0, saturated = 0;
    for (int r = 0; r < before.rows; ++r) {
        for (int c = 0; c < before.cols; ++c) {
            const int b = before.at<uchar>(r, c), a = after.at<uchar>(r, c);
            if (b == 255) {
                EXPECT_EQ(a, 255);
                ++saturated;
                continue;
            }
            ASSERT_TRUE(a == b || a == b + 1) << r << "," << c << ": " << b << " -> " << a;
            raised += a - b;
        }
    }
    const double share = static_cast<double>(raised) / static_cast<double>(before.total() - saturated);
    EXPECT_GT(saturated, 0);  // the ramp reaches 255, so the saturation is checked
    EXPECT_NEAR(share, 0.5, 0.02);
}

TEST(GreyJitter, TheSameJitterAndFrameGiveTheSamePixelsOthersDoNot) {
    EXPECT_EQ(cv::norm(jittered(3, 10), jittered(3, 10), cv::NORM_INF), 0);
    // Another frame or another jitter seed: a different half of the pixels.
    const cv::Mat base = jittered(3, 10);
    for (const cv::Mat& other : {jittered(3, 11), jittered(4, 10)}) {
        const double differing =
            static_cast<double>(cv::countNonZero(base != other)) / static_cast<double>(base.total());
        EXPECT_NEAR(differing, 0.5, 0.03);
    }
}

}  // namespace
}  // namespace blindnav::sim
