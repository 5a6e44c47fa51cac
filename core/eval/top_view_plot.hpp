#pragma once
// Draws trajectories from above to a PNG: people read a picture faster than a table. "Above" is
// the plane of the two main directions of the first trajectory (PCA), so it works whatever axis
// convention the data uses (KITTI: y down, our synthetic worlds: y up).

#include <string>
#include <vector>

#include <Eigen/Core>

namespace blindnav::eval {

struct PlotSeries {
    std::string label;
    std::vector<Eigen::Vector3d> positions;
    unsigned char b = 0, g = 0, r = 0;  // colour
};

// Throws blindnav::Error when the image cannot be written.
void plot_top_view(const std::vector<PlotSeries>& series, const std::string& title,
                   const std::string& png_path);

}  // namespace blindnav::eval
