#pragma once
// The residual of every optimization here: a point's projection in a camera parametrized as
// world-to-camera angle-axis (3) + translation (3), minus its observed undistorted pixel, scaled by
// the square root of the observation's information (1 / sigma^2 of its pyramid level).

#include <ceres/ceres.h>
#include <ceres/rotation.h>

namespace blindnav::optimize {

struct ReprojectionCost {
    ReprojectionCost(double u, double v, double sqrt_info, double fx, double fy, double cx, double cy)
        : u(u), v(v), w(sqrt_info), fx(fx), fy(fy), cx(cx), cy(cy) {}

    template <typename T>
    bool operator()(const T* camera, const T* point, T* residual) const {
        T p[3];
        ceres::AngleAxisRotatePoint(camera, point, p);
        p[0] += camera[3];
        p[1] += camera[4];
        p[2] += camera[5];
        if (p[2] <= T(1e-6)) {
            // Behind the camera: a large, smooth penalty rather than a failed evaluation.
            residual[0] = T(w * 1e3);
            residual[1] = T(w * 1e3);
            return true;
        }
        residual[0] = T(w) * (T(fx) * p[0] / p[2] + T(cx) - T(u));
        residual[1] = T(w) * (T(fy) * p[1] / p[2] + T(cy) - T(v));
        return true;
    }

    double u, v, w, fx, fy, cx, cy;
};

// Same with the point held fixed (pose-only optimization).
struct PoseOnlyCost {
    PoseOnlyCost(double u, double v, double sqrt_info, double fx, double fy, double cx, double cy,
                 const double* xyz)
        : base(u, v, sqrt_info, fx, fy, cx, cy), x(xyz[0]), y(xyz[1]), z(xyz[2]) {}
    template <typename T>
    bool operator()(const T* camera, T* residual) const {
        const T point[3] = {T(x), T(y), T(z)};
        return base(camera, point, residual);
    }
    ReprojectionCost base;
    double x, y, z;
};

// Chi-square threshold of a 2D residual at 95 %: an observation beyond it is an outlier.
inline constexpr double kChi2Mono = 5.991;

}  // namespace blindnav::optimize
