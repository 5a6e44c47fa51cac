#include "core/optimize/reprojection_cost.hpp"

#include <cmath>

#include <Eigen/Core>

namespace blindnav::optimize {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
    Eigen::Matrix3d m;
    m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return m;
}

// The rotation of angle-axis w and its left Jacobian (exp(w + d) ~ exp(J d) exp(w) for a small d),
// from one sine and cosine. Near zero, first order as ceres::AngleAxisRotatePoint does it.
struct Rotation {
    Eigen::Matrix3d r, left_jacobian;
};

Rotation rotation_of(const Eigen::Vector3d& w) {
    const double theta2 = w.squaredNorm();
    const Eigen::Matrix3d k = skew(w);
    const Eigen::Matrix3d k2 = k * k;
    Rotation out;
    if (theta2 < 1e-10) {  // the next terms are below double precision here
        out.r = Eigen::Matrix3d::Identity() + k;
        out.left_jacobian = Eigen::Matrix3d::Identity() + 0.5 * k + (1.0 / 6.0) * k2;
        return out;
    }
    const double theta = std::sqrt(theta2), s = std::sin(theta), c = std::cos(theta);
    out.r = Eigen::Matrix3d::Identity() + s / theta * k + (1 - c) / theta2 * k2;
    out.left_jacobian =
        Eigen::Matrix3d::Identity() + (1 - c) / theta2 * k + (theta - s) / (theta2 * theta) * k2;
    return out;
}

}  // namespace

bool ReprojectionCostFunction::Evaluate(double const* const* parameters, double* residuals,
                                        double** jacobians) const {
    const double* camera = parameters[0];
    const Eigen::Vector3d w(camera[0], camera[1], camera[2]);
    const Rotation rot = rotation_of(w);
    const Eigen::Vector3d rx = rot.r * Eigen::Map<const Eigen::Vector3d>(parameters[1]);
    const Eigen::Vector3d p = rx + Eigen::Vector3d(camera[3], camera[4], camera[5]);
    const ReprojectionCost& c = cost_;
    if (p.z() <= kMinDepth) {
        residuals[0] = residuals[1] = c.w * kBehindResidual;
        if (jacobians != nullptr) {
            for (int b = 0; b < 2; ++b) {
                if (jacobians[b] != nullptr)
                    std::fill(jacobians[b], jacobians[b] + 2 * (b == 0 ? 6 : 3), 0.0);
            }
        }
        return true;
    }
    const double iz = 1.0 / p.z();
    residuals[0] = c.w * (c.fx * p.x() * iz + c.cx - c.u);
    residuals[1] = c.w * (c.fy * p.y() * iz + c.cy - c.v);
    if (jacobians == nullptr)
        return true;
    // d(residual)/d(point in the camera), whitened.
    Eigen::Matrix<double, 2, 3> dp;
    dp << c.w * c.fx * iz, 0, -c.w * c.fx * p.x() * iz * iz, 0, c.w * c.fy * iz,
        -c.w * c.fy * p.y() * iz * iz;
    if (jacobians[0] != nullptr) {
        Eigen::Map<Eigen::Matrix<double, 2, 6, Eigen::RowMajor>> j(jacobians[0]);
        j.leftCols<3>() = -dp * skew(rx) * rot.left_jacobian;
        j.rightCols<3>() = dp;
    }
    if (jacobians[1] != nullptr) {
        Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> j(jacobians[1]);
        j = dp * rot.r;
    }
    return true;
}

}  // namespace blindnav::optimize
