#include "core/sim/texture.hpp"

#include <opencv2/imgproc.hpp>

namespace blindnav::sim {

MipTexture::MipTexture(const cv::Mat& level0) : channels_(level0.channels()) {
    CV_Assert(level0.depth() == CV_8U && (channels_ == 1 || channels_ == 3));
    levels_.push_back(level0.isContinuous() ? level0 : level0.clone());
    while (levels_.back().cols > 1 || levels_.back().rows > 1) {
        const cv::Mat& prev = levels_.back();
        cv::Mat next;
        // INTER_AREA averages 2x2 blocks: the box filter a mip level is defined by.
        cv::resize(prev, next, cv::Size(std::max(1, prev.cols / 2), std::max(1, prev.rows / 2)), 0, 0,
                   cv::INTER_AREA);
        levels_.push_back(next);
    }
}

std::size_t MipTexture::bytes() const {
    std::size_t total = 0;
    for (const auto& l : levels_)
        total += l.total() * l.elemSize();
    return total;
}

}  // namespace blindnav::sim
