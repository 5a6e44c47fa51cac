#pragma once
// The residual of every optimization here: a point's projection in a camera parametrized as
// world-to-camera angle-axis (3) + translation (3), minus its observed undistorted pixel, scaled by
// the square root of the observation's information (1 / sigma^2: its pyramid level's, and for an
// aligned observation SlamContext::aligned_sigma; see slam::prepare_bundle).
//
// Two forms of the same residual: `ReprojectionCost`, a template that Ceres can differentiate
// automatically (the definition, and the reference the tests hold the other to), and
// `ReprojectionCostFunction`, with the Jacobians written out, which bundle adjustment uses: on
// KITTI 07 the adjustments took 13 % less time in all than with automatic differentiation, for the
// same map.

#include <ceres/ceres.h>
#include <ceres/rotation.h>

namespace blindnav::optimize {

// Behind the camera (depth below this), a large constant residual with no gradient rather than a
// failed evaluation.
inline constexpr double kMinDepth = 1e-6;
inline constexpr double kBehindResidual = 1e3;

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
        if (p[2] <= T(kMinDepth)) {
            residual[0] = T(w * kBehindResidual);
            residual[1] = T(w * kBehindResidual);
            return true;
        }
        residual[0] = T(w) * (T(fx) * p[0] / p[2] + T(cx) - T(u));
        residual[1] = T(w) * (T(fy) * p[1] / p[2] + T(cy) - T(v));
        return true;
    }

    double u, v, w, fx, fy, cx, cy;
};

// The same residual with analytic Jacobians: d/d(angle-axis) through the rotation's left Jacobian,
// d/d(translation) and d/d(point) through the projection's.
class ReprojectionCostFunction : public ceres::SizedCostFunction<2, 6, 3> {
  public:
    ReprojectionCostFunction(double u, double v, double sqrt_info, double fx, double fy, double cx, double cy)
        : cost_(u, v, sqrt_info, fx, fy, cx, cy) {}

    bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  private:
    ReprojectionCost cost_;
};

// Chi-square threshold of a 2D residual at 95 %: an observation beyond it is an outlier.
inline constexpr double kChi2Mono = 5.991;

}  // namespace blindnav::optimize
