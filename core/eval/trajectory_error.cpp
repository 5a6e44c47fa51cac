#include "core/eval/trajectory_error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/common/error.hpp"

namespace blindnav::eval {
namespace {

struct Matched {
    std::vector<Association> pairs;
    std::vector<Eigen::Vector3d> gt_positions, est_positions;
};

Matched match(const io::Trajectory& gt, const io::Trajectory& est, double max_dt) {
    Matched m;
    m.pairs = associate(gt, est, max_dt);
    if (m.pairs.size() < 3) {
        throw Error("only " + std::to_string(m.pairs.size()) + " poses associate within " +
                    std::to_string(max_dt) + " s (ground truth " + std::to_string(gt.size()) + ", estimate " +
                    std::to_string(est.size()) + "): check the timestamps or --max-dt");
    }
    for (const Association& a : m.pairs) {
        m.gt_positions.push_back(gt[a.gt].camera_to_world.translation());
        m.est_positions.push_back(est[a.est].camera_to_world.translation());
    }
    return m;
}

}  // namespace

ErrorStats summarize(const std::vector<double>& errors) {
    ErrorStats s;
    s.count = errors.size();
    if (errors.empty()) {
        return s;
    }
    std::vector<double> sorted = errors;
    std::sort(sorted.begin(), sorted.end());
    double sum = 0, sum_sq = 0;
    for (double e : sorted) {
        sum += e;
        sum_sq += e * e;
    }
    const double n = static_cast<double>(sorted.size());
    s.mean = sum / n;
    s.rmse = std::sqrt(sum_sq / n);
    s.std = std::sqrt(std::max(0.0, sum_sq / n - s.mean * s.mean));
    s.min = sorted.front();
    s.max = sorted.back();
    const std::size_t mid = sorted.size() / 2;
    s.median = sorted.size() % 2 == 1 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
    return s;
}

double percentile(std::vector<double> values, double q) {
    if (values.empty())
        throw Error("percentile of no values");
    std::sort(values.begin(), values.end());
    const double rank = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
    return values[static_cast<std::size_t>(std::lround(rank))];
}

AteResult absolute_trajectory_error(const io::Trajectory& gt, const io::Trajectory& est,
                                    const AteOptions& options) {
    const Matched m = match(gt, est, options.max_dt);
    AteResult r;
    r.pairs = m.pairs;
    r.alignment = align_points(m.est_positions, m.gt_positions, options.align);
    for (std::size_t i = 0; i < m.pairs.size(); ++i) {
        r.errors.push_back((m.gt_positions[i] - r.alignment.apply(m.est_positions[i])).norm());
    }
    r.stats = summarize(r.errors);
    return r;
}

RpeResult relative_pose_error(const io::Trajectory& gt, const io::Trajectory& est,
                              const RpeOptions& options) {
    if (!(options.delta > 0)) {
        throw Error("RPE delta must be positive");
    }
    const Matched m = match(gt, est, options.max_dt);
    RpeResult r;
    r.matched = m.pairs.size();
    r.alignment = align_points(m.est_positions, m.gt_positions, options.align);

    std::vector<Eigen::Isometry3d> q, p;  // ground truth and aligned estimate, in pair order
    for (const Association& a : m.pairs) {
        q.push_back(gt[a.gt].camera_to_world);
        p.push_back(r.alignment.apply(est[a.est].camera_to_world));
    }
    // Path length along the ground truth, for deltas in metres.
    std::vector<double> travelled(q.size(), 0.0);
    for (std::size_t i = 1; i < q.size(); ++i) {
        travelled[i] = travelled[i - 1] + (q[i].translation() - q[i - 1].translation()).norm();
    }
    std::vector<double> trans, rot;
    for (std::size_t i = 0; i < q.size(); ++i) {
        std::size_t j = 0;
        if (options.unit == DeltaUnit::frames) {
            j = i + static_cast<std::size_t>(std::llround(options.delta));
        } else {
            j = static_cast<std::size_t>(std::lower_bound(travelled.begin() + static_cast<long>(i),
                                                          travelled.end(), travelled[i] + options.delta) -
                                         travelled.begin());
        }
        if (j >= q.size()) {
            break;
        }
        const Eigen::Isometry3d e = (q[i].inverse() * q[j]).inverse() * (p[i].inverse() * p[j]);
        trans.push_back(e.translation().norm());
        const double c = std::clamp((e.linear().trace() - 1.0) * 0.5, -1.0, 1.0);
        rot.push_back(std::acos(c) * 180.0 / std::numbers::pi);
    }
    if (trans.empty()) {
        throw Error("RPE: the trajectory is shorter than delta");
    }
    r.translation = summarize(trans);
    r.rotation_deg = summarize(rot);
    return r;
}

}  // namespace blindnav::eval
