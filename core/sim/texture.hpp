#pragma once
// Textures of the synthetic world: 8-bit images (grey or BGR) with a mip pyramid, sampled with
// trilinear filtering so that distant walls do not alias into flickering false corners.

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace blindnav::sim {

class MipTexture {
  public:
    MipTexture() = default;
    explicit MipTexture(const cv::Mat& level0);  // CV_8UC1 or CV_8UC3

    int channels() const { return channels_; }
    int width() const { return levels_.empty() ? 0 : levels_[0].cols; }
    int height() const { return levels_.empty() ? 0 : levels_[0].rows; }
    int level_count() const { return static_cast<int>(levels_.size()); }
    const cv::Mat& level(int i) const { return levels_[static_cast<std::size_t>(i)]; }
    std::size_t bytes() const;

  private:
    std::vector<cv::Mat> levels_;
    int channels_ = 1;
};

}  // namespace blindnav::sim
