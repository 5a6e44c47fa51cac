#include "core/guidance/ground_frame.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

#include "core/common/splitmix64.hpp"

namespace blindnav::guidance {
namespace {

double median(std::vector<double> v) {
    if (v.empty())
        return 0;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

}  // namespace

GroundFrame::GroundFrame(const Eigen::Vector3d& origin, const Eigen::Vector3d& up, const Eigen::Vector3d& a,
                         double metres_per_unit)
    : origin_(origin), up_(up.normalized()), scale_(metres_per_unit) {
    a_ = (a - a.dot(up_) * up_).normalized();
    b_ = a_.cross(up_);
}

GroundFrame GroundFrame::world_y_up() {
    return GroundFrame(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(), 1.0);
}

Eigen::Vector2d GroundFrame::to_ground(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - origin_;
    return scale_ * Eigen::Vector2d(d.dot(a_), d.dot(b_));
}

Eigen::Vector2d GroundFrame::heading(const Eigen::Isometry3d& camera_to_world) const {
    const Eigen::Vector3d z = camera_to_world.linear().col(2);
    return Eigen::Vector2d(z.dot(a_), z.dot(b_)).normalized();
}

double GroundFrame::height(const Eigen::Vector3d& p) const {
    return scale_ * (p - origin_).dot(up_);
}

std::optional<FloorFit> fit_floor(const data::Map& map, std::string* reason) {
    auto fail = [&](const std::string& why) -> std::optional<FloorFit> {
        if (reason != nullptr)
            *reason = why;
        return std::nullopt;
    };
    const auto order = map.keyframes_in_order();
    if (order.size() < 2)
        return fail("the map has fewer than two keyframes");
    std::vector<Eigen::Vector3d> centres;
    Eigen::Vector3d up_estimate = Eigen::Vector3d::Zero();
    for (data::KeyframeId id : order) {
        const data::Keyframe* kf = map.keyframe(id);
        centres.push_back(kf->centre());
        up_estimate -= kf->camera_to_world().linear().col(1);  // camera y points down
    }
    up_estimate.normalize();
    // Candidates: points below the nearest keyframe centre.
    std::vector<Eigen::Vector3d> candidates;
    for (data::PointId id : map.point_ids()) {
        const Eigen::Vector3d& p = map.point(id)->position();
        std::size_t nearest = 0;
        double best = 1e300;
        for (std::size_t k = 0; k < centres.size(); k += std::max<std::size_t>(1, centres.size() / 200)) {
            const double d = (centres[k] - p).squaredNorm();
            if (d < best) {
                best = d;
                nearest = k;
            }
        }
        if ((p - centres[nearest]).dot(up_estimate) < 0)
            candidates.push_back(p);
    }
    if (candidates.size() < 30)
        return fail("too few map points below the cameras (" + std::to_string(candidates.size()) + ")");

    SplitMix64 rng{12345};
    FloorFit best;
    std::vector<double> heights(centres.size());
    for (int it = 0; it < 400; ++it) {
        const Eigen::Vector3d& p0 = candidates[rng.next() % candidates.size()];
        const Eigen::Vector3d& p1 = candidates[rng.next() % candidates.size()];
        const Eigen::Vector3d& p2 = candidates[rng.next() % candidates.size()];
        Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
        if (n.norm() < 1e-12)
            continue;
        n.normalize();
        if (n.dot(up_estimate) < 0)
            n = -n;
        if (n.dot(up_estimate) < std::cos(25.0 * M_PI / 180.0))
            continue;  // not a floor
        Plane plane{n, -n.dot(p0)};
        for (std::size_t k = 0; k < centres.size(); ++k)
            heights[k] = plane.signed_distance(centres[k]);
        const double h = median(heights);
        if (!(h > 0))
            continue;                       // the cameras must be above it
        const double tolerance = 0.03 * h;  // ~5 cm at eye height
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
    // Least-squares refinement on the inliers.
    std::vector<Eigen::Vector3d> in;
    for (const auto& p : candidates) {
        if (std::abs(best.plane.signed_distance(p)) < 0.03 * best.camera_height_units)
            in.push_back(p);
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : in)
        mean += p;
    mean /= static_cast<double>(in.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : in)
        cov += (p - mean) * (p - mean).transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU);
    Eigen::Vector3d n = svd.matrixU().col(2);
    if (n.dot(best.plane.normal) < 0)
        n = -n;
    best.plane = Plane{n, -n.dot(mean)};
    for (std::size_t k = 0; k < centres.size(); ++k)
        heights[k] = best.plane.signed_distance(centres[k]);
    best.camera_height_units = median(heights);
    best.inliers = static_cast<int>(in.size());
    best.candidates = static_cast<int>(candidates.size());
    if (!(best.camera_height_units > 0))
        return fail("the fitted floor is not below the cameras");
    return best;
}

namespace {

// Up from the floor, origin at the first keyframe's foot point.
GroundFrame frame_on_floor(const data::Map& map, const FloorFit& floor, double metres_per_unit) {
    const data::Keyframe* first = map.keyframe(map.keyframes_in_order().front());
    const Eigen::Vector3d c = first->centre();
    const Eigen::Vector3d origin = c - floor.plane.signed_distance(c) * floor.plane.normal;
    const Eigen::Vector3d a = first->camera_to_world().linear().col(0);
    return GroundFrame(origin, floor.plane.normal, a, metres_per_unit);
}

}  // namespace

std::optional<GroundFrame> ground_frame_from_eye_height(const data::Map& map, double eye_height_m,
                                                        std::string* reason) {
    const auto floor = fit_floor(map, reason);
    if (!floor)
        return std::nullopt;
    return frame_on_floor(map, *floor, eye_height_m / floor->camera_height_units);
}

std::optional<GroundFrame> ground_frame_with_scale(const data::Map& map, double metres_per_unit,
                                                   std::string* reason) {
    const auto floor = fit_floor(map, reason);
    if (!floor)
        return std::nullopt;
    return frame_on_floor(map, *floor, metres_per_unit);
}

}  // namespace blindnav::guidance
