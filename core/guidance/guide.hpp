#pragma once
// Guidance for one frame: where the user is on the route, how far off it, which way to go next, and
// whether they have arrived. It holds the little state guidance needs (progress along the route,
// the off-route hysteresis) and never guesses: without a trusted pose it says so.

#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "core/guidance/ground_frame.hpp"
#include "core/guidance/route.hpp"

namespace blindnav::guidance {

enum class NextStep { straight, slight_left, left, turn_around, slight_right, right, arrived, unknown };
const char* to_string(NextStep step);

enum class StepMethod {
    heading,  // the signed angle between where the user faces and a point ahead on the route (default)
    paper,    // the published rule: sign of the cross product camera->nearest keyframe, camera->K-th next
};

enum class PoseQuality { trusted, low_confidence, lost };

struct GuideOptions {
    double off_route_m = 0.60;      // alert beyond
    double back_on_route_m = 0.45;  // clear below (hysteresis)
    double look_ahead_m = 1.5;
    double straight_deg = 20;      // |angle| below: straight
    double slight_deg = 35;        // below: slight left/right; above: left/right
    double turn_around_deg = 150;  // above: turn around
    double arrive_m = 0.75;        // route left below: arrived
    int paper_k = 5;
    double paper_straight_deg = 20;  // the paper's rule: angle between the two rays below: straight
    StepMethod method = StepMethod::heading;
};

struct TurnAhead {
    double s = 0;           // where the turn is along the route, metres (identifies it)
    double distance_m = 0;  // from the user, along the route
    double angle_deg = 0;   // > 0 right
};

struct Guidance {
    bool valid = false;                                  // a trusted pose was given
    Eigen::Vector2d position = Eigen::Vector2d::Zero();  // ground, metres
    double route_s = 0, route_left = 0;
    double lateral_m = 0;
    double signed_lateral_m = 0;  // > 0: the user is right of the route (go left to return)
    bool off_route = false;
    double heading_error_deg = 0;  // > 0: the route lies to the user's right
    NextStep next_step = NextStep::unknown;
    NextStep paper_step = NextStep::unknown;  // the paper's rule, always computed beside
    bool arrived = false;
    std::optional<TurnAhead> turn_ahead;  // the route's next turn, if any is left
    // The user has come to the end of a mapped part of the route that is not its end (the recording
    // left a stretch unmapped: session::RoutePlan): guidance is paused (valid is false) until the
    // next part is found.
    bool at_gap = false;
    // The route ends where this part ends (false on a part before a gap: its end is not "arrived").
    bool last_part = true;
};

class Guide {
  public:
    Guide(Route route, GroundFrame frame, GuideOptions options = {});

    // camera_to_world in the map frame.
    Guidance update(const Eigen::Isometry3d& camera_to_world, PoseQuality quality);
    const Route& route() const { return route_; }
    const GroundFrame& frame() const { return frame_; }

    // Classification of a signed angle (degrees, > 0 right) by the options' thresholds.
    NextStep classify(double angle_deg) const;

  private:
    NextStep paper_rule(const Eigen::Vector2d& position, double route_s) const;
    // Where on the route the first trusted pose is (no progress yet to stay near).
    geometry::PolylineProjection first_projection(const Eigen::Vector2d& ground_position) const;

    Route route_;
    GroundFrame frame_;
    GuideOptions options_;
    double progress_ = -1;  // route_s of the last trusted frame; < 0 before the first
    bool off_route_ = false;
};

}  // namespace blindnav::guidance
