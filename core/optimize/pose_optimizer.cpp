#include "core/optimize/pose_optimizer.hpp"

#include <cmath>

#include "core/optimize/reprojection_cost.hpp"
#include "core/optimize/se3_params.hpp"

namespace blindnav::optimize {

std::array<double, 6> to_params(const Eigen::Isometry3d& t) {
    std::array<double, 6> p{};
    const Eigen::AngleAxisd aa(Eigen::Matrix3d(t.linear()));
    const Eigen::Vector3d v = aa.axis() * aa.angle();
    p[0] = v.x(), p[1] = v.y(), p[2] = v.z();
    p[3] = t.translation().x(), p[4] = t.translation().y(), p[5] = t.translation().z();
    return p;
}

Eigen::Isometry3d from_params(const double* p) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d v(p[0], p[1], p[2]);
    const double angle = v.norm();
    t.linear() = angle < 1e-15 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
    t.translation() = Eigen::Vector3d(p[3], p[4], p[5]);
    return t;
}

int optimize_pose(const camera::PinholeCamera& cam, std::vector<PoseObservation>& obs, Eigen::Isometry3d& world_to_camera) {
    if (obs.size() < 3) return 0;
    std::array<double, 6> params = to_params(world_to_camera);
    for (auto& o : obs) o.outlier = false;
    int inliers = 0;
    for (int round = 0; round < 4; ++round) {
        ceres::Problem problem;
        int used = 0;
        for (const PoseObservation& o : obs) {
            if (o.outlier) continue;
            auto* cost = new ceres::AutoDiffCostFunction<PoseOnlyCost, 2, 6>(new PoseOnlyCost(
                o.pixel.x(), o.pixel.y(), std::sqrt(o.information), cam.fx(), cam.fy(), cam.cx(), cam.cy(), o.point.data()));
            problem.AddResidualBlock(cost, round < 3 ? new ceres::HuberLoss(std::sqrt(kChi2Mono)) : nullptr, params.data());
            ++used;
        }
        if (used < 3) break;
        ceres::Solver::Options options;
        options.linear_solver_type = ceres::DENSE_QR;
        options.max_num_iterations = 10;
        options.num_threads = 1;
        ceres::Solver::Summary summary;
        ceres::Solve(options, &problem, &summary);
        // Re-classify every observation (an outlier may come back).
        const Eigen::Isometry3d t = from_params(params.data());
        inliers = 0;
        for (PoseObservation& o : obs) {
            const Eigen::Vector3d pc = t * o.point;
            if (pc.z() <= 0) {
                o.outlier = true;
                continue;
            }
            const Eigen::Vector2d e = cam.project(pc) - o.pixel;
            o.outlier = e.squaredNorm() * o.information > kChi2Mono;
            inliers += !o.outlier;
        }
        if (inliers < 10) break;
    }
    world_to_camera = from_params(params.data());
    return inliers;
}

}  // namespace blindnav::optimize
