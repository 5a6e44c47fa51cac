#include "core/slam/aligned_error_model.hpp"

#include <cmath>

#include "core/optimize/reprojection_cost.hpp"

namespace blindnav::slam {

AlignedErrorStats measure_aligned_errors(const SlamContext& ctx, const data::Map& map) {
    const double gate = optimize::kChi2Mono * ctx.aligned_sigma * ctx.aligned_sigma;
    double sum_squares = 0, sum_products = 0, sum_pair_squares = 0;
    AlignedErrorStats stats;
    for (data::PointId pid : map.point_ids()) {
        const data::MapPoint* point = map.point(pid);
        if (point == nullptr)
            continue;
        // The last counted aligned error of this point (a plain pair: GCC 12 misreads an optional
        // Eigen vector as uninitialized).
        bool has_previous = false;
        Eigen::Vector2d previous = Eigen::Vector2d::Zero();
        for (const auto& [kf_id, f] : point->observations()) {  // keyframe ids grow with time
            const data::Keyframe* kf = map.keyframe(kf_id);
            const auto feature = static_cast<std::size_t>(f);
            if (kf == nullptr || !kf->refined(feature))
                continue;
            const Eigen::Vector3d pc = kf->world_to_camera() * point->position();
            if (pc.z() <= 0)
                continue;
            const auto level = static_cast<std::size_t>(kf->features().keypoints[feature].octave);
            const Eigen::Vector2d e = (kf->features().undistorted[feature] - ctx.camera.project(pc)) /
                                      std::sqrt(ctx.level_sigma2[level]);
            if (e.squaredNorm() > gate) {
                has_previous = false;
                continue;
            }
            sum_squares += e.squaredNorm();
            ++stats.observations;
            if (has_previous) {
                sum_products += e.dot(previous);
                sum_pair_squares += 0.5 * (e.squaredNorm() + previous.squaredNorm());
                ++stats.pairs;
            }
            previous = e;
            has_previous = true;
        }
    }
    if (stats.observations > 0)
        stats.rms = std::sqrt(sum_squares / (2.0 * stats.observations));
    if (sum_pair_squares > 0)
        stats.lag1_correlation = sum_products / sum_pair_squares;
    return stats;
}

}  // namespace blindnav::slam
