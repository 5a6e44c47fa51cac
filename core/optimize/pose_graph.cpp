#include "core/optimize/pose_graph.hpp"

#include <array>
#include <cmath>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

namespace blindnav::optimize {
namespace {

// Parameters per pose: angle-axis (3), translation (3), log of the scale (1).
using Params = std::array<double, 7>;

Params to_params(const Sim3& s) {
    Params p{};
    const Eigen::Matrix3d r = s.rotation;  // column-major, as ceres expects
    ceres::RotationMatrixToAngleAxis(r.data(), p.data());
    p[3] = s.translation.x();
    p[4] = s.translation.y();
    p[5] = s.translation.z();
    p[6] = std::log(s.scale);
    return p;
}

Sim3 from_params(const Params& p) {
    Sim3 s;
    Eigen::Matrix3d r;
    ceres::AngleAxisToRotationMatrix(p.data(), r.data());
    s.rotation = r;
    s.translation = Eigen::Vector3d(p[3], p[4], p[5]);
    s.scale = std::exp(p[6]);
    return s;
}

// Residual: the error transform E = M^-1 * S_i * S_j^-1 (identity when the edge holds), as its
// rotation angle-axis, translation and log scale.
struct SimilarityEdgeCost {
    SimilarityEdgeCost(const Sim3& measured, double weight) : inverse(measured.inverse()), weight(weight) {}

    template <typename T>
    bool operator()(const T* pi, const T* pj, T* residual) const {
        using M3 = Eigen::Matrix<T, 3, 3>;
        using V3 = Eigen::Matrix<T, 3, 1>;
        M3 ri, rj;
        ceres::AngleAxisToRotationMatrix(pi, ri.data());
        ceres::AngleAxisToRotationMatrix(pj, rj.data());
        const V3 ti(pi[3], pi[4], pi[5]), tj(pj[3], pj[4], pj[5]);
        const T si = ceres::exp(pi[6]), sj = ceres::exp(pj[6]);
        // A = S_i * S_j^-1
        const T sa = si / sj;
        const M3 ra = ri * rj.transpose();
        const V3 ta = ti - (si / sj) * (ri * (rj.transpose() * tj));
        // E = M^-1 * A
        const M3 rm = inverse.rotation.cast<T>();
        const T sm = T(inverse.scale);
        const M3 re = rm * ra;
        const V3 te = sm * (rm * ta) + inverse.translation.cast<T>();
        T aa[3];
        ceres::RotationMatrixToAngleAxis(re.data(), aa);
        for (int k = 0; k < 3; ++k) {
            residual[k] = T(weight) * aa[k];
            residual[3 + k] = T(weight) * te[k];
        }
        residual[6] = T(weight) * ceres::log(sm * sa);
        return true;
    }

    Sim3 inverse;
    double weight;
};

}  // namespace

bool optimize_pose_graph(std::vector<Sim3>& poses, const std::vector<PoseGraphEdge>& edges, std::size_t fixed,
                         int iterations) {
    if (poses.empty() || fixed >= poses.size())
        return false;
    std::vector<Params> params;
    params.reserve(poses.size());
    for (const Sim3& s : poses)
        params.push_back(to_params(s));
    ceres::Problem problem;
    for (const PoseGraphEdge& e : edges) {
        if (e.i >= poses.size() || e.j >= poses.size() || e.i == e.j)
            continue;
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SimilarityEdgeCost, 7, 7, 7>(
                                     new SimilarityEdgeCost(e.measured, e.weight)),
                                 nullptr, params[e.i].data(), params[e.j].data());
    }
    if (!problem.HasParameterBlock(params[fixed].data()))
        return false;
    problem.SetParameterBlockConstant(params[fixed].data());
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    // Eigen's sparse Cholesky when Ceres has it: single-threaded and dependency-free, where
    // SuiteSparse's CHOLMOD runs OpenMP threads of its own (and TSan cannot see into libgomp).
    if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE))
        options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
    options.max_num_iterations = iterations;
    options.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    if (!summary.IsSolutionUsable())
        return false;
    for (std::size_t k = 0; k < poses.size(); ++k)
        poses[k] = from_params(params[k]);
    return true;
}

}  // namespace blindnav::optimize
