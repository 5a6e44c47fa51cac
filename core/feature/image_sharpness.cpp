#include "core/feature/image_sharpness.hpp"

#include <algorithm>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace blindnav::feature {
namespace {

// Mean absolute Sobel response along x (dx = 1) or y; 16-bit so that nothing saturates.
double mean_gradient(const cv::Mat& grey, int dx) {
    cv::Mat d;
    cv::Sobel(grey, d, CV_16S, dx, 1 - dx);
    return cv::norm(d, cv::NORM_L1) / static_cast<double>(d.total());
}

}  // namespace

double fine_detail(const cv::Mat& grey) {
    CV_Assert(grey.type() == CV_8UC1);
    cv::Mat half, quarter;
    cv::pyrDown(grey, half);
    cv::pyrDown(half, quarter);
    double ratio = -1;
    for (int dx : {0, 1}) {
        const double coarse = mean_gradient(quarter, dx);
        if (coarse < 1.0)
            return 0;  // no contrast to judge by
        const double r = 4 * mean_gradient(grey, dx) / coarse;
        ratio = ratio < 0 ? r : std::min(ratio, r);
    }
    return ratio;
}

}  // namespace blindnav::feature
