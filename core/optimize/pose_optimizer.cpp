#include "core/optimize/pose_optimizer.hpp"

#include <cmath>

#include <Eigen/Cholesky>

#include "core/optimize/reprojection_cost.hpp"

namespace blindnav::optimize {
namespace {

// A pose has six parameters: a hand-written Levenberg-Marquardt with Huber weights (IRLS) does the
// work of Ceres here without its per-problem setup, which cost more than the solving (measured:
// pose optimization was the largest part of per-frame tracking). Bundle adjustment stays on Ceres.
constexpr int kIterations = 10;

// Left update: T <- exp(delta) * T, delta = (rotation vector, translation).
Eigen::Isometry3d apply_update(const Eigen::Matrix<double, 6, 1>& delta, const Eigen::Isometry3d& t) {
    Eigen::Isometry3d d = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d w = delta.head<3>();
    const double angle = w.norm();
    if (angle > 1e-15)
        d.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
    d.translation() = delta.tail<3>();
    Eigen::Isometry3d out = d * t;
    // Keep the rotation a rotation after many small updates.
    const Eigen::Quaterniond q(out.linear());
    out.linear() = q.normalized().toRotationMatrix();
    return out;
}

struct Normal {
    Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    double cost = 0;
};

// Robust cost and (when `with_jacobians`) the normal equations at pose t, over the inliers.
Normal evaluate(const camera::PinholeCamera& cam, const std::vector<PoseObservation>& obs,
                const Eigen::Isometry3d& t, bool robust, bool with_jacobians) {
    const double delta = std::sqrt(kChi2Mono);
    Normal n;
    for (const PoseObservation& o : obs) {
        if (o.outlier)
            continue;
        const Eigen::Vector3d pc = t * o.point;
        if (pc.z() <= 1e-6) {
            n.cost += 2 * delta * 1e3;  // behind the camera: heavily penalized, no gradient
            continue;
        }
        const double iz = 1.0 / pc.z();
        const Eigen::Vector2d r(cam.fx() * pc.x() * iz + cam.cx() - o.pixel.x(),
                                cam.fy() * pc.y() * iz + cam.cy() - o.pixel.y());
        const double s = std::sqrt(o.information);
        const double e = s * r.norm();  // whitened error
        double w = 1.0;
        if (robust && e > delta) {
            w = delta / e;
            n.cost += 2 * delta * e - delta * delta;
        } else {
            n.cost += e * e;
        }
        if (!with_jacobians)
            continue;
        Eigen::Matrix<double, 2, 3> jp;
        jp << cam.fx() * iz, 0, -cam.fx() * pc.x() * iz * iz, 0, cam.fy() * iz, -cam.fy() * pc.y() * iz * iz;
        Eigen::Matrix<double, 3, 6> dp;
        dp << 0, pc.z(), -pc.y(), 1, 0, 0,  //
            -pc.z(), 0, pc.x(), 0, 1, 0,    //
            pc.y(), -pc.x(), 0, 0, 0, 1;
        const Eigen::Matrix<double, 2, 6> j = jp * dp;
        const double k = w * o.information;
        n.h.noalias() += k * j.transpose() * j;
        n.g.noalias() += k * j.transpose() * r;
    }
    return n;
}

void solve_round(const camera::PinholeCamera& cam, const std::vector<PoseObservation>& obs,
                 Eigen::Isometry3d& t, bool robust) {
    double lambda = 1e-4;
    for (int it = 0; it < kIterations; ++it) {
        const Normal n = evaluate(cam, obs, t, robust, true);
        bool improved = false;
        for (int attempt = 0; attempt < 6 && !improved; ++attempt) {
            Eigen::Matrix<double, 6, 6> a = n.h;
            a.diagonal() += lambda * (n.h.diagonal().array() + 1e-9).matrix();
            const Eigen::Matrix<double, 6, 1> step = a.ldlt().solve(-n.g);
            if (!step.allFinite())
                return;
            const Eigen::Isometry3d candidate = apply_update(step, t);
            if (evaluate(cam, obs, candidate, robust, false).cost < n.cost) {
                t = candidate;
                lambda = std::max(1e-7, lambda * 0.1);
                improved = true;
                if (step.norm() < 1e-10)
                    return;
            } else {
                lambda *= 10;
            }
        }
        if (!improved)
            return;  // at a minimum
    }
}

}  // namespace

int optimize_pose(const camera::PinholeCamera& cam, std::vector<PoseObservation>& obs,
                  Eigen::Isometry3d& world_to_camera) {
    if (obs.size() < 3)
        return 0;
    for (auto& o : obs)
        o.outlier = false;
    Eigen::Isometry3d t = world_to_camera;
    int inliers = 0;
    // ORB-SLAM's schedule: four rounds, robust in the first three, observations re-classified
    // after each (an outlier may come back).
    for (int round = 0; round < 4; ++round) {
        int used = 0;
        for (const auto& o : obs)
            used += !o.outlier;
        if (used < 3)
            break;
        solve_round(cam, obs, t, round < 3);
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
        if (inliers < 10)
            break;
    }
    if (t.matrix().allFinite())
        world_to_camera = t;
    return inliers;
}

}  // namespace blindnav::optimize
