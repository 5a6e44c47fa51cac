#include "core/guidance/guide.hpp"

#include <cmath>

#include "core/geometry/ground_plane.hpp"

namespace blindnav::guidance {
namespace {

constexpr double kPassApartM = 3.0;  // two passes of a route over one place lie this far apart along it
constexpr double kSamePlaceM = 0.3;  // a pass this much farther than the nearest is still "here"

}  // namespace

const char* to_string(NextStep s) {
    switch (s) {
        case NextStep::straight:
            return "straight";
        case NextStep::slight_left:
            return "slight_left";
        case NextStep::left:
            return "left";
        case NextStep::turn_around:
            return "turn_around";
        case NextStep::slight_right:
            return "slight_right";
        case NextStep::right:
            return "right";
        case NextStep::arrived:
            return "arrived";
        case NextStep::unknown:
            return "unknown";
    }
    return "unknown";
}

Guide::Guide(Route route, GroundFrame frame, GuideOptions options)
    : route_(std::move(route)), frame_(frame), options_(options) {}

NextStep Guide::classify(double a) const {
    const double m = std::abs(a);
    if (m < options_.straight_deg)
        return NextStep::straight;
    if (m >= options_.turn_around_deg)
        return NextStep::turn_around;
    if (m < options_.slight_deg)
        return a > 0 ? NextStep::slight_right : NextStep::slight_left;
    return a > 0 ? NextStep::right : NextStep::left;
}

NextStep Guide::paper_rule(const Eigen::Vector2d& g, double route_s) const {
    // The nearest route keyframe ahead of the user's progress (one behind would point backwards),
    // and the K-th next one.
    const auto& samples = route_.samples();
    std::size_t nearest = samples.size() - 1;
    double best = 1e300;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const double d = (samples[i] - g).squaredNorm();
        const double ahead = route_.sample_s()[i] - route_s;
        if (ahead >= 0 && ahead < 3.0 && d < best) {
            best = d;
            nearest = i;
        }
    }
    const std::size_t ahead =
        std::min(samples.size() - 1, nearest + static_cast<std::size_t>(options_.paper_k));
    const Eigen::Vector2d v1 = samples[nearest] - g, v2 = samples[ahead] - g;
    if (v1.norm() < 1e-9 || v2.norm() < 1e-9)
        return NextStep::straight;
    const double cross = v1.x() * v2.y() - v1.y() * v2.x();  // > 0: v2 lies right of v1 (ground_plane.hpp)
    const double angle = std::acos(std::clamp(v1.normalized().dot(v2.normalized()), -1.0, 1.0)) * 180 / M_PI;
    if (angle < options_.paper_straight_deg)
        return NextStep::straight;
    return cross > 0 ? NextStep::right : NextStep::left;
}

geometry::PolylineProjection Guide::first_projection(const Eigen::Vector2d& g) const {
    // A route that ends where it began (a loop) passes the first position twice, and drift can put
    // its end the nearer. A walk starts at the start: of the passes about as near as the nearest,
    // take the earliest.
    const geometry::Polyline2d& dense = route_.dense();
    geometry::PolylineProjection best = dense.project(g);
    while (best.arc_length > kPassApartM) {
        const geometry::PolylineProjection earlier =
            dense.project_within(g, 0, best.arc_length - kPassApartM);
        if (earlier.distance > best.distance + kSamePlaceM)
            break;
        best = earlier;
    }
    return best;
}

Guidance Guide::update(const Eigen::Isometry3d& camera_to_world, PoseQuality quality) {
    Guidance out;
    if (quality != PoseQuality::trusted || route_.dense().empty())
        return out;  // no guess without a pose
    out.valid = true;
    const Eigen::Vector2d g = frame_.to_ground(camera_to_world.translation());
    out.position = g;
    // Stay on the stretch walked so far where the route passes close to itself (loops).
    const geometry::PolylineProjection p =
        progress_ < 0 ? first_projection(g)
                      : route_.dense().project_within(g, progress_ - 3.0, progress_ + 5.0);
    progress_ = p.arc_length;
    out.route_s = p.arc_length;
    out.route_left = std::max(0.0, route_.length() - p.arc_length);
    out.lateral_m = p.distance;
    out.signed_lateral_m = p.signed_offset;
    if (off_route_ ? p.distance < options_.back_on_route_m : p.distance > options_.off_route_m)
        off_route_ = !off_route_;
    out.off_route = off_route_;

    const Eigen::Vector2d heading = frame_.heading(camera_to_world);
    const Eigen::Vector2d target = route_.dense().point_at(p.arc_length + options_.look_ahead_m);
    const Eigen::Vector2d to_target = target - g;
    out.heading_error_deg =
        to_target.norm() < 1e-6 ? 0.0 : geometry::signed_angle_right(heading, to_target) * 180 / M_PI;
    out.paper_step = paper_rule(g, p.arc_length);
    for (const TurnPoint& turn : route_.turn_points()) {
        if (turn.s > p.arc_length) {
            out.turn_ahead = TurnAhead{turn.s, turn.s - p.arc_length, turn.angle_deg};
            break;
        }
    }
    out.arrived = out.route_left < options_.arrive_m;
    if (out.arrived) {
        out.next_step = NextStep::arrived;
    } else if (options_.method == StepMethod::paper) {
        out.next_step = out.paper_step;
    } else {
        out.next_step = classify(out.heading_error_deg);
    }
    return out;
}

}  // namespace blindnav::guidance
