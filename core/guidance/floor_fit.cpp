#include "core/guidance/floor_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "core/common/splitmix64.hpp"
#include "core/geometry/point_spread.hpp"

namespace blindnav::guidance {
namespace {

double quantile(std::vector<double> v, double q) {
    if (v.empty())
        return 0;
    const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
    std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
    return v[k];
}

// "Up" from the camera path, which is level: a walker's eyes stay at one height. A path that turns
// spans the horizontal plane, whose normal is up. A straight one only says that up is across it:
// the cameras' mean up (tilted along the path by the gaze's pitch) with the travel direction taken
// out. Oriented like the cameras' up.
Eigen::Vector3d up_from_path(const std::vector<Eigen::Vector3d>& centres, const Eigen::Vector3d& cameras_up) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(
        geometry::point_spread(centres).scatter);  // ascending
    const Eigen::Vector3d values = eig.eigenvalues();
    const Eigen::Vector3d travel = eig.eigenvectors().col(2);
    if (values(1) > 0.01 * values(2) && values(0) < 0.01 * values(1)) {
        Eigen::Vector3d n = eig.eigenvectors().col(0);
        if (n.dot(cameras_up) < 0)
            n = -n;
        if (n.dot(cameras_up) > std::cos(30.0 * M_PI / 180.0))
            return n;
    }
    return (cameras_up - cameras_up.dot(travel) * travel).normalized();
}

// The share of the walk a keyframe stands for: half the time to each neighbour. Keyframes come
// thicker in turns, where the scale drifts; counted by time, the median is the walk's, not the turns'.
double time_share(const std::vector<double>& stamps, std::size_t k) {
    const double before = k > 0 ? stamps[k] - stamps[k - 1] : 0;
    const double after = k + 1 < stamps.size() ? stamps[k + 1] - stamps[k] : 0;
    return std::max(1e-3, 0.5 * (before + after));
}

double weighted_median(std::vector<std::pair<double, double>> values) {
    std::sort(values.begin(), values.end());
    double total = 0;
    for (const auto& v : values)
        total += v.second;
    double sum = 0;
    for (const auto& [value, weight] : values) {
        sum += weight;
        if (sum >= 0.5 * total)
            return value;
    }
    return values.empty() ? 0 : values.back().first;
}

// The segment of the keyframes that see the point (a point is seen from one segment only).
int segment_of(const data::Map& map, const data::MapPoint& point) {
    if (const data::Keyframe* kf = map.keyframe(point.first_keyframe()))
        return kf->segment();
    for (const auto& [id, feature] : point.observations()) {
        if (const data::Keyframe* kf = map.keyframe(id))
            return kf->segment();
    }
    return -1;
}

// When a point was first mapped: the earliest keyframe that has it (its first one may be culled).
double first_seen(const data::Map& map, const data::MapPoint& point) {
    double t = 1e300;
    if (const data::Keyframe* kf = map.keyframe(point.first_keyframe()))
        t = kf->stamp().seconds();
    for (const auto& [id, feature] : point.observations()) {
        if (const data::Keyframe* kf = map.keyframe(id))
            t = std::min(t, kf->stamp().seconds());
    }
    return t;
}

double median_height(const Plane& plane, const std::vector<Eigen::Vector3d>& centres) {
    std::vector<double> heights;
    heights.reserve(centres.size());
    for (const auto& c : centres)
        heights.push_back(plane.signed_distance(c));
    return quantile(std::move(heights), 0.5);
}

// The camera height above the floor among `points` within `radius` of `centre` (measured across
// `up`): the median of the densest band of heights (`band` wide) near `expected`; nothing without
// `min_points` in it.
std::optional<double> local_height(const Eigen::Vector3d& centre, const std::vector<Eigen::Vector3d>& points,
                                   const Eigen::Vector3d& up, double expected, double radius, int min_points,
                                   double band) {
    std::vector<double> depths;
    const double r2 = radius * radius;
    for (const auto& p : points) {
        const Eigen::Vector3d d = centre - p;
        const double below = d.dot(up);
        if (below < 0.75 * expected || below > 1.25 * expected)
            continue;  // not this floor; drift along a route stays well inside 25 %
        if ((d - below * up).squaredNorm() < r2)
            depths.push_back(below);
    }
    if (depths.size() < static_cast<std::size_t>(min_points))
        return std::nullopt;
    std::sort(depths.begin(), depths.end());
    std::size_t best_first = 0, best_count = 0;
    for (std::size_t first = 0, last = 0; last < depths.size(); ++last) {
        while (depths[last] - depths[first] > band)
            ++first;
        if (last - first + 1 > best_count) {
            best_count = last - first + 1;
            best_first = first;
        }
    }
    if (best_count < static_cast<std::size_t>(min_points))
        return std::nullopt;
    return depths[best_first + best_count / 2];
}

}  // namespace

std::optional<FloorFit> fit_floor(const data::Map& map, std::string* reason, const FloorFitOptions& o) {
    auto fail = [&](const std::string& why) -> std::optional<FloorFit> {
        if (reason != nullptr)
            *reason = why;
        return std::nullopt;
    };
    const auto order = o.segment < 0 ? map.keyframes_in_order() : map.keyframes_in_order(o.segment);
    if (order.size() < 2)
        return fail(o.segment < 0 ? "the map has fewer than two keyframes"
                                  : "the part of the map has fewer than two keyframes");
    std::vector<Eigen::Vector3d> centres;
    std::vector<double> stamps;
    Eigen::Vector3d cameras_up = Eigen::Vector3d::Zero();
    for (data::KeyframeId id : order) {
        const data::Keyframe* kf = map.keyframe(id);
        centres.push_back(kf->centre());
        stamps.push_back(kf->stamp().seconds());
        cameras_up -= kf->camera_to_world().linear().col(1);  // camera y points down
    }
    const Eigen::Vector3d up = up_from_path(centres, cameras_up.normalized());

    // Candidates: points below their nearest keyframe centre, with how far below.
    std::vector<Eigen::Vector3d> candidates;
    std::vector<double> below, seen_at;
    const std::size_t stride = std::max<std::size_t>(1, centres.size() / 200);
    for (data::PointId id : map.point_ids()) {
        if (o.segment >= 0 && segment_of(map, *map.point(id)) != o.segment)
            continue;  // another part's coordinates
        const Eigen::Vector3d& p = map.point(id)->position();
        std::size_t nearest = 0;
        double best = 1e300;
        for (std::size_t k = 0; k < centres.size(); k += stride) {
            const double d = (centres[k] - p).squaredNorm();
            if (d < best) {
                best = d;
                nearest = k;
            }
        }
        const double depth = (centres[nearest] - p).dot(up);
        if (depth > 0) {
            candidates.push_back(p);
            below.push_back(depth);
            seen_at.push_back(first_seen(map, *map.point(id)));
        }
    }
    if (candidates.size() < 30)
        return fail("too few map points below the cameras (" + std::to_string(candidates.size()) + ")");

    // Hypotheses from the lower half only: the floor is the lowest surface, and walls, which have
    // more points, would otherwise be drawn nearly every time.
    const double median_below = quantile(below, 0.5);
    std::vector<std::size_t> low;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (below[i] >= median_below)
            low.push_back(i);
    }
    const double min_cos = std::cos(o.max_tilt_deg * M_PI / 180.0);
    SplitMix64 rng{12345};
    FloorFit best;
    for (int it = 0; it < o.iterations; ++it) {
        const Eigen::Vector3d& p0 = candidates[low[rng.next() % low.size()]];
        const Eigen::Vector3d& p1 = candidates[low[rng.next() % low.size()]];
        const Eigen::Vector3d& p2 = candidates[low[rng.next() % low.size()]];
        Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
        if (n.norm() < 1e-12)
            continue;
        n.normalize();
        if (n.dot(up) < 0)
            n = -n;
        if (n.dot(up) < min_cos)
            continue;  // not level with the path
        const Plane plane{n, -n.dot(p0)};
        const double h = median_height(plane, centres);
        if (!(h > 0))
            continue;  // the cameras must be above it
        const double tolerance = o.tolerance * h;
        int inliers = 0;
        for (const auto& p : candidates)
            inliers += std::abs(plane.signed_distance(p)) < tolerance;
        if (inliers > best.inliers) {
            best.plane = plane;
            best.inliers = inliers;
            best.camera_height_units = h;
        }
    }
    if (best.inliers < 20)
        return fail("no floor plane found among the map points below the cameras");

    // Least-squares refinement on the inliers; kept only if it stays level with the path.
    std::vector<Eigen::Vector3d> in;
    for (const auto& p : candidates) {
        if (std::abs(best.plane.signed_distance(p)) < o.tolerance * best.camera_height_units)
            in.push_back(p);
    }
    const geometry::PointSpread spread = geometry::point_spread(in);
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(spread.scatter, Eigen::ComputeFullU);
    Eigen::Vector3d n = svd.matrixU().col(2);
    if (n.dot(best.plane.normal) < 0)
        n = -n;
    if (n.dot(up) >= min_cos)
        best.plane = Plane{n, -n.dot(spread.mean)};
    best.camera_height_units = median_height(best.plane, centres);
    best.inliers = static_cast<int>(in.size());
    best.candidates = static_cast<int>(candidates.size());
    best.keyframes = static_cast<int>(centres.size());
    if (!(best.camera_height_units > 0))
        return fail("the fitted floor is not below the cameras");

    // Two measures of the camera height per keyframe, with opposite faults. Under it: the floor
    // around the keyframe, mapped seconds before it got there, so a drift of the scale in between
    // shows as a lag. Ahead of it: the floor points it sees itself, mapped in its own scale but
    // metres away, so a small error in "up" tilts them. The route's height is the median of both, by time;
    // the spread of the drift is taken from the first, which stays smooth along the route.
    const double h0 = best.camera_height_units;
    std::vector<double> heights;
    std::vector<std::pair<double, double>> both;  // height, the walk's time it stands for
    for (std::size_t k = 0; k < centres.size(); ++k) {
        std::vector<Eigen::Vector3d> under;  // of the same pass: see local_time_window
        for (std::size_t i = 0; i < candidates.size(); ++i) {
            if (std::abs(seen_at[i] - stamps[k]) <= o.local_time_window)
                under.push_back(candidates[i]);
        }
        const auto h = local_height(centres[k], under, best.plane.normal, h0, o.local_radius * h0,
                                    o.min_local_points, o.local_window * h0);
        best.keyframe_heights.push_back(h.value_or(0.0));
        if (h) {
            heights.push_back(*h);
            both.emplace_back(*h, time_share(stamps, k));
        }
        std::vector<Eigen::Vector3d> ahead;
        for (data::PointId id : map.keyframe(order[k])->points()) {
            if (const data::MapPoint* p = map.point(id))
                ahead.push_back(p->position());
        }
        if (const auto a = local_height(centres[k], ahead, best.plane.normal, h0,
                                        std::numeric_limits<double>::infinity(), o.min_ahead_points,
                                        o.local_window * h0)) {
            both.emplace_back(*a, time_share(stamps, k));
            ++best.ahead_heights;
        }
    }
    best.local_heights = static_cast<int>(heights.size());
    if (best.local_heights >= 3 && best.local_heights >= o.min_local_share * best.keyframes) {
        const double median = quantile(heights, 0.5);
        best.camera_height_units = weighted_median(std::move(both));
        // The spread of the drift, not of the head's bob: heights smoothed over a few keyframes
        // (about a second and a half, three steps) first.
        const std::size_t count = heights.size(), width = std::min<std::size_t>(o.spread_window, count);
        std::vector<double> smooth(count);
        for (std::size_t i = 0; i < count; ++i) {
            const std::size_t first = std::min(i - std::min(i, width / 2), count - width);
            smooth[i] = quantile(std::vector<double>(heights.begin() + static_cast<long>(first),
                                                     heights.begin() + static_cast<long>(first + width)),
                                 0.5);
        }
        best.height_spread = (quantile(smooth, 0.9) - quantile(smooth, 0.1)) / (2 * median);
    }
    return best;
}

}  // namespace blindnav::guidance
