#include "core/guidance/obstacle_tracks.hpp"

#include <algorithm>
#include <limits>

namespace blindnav::guidance {

Eigen::Vector2d ObstacleTracks::Track::position() const {
    std::vector<double> x, y;
    for (const Eigen::Vector2d& p : placements) {
        x.push_back(p.x());
        y.push_back(p.y());
    }
    auto median = [](std::vector<double>& v) {
        std::sort(v.begin(), v.end());
        const std::size_t n = v.size();
        return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    };
    return {median(x), median(y)};
}

std::vector<TrackedObstacle> ObstacleTracks::update(double t,
                                                    const std::vector<Eigen::Vector2d>& placements) {
    std::erase_if(tracks_, [&](const Track& k) { return t - k.last_t > options_.forget_s || t < k.last_t; });
    // Greedy nearest-first association, each track continued at most once per run.
    std::vector<int> track_of(placements.size(), -1);
    std::vector<bool> taken(tracks_.size(), false);
    std::vector<Eigen::Vector2d> where;  // each track's position, computed once
    for (const Track& k : tracks_)
        where.push_back(k.position());
    while (true) {
        double best = options_.gate_m;
        int bi = -1, bk = -1;
        for (std::size_t i = 0; i < placements.size(); ++i) {
            if (track_of[i] >= 0)
                continue;
            for (std::size_t k = 0; k < tracks_.size(); ++k) {
                const double d =
                    taken[k] ? std::numeric_limits<double>::infinity() : (where[k] - placements[i]).norm();
                if (d < best) {
                    best = d;
                    bi = static_cast<int>(i);
                    bk = static_cast<int>(k);
                }
            }
        }
        if (bi < 0)
            break;
        track_of[static_cast<std::size_t>(bi)] = bk;
        taken[static_cast<std::size_t>(bk)] = true;
    }
    std::vector<TrackedObstacle> out;
    for (std::size_t i = 0; i < placements.size(); ++i) {
        if (track_of[i] < 0) {
            track_of[i] = static_cast<int>(tracks_.size());
            tracks_.push_back(Track{next_id_++, t, 0, {}});
        }
        Track& k = tracks_[static_cast<std::size_t>(track_of[i])];
        k.last_t = t;
        ++k.hits;
        k.placements.push_back(placements[i]);
        while (k.placements.size() > options_.median_of)
            k.placements.pop_front();
        out.push_back({k.id, k.hits >= options_.confirm_hits, k.position()});
    }
    return out;
}

}  // namespace blindnav::guidance
