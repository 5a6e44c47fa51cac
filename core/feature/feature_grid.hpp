#pragma once
// Buckets of feature indices over the image (self-contained: no pointer to the features), for "which features
// lie within r pixels of here" during matching by projection.

#include <vector>

#include <Eigen/Core>

#include "core/feature/features.hpp"

namespace blindnav::feature {

class FeatureGrid {
  public:
    FeatureGrid() = default;
    FeatureGrid(const Features& features, int width, int height);

    // Indices of features within `radius` of (x, y) (undistorted pixels), with level in
    // [min_level, max_level] (max_level < 0: any).
    std::vector<int> in_area(double x, double y, double radius, int min_level = 0, int max_level = -1) const;

  private:
    static constexpr int kCols = 64, kRows = 48;
    // Copies of positions and levels: the grid stays valid when the features it indexes move.
    std::vector<Eigen::Vector2d> positions_;
    std::vector<int> levels_;
    double cell_w_ = 1, cell_h_ = 1;
    // Compressed rows: the features of cell c are indices_[offsets_[c] .. offsets_[c + 1]) (two
    // allocations per keyframe instead of one per cell).
    std::vector<int> offsets_, indices_;
};

}  // namespace blindnav::feature
