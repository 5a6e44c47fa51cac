#include "core/eval/association.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace blindnav::eval {

std::vector<Association> associate(const io::Trajectory& gt, const io::Trajectory& est, double max_dt) {
    std::vector<std::size_t> gt_order(gt.size());
    std::iota(gt_order.begin(), gt_order.end(), 0);
    std::sort(gt_order.begin(), gt_order.end(),
              [&](std::size_t a, std::size_t b) { return gt[a].t < gt[b].t; });

    struct Candidate {
        double dt;
        std::size_t gt, est;
    };
    std::vector<Candidate> candidates;
    for (std::size_t e = 0; e < est.size(); ++e) {
        const double t = est[e].t;
        auto it = std::lower_bound(gt_order.begin(), gt_order.end(), t - max_dt,
                                   [&](std::size_t g, double v) { return gt[g].t < v; });
        for (; it != gt_order.end() && gt[*it].t <= t + max_dt; ++it) {
            const double dt = std::abs(gt[*it].t - t);
            if (dt <= max_dt) {
                candidates.push_back({dt, *it, e});
            }
        }
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.dt < b.dt; });
    std::vector<bool> gt_used(gt.size(), false), est_used(est.size(), false);
    std::vector<Association> out;
    for (const Candidate& c : candidates) {
        if (!gt_used[c.gt] && !est_used[c.est]) {
            gt_used[c.gt] = est_used[c.est] = true;
            out.push_back({c.gt, c.est});
        }
    }
    std::sort(out.begin(), out.end(),
              [&](const Association& a, const Association& b) { return gt[a.gt].t < gt[b.gt].t; });
    return out;
}

}  // namespace blindnav::eval
