#include "core/slam/sim3_ransac.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "core/common/splitmix64.hpp"

namespace blindnav::slam {

Sim3 umeyama_sim3(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to) {
    Eigen::Matrix3Xd a(3, from.size()), b(3, to.size());
    for (std::size_t k = 0; k < from.size(); ++k) {
        a.col(static_cast<Eigen::Index>(k)) = from[k];
        b.col(static_cast<Eigen::Index>(k)) = to[k];
    }
    return Sim3::from_matrix(Eigen::umeyama(a, b, true));
}

std::optional<Sim3> estimate_sim3_ransac(const std::vector<Eigen::Vector3d>& from,
                                         const std::vector<Eigen::Vector3d>& to, const Sim3RansacOptions& o,
                                         std::vector<std::size_t>* inliers) {
    const auto min_inliers = static_cast<std::size_t>(o.min_inliers);
    if (from.size() < min_inliers || from.size() < 3 || from.size() != to.size())
        return std::nullopt;
    const auto count = [&](const Sim3& s, std::vector<std::size_t>* in) {
        std::size_t n = 0;
        for (std::size_t k = 0; k < from.size(); ++k) {
            if ((s.apply(from[k]) - to[k]).norm() < o.inlier_distance) {
                ++n;
                if (in)
                    in->push_back(k);
            }
        }
        return n;
    };
    SplitMix64 rng{o.seed + from.size()};
    std::size_t best = 0;
    Sim3 best_fit;
    for (int it = 0; it < o.iterations; ++it) {
        std::size_t k[3];
        for (auto& x : k)
            x = rng.next() % from.size();
        if (k[0] == k[1] || k[1] == k[2] || k[0] == k[2])
            continue;
        const Sim3 s = umeyama_sim3({from[k[0]], from[k[1]], from[k[2]]}, {to[k[0]], to[k[1]], to[k[2]]});
        if (!std::isfinite(s.scale) || s.scale <= 0)
            continue;
        const std::size_t n = count(s, nullptr);
        if (n > best) {
            best = n;
            best_fit = s;
        }
    }
    if (best < min_inliers)
        return std::nullopt;
    // Refit on every inlier, then recount.
    std::vector<std::size_t> in;
    count(best_fit, &in);
    std::vector<Eigen::Vector3d> f, t;
    for (std::size_t k : in) {
        f.push_back(from[k]);
        t.push_back(to[k]);
    }
    const Sim3 refined = umeyama_sim3(f, t);
    std::vector<std::size_t> out;
    if (!std::isfinite(refined.scale) || refined.scale <= 0 || count(refined, &out) < min_inliers)
        return std::nullopt;
    if (inliers != nullptr)
        *inliers = std::move(out);
    return refined;
}

}  // namespace blindnav::slam
