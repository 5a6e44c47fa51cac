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
    t.linear() =
        angle < 1e-15 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
    t.translation() = Eigen::Vector3d(p[3], p[4], p[5]);
    return t;
}

}  // namespace blindnav::optimize
