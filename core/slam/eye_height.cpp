#include "core/slam/eye_height.hpp"

#include <algorithm>
#include <deque>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/guidance/floor_fit.hpp"

namespace blindnav::slam {
namespace {

double median(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

// When a point was first mapped: the earliest keyframe that sees it.
double first_mapped(const data::Map& map, const data::MapPoint& point) {
    double t = 1e300;
    for (const auto& [id, feature] : point.observations()) {
        if (const data::Keyframe* kf = map.keyframe(id))
            t = std::min(t, kf->stamp().seconds());
    }
    return t;
}

}  // namespace

std::optional<double> depth_beneath(const Eigen::Vector3d& centre, const Eigen::Vector3d& point,
                                    const Eigen::Vector3d& up, double expected, const EyeHeightOptions& o) {
    const Eigen::Vector3d d = centre - point;
    const double depth = d.dot(up);
    if (depth < o.min_share * expected || depth > o.max_share * expected)
        return std::nullopt;
    if ((d - depth * up).squaredNorm() > o.radius * o.radius * expected * expected)
        return std::nullopt;
    return depth;
}

std::vector<Beneath> densest_band(std::vector<Beneath> beneath, double width) {
    std::sort(beneath.begin(), beneath.end(),
              [](const Beneath& a, const Beneath& b) { return a.depth < b.depth; });
    std::size_t best_first = 0, best_count = 0;
    for (std::size_t first = 0, last = 0; last < beneath.size(); ++last) {
        while (beneath[last].depth - beneath[first].depth > width)
            ++first;
        if (last - first + 1 > best_count) {
            best_count = last - first + 1;
            best_first = first;
        }
    }
    const auto first = beneath.begin() + static_cast<long>(best_first);
    return {first, first + static_cast<long>(best_count)};
}

EyeHeightTerms add_eye_height_terms(const data::Map& map, PreparedBundle& bundle, int segment,
                                    const EyeHeightOptions& o) {
    guidance::FloorFitOptions floor_options;
    floor_options.segment = segment;
    const auto floor = guidance::fit_floor(map, nullptr, floor_options);
    if (!floor || !(floor->camera_height_units > 0))
        return {};
    const auto order = segment < 0 ? map.keyframes_in_order() : map.keyframes_in_order(segment);
    return add_eye_height_terms(map, bundle, order,
                                {.up = floor->plane.normal, .height = floor->camera_height_units}, o);
}

EyeHeightTerms add_eye_height_terms(const data::Map& map, PreparedBundle& bundle,
                                    const std::vector<data::KeyframeId>& order, const EyeHeightFloor& floor,
                                    const EyeHeightOptions& o) {
    if (!(floor.height > 0))
        return {};
    const Eigen::Vector3d up = floor.up;
    const double start = floor.height;

    std::unordered_map<data::KeyframeId, std::size_t> camera_index;
    for (std::size_t i = 0; i < bundle.cameras.size(); ++i)
        camera_index.emplace(bundle.cameras[i], i);
    // The bundle's points by when they were first mapped: a keyframe's floor was mapped from a few
    // metres back, seconds before it got there.
    std::vector<std::pair<double, std::size_t>> by_time;
    by_time.reserve(bundle.points.size());
    for (std::size_t i = 0; i < bundle.points.size(); ++i) {
        if (const data::MapPoint* p = map.point(bundle.points[i]))
            by_time.emplace_back(first_mapped(map, *p), i);
    }
    std::sort(by_time.begin(), by_time.end());

    optimize::BaFloor terms{.up = up, .height = start, .sigma = o.sigma, .terms = {}};
    EyeHeightTerms added{.height = start};
    std::deque<double> recent;  // the heights of the last keyframes with a floor
    for (data::KeyframeId id : order) {
        const auto camera = camera_index.find(id);
        const data::Keyframe* kf = map.keyframe(id);
        if (camera == camera_index.end() || kf == nullptr)
            continue;
        const double expected = recent.empty() ? start : median({recent.begin(), recent.end()});
        const Eigen::Vector3d centre = kf->centre();
        const double t = kf->stamp().seconds();
        std::vector<Beneath> beneath;
        auto it =
            std::lower_bound(by_time.begin(), by_time.end(), std::pair{t - o.time_window, std::size_t{0}});
        for (; it != by_time.end() && it->first <= t + o.time_window; ++it) {
            if (const auto depth = depth_beneath(centre, bundle.problem.points[it->second], up, expected, o))
                beneath.push_back({*depth, it->second});
        }
        const std::vector<Beneath> band = densest_band(std::move(beneath), o.band * expected);
        if (band.size() < static_cast<std::size_t>(o.min_points))
            continue;
        const double share = 1.0 / static_cast<double>(band.size());
        for (const Beneath& b : band)
            terms.terms.push_back({.camera = camera->second, .point = b.point, .share = share});
        recent.push_back(band[band.size() / 2].depth);
        if (recent.size() > static_cast<std::size_t>(o.running))
            recent.pop_front();
        ++added.keyframes;
        added.terms += static_cast<int>(band.size());
    }
    if (added.keyframes > 0)
        bundle.problem.floor = std::move(terms);
    return added;
}

}  // namespace blindnav::slam
