#include "core/eval/alignment.hpp"

#include <cstring>

#include <Eigen/Geometry>

#include "core/common/error.hpp"

namespace blindnav::eval {

AlignMode parse_align_mode(const char* name) {
    if (std::strcmp(name, "none") == 0)
        return AlignMode::none;
    if (std::strcmp(name, "se3") == 0)
        return AlignMode::se3;
    if (std::strcmp(name, "sim3") == 0)
        return AlignMode::sim3;
    throw Error(std::string("unknown alignment \"") + name + "\" (none, se3, sim3)");
}

const char* to_string(AlignMode mode) {
    switch (mode) {
        case AlignMode::none:
            return "none";
        case AlignMode::se3:
            return "se3";
        case AlignMode::sim3:
            return "sim3";
    }
    return "?";
}

Sim3 align_points(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                  AlignMode mode) {
    if (source.size() != target.size()) {
        throw Error("alignment needs the same number of source and target points");
    }
    if (mode == AlignMode::none) {
        return Sim3{};
    }
    if (source.size() < 3) {
        throw Error("alignment needs at least 3 matched poses, got " + std::to_string(source.size()));
    }
    Eigen::Matrix3Xd src(3, source.size()), dst(3, target.size());
    for (std::size_t i = 0; i < source.size(); ++i) {
        src.col(static_cast<Eigen::Index>(i)) = source[i];
        dst.col(static_cast<Eigen::Index>(i)) = target[i];
    }
    // Eigen's implementation of Umeyama's closed form (SVD of the cross-covariance with the
    // reflection fix), a well-tested library routine rather than our own.
    const Eigen::Matrix4d m = Eigen::umeyama(src, dst, mode == AlignMode::sim3);
    if (!m.allFinite()) {
        throw Error("alignment failed: degenerate trajectory (all positions equal?)");
    }
    return Sim3::from_matrix(m);
}

}  // namespace blindnav::eval
