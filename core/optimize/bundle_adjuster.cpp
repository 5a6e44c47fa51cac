#include "core/optimize/bundle_adjuster.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <optional>

#include "core/optimize/eye_height_cost.hpp"
#include "core/optimize/reprojection_cost.hpp"
#include "core/optimize/se3_params.hpp"

namespace blindnav::optimize {
namespace {

class StopWhenAsked : public ceres::IterationCallback {
  public:
    StopWhenAsked(const std::atomic<bool>& stop, int min_iterations)
        : stop_(stop), min_iterations_(min_iterations) {}
    // Ceres calls this after each iteration, and first after evaluating the start (iteration 0).
    ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
        return summary.iteration >= min_iterations_ && stop_.load(std::memory_order_relaxed)
                   ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                   : ceres::SOLVER_CONTINUE;
    }

  private:
    const std::atomic<bool>& stop_;
    int min_iterations_;
};

}  // namespace

bool bundle_adjust(const camera::PinholeCamera& cam, BaProblem& ba, const BaOptions& opts) {
    std::vector<std::array<double, 6>> poses;
    poses.reserve(ba.cameras.size());
    for (const BaCamera& c : ba.cameras)
        poses.push_back(to_params(c.world_to_camera));
    std::vector<Eigen::Vector3d> points = ba.points;

    // The residuals and the robust kernel are owned here, in bulk (one kernel for all), rather than
    // as one heap object each that the problem deletes: the final adjustment of an 800-frame route
    // has about 100,000 residuals. Measured: same maps to the byte, the 800-frame route's peak
    // memory 278 -> 254 MB, KITTI 07's adjustments 0.82x the time (median of 3 runs). Declared
    // before the problem, so that they outlive it.
    std::deque<ReprojectionCostFunction> costs;
    ceres::HuberLoss huber(std::sqrt(kChi2Mono));
    std::deque<ceres::ScaledLoss> shared_losses;
    // The eye height, robust (a point taken for floor may lie on a box): beyond two sigmas a term
    // pulls with a constant force, so a scale that jumped is still pulled back.
    double height = ba.floor ? ba.floor->height : 0.0;
    std::vector<std::unique_ptr<ceres::CostFunction>> height_costs;
    ceres::HuberLoss height_huber(2.0);
    std::deque<ceres::ScaledLoss> height_losses;
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    for (const BaObservation& o : ba.observations) {
        ReprojectionCostFunction& cost = costs.emplace_back(
            o.pixel.x(), o.pixel.y(), std::sqrt(o.information), cam.fx(), cam.fy(), cam.cx(), cam.cy());
        ceres::LossFunction* loss = opts.robust ? &huber : nullptr;
        // A shared observation counts for its share of the cost, with the same robust kernel in
        // pixels as a whole one.
        if (o.share != 1.0)
            loss = &shared_losses.emplace_back(loss, o.share, ceres::DO_NOT_TAKE_OWNERSHIP);
        problem.AddResidualBlock(&cost, loss, poses[o.camera].data(), points[o.point].data());
    }
    if (ba.floor) {
        for (const BaHeight& h : ba.floor->terms) {
            auto* cost = new ceres::AutoDiffCostFunction<EyeHeightCost, 1, 6, 3, 1>(
                new EyeHeightCost(ba.floor->up, ba.floor->sigma));
            height_costs.emplace_back(cost);
            ceres::LossFunction* loss =
                &height_losses.emplace_back(&height_huber, h.share, ceres::DO_NOT_TAKE_OWNERSHIP);
            problem.AddResidualBlock(cost, loss, poses[h.camera].data(), points[h.point].data(), &height);
        }
        if (ba.floor->prior_sigma > 0 && !ba.floor->terms.empty()) {
            auto* cost = new ceres::AutoDiffCostFunction<HeightPriorCost, 1, 1>(
                new HeightPriorCost(ba.floor->height, ba.floor->prior_sigma));
            height_costs.emplace_back(cost);
            problem.AddResidualBlock(cost, nullptr, &height);
        }
    }
    for (std::size_t i = 0; i < ba.cameras.size(); ++i) {
        if (ba.cameras[i].fixed && problem.HasParameterBlock(poses[i].data()))
            problem.SetParameterBlockConstant(poses[i].data());
    }
    ceres::Solver::Options options;
    // Dense Schur complement for local windows (tens of cameras), sparse for global adjustment.
    // Fixed cameras do not enter the reduced system: count the free ones.
    const auto free_cameras =
        std::count_if(ba.cameras.begin(), ba.cameras.end(), [](const BaCamera& c) { return !c.fixed; });
    options.linear_solver_type = free_cameras <= 60 ? ceres::DENSE_SCHUR : ceres::SPARSE_SCHUR;
    options.max_num_iterations = opts.iterations;
    options.num_threads = 1;
    std::optional<StopWhenAsked> stop;
    if (opts.stop != nullptr) {
        stop.emplace(*opts.stop, opts.min_iterations);
        options.callbacks.push_back(&*stop);
    }
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    if (!summary.IsSolutionUsable())
        return false;

    for (std::size_t i = 0; i < ba.cameras.size(); ++i)
        ba.cameras[i].world_to_camera = from_params(poses[i].data());
    ba.points = points;
    if (ba.floor)
        ba.floor->height = height;
    for (BaObservation& o : ba.observations) {
        const Eigen::Vector3d pc = ba.cameras[o.camera].world_to_camera * ba.points[o.point];
        o.outlier = pc.z() <= 0 || (cam.project(pc) - o.pixel).squaredNorm() * o.information > kChi2Mono;
    }
    return true;
}

}  // namespace blindnav::optimize
