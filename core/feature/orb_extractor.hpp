#pragma once
// ORB features spread evenly over the image, as ORB-SLAM extracts them: FAST corners on an image
// pyramid, detected per cell with a high threshold and retried with a low one where a cell has
// none, then kept per level by a grid so that strong corners in one textured corner of the image do
// not crowd out the rest; orientation by intensity centroid; steered BRIEF descriptors.

#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/camera/camera_settings.hpp"
#include "core/camera/pinhole_camera.hpp"
#include "core/feature/features.hpp"

namespace blindnav::feature {

class OrbExtractor {
  public:
    OrbExtractor(const camera::OrbSettings& settings, const camera::PinholeCamera& camera);

    // Extracts from an 8-bit grey image of the camera's size. Reuses internal buffers.
    void extract(const cv::Mat& grey, Features& out);

    int levels() const { return settings_.n_levels; }
    double scale_factor() const { return settings_.scale_factor; }
    const std::vector<double>& scales() const { return scales_; }  // scale of each level
    const std::vector<double>& sigma2() const { return sigma2_; }  // scale^2: pixel noise variance
    const camera::PinholeCamera& camera() const { return camera_; }

    // The last extracted image's pyramid level (empty when the level was too small to use).
    const cv::Mat& level_image(int level) const { return pyramid_.at(static_cast<std::size_t>(level)); }
    // A point of a level image in full-image pixels (see pyramid_coordinates.hpp).
    cv::Point2f to_full_image(cv::Point2f level_point, int level) const;

  private:
    void detect_level(int level, std::vector<cv::KeyPoint>& kps) const;

    camera::OrbSettings settings_;
    camera::PinholeCamera camera_;
    std::vector<double> scales_, sigma2_;
    std::vector<int> per_level_;  // features wanted per level
    std::vector<cv::Mat> pyramid_, blurred_;
    std::vector<int> disk_extent_;
    // Scratch space reused between frames (detect_level runs on the extracting thread only).
    mutable std::vector<cv::KeyPoint> fast_buffer_;
    mutable std::vector<std::uint8_t> cell_strong_;  // half-width of the orientation disk per row
};

}  // namespace blindnav::feature
