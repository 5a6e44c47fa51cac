#include "core/solve/triangulation.hpp"

#include <Eigen/SVD>

namespace blindnav::solve {

Eigen::Vector3d triangulate_dlt(const Eigen::Matrix<double, 3, 4>& p1, const Eigen::Matrix<double, 3, 4>& p2,
                                const Eigen::Vector2d& x1, const Eigen::Vector2d& x2) {
    Eigen::Matrix4d a;
    a.row(0) = x1.x() * p1.row(2) - p1.row(0);
    a.row(1) = x1.y() * p1.row(2) - p1.row(1);
    a.row(2) = x2.x() * p2.row(2) - p2.row(0);
    a.row(3) = x2.y() * p2.row(2) - p2.row(1);
    const Eigen::JacobiSVD<Eigen::Matrix4d> svd(a, Eigen::ComputeFullV);
    const Eigen::Vector4d h = svd.matrixV().col(3);
    return h.head<3>() / h(3);
}

std::optional<Eigen::Vector3d> triangulate_checked(const camera::PinholeCamera& cam,
                                                   const Eigen::Isometry3d& t1, const Eigen::Isometry3d& t2,
                                                   const Eigen::Vector2d& x1, const Eigen::Vector2d& x2,
                                                   const TriangulationCheck& check) {
    const Eigen::Matrix3d k = cam.K();
    const Eigen::Matrix<double, 3, 4> p1 = k * t1.matrix().topRows<3>();
    const Eigen::Matrix<double, 3, 4> p2 = k * t2.matrix().topRows<3>();
    // Parallax from the rays before triangulating: a near-zero angle gives no depth.
    const Eigen::Vector3d r1 =
        t1.linear().transpose() * cam.K().inverse() * Eigen::Vector3d(x1.x(), x1.y(), 1);
    const Eigen::Vector3d r2 =
        t2.linear().transpose() * cam.K().inverse() * Eigen::Vector3d(x2.x(), x2.y(), 1);
    const double cos_rays = r1.normalized().dot(r2.normalized());
    if (cos_rays > check.min_parallax_cos || cos_rays < 0)
        return std::nullopt;
    const Eigen::Vector3d x = triangulate_dlt(p1, p2, x1, x2);
    if (!x.allFinite())
        return std::nullopt;
    const Eigen::Vector3d c1 = t1 * x, c2 = t2 * x;
    if (c1.z() <= 0 || c2.z() <= 0)
        return std::nullopt;
    auto reproj2 = [&](const Eigen::Vector3d& pc, const Eigen::Vector2d& obs) {
        const Eigen::Vector2d px(cam.fx() * pc.x() / pc.z() + cam.cx(),
                                 cam.fy() * pc.y() / pc.z() + cam.cy());
        return (px - obs).squaredNorm();
    };
    if (reproj2(c1, x1) > 5.991 * check.sigma2_1 || reproj2(c2, x2) > 5.991 * check.sigma2_2)
        return std::nullopt;
    return x;
}

}  // namespace blindnav::solve
