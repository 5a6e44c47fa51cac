#include "core/slam/final_adjustment.hpp"

#include <chrono>
#include <vector>

#include "core/guidance/floor_fit.hpp"
#include "core/slam/map_maintenance.hpp"

namespace blindnav::slam {
namespace {

std::optional<double> floor_spread(const data::Map& map, int segment) {
    guidance::FloorFitOptions options;
    options.segment = segment;
    const auto fit = guidance::fit_floor(map, nullptr, options);
    // A spread of 0 means too few keyframes had a floor under them to measure one.
    if (!fit || !(fit->height_spread > 0))
        return std::nullopt;
    return fit->height_spread;
}

// The floor's spread as if `bundle`'s solution were applied; the map is left as it was.
std::optional<double> spread_of_solution(data::Map& map, const PreparedBundle& bundle, int segment) {
    const optimize::BaProblem& ba = bundle.problem;
    std::vector<Eigen::Isometry3d> poses(bundle.cameras.size());
    std::vector<Eigen::Vector3d> points(bundle.points.size());
    for (std::size_t i = 0; i < bundle.cameras.size(); ++i) {
        data::Keyframe* kf = map.keyframe(bundle.cameras[i]);
        poses[i] = kf->world_to_camera();
        kf->set_world_to_camera(ba.cameras[i].world_to_camera);
    }
    for (std::size_t i = 0; i < bundle.points.size(); ++i) {
        data::MapPoint* p = map.point(bundle.points[i]);
        points[i] = p->position();
        p->set_position(ba.points[i]);
    }
    const auto spread = floor_spread(map, segment);
    for (std::size_t i = 0; i < bundle.cameras.size(); ++i)
        map.keyframe(bundle.cameras[i])->set_world_to_camera(poses[i]);
    for (std::size_t i = 0; i < bundle.points.size(); ++i)
        map.point(bundle.points[i])->set_position(points[i]);
    return spread;
}

// Leaves what applying a solved bundle needs: its solution and its outlier observations (the
// inliers' observations are most of its memory).
void keep_only_outliers(PreparedBundle& bundle) {
    std::vector<optimize::BaObservation>& observations = bundle.problem.observations;
    std::erase_if(observations, [](const optimize::BaObservation& o) { return !o.outlier; });
    observations.shrink_to_fit();
}

// Starts `to` from `from`'s solution: the same keyframes and points, prepared from the same map.
void start_from(const PreparedBundle& from, PreparedBundle& to) {
    if (to.cameras != from.cameras || to.points != from.points)
        return;
    for (std::size_t i = 0; i < from.cameras.size(); ++i)
        to.problem.cameras[i].world_to_camera = from.problem.cameras[i].world_to_camera;
    to.problem.points = from.problem.points;
    if (to.problem.floor && from.problem.floor)
        to.problem.floor->height = from.problem.floor->height;
}

// The global bundle with the eye height's terms when asked.
std::optional<PreparedBundle> prepare(const SlamContext& context, const data::Map& map,
                                      const FinalAdjustmentOptions& options, EyeHeightTerms* added) {
    std::optional<PreparedBundle> bundle = prepare_global_bundle(context, map, options.segment);
    if (bundle && options.eye_height_sigma > 0) {
        EyeHeightOptions eye;
        eye.sigma = options.eye_height_sigma;
        *added = add_eye_height_terms(map, *bundle, options.segment, eye);
    }
    return bundle;
}

}  // namespace

bool prefers_candidate(const FinalAdjustment& spreads, double default_margin) {
    return spreads.spread_default && spreads.spread_candidate &&
           *spreads.spread_candidate < default_margin * *spreads.spread_default;
}

FinalAdjustment final_bundle_adjustment(const SlamContext& context, data::Map& map,
                                        const FinalAdjustmentOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    FinalAdjustment result;
    result.aligned_sigma = context.aligned_sigma;
    const optimize::BaOptions solve{.iterations = options.iterations};
    std::optional<PreparedBundle> prepared = prepare(context, map, options, &result.eye_height);
    if (!prepared || !solve_bundle(context, *prepared, solve))
        return result;
    PreparedBundle chosen = std::move(*prepared);
    prepared.reset();
    if (options.candidate_sigma > 0 && options.candidate_sigma != context.aligned_sigma) {
        keep_only_outliers(chosen);
        SlamContext other_context = context;
        other_context.aligned_sigma = options.candidate_sigma;
        EyeHeightTerms other_terms;
        std::optional<PreparedBundle> other = prepare(other_context, map, options, &other_terms);
        if (other && options.eye_height_sigma > 0)
            start_from(chosen, *other);
        if (other && solve_bundle(other_context, *other, solve)) {
            result.spread_default = spread_of_solution(map, chosen, options.segment);
            result.spread_candidate = spread_of_solution(map, *other, options.segment);
            if (prefers_candidate(result, options.default_margin)) {
                chosen = std::move(*other);
                result.aligned_sigma = options.candidate_sigma;
            }
        }
    }
    // The outlier test that apply_bundle uses was made in the solve, under the chosen weights.
    apply_global_bundle(context, map, chosen);
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

}  // namespace blindnav::slam
