#pragma once
// Descriptor matching under geometric constraints, as ORB-SLAM matches: by projection (a map
// point is looked for near where it projects), in a window (two-view initialization), and along
// epipolar lines (triangulating new points between keyframes). Every search applies a distance
// threshold, a nearest/second-nearest ratio and, where orientations are comparable, a check that
// rotations between matches agree.

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/data/ids.hpp"
#include "core/data/keyframe.hpp"
#include "core/feature/feature_grid.hpp"
#include "core/feature/features.hpp"

namespace blindnav::match {

inline constexpr int kThresholdLow = 50;    // Hamming distance of a confident match
inline constexpr int kThresholdHigh = 100;  // of an acceptable match under a tight geometric prior

struct ProjectedPoint {
    data::PointId id = data::kNone;
    Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // undistorted
    int level = 0;                                    // predicted pyramid level
    feature::Descriptor descriptor{};
    double radius = 1;  // search radius, pixels at level 0
};

// For each point, the best feature within its radius (levels level-1..level+1) not already in
// `matches`; writes matches[feature] = point id. Returns the number of new matches.
int match_by_projection(const feature::Features& features, const feature::FeatureGrid& grid,
                        const std::vector<ProjectedPoint>& points, std::vector<data::PointId>& matches,
                        double ratio = 0.8, int max_distance = kThresholdHigh);

// Matches of features of image 1 to image 2 for initialization: each feature i of image 1 is
// looked for within `window` pixels of search_centres[i] in image 2 (where it was last seen, so
// that features followed from frame to frame may move far), among features one pyramid level
// either side of its own (level 0 alone gave 100-220 matches between neighbouring frames of a
// foreign walk). Returns for each feature of image 1 the index in image 2 or -1.
std::vector<int> match_in_window(const feature::Features& f1, const feature::Features& f2,
                                 const feature::FeatureGrid& grid2,
                                 const std::vector<Eigen::Vector2d>& search_centres, double window,
                                 double ratio = 0.9);

// Pairs (feature of k1, feature of k2), both without a map point, whose descriptors match and whose
// positions satisfy x2^T F12 x1 = 0 within the level's noise. F12 maps undistorted pixels of k1 to
// lines in k2.
std::vector<std::pair<int, int>> match_for_triangulation(const data::Keyframe& k1, const data::Keyframe& k2,
                                                         const Eigen::Matrix3d& f12,
                                                         const std::vector<double>& level_sigma2);

// Keeps only matches whose orientation change falls in the three most common 12-degree bins.
void keep_consistent_rotation(const feature::Features& f1, const feature::Features& f2,
                              std::vector<std::pair<int, int>>& pairs);

}  // namespace blindnav::match
