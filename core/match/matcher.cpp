#include "core/match/matcher.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/match/epipolar_candidates.hpp"

namespace blindnav::match {

int match_by_projection(const feature::Features& features, const feature::FeatureGrid& grid,
                        const std::vector<ProjectedPoint>& points, std::vector<data::PointId>& matches,
                        double ratio, int max_distance) {
    int count = 0;
    std::vector<int> best_for_feature(features.size(), 256);
    for (const ProjectedPoint& p : points) {
        const std::vector<int> candidates =
            grid.in_area(p.pixel.x(), p.pixel.y(), p.radius, std::max(0, p.level - 1), p.level + 1);
        int best = 256, second = 256, best_idx = -1, best_level = -1, second_level = -1;
        for (int idx : candidates) {
            const auto i = static_cast<std::size_t>(idx);
            if (matches[i] != data::kNone)
                continue;
            const int d = feature::hamming(p.descriptor, features.descriptors[i]);
            if (d < best) {
                second = best;
                second_level = best_level;
                best = d;
                best_idx = idx;
                best_level = features.keypoints[i].octave;
            } else if (d < second) {
                second = d;
                second_level = features.keypoints[i].octave;
            }
        }
        if (best_idx < 0 || best > max_distance)
            continue;
        // Ratio test only between candidates of the same level (different levels differ anyway).
        if (best_level == second_level && best > ratio * second)
            continue;
        const auto i = static_cast<std::size_t>(best_idx);
        if (best >= best_for_feature[i])
            continue;
        best_for_feature[i] = best;
        matches[i] = p.id;
        ++count;
    }
    return count;
}

void keep_consistent_rotation(const feature::Features& f1, const feature::Features& f2,
                              std::vector<std::pair<int, int>>& pairs) {
    constexpr int kBins = 30;
    std::array<std::vector<std::size_t>, kBins> hist;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        float rot = f1.keypoints[static_cast<std::size_t>(pairs[k].first)].angle -
                    f2.keypoints[static_cast<std::size_t>(pairs[k].second)].angle;
        if (rot < 0)
            rot += 360.f;
        const int bin = std::min(kBins - 1, static_cast<int>(rot * kBins / 360.f));
        hist[static_cast<std::size_t>(bin)].push_back(k);
    }
    std::array<int, kBins> order{};
    for (int i = 0; i < kBins; ++i)
        order[static_cast<std::size_t>(i)] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) {
        return hist[static_cast<std::size_t>(a)].size() > hist[static_cast<std::size_t>(b)].size();
    });
    std::vector<bool> keep(pairs.size(), false);
    const std::size_t top = hist[static_cast<std::size_t>(order[0])].size();
    for (int r = 0; r < 3; ++r) {
        const auto& bin = hist[static_cast<std::size_t>(order[static_cast<std::size_t>(r)])];
        if (r > 0 && bin.size() < 0.1 * top)
            break;  // ORB-SLAM's rule: minor bins are noise
        for (std::size_t k : bin)
            keep[k] = true;
    }
    std::vector<std::pair<int, int>> out;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        if (keep[k])
            out.push_back(pairs[k]);
    }
    pairs.swap(out);
}

std::vector<int> match_in_window(const feature::Features& f1, const feature::Features& f2,
                                 const feature::FeatureGrid& grid2,
                                 const std::vector<Eigen::Vector2d>& search_centres, double window,
                                 double ratio) {
    std::vector<int> best_in_2(f2.size(), 256), owner(f2.size(), -1);
    std::vector<int> m12(f1.size(), -1);
    for (std::size_t i = 0; i < f1.size(); ++i) {
        const int level = f1.keypoints[i].octave;
        const Eigen::Vector2d& p = search_centres[i];
        int best = 256, second = 256, best_j = -1;
        for (int j : grid2.in_area(p.x(), p.y(), window, std::max(0, level - 1), level + 1)) {
            const int d = feature::hamming(f1.descriptors[i], f2.descriptors[static_cast<std::size_t>(j)]);
            if (d > best_in_2[static_cast<std::size_t>(j)])
                continue;
            if (d < best) {
                second = best;
                best = d;
                best_j = j;
            } else if (d < second) {
                second = d;
            }
        }
        if (best_j < 0 || best > kThresholdLow || best >= ratio * second)
            continue;
        const auto j = static_cast<std::size_t>(best_j);
        if (owner[j] >= 0)
            m12[static_cast<std::size_t>(owner[j])] = -1;  // a better claim wins
        owner[j] = static_cast<int>(i);
        best_in_2[j] = best;
        m12[i] = best_j;
    }
    std::vector<std::pair<int, int>> pairs;
    for (std::size_t i = 0; i < m12.size(); ++i) {
        if (m12[i] >= 0)
            pairs.emplace_back(static_cast<int>(i), m12[i]);
    }
    keep_consistent_rotation(f1, f2, pairs);
    std::vector<int> out(f1.size(), -1);
    for (const auto& [a, b] : pairs)
        out[static_cast<std::size_t>(a)] = b;
    return out;
}

std::vector<std::pair<int, int>> match_for_triangulation(const data::Keyframe& k1, const data::Keyframe& k2,
                                                         const Eigen::Matrix3d& f12,
                                                         const std::vector<double>& level_sigma2) {
    const feature::Features& a = k1.features();
    const feature::Features& b = k2.features();
    std::vector<int> free_b;
    for (std::size_t j = 0; j < b.size(); ++j) {
        if (k2.point(j) == data::kNone)
            free_b.push_back(static_cast<int>(j));
    }
    // Within the widest band any level allows (plus a pixel); each candidate is then held to its
    // own level's band. The smallest descriptor distance wins, the lowest index among equals.
    const double widest = std::sqrt(3.84 * *std::max_element(level_sigma2.begin(), level_sigma2.end()));
    const EpipolarCandidates candidates(b.undistorted, free_b, left_epipole(f12), widest + 1.0);
    // What each candidate is compared by, laid out in the candidates' slot order: a line's
    // candidates are then a few contiguous runs instead of scattered reads (the search was about
    // 12 % of recording time on KITTI 07; triangulation now takes 0.65x as long, same matches).
    struct Slot {
        feature::Descriptor descriptor;
        Eigen::Vector2d position;
        double band2;  // squared distance from the line its level accepts
        int feature;
    };
    std::vector<Slot> slots;
    slots.reserve(candidates.slots().size());
    for (int j : candidates.slots()) {
        const auto uj = static_cast<std::size_t>(j);
        slots.push_back({b.descriptors[uj], b.undistorted[uj],
                         3.84 * level_sigma2[static_cast<std::size_t>(b.keypoints[uj].octave)], j});
    }
    EpipolarCandidates::SlotRanges ranges;
    std::vector<int> best_for_b(b.size(), 256), owner(b.size(), -1);
    std::vector<int> m(a.size(), -1);
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (k1.point(i) != data::kNone)
            continue;
        const Eigen::Vector3d x1(a.undistorted[i].x(), a.undistorted[i].y(), 1.0);
        const Eigen::Vector3d line = f12 * x1;  // in k2: l . x2 = 0
        const double norm2 = line.x() * line.x() + line.y() * line.y();
        if (norm2 < 1e-18)
            continue;
        candidates.slots_for_line(line, ranges);
        int best = kThresholdLow + 1, best_j = -1;
        for (const auto& [first, last] : ranges) {
            for (int s = first; s < last; ++s) {
                const Slot& slot = slots[static_cast<std::size_t>(s)];
                const int d = feature::hamming(a.descriptors[i], slot.descriptor);
                if (d > best || (d == best && (best_j < 0 || slot.feature > best_j)))
                    continue;
                const double dist = line.x() * slot.position.x() + line.y() * slot.position.y() + line.z();
                if (dist * dist / norm2 > slot.band2)
                    continue;
                best = d;
                best_j = slot.feature;
            }
        }
        if (best_j < 0)
            continue;
        const auto j = static_cast<std::size_t>(best_j);
        if (best >= best_for_b[j])
            continue;
        if (owner[j] >= 0)
            m[static_cast<std::size_t>(owner[j])] = -1;
        owner[j] = static_cast<int>(i);
        best_for_b[j] = best;
        m[i] = best_j;
    }
    std::vector<std::pair<int, int>> pairs;
    for (std::size_t i = 0; i < m.size(); ++i) {
        if (m[i] >= 0)
            pairs.emplace_back(static_cast<int>(i), m[i]);
    }
    keep_consistent_rotation(a, b, pairs);
    return pairs;
}

}  // namespace blindnav::match
