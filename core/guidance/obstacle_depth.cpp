#include "core/guidance/obstacle_depth.hpp"

#include <algorithm>
#include <vector>

#include "core/solve/epipolar.hpp"
#include "core/solve/triangulation.hpp"

namespace blindnav::guidance {
namespace {

// Whether feature i of `a` is also the best epipolar-compatible match of feature j of `b`: a part of
// the obstacle that has left the earlier view still finds a "best" match there, at a wrong depth
// (seen during turns: obstacles placed at a fifth of their distance); the way back rejects it.
bool mutual_best(const feature::Features& a, const feature::Features& b, std::size_t i, std::size_t j,
                 const Eigen::Matrix3d& f, const FeatureDepthOptions& o) {
    const Eigen::Vector3d line = f.transpose() * b.undistorted[j].homogeneous();  // before -> lines in now
    const double norm = std::hypot(line.x(), line.y());
    if (norm < 1e-12)
        return false;
    const int d_ij = feature::hamming(a.descriptors[i], b.descriptors[j]);
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (k != i && feature::hamming(a.descriptors[k], b.descriptors[j]) < d_ij &&
            std::abs(line.dot(a.undistorted[k].homogeneous())) / norm <= o.max_epipolar_px)
            return false;
    }
    return true;
}

// The near end of the points in the box (the obstacle is in front of what shows behind it): a low
// quantile, by distance from the camera, of the points that others agree with. A few wrong matches
// scattered in front (seen in turns) have no neighbours and are dropped first; the quantile absorbs
// the rest of the noise. `found` holds (distance, point).
std::optional<Eigen::Vector3d> near_point(std::vector<std::pair<double, Eigen::Vector3d>>& found,
                                          const FeatureDepthOptions& o) {
    std::sort(found.begin(), found.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
    std::vector<double> d;
    for (const auto& f : found)
        d.push_back(f.first);
    std::vector<const Eigen::Vector3d*> agreed;
    for (std::size_t i = 0; i < d.size(); ++i) {
        const auto first = std::lower_bound(d.begin(), d.end(), d[i] / (1 + o.depth_window));
        const auto last = std::upper_bound(d.begin(), d.end(), d[i] * (1 + o.depth_window));
        if (d[i] > 0 && last - first - 1 >= o.min_neighbours)
            agreed.push_back(&found[i].second);
    }
    if (2 * static_cast<int>(agreed.size()) < o.min_points)
        return std::nullopt;
    return *agreed[static_cast<std::size_t>(o.near_quantile * static_cast<double>(agreed.size() - 1))];
}

}  // namespace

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
        if (best > o.max_hamming || best >= o.ratio * second || !mutual_best(a, b, i, best_j, f, o))
            continue;
        const auto x = solve::triangulate_checked(camera, t_now, t_before, a.undistorted[i],
                                                  b.undistorted[best_j], check);
        if (x)
            found.emplace_back((*x - now.camera_to_world.translation()).norm(), *x);
    }
    const int points = static_cast<int>(found.size());
    if (points < o.min_points)
        return std::nullopt;
    const std::optional<Eigen::Vector3d> point = near_point(found, o);
    if (!point)
        return std::nullopt;
    // The point found may lie at any side of the box (or on the background beside the obstacle):
    // the obstacle's direction is the box centre's.
    const Eigen::Vector2d centre = camera.undistort_pixel({box.x + box.width / 2, box.y + box.height / 2});
    const Eigen::Vector3d bearing =
        now.camera_to_world.linear() * Eigen::Vector3d(centre.x(), centre.y(), 1.0);
    return FeatureDepth{*point, bearing.normalized(), points};
}

}  // namespace blindnav::guidance
