#pragma once
// A camera's height over a floor point beneath it, against the one height a walker's eye (or a
// car's camera) keeps over the floor: the residual that holds a monocular map's scale along a
// route (slam/eye_height.hpp says where the floor points come from and why).
//
// Parameters: the camera as world-to-camera angle-axis (3) + translation (3), as in
// reprojection_cost.hpp; the point (3); the shared height (1). Residual: (up . (centre - point) /
// height - 1) / sigma, where centre = -R^T t and sigma is a share of the height. Relative, so that
// it has no say in the map's scale: in map units, shrinking the whole map would shrink every
// error with it (measured: the height fell from 0.15 to 0.0002 in 93 iterations).

#include <ceres/rotation.h>

#include <Eigen/Core>

namespace blindnav::optimize {

struct EyeHeightCost {
    EyeHeightCost(const Eigen::Vector3d& up, double sigma) : up(up), inverse_sigma(1.0 / sigma) {}

    template <typename T>
    bool operator()(const T* camera, const T* point, const T* height, T* residual) const {
        // R^T t is t rotated by the inverse angle-axis.
        const T inverse[3] = {-camera[0], -camera[1], -camera[2]};
        T rotated[3];
        ceres::AngleAxisRotatePoint(inverse, camera + 3, rotated);
        T above = T(0);
        for (int i = 0; i < 3; ++i)
            above += T(up[i]) * (-rotated[i] - point[i]);
        residual[0] = T(inverse_sigma) * (above / height[0] - T(1));
        return true;
    }

    Eigen::Vector3d up;
    double inverse_sigma;
};

// The shared height against the height it is expected at: (height / expected - 1) / sigma.
struct HeightPriorCost {
    HeightPriorCost(double expected, double sigma) : expected(expected), inverse_sigma(1.0 / sigma) {}

    template <typename T>
    bool operator()(const T* height, T* residual) const {
        residual[0] = T(inverse_sigma) * (height[0] / T(expected) - T(1));
        return true;
    }

    double expected;
    double inverse_sigma;
};

}  // namespace blindnav::optimize
