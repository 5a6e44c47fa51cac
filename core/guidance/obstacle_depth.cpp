#include "core/guidance/obstacle_depth.hpp"

#include <algorithm>
#include <vector>

#include "core/solve/epipolar.hpp"
#include "core/solve/triangulation.hpp"

namespace blindnav::guidance {
std::optional<FeatureDepth> obstacle_from_features(const camera::PinholeCamera& camera,
                                                   const PosedFeatures& now, const PosedFeatures& before,
                                                   const ImageBox& box, const FeatureDepthOptions& o) {
    if (now.features == nullptr || before.features == nullptr)
        return std::nullopt;
    const feature::Features& a = *now.features;
    const feature::Features& b = *before.features;
    const Eigen::Isometry3d t_now = now.camera_to_world.inverse(),
                            t_before = before.camera_to_world.inverse();
    const Eigen::Matrix3d f =
        solve::fundamental_matrix(t_now, t_before, camera.K());  // now -> lines in before

    const double x0 = box.x + o.box_margin * box.width, x1 = box.x + (1 - o.box_margin) * box.width;
    const double y0 = box.y + o.box_margin * box.height, y1 = box.y + (1 - o.box_margin) * box.height;
    solve::TriangulationCheck check;
    // An obstacle straight ahead lies near the epipole of a forward walk: its parallax is small
    // (0.7 deg at 3 m for 0.4 m of walk), so the bar is low (0.26 deg) and the quantile over many
    // features absorbs the noisier ones.
    check.min_parallax_cos = 0.99999;
    check.sigma2_1 = check.sigma2_2 = 4.0;
    std::vector<std::pair<double, Eigen::Vector3d>> found;  // (distance from the camera, point)
    for (std::size_t i = 0; i < a.size(); ++i) {
        const cv::Point2f& p = a.keypoints[i].pt;
        if (p.x < x0 || p.x > x1 || p.y < y0 || p.y > y1)
            continue;
        const Eigen::Vector3d line = f * a.undistorted[i].homogeneous();
        const double norm = std::hypot(line.x(), line.y());
        if (norm < 1e-12)
            continue;
        int best = 256, second = 256;
        std::size_t best_j = 0;
        for (std::size_t j = 0; j < b.size(); ++j) {
            const int d = feature::hamming(a.descriptors[i], b.descriptors[j]);
            if (d >= second)
                continue;
            if (std::abs(line.dot(b.undistorted[j].homogeneous())) / norm > o.max_epipolar_px)
                continue;
            if (d < best) {
                second = best;
                best = d;
                best_j = j;
            } else {
                second = d;
            }
        }
        if (best > o.max_hamming || best >= o.ratio * second)
            continue;
        const auto x = solve::triangulate_checked(camera, t_now, t_before, a.undistorted[i],
                                                  b.undistorted[best_j], check);
        if (x)
            found.emplace_back((*x - now.camera_to_world.translation()).norm(), *x);
    }
    if (static_cast<int>(found.size()) < o.min_points)
        return std::nullopt;
    const auto k = static_cast<std::size_t>(o.near_quantile * static_cast<double>(found.size() - 1));
    std::nth_element(found.begin(), found.begin() + static_cast<long>(k), found.end(),
                     [](const auto& l, const auto& r) { return l.first < r.first; });
    return FeatureDepth{found[k].second, static_cast<int>(found.size())};
}

}  // namespace blindnav::guidance
