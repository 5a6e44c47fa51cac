#pragma once
// Least-squares alignment of point sets (Umeyama 1991), the alignment behind evo's `--align` and
// `--correct_scale` and the TUM benchmark's ATE.

#include <vector>

#include <Eigen/Core>

#include "core/common/sim3.hpp"

namespace blindnav::eval {

enum class AlignMode { none, se3, sim3 };

AlignMode parse_align_mode(const char* name);  // "none", "se3", "sim3"
const char* to_string(AlignMode mode);

// The transform T minimizing sum |target_i - T(source_i)|^2 (scale fixed at 1 for se3, identity
// for none). Needs at least 3 non-collinear points for se3/sim3; throws blindnav::Error otherwise.
Sim3 align_points(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                  AlignMode mode);

}  // namespace blindnav::eval
