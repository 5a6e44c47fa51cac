#include "core/slam/local_eye_height.hpp"

#include <algorithm>
#include <vector>

#include "core/guidance/floor_fit.hpp"

namespace blindnav::slam {
namespace {

double median(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

// The length of the path of a segment's keyframes, map units.
double walked(const data::Map& map, int segment) {
    double length = 0;
    const data::Keyframe* last = nullptr;
    for (data::KeyframeId id : map.keyframes_in_order(segment)) {
        const data::Keyframe* kf = map.keyframe(id);
        if (last != nullptr)
            length += (kf->centre() - last->centre()).norm();
        last = kf;
    }
    return length;
}

}  // namespace

LocalEyeHeight::SegmentFloor* LocalEyeHeight::floor_of(const data::Map& map, int segment) {
    const std::size_t keyframes = map.keyframes_in_order(segment).size();
    if (keyframes < static_cast<std::size_t>(options_.min_keyframes))
        return nullptr;
    auto it = floors_.find(segment);
    const bool due = it == floors_.end() ||
                     keyframes >= it->second.fitted_at + static_cast<std::size_t>(options_.refit_keyframes) ||
                     static_cast<double>(keyframes) >=
                         (1 + options_.refit_growth) * static_cast<double>(it->second.fitted_at);
    if (!due)
        return &it->second;
    if (it == floors_.end()) {
        const auto tried = tried_at_.find(segment);
        if (tried != tried_at_.end() &&
            keyframes < tried->second + static_cast<std::size_t>(options_.min_keyframes))
            return nullptr;  // tried lately
        tried_at_[segment] = keyframes;
    }
    guidance::FloorFitOptions fit_options;
    fit_options.segment = segment;
    const auto fit = guidance::fit_floor(map, nullptr, fit_options);
    ++stats_.floor_fits;
    if (it == floors_.end() && fit &&
        walked(map, segment) < options_.min_walk_heights * fit->camera_height_units)
        return nullptr;
    if (!fit || !(fit->camera_height_units > 0)) {
        if (it == floors_.end())
            return nullptr;
        it->second.fitted_at = keyframes;  // keep the last "up"; try again when due
        return &it->second;
    }
    if (it == floors_.end()) {
        // The first height is the fit's: the segment's median over its floor.
        it = floors_.emplace(segment, SegmentFloor{}).first;
        it->second.heights.push_back(fit->camera_height_units);
    }
    it->second.up = fit->plane.normal;
    it->second.fitted_at = keyframes;
    return &it->second;
}

void LocalEyeHeight::start(int segment, const EyeHeightFloor& floor, std::size_t keyframes) {
    SegmentFloor& f = floors_[segment];
    f.up = floor.up;
    f.fitted_at = keyframes;
    f.heights = {floor.height};
}

double LocalEyeHeight::height(int segment) const {
    const auto it = floors_.find(segment);
    if (it == floors_.end() || it->second.heights.empty())
        return 0;
    return median({it->second.heights.begin(), it->second.heights.end()});
}

EyeHeightOptions LocalEyeHeight::terms_options() const {
    EyeHeightOptions o;
    o.sigma = options_.sigma;
    return o;
}

std::vector<data::PointId> LocalEyeHeight::floor_beneath(const data::Map& map,
                                                         const std::set<data::KeyframeId>& window,
                                                         int segment) {
    if (!enabled())
        return {};
    const SegmentFloor* floor = floor_of(map, segment);
    if (floor == nullptr || floor->heights.empty())
        return {};
    const double expected = height(segment);
    const EyeHeightOptions o = terms_options();
    double first = 1e300, last = -1e300;
    for (data::KeyframeId id : window) {
        if (const data::Keyframe* kf = map.keyframe(id)) {
            first = std::min(first, kf->stamp().seconds());
            last = std::max(last, kf->stamp().seconds());
        }
    }
    // The points of the segment's keyframes of that time, once each.
    std::vector<data::PointId> candidates;
    for (data::KeyframeId id : map.keyframes_in_order(segment)) {
        const data::Keyframe* kf = map.keyframe(id);
        const double t = kf->stamp().seconds();
        if (t < first - o.time_window || t > last)
            continue;
        for (data::PointId p : kf->points()) {
            if (p != data::kNone && map.point(p) != nullptr)
                candidates.push_back(p);
        }
    }
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    std::vector<data::PointId> out;
    for (data::KeyframeId id : window) {
        const data::Keyframe* kf = map.keyframe(id);
        if (kf == nullptr)
            continue;
        const Eigen::Vector3d centre = kf->centre();
        std::vector<Beneath> beneath;
        for (std::size_t i = 0; i < candidates.size(); ++i) {
            if (const auto depth =
                    depth_beneath(centre, map.point(candidates[i])->position(), floor->up, expected, o))
                beneath.push_back({*depth, i});
        }
        const std::vector<Beneath> band = densest_band(std::move(beneath), o.band * expected);
        if (band.size() < static_cast<std::size_t>(o.min_points))
            continue;
        for (const Beneath& b : band)
            out.push_back(candidates[b.point]);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

bool LocalEyeHeight::add_terms(const data::Map& map, PreparedBundle& bundle, int segment) {
    if (!enabled())
        return false;
    SegmentFloor* floor = floor_of(map, segment);
    if (floor == nullptr || floor->heights.empty())
        return false;
    const double expected = height(segment);
    std::vector<data::KeyframeId> order = bundle.cameras;
    std::sort(order.begin(), order.end(), [&](data::KeyframeId a, data::KeyframeId b) {
        return map.keyframe(a)->stamp().seconds() < map.keyframe(b)->stamp().seconds();
    });
    const EyeHeightTerms added =
        add_eye_height_terms(map, bundle, order, {.up = floor->up, .height = expected}, terms_options());
    if (added.keyframes == 0 || !bundle.problem.floor)
        return false;
    bundle.problem.floor->prior_sigma = options_.prior_sigma;
    ++stats_.adjustments;
    return true;
}

void LocalEyeHeight::solved(int segment, const PreparedBundle& bundle) {
    const auto it = floors_.find(segment);
    if (it == floors_.end() || !bundle.problem.floor || !(bundle.problem.floor->height > 0))
        return;
    it->second.heights.push_back(bundle.problem.floor->height);
    if (it->second.heights.size() > static_cast<std::size_t>(options_.running))
        it->second.heights.pop_front();
}

}  // namespace blindnav::slam
